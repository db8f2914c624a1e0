#pragma once
/// \file NMSBuilder / ALBA (MAF) projects: the MSF XML of an .nms project (MSF 2.x). The
/// project is a tree of VMEs (virtual medical entities: groups, surfaces, landmark clouds and
/// their landmarks, meters...), each with a pose matrix, tags and linked data files. Positions
/// are in the project's units (millimetres for NMSBuilder projects).
#include <io/error.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace msk::io::nms {

/// A tag of a VME's tag array (TItem): Type "NUM" (values parsed as numbers) or "STR".
struct Tag {
  std::string name;
  std::string type;
  std::vector<std::string> values;  ///< The TC components as written.
  std::vector<double> numbers;      ///< The components of a NUM tag (empty for STR).
  bool operator==(const Tag&) const = default;
};

/// A data item of a VME's DataVector (VItem): the file holding e.g. a surface's vtkPolyData.
struct DataItem {
  std::string url;                  ///< As written, relative to the project.
  int64_t id = 0;                   ///< The item Id (NNN of "<project>.NNN.vtk").
  std::string data_type;            ///< e.g. "vtkPolyData".
  double time_stamp = 0.0;
  std::filesystem::path file;       ///< The existing file the URL resolves to; empty if none found.
  bool operator==(const DataItem&) const = default;
};

/// A link from one VME to another (e.g. a meter's StartVME).
struct Link {
  std::string name;
  int64_t node_id = 0;
  bool operator==(const Link&) const = default;
};

/// A VME. `matrix` is its pose in its parent (the first, earliest Matrix of its MatrixVector,
/// else its Transform, else identity), row-major as written; `world_matrix` is the product of
/// the matrices from the root down to this node.
struct Node {
  std::string name;
  std::string type;                 ///< e.g. "albaVMESurface", "mafVMELandmarkCloud".
  int64_t id = 0;
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d world_matrix = Eigen::Matrix4d::Identity();
  std::vector<Tag> tags;
  std::vector<DataItem> data;
  std::vector<Link> links;
  std::vector<Node> children;       ///< In file order (not sorted).
  bool operator==(const Node&) const = default;

  /// True when the type names that kind of VME (any prefix: maf, alba, med...).
  bool is_surface() const;
  bool is_landmark_cloud() const;
  bool is_landmark() const;
  bool is_group() const;
  /// The tag named `tag_name`, or nullptr.
  const Tag* tag(std::string_view tag_name) const;
  /// The single number of NUM tag `tag_name`, or nullopt when absent or not one number.
  std::optional<double> number(std::string_view tag_name) const;
  /// The direct child named `child_name`, or nullptr.
  const Node* child(std::string_view child_name) const;
  /// World position of the node's origin (translation column of world_matrix).
  Eigen::Vector3d world_position() const { return world_matrix.block<3, 1>(0, 3); }
};

/// A landmark of a cloud with its position in the project (world) frame.
struct Landmark {
  std::string name;
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();
  bool operator==(const Landmark&) const = default;
};

/// A surface VME with its data file and mass tag.
struct Surface {
  std::string name;
  int64_t node_id = 0;
  int64_t item_id = 0;              ///< DataVector item Id (the NNN of the file).
  std::string url;
  std::filesystem::path file;       ///< Resolved existing file, empty if not found.
  std::optional<double> surface_mass;  ///< SURFACE_MASS tag (NMSBuilder: enclosed volume, mm³).
  Eigen::Matrix4d world_matrix = Eigen::Matrix4d::Identity();
};

/// A whole project.
struct Project {
  std::string file;                 ///< Name given to the reader.
  std::string version;              ///< MSF Version attribute, e.g. "2.2".
  Node root;

  /// The first node named `name` in depth-first file order, or nullptr.
  const Node* find(std::string_view name) const;
  /// All surface nodes with their first data item, depth-first.
  std::vector<Surface> surfaces() const;
  /// All landmark cloud nodes, depth-first.
  std::vector<const Node*> landmark_clouds() const;
  /// The landmarks (landmark children) of cloud `cloud`, in file order, positions in the world
  /// frame. Throws std::out_of_range when no landmark cloud has that name.
  std::vector<Landmark> landmarks(std::string_view cloud) const;
};

/// How to read a project.
struct ReadOptions {
  /// Directories searched, in order, for the files DataVector URLs name. Empty: the project's
  /// directory, then its "meshes" subdirectory.
  std::vector<std::filesystem::path> data_directories;
};

}  // namespace msk::io::nms

namespace msk::io {

using NmsProject = nms::Project;
using NmsNode = nms::Node;
using NmsReadOptions = nms::ReadOptions;

/// Reads the MSF XML of the .nms project at `path`, resolving data files per `options`.
/// \throws IoError when the file cannot be read.
/// \throws ParseError (file and XML line) for malformed XML, a root that is not <MSF> holding a
///   <Root>, a node without Name, Type or Id, a non-numeric or non-finite number (Id, NUM tag,
///   matrix), a matrix that is not 16 numbers, a tag whose Mult differs from its value count,
///   or a child count that differs from NumberOfItems.
NmsProject read_nms(const std::filesystem::path& path, const NmsReadOptions& options = {});

/// Parses an MSF document held in memory. `name` names the input in errors; data files are
/// resolved against options.data_directories only (none found when it is empty).
/// \throws ParseError as read_nms does.
NmsProject parse_nms(std::span<const std::byte> bytes, const std::string& name, const NmsReadOptions& options = {});

}  // namespace msk::io

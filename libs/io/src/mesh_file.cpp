// Mesh files by extension.
#include <io/mesh_file.hpp>

#include <io/error.hpp>
#include <io/obj.hpp>
#include <io/off.hpp>
#include <io/ply.hpp>
#include <io/vtk_legacy.hpp>

#include <string>

namespace msk::io {

namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return ext;
}

}  // namespace

PolyData read_mesh(const std::filesystem::path& path, const MeshReadOptions& options) {
  const std::string ext = lower_extension(path);
  if (ext == ".vtk") return read_vtk_legacy(path, options);
  if (ext == ".vtp") return read_vtp(path, options);
  if (ext == ".stl") return read_stl(path, options);
  if (ext == ".obj") return read_obj(path, options);
  if (ext == ".ply") return read_ply(path, options);
  if (ext == ".off") return read_off(path, options);
  throw IoError("cannot read " + path.string() + ": unknown mesh extension '" + path.extension().string() +
                "' (known: .vtk .vtp .stl .obj .ply .off)");
}

void write_mesh(const std::filesystem::path& path, const PolyData& data, const MeshWriteOptions& options) {
  const std::string ext = lower_extension(path);
  if (ext == ".vtp") return write_vtp(path, data, options.vtp);
  if (ext == ".stl") return write_stl(path, data.mesh, options.stl);
  if (ext == ".vtk") return write_vtk_legacy(path, data, options.vtk);
  throw IoError("cannot write " + path.string() + ": unknown mesh extension '" + path.extension().string() +
                "' (writable: .vtp .stl .vtk)");
}

}  // namespace msk::io

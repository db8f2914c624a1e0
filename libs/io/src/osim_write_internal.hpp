#pragma once
// Private interface between the .osim writer's translation units (osim_write*.cpp).
#include <io/osim.hpp>

#include <tinyxml2.h>

#include <string>
#include <vector>

namespace msk::io::osim::detail {

/// An XML element writer over tinyxml2's printer (escapes text and attributes).
class XmlOut {
 public:
  XmlOut() : printer_(nullptr, false) {}
  /// Opens <tag> (with name="..." when `name` is given).
  void open(const char* tag, const std::string* name = nullptr);
  void open(const char* tag, const std::string& name) { open(tag, &name); }
  /// Adds an attribute to the element just opened.
  void attribute(const char* key, const char* value) { printer_.PushAttribute(key, value); }
  void close() { printer_.CloseElement(); }
  /// <tag>text</tag>
  void leaf(const char* tag, const std::string& text);
  void leaf(const char* tag, double value);
  void leaf(const char* tag, const Vec3& value);
  void leaf(const char* tag, const std::vector<double>& values);
  void leaf(const char* tag, bool value) { leaf(tag, std::string(value ? "true" : "false")); }
  /// <tag><objects/><groups/></tag> style empty set.
  void empty_set(const char* tag);
  void declaration(const char* text) { printer_.PushDeclaration(text); }
  std::string str() const { return printer_.CStr(); }

 private:
  tinyxml2::XMLPrinter printer_;
};

/// Shortest text that reads back to exactly `value`.
std::string format_number(double value);
/// "/ground" or "/bodyset/<name>".
std::string body_path(const Model& model, const std::string& body);
/// "/jointset/<joint>/<coordinate>"; throws std::invalid_argument when no joint has it.
std::string coordinate_path(const Model& model, const std::string& coordinate);

/// Writes `f` as a function element (a MultiplierFunction around it when scale != 1), with
/// name="<name>" when `name` is not null. Throws std::invalid_argument for unsupported ones.
void write_function(XmlOut& out, const Function& f, const char* name);
/// Writes the MarkerSet.
void write_markers(XmlOut& out, const Model& model);
/// Writes one CoordinateCouplerConstraint (osim_constraint.cpp). \pre c is a coupler.
void write_coupler(XmlOut& out, const Constraint& c);
/// Writes the ForceSet (muscles as `options.muscle_class`).
void write_forces(XmlOut& out, const Model& model, const OsimWriteOptions& options);
/// Throws std::invalid_argument describing the first inconsistency write_osim cannot write.
void check_writable(const Model& model);

}  // namespace msk::io::osim::detail

// ParaView collection files (.pvd): a VTKFile of type Collection listing DataSets.
#include "mesh_text.hpp"
#include <io/vtp.hpp>

#include "mesh_bytes.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace msk::io {

namespace {

}  // namespace

void write_pvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries) {
  std::string xml =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const PvdEntry& e : entries) {
    if (!std::isfinite(e.timestep))
      throw std::invalid_argument("write_pvd: entry " + e.file.generic_string() + " has a non-finite timestep");
    char ts[32];
    std::snprintf(ts, sizeof ts, "%.17g", e.timestep);
    xml += std::string("    <DataSet timestep=\"") + ts + "\" group=\"\" part=\"" + std::to_string(e.part) +
           "\" file=\"" + meshio::escape_xml(e.file.generic_string()) + "\"/>\n";
  }
  xml += "  </Collection>\n</VTKFile>\n";
  meshio::write_file_bytes(path, std::as_bytes(std::span(xml.data(), xml.size())));
}

std::vector<PvdEntry> read_pvd(const std::filesystem::path& path) {
  const std::vector<std::byte> bytes = meshio::read_file_bytes(path);
  const std::string name = path.string();
  const std::string_view text = meshio::as_chars(bytes);
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
    throw ParseError(name, Position::line, static_cast<uint64_t>(std::max(doc.ErrorLineNum(), 1)),
                     std::string("malformed XML: ") + doc.ErrorStr());
  const tinyxml2::XMLElement* root = doc.RootElement();
  const char* type = root->Attribute("type");
  if (std::string_view(root->Name()) != "VTKFile" || type == nullptr || std::string_view(type) != "Collection")
    throw ParseError(name, Position::line, static_cast<uint64_t>(root->GetLineNum()),
                     "not a VTKFile of type Collection");
  const tinyxml2::XMLElement* coll = root->FirstChildElement("Collection");
  if (coll == nullptr)
    throw ParseError(name, Position::line, static_cast<uint64_t>(root->GetLineNum()), "no Collection element");
  std::vector<PvdEntry> out;
  for (const auto* d = coll->FirstChildElement("DataSet"); d != nullptr; d = d->NextSiblingElement("DataSet")) {
    const auto line = static_cast<uint64_t>(d->GetLineNum());
    PvdEntry e;
    const char* file = d->Attribute("file");
    if (file == nullptr) throw ParseError(name, Position::line, line, "DataSet has no file attribute");
    e.file = file;
    if (const char* ts = d->Attribute("timestep"); ts != nullptr) {
      const std::string_view s(ts);
      const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), e.timestep);
      if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(e.timestep))
        throw ParseError(name, Position::line, line,
                         "DataSet timestep \"" + std::string(s.substr(0, 40)) + "\" is not a finite number");
    }
    if (d->QueryIntAttribute("part", &e.part) == tinyxml2::XML_WRONG_ATTRIBUTE_TYPE)
      throw ParseError(name, Position::line, line, "DataSet part is not an integer");
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace msk::io

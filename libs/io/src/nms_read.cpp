// The .nms (ALBA / MAF MSF XML) reader: the VME tree, matrices, tags, data items, links.
#include <io/nms.hpp>

#include "model_xml.hpp"

#include <charconv>
#include <system_error>

namespace msk::io {

namespace {

using model_xml::Reader;
using tinyxml2::XMLElement;

int64_t integer_attribute(const Reader& reader, const XMLElement& e, const char* name) {
  const std::string text = reader.attribute(e, name);
  int64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) {
    reader.fail(e, std::string("attribute ") + name + " is not an integer: '" + text.substr(0, 40) + "'");
  }
  return v;
}

// Checks the NumberOfItems-style attribute `count_name` of `e` (when present) against `actual`.
void check_count(const Reader& reader, const XMLElement& e, const char* count_name, std::size_t actual) {
  if (e.Attribute(count_name) == nullptr) return;
  const int64_t declared = integer_attribute(reader, e, count_name);
  if (declared != static_cast<int64_t>(actual)) {
    reader.fail(e, std::string(count_name) + " is " + std::to_string(declared) + " but " + std::to_string(actual) +
                       " items are present");
  }
}

Eigen::Matrix4d read_matrix(const Reader& reader, const XMLElement& e) {
  const auto v = reader.numbers(e, 16);
  Eigen::Matrix4d m;
  for (std::size_t r = 0; r < 4; ++r) {
    for (std::size_t c = 0; c < 4; ++c) m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = v[r * 4 + c];
  }
  return m;
}

nms::Tag read_tag(const Reader& reader, const XMLElement& e) {
  nms::Tag tag;
  tag.name = reader.attribute(e, "Name");
  tag.type = e.Attribute("Type") != nullptr ? e.Attribute("Type") : "STR";
  for (const XMLElement* item = e.FirstChildElement("TItem"); item != nullptr; item = item->NextSiblingElement("TItem")) {
    for (const XMLElement* c = item->FirstChildElement("TC"); c != nullptr; c = c->NextSiblingElement("TC")) {
      tag.values.push_back(Reader::text(*c));
      if (tag.type == "NUM") tag.numbers.push_back(reader.number(*c));
    }
  }
  check_count(reader, e, "Mult", tag.values.size());
  return tag;
}

void read_attributes(const Reader& reader, const XMLElement& node, nms::Node& out) {
  const XMLElement* attributes = Reader::child(node, "Attributes");
  if (attributes == nullptr) return;
  std::size_t items = 0;
  for (const XMLElement* item = attributes->FirstChildElement("Item"); item != nullptr;
       item = item->NextSiblingElement("Item")) {
    ++items;
    const char* type = item->Attribute("Type");
    if (type == nullptr || std::string_view(type).find("TagArray") == std::string_view::npos) continue;
    std::size_t tags = 0;
    for (const XMLElement* t = item->FirstChildElement("TItem"); t != nullptr; t = t->NextSiblingElement("TItem")) {
      out.tags.push_back(read_tag(reader, *t));
      ++tags;
    }
    check_count(reader, *item, "NumberOfTags", tags);
  }
  check_count(reader, *attributes, "NumberOfItems", items);
}

void read_pose(const Reader& reader, const XMLElement& node, nms::Node& out) {
  if (const XMLElement* vector = Reader::child(node, "MatrixVector")) {
    std::size_t count = 0;
    double earliest = 0.0;
    for (const XMLElement* m = vector->FirstChildElement("Matrix"); m != nullptr; m = m->NextSiblingElement("Matrix")) {
      const double time = m->Attribute("TimeStamp") != nullptr ? reader.parse_number(m->Attribute("TimeStamp"), *m) : 0.0;
      const Eigen::Matrix4d matrix = read_matrix(reader, *m);
      if (count == 0 || time < earliest) {
        out.matrix = matrix;
        earliest = time;
      }
      ++count;
    }
    check_count(reader, *vector, "NumberOfItems", count);
    if (count > 0) return;
  }
  if (const XMLElement* transform = Reader::child(node, "Transform")) out.matrix = read_matrix(reader, *transform);
}

std::filesystem::path resolve(const std::string& url, const std::vector<std::filesystem::path>& directories) {
  if (url.empty()) return {};
  for (const auto& dir : directories) {
    std::error_code ec;
    std::filesystem::path candidate = dir / model_xml::normalise_separators(url);
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
  }
  return {};
}

void read_data(const Reader& reader, const XMLElement& node, const std::vector<std::filesystem::path>& directories,
               nms::Node& out) {
  const XMLElement* vector = Reader::child(node, "DataVector");
  if (vector == nullptr) return;
  std::size_t count = 0;
  for (const XMLElement* v = vector->FirstChildElement("VItem"); v != nullptr; v = v->NextSiblingElement("VItem")) {
    nms::DataItem item;
    item.url = Reader::text_or(*v, "URL", "");
    if (const XMLElement* id = Reader::child(*v, "Id")) item.id = reader.integer(*id);
    item.data_type = Reader::text_or(*v, "DataType", "");
    item.time_stamp = reader.number_or(*v, "TimeStamp", 0.0);
    item.file = resolve(item.url, directories);
    out.data.push_back(std::move(item));
    ++count;
  }
  check_count(reader, *vector, "NumberOfItems", count);
}

nms::Node read_node(const Reader& reader, const XMLElement& e, const Eigen::Matrix4d& parent_world,
                    const std::vector<std::filesystem::path>& directories) {
  nms::Node node;
  node.name = reader.attribute(e, "Name");
  node.type = reader.attribute(e, "Type");
  node.id = integer_attribute(reader, e, "Id");
  read_attributes(reader, e, node);
  read_pose(reader, e, node);
  node.world_matrix = parent_world * node.matrix;
  read_data(reader, e, directories, node);
  if (const XMLElement* links = Reader::child(e, "Links")) {
    for (const XMLElement* l = links->FirstChildElement("Link"); l != nullptr; l = l->NextSiblingElement("Link")) {
      node.links.push_back({reader.attribute(*l, "Name"), integer_attribute(reader, *l, "NodeId")});
    }
    check_count(reader, *links, "NumberOfLinks", node.links.size());
  }
  if (const XMLElement* children = Reader::child(e, "Children")) {
    for (const XMLElement* c = children->FirstChildElement("Node"); c != nullptr; c = c->NextSiblingElement("Node")) {
      node.children.push_back(read_node(reader, *c, node.world_matrix, directories));
    }
    check_count(reader, *children, "NumberOfItems", node.children.size());
  }
  return node;
}

NmsProject parse_with(std::span<const std::byte> bytes, const std::string& name,
                      const std::vector<std::filesystem::path>& directories) {
  const Reader reader(name);
  const std::string text = model_xml::to_utf8_text(bytes, name);
  tinyxml2::XMLDocument doc;
  reader.parse(doc, text);
  const XMLElement& msf = *doc.RootElement();
  if (std::string_view(msf.Name()) != "MSF") reader.fail(msf, "not an MSF document (expected <MSF>)");
  NmsProject project;
  project.file = name;
  project.version = msf.Attribute("Version") != nullptr ? msf.Attribute("Version") : "";
  project.root = read_node(reader, reader.require(msf, "Root"), Eigen::Matrix4d::Identity(), directories);
  return project;
}

}  // namespace

NmsProject parse_nms(std::span<const std::byte> bytes, const std::string& name, const NmsReadOptions& options) {
  return parse_with(bytes, name, options.data_directories);
}

NmsProject read_nms(const std::filesystem::path& path, const NmsReadOptions& options) {
  const auto bytes = model_xml::read_file(path);
  std::vector<std::filesystem::path> directories = options.data_directories;
  if (directories.empty()) {
    const std::filesystem::path dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
    directories = {dir, dir / "meshes"};
  }
  return parse_with(bytes, path.string(), directories);
}

}  // namespace msk::io

// Queries of an .nms project: nodes by name, surfaces, landmark clouds and landmarks.
#include <io/nms.hpp>

#include <algorithm>
#include <functional>
#include <stdexcept>

namespace msk::io::nms {

namespace {

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// Calls `visit` on `node` and its descendants depth-first until it returns true; returns that node.
const Node* depth_first(const Node& node, const std::function<bool(const Node&)>& visit) {
  if (visit(node)) return &node;
  for (const auto& c : node.children) {
    if (const Node* found = depth_first(c, visit)) return found;
  }
  return nullptr;
}

}  // namespace

bool Node::is_surface() const { return ends_with(type, "VMESurface"); }
bool Node::is_landmark_cloud() const { return ends_with(type, "VMELandmarkCloud"); }
bool Node::is_landmark() const { return ends_with(type, "VMELandmark"); }
bool Node::is_group() const { return ends_with(type, "VMEGroup"); }

const Tag* Node::tag(std::string_view tag_name) const {
  const auto it = std::find_if(tags.begin(), tags.end(), [&](const Tag& t) { return t.name == tag_name; });
  return it == tags.end() ? nullptr : &*it;
}

std::optional<double> Node::number(std::string_view tag_name) const {
  const Tag* t = tag(tag_name);
  if (t == nullptr || t->numbers.size() != 1) return std::nullopt;
  return t->numbers[0];
}

const Node* Node::child(std::string_view child_name) const {
  const auto it = std::find_if(children.begin(), children.end(), [&](const Node& n) { return n.name == child_name; });
  return it == children.end() ? nullptr : &*it;
}

const Node* Project::find(std::string_view name) const {
  return depth_first(root, [&](const Node& n) { return n.name == name; });
}

std::vector<Surface> Project::surfaces() const {
  std::vector<Surface> out;
  depth_first(root, [&](const Node& n) {
    if (!n.is_surface()) return false;
    Surface s;
    s.name = n.name;
    s.node_id = n.id;
    if (!n.data.empty()) {
      s.item_id = n.data.front().id;
      s.url = n.data.front().url;
      s.file = n.data.front().file;
    }
    s.surface_mass = n.number("SURFACE_MASS");
    s.world_matrix = n.world_matrix;
    out.push_back(std::move(s));
    return false;
  });
  return out;
}

std::vector<const Node*> Project::landmark_clouds() const {
  std::vector<const Node*> out;
  depth_first(root, [&](const Node& n) {
    if (n.is_landmark_cloud()) out.push_back(&n);
    return false;
  });
  return out;
}

std::vector<Landmark> Project::landmarks(std::string_view cloud) const {
  const Node* c = depth_first(root, [&](const Node& n) { return n.is_landmark_cloud() && n.name == cloud; });
  if (c == nullptr) throw std::out_of_range(file + ": no landmark cloud named '" + std::string(cloud) + "'");
  std::vector<Landmark> out;
  for (const auto& child : c->children) {
    if (child.is_landmark()) out.push_back({child.name, child.world_position()});
  }
  return out;
}

}  // namespace msk::io::nms

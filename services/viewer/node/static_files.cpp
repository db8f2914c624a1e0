// The page's files: request targets resolved inside the web root, with their content types.
#include <viewer_node/server_state.hpp>

#include <fstream>
#include <map>
#include <sstream>

namespace msk::viewer {

namespace {

std::string content_type_of(const std::filesystem::path& path) {
  static const std::map<std::string, std::string> types = {{".html", "text/html; charset=utf-8"},
                                                           {".js", "text/javascript; charset=utf-8"},
                                                           {".mjs", "text/javascript; charset=utf-8"},
                                                           {".css", "text/css; charset=utf-8"},
                                                           {".json", "application/json"},
                                                           {".png", "image/png"},
                                                           {".svg", "image/svg+xml"},
                                                           {".wasm", "application/wasm"},
                                                           {".map", "application/json"},
                                                           {".ico", "image/x-icon"}};
  const auto it = types.find(path.extension().string());
  return it == types.end() ? "application/octet-stream" : it->second;
}

}  // namespace

std::optional<StaticFile> read_static_file(const std::filesystem::path& web_root, std::string_view target) {
  if (const auto q = target.find_first_of("?#"); q != std::string_view::npos) target = target.substr(0, q);
  // "//x" would make the path below absolute, outside the web root.
  if (target.empty() || target.front() != '/' || target.starts_with("//")) return std::nullopt;
  if (target.find("..") != std::string_view::npos || target.find('\\') != std::string_view::npos ||
      target.find('\0') != std::string_view::npos)
    return std::nullopt;
  std::string relative(target.substr(1));
  if (relative.empty() || relative.back() == '/') relative += "index.html";
  const auto path = web_root / relative;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream body;
  body << in.rdbuf();
  return StaticFile{.body = std::move(body).str(), .content_type = content_type_of(path)};
}

}  // namespace msk::viewer

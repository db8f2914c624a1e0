// The page's files (read_static_file): request targets resolved inside the web root, "/" and
// "/dir/" as index.html, the query string and fragment stripped, the content type from the
// extension; targets with "..", a backslash or a NUL, without a leading slash, or naming a
// missing file or a directory serve nothing.
#include <viewer_node/server_state.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/temp_dir.hpp"

namespace {

using msk::viewer::read_static_file;

void write_file(const std::filesystem::path& path, const std::string& content) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << content;
}

class viewer_static_files : public ::testing::Test {
 protected:
  viewer_static_files() : root_(dir_ / "web") {
    write_file(root_ / "index.html", "<!doctype html><title>root</title>\n");
    write_file(root_ / "src" / "main.js", "console.log('main');\n");
    write_file(root_ / "src" / "index.html", "<title>src</title>");
    write_file(root_ / "style.css", "body { margin: 0; }\n");
    write_file(root_ / "data.json", R"({"a": 1})");
    write_file(root_ / "blob.bin", std::string("\0\1\2\3MSKV\0", 9));
    write_file(root_ / "README", "no extension");
    std::filesystem::create_directories(root_ / "empty");
    write_file(dir_ / "secret.txt", "outside the web root");
  }
  std::optional<msk::viewer::StaticFile> get(std::string_view target) const { return read_static_file(root_, target); }

  msk::test_data::TempDir dir_{"msk-viewer-static-"};
  std::filesystem::path root_;
};

TEST_F(viewer_static_files, RootAndDirectoriesServeTheirIndex) {
  auto f = get("/");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->body, "<!doctype html><title>root</title>\n");
  EXPECT_EQ(f->content_type, "text/html; charset=utf-8");
  f = get("/src/");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->body, "<title>src</title>");
  f = get("/index.html");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->body, "<!doctype html><title>root</title>\n");
}

TEST_F(viewer_static_files, QueryAndFragmentAreStripped) {
  auto f = get("/src/main.js?v=3&x=..");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->body, "console.log('main');\n");
  f = get("/?reload=1");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->body, "<!doctype html><title>root</title>\n");
  f = get("/style.css#top");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->body, "body { margin: 0; }\n");
  f = get("/src/?a#b");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->body, "<title>src</title>");
  EXPECT_FALSE(get("?x=/index.html")) << "nothing before the query";
}

TEST_F(viewer_static_files, ContentTypes) {
  EXPECT_EQ(get("/index.html")->content_type, "text/html; charset=utf-8");
  EXPECT_EQ(get("/src/main.js")->content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(get("/style.css")->content_type, "text/css; charset=utf-8");
  EXPECT_EQ(get("/data.json")->content_type, "application/json");
  EXPECT_EQ(get("/blob.bin")->content_type, "application/octet-stream");
  EXPECT_EQ(get("/README")->content_type, "application/octet-stream");
}

TEST_F(viewer_static_files, BodiesAreReadWhole) {
  const auto f = get("/blob.bin");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->body, std::string("\0\1\2\3MSKV\0", 9));
}

TEST_F(viewer_static_files, TargetsThatNameNothing) {
  // Outside the root, or trying to.
  EXPECT_FALSE(get("/../secret.txt"));
  EXPECT_FALSE(get("/src/../index.html"));
  EXPECT_FALSE(get("/.."));
  EXPECT_FALSE(get("/src/.."));
  EXPECT_FALSE(get("/..%2fsecret.txt"));
  // A backslash or a NUL.
  EXPECT_FALSE(get("/src\\main.js"));
  EXPECT_FALSE(get("\\index.html"));
  EXPECT_FALSE(get(std::string_view("/index.html\0.js", 15)));
  // Missing files and directories.
  EXPECT_FALSE(get("/missing.js"));
  EXPECT_FALSE(get("/src/missing/"));
  EXPECT_FALSE(get("/src"));
  EXPECT_FALSE(get("/empty/"));
  EXPECT_FALSE(get("/empty"));
  // Not starting with a slash.
  EXPECT_FALSE(get("index.html"));
  EXPECT_FALSE(get("src/main.js"));
  EXPECT_FALSE(get(""));
  EXPECT_FALSE(get("http://host/index.html"));
}

TEST_F(viewer_static_files, AnAbsolutePathAfterTheSlashStaysInsideTheRoot) {
  // "//abs/path": std::filesystem's root / "/abs/path" is "/abs/path" itself, outside the
  // web root; a browser (or anyone) asking for GET //etc/passwd must not get it.
  const auto secret = (dir_ / "secret.txt").string();
  ASSERT_EQ(secret.front(), '/');
  const auto f = get("/" + secret);
  EXPECT_FALSE(f) << "served " << secret << " from outside the web root: '" << (f ? f->body : "") << "'";
}

}  // namespace

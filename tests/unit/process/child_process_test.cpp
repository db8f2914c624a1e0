// Child processes as the launcher runs them: both output streams appended to a log file, a
// process group of their own (a terminal's Ctrl-C reaches only the supervisor), exit codes.
#include <process/child_process.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

using msk::process::ChildProcess;
using msk::process::ChildStdout;

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct LogFile : ::testing::Test {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("msk-child-" + std::to_string(getpid()) + ".log");
  ~LogFile() override { std::filesystem::remove(path); }
};

TEST_F(LogFile, BothStreamsAreAppendedToIt) {
  for (const char* word : {"first", "second"}) {
    ChildProcess child({.program = "sh",
                        .args = {"-c", std::string("echo ") + word + "; echo " + word + "-err >&2; exit 3"},
                        .out = ChildStdout::log_file,
                        .log_file = path.string()});
    EXPECT_EQ(child.wait(std::chrono::seconds(10)), 3);
  }
  EXPECT_EQ(read(path), "first\nfirst-err\nsecond\nsecond-err\n");
}

TEST_F(LogFile, AnUnwritableLogIsNamed) {
  try {
    ChildProcess child({.program = "true", .out = ChildStdout::log_file, .log_file = "/no/such/dir/x.log"});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/dir/x.log"), std::string::npos) << e.what();
  }
}

TEST(ChildProcessGroup, AChildOfItsOwnGroupLeadsIt) {
  // Field 5 of /proc/PID/stat is the process group.
  const std::string script = "set -- $(cat /proc/$$/stat); echo $1 $5";
  ChildProcess own({.program = "sh", .args = {"-c", script}, .out = ChildStdout::capture, .own_process_group = true});
  std::string text;
  ASSERT_TRUE(own.read_all(text, std::chrono::seconds(10)));
  std::istringstream in(text);
  long pid = 0, group = 0;
  in >> pid >> group;
  EXPECT_EQ(pid, group);
  ChildProcess shared({.program = "sh", .args = {"-c", script}, .out = ChildStdout::capture});
  text.clear();
  ASSERT_TRUE(shared.read_all(text, std::chrono::seconds(10)));
  std::istringstream in2(text);
  in2 >> pid >> group;
  EXPECT_EQ(group, static_cast<long>(getpgrp()));
}

TEST(ChildProcessExit, ASignalIs128PlusItsNumber) {
  ChildProcess child({.program = "sh", .args = {"-c", "kill -KILL $$"}, .out = ChildStdout::discard});
  EXPECT_EQ(child.wait(std::chrono::seconds(10)), 128 + 9);
}

}  // namespace

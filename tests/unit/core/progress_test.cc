// Progress written to a log file (stderr not a terminal): one line per tenth of the work, none
// when disabled.
#include "dart/core/progress.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace dart {
namespace {

// Runs fn with stderr redirected to a file; returns the file's lines.
template <typename Fn>
std::vector<std::string> StderrLines(Fn fn) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("dart_progress_" + std::to_string(getpid()));
  std::fflush(stderr);
  const int saved = dup(STDERR_FILENO);
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  dup2(fd, STDERR_FILENO);
  close(fd);
  fn();
  std::fflush(stderr);
  dup2(saved, STDERR_FILENO);
  close(saved);
  std::vector<std::string> lines;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::filesystem::remove(path);
  return lines;
}

TEST(Progress, WritesALinePerTenthToALogFile) {
  const std::vector<std::string> lines = StderrLines([] {
    Progress p("train dual", 25);
    for (int i = 0; i < 25; ++i) p.Tick();
  });
  ASSERT_EQ(lines.size(), 10u);
  EXPECT_EQ(lines.front().rfind("train dual: 3/25 (12 %) ", 0), 0u) << lines.front();
  EXPECT_EQ(lines.back().rfind("train dual: 25/25 (100 %) ", 0), 0u) << lines.back();
  EXPECT_NE(lines.back().find("eta 0.0 s"), std::string::npos) << lines.back();

  // Set() jumping past several tenths writes one line; Done() adds none; disabled writes none.
  const std::vector<std::string> jumps = StderrLines([] {
    Progress p("eval", 100);
    p.Set(45);
    p.Set(46);
    p.Done();
    Progress quiet("quiet", 10, false);
    quiet.Tick(10);
  });
  ASSERT_EQ(jumps.size(), 1u);
  EXPECT_EQ(jumps[0].rfind("eval: 45/100 (45 %) ", 0), 0u) << jumps[0];
}

}  // namespace
}  // namespace dart

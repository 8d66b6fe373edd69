// The real `dart` binary as a process, for tests of the command line: its exit code and what it
// printed. DART_BIN is the binary's path (a compile definition of the test target).
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace dart::test_support {

struct DartResult {
  int code = -1;  // the exit status, or 128 + the signal that ended it
  std::string out, err;
};

inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs `env dart args` in the folder `dir` (stdout and stderr captured in files there); `env` is
// prepended as it is (e.g. "DART_DOMAIN=7"). Paths in `args` are best absolute.
inline DartResult RunDart(const std::string& binary, const std::string& args,
                          const std::filesystem::path& dir, const std::string& env = "") {
  const std::filesystem::path out = dir / "dart_stdout.txt", err = dir / "dart_stderr.txt";
  const std::string cmd = "cd '" + dir.string() + "' && " + env + " " + binary + " " + args +
                          " > '" + out.string() + "' 2> '" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  DartResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = ReadText(out);
  r.err = ReadText(err);
  return r;
}

}  // namespace dart::test_support

#include "dart/core/paths.h"

#include <unistd.h>

#include <cstdlib>

#include "dart/core/error.h"

namespace dart {
namespace fs = std::filesystem;

namespace {
fs::path ExecutableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}
}  // namespace

fs::path ProjectRoot() {
  if (const char* home = std::getenv("DART_HOME"); home && *home) return fs::path(home);
  if (fs::exists(fs::path(DART_SOURCE_DIR) / "configs")) return fs::path(DART_SOURCE_DIR);
  const fs::path installed = ExecutableDir() / ".." / "share" / "dart";
  if (fs::exists(installed / "configs")) return fs::weakly_canonical(installed);
  Fail("cannot find the dart configs/ folder: set DART_HOME to the project checkout");
}

fs::path ConfigsDir() { return ProjectRoot() / "configs"; }

fs::path ConfigPath(const std::string& relative) {
  const fs::path p = ConfigsDir() / relative;
  if (!fs::exists(p)) Fail("{}: configuration file not found", p.string());
  return p;
}

fs::path SharedDir() {
  if (const char* shared = std::getenv("DART_SHARED"); shared && *shared) return fs::path(shared);
  return fs::path(DART_SHARED_DIR);
}

}  // namespace dart

// Where the project's data lives. configs/ is found from $DART_HOME, then the source tree the
// binary was built from, then next to the executable (../share/dart). shared/ (reference models,
// demos) from $DART_SHARED, then the folder beside the source tree.
#pragma once

#include <filesystem>
#include <string>

namespace dart {

std::filesystem::path ProjectRoot();
std::filesystem::path ConfigsDir();
// A file under configs/, e.g. ConfigPath("robots/g1_29dof.xml"); throws if it does not exist.
std::filesystem::path ConfigPath(const std::string& relative);
std::filesystem::path SharedDir();

}  // namespace dart

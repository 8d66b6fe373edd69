// Logging through spdlog: one call at start-up sets the level and optional log file.
#pragma once

#include <spdlog/spdlog.h>

#include <string>

namespace dart {

// level: trace, debug, info, warn, error. An empty file logs to stderr only.
void SetupLogging(const std::string& level, const std::string& file = "");

}  // namespace dart

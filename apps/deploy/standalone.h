// One `dart` subcommand as a program of its own: `dart-<name> ARGS` runs `dart <name> ARGS`
// through the same registry function, flags and exit codes (cli_checks.h).
#pragma once

#include <string>
#include <vector>

#include "cli_checks.h"
#include "commands.h"
#include "dart/core/log.h"

namespace dart::cli {

inline int RunStandalone(const std::string& command, int argc, char** argv) {
  CLI::App app{"dart-" + command + ": dart " + command + " as its own program", "dart-" + command};
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn or error");
  app.parse_complete_callback([&] { dart::SetupLogging(log_level); });
  AddDeployCommands(app);
  app.require_subcommand(1);
  app.fallthrough();  // --log-level after the command's own arguments
  RequireFiniteNumbers(app);
  std::vector<const char*> args = {argv[0], command.c_str()};
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  return RunCommandLine(app, static_cast<int>(args.size()), args.data());
}

}  // namespace dart::cli

// dart config check FILE: loads a YAML configuration and validates it against the schema of its
// kind, reporting the first bad key with file, key, expectation and nearest valid key.
#include <fmt/format.h>

#include "commands.h"
#include "dart/core/config.h"
#include "dart/core/error.h"

namespace dart::cli {

void AddConfigCommands(CLI::App& app) {
  auto* config = app.add_subcommand("config", "Check YAML configuration files");
  config->require_subcommand(1);
  auto* check = config->add_subcommand("check", "Parse a YAML file and report syntax errors");
  auto file = std::make_shared<std::string>();
  check->add_option("file", *file, "YAML file")->required();
  check->callback([file] {
    const Config cfg = Config::Load(*file);
    fmt::print("{}: ok ({} top-level keys)\n", *file, cfg.Keys().size());
  });
}

}  // namespace dart::cli

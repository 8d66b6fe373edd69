// dart security init DIR [IDENTITY...]: a DDS Security folder (CA, one identity certificate per
// service or host, signed governance and permissions; dart/dds/security.h, docs/security.md);
// run it again with new names to add identities (the CA is kept, the permissions re-signed).
// dart security list DIR: its identities.
#include <fmt/format.h>

#include "commands.h"
#include "dart/dds/security.h"
#include "dart/orchestrator/pipeline_services.h"

namespace dart::cli {

void AddSecurityCommands(CLI::App& app) {
  auto* group = app.add_subcommand("security", "DDS Security: make and list credentials");
  group->require_subcommand(1);
  struct Args {
    std::string dir;
    std::vector<std::string> identities;
  };
  auto args = std::make_shared<Args>();
  auto* init = group->add_subcommand(
      "init", "Make (or extend) a security folder: CA, identities, governance, permissions");
  init->add_option("dir", args->dir, "The folder")->required();
  init->add_option("identities", args->identities,
                   "Identities to make (default: the loop's services and monitor, launch)");
  init->callback([args] {
    std::vector<std::string> names = args->identities;
    if (names.empty()) {
      names = orchestrator::PipelineServiceNames();
      names.insert(names.end(), {"monitor", "launch"});
    }
    dds::InitSecurity(args->dir, names);
    fmt::print("{}: identities {}\n", args->dir,
               fmt::join(dds::SecurityIdentities(args->dir), ", "));
  });
  auto* list = group->add_subcommand("list", "The identities of a security folder");
  list->add_option("dir", args->dir, "The folder")->required()->check(CLI::ExistingDirectory);
  list->callback([args] {
    for (const auto& name : dds::SecurityIdentities(args->dir)) fmt::print("{}\n", name);
  });
}

}  // namespace dart::cli

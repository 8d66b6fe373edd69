// The options every `dart` command that joins the DDS bus shares: --discovery-server (the
// ROS_DISCOVERY_SERVER syntax, dart/dds/discovery.h). It wins over $ROS_DISCOVERY_SERVER, which
// wins over the profile; the value is exported to the processes the command starts.
#pragma once

#include <CLI/CLI.hpp>

namespace dart::cli {

void AddDiscoveryServerOption(CLI::App* cmd);

}  // namespace dart::cli

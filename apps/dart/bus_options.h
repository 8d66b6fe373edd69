// The options every `dart` command that joins the DDS bus shares: --discovery-server (the
// ROS_DISCOVERY_SERVER syntax, dart/dds/discovery.h; it wins over $ROS_DISCOVERY_SERVER, which
// wins over the profile) and --statistics (Fast DDS statistics topics, dart/dds/statistics.h).
// Both are exported to the processes the command starts.
#pragma once

#include <CLI/CLI.hpp>

namespace dart::cli {

void AddDiscoveryServerOption(CLI::App* cmd);  // --discovery-server and --statistics

}  // namespace dart::cli

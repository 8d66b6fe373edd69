// The options every `dart` command that joins the DDS bus shares: --discovery-server (the
// ROS_DISCOVERY_SERVER syntax, dart/dds/discovery.h; it wins over $ROS_DISCOVERY_SERVER, which
// wins over the profile), --initial-peers (unicast discovery to listed hosts,
// dart/dds/initial_peers.h), --statistics (Fast DDS statistics topics, dart/dds/statistics.h) and
// --security DIR --identity NAME (DDS Security, dart/dds/security.h). All are exported to the
// processes the command starts.
#pragma once

#include <CLI/CLI.hpp>

namespace dart::cli {

// --discovery-server, --initial-peers, --statistics, --security
void AddDiscoveryServerOption(CLI::App* cmd);

}  // namespace dart::cli

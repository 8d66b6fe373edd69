// The subcommands of `dart`. Each group lives in its own cmd_<name>.cc and adds itself to the
// app through one function listed in main.cc (an explicit registry, no static initialisers).
// A command callback throws dart::Error for user-facing failures; main prints it and exits 1.
#pragma once

#include <CLI/CLI.hpp>

namespace dart::cli {

void AddRobotCommands(CLI::App& app);       // dart robot check|info
void AddMotionCommands(CLI::App& app);      // dart import, dart inspect
void AddMonitorCommand(CLI::App& app);      // dart monitor
void AddServeCommand(CLI::App& app);        // dart serve <service>
void AddDiscoveryCommand(CLI::App& app);    // dart discovery
void AddLaunchCommand(CLI::App& app);       // dart launch HOSTS.yaml
void AddSecurityCommands(CLI::App& app);    // dart security init|list
void AddRunCommand(CLI::App& app);          // dart run
void AddPipelineCommands(CLI::App& app);    // dart pipeline pause|resume|stop
void AddEvalCommand(CLI::App& app);         // dart eval
void AddConfigCommands(CLI::App& app);      // dart config check
void AddRenderCommand(CLI::App& app);       // dart render
void AddTaskCommands(CLI::App& app);        // dart tasks list|show
void AddFeasibilityCommand(CLI::App& app);  // dart feasibility
void AddFilterCommand(CLI::App& app);       // dart filter
void AddSeedsCommands(CLI::App& app);       // dart seeds make|check|panel|evaluate
void AddGeneratorCommands(CLI::App& app);   // dart generator train, dart generate
void AddArchiveCommands(CLI::App& app);     // dart archive show|export|add
void AddReportCommand(CLI::App& app);       // dart report
void AddDeployCommands(CLI::App& app);      // dart deploy, dart sim-bridge
void AddTrackerCommands(CLI::App& app);     // dart tracker train

}  // namespace dart::cli

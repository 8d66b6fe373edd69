// dart: one command-line program in front of the whole pipeline, the way git or ros2 front theirs.
#include <spdlog/spdlog.h>

#include "cli_checks.h"
#include "commands.h"
#include "dart/core/blas_check.h"
#include "dart/core/log.h"
#include "dart/core/version.h"

int main(int argc, char** argv) {
  CLI::App app{
      "dart: teach a Unitree G1 loco-manipulation skills from a few demonstrations "
      "(Humanoid-DART) with services over Fast DDS.",
      "dart"};
  app.require_subcommand(1);
  app.set_version_flag("--version", dart::BuildDescription());
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn or error")
      ->capture_default_str();
  app.parse_complete_callback([&] {
    dart::SetupLogging(log_level);
    dart::WarnIfSlowBlas();
  });

  // The explicit registry of subcommand groups (commands.h).
  dart::cli::AddRunCommand(app);
  dart::cli::AddPipelineCommands(app);
  dart::cli::AddEvalCommand(app);
  dart::cli::AddConfigCommands(app);
  dart::cli::AddFeasibilityCommand(app);
  dart::cli::AddFilterCommand(app);
  dart::cli::AddSeedsCommands(app);
  dart::cli::AddGeneratorCommands(app);
  dart::cli::AddArchiveCommands(app);
  dart::cli::AddReportCommand(app);
  dart::cli::AddRenderCommand(app);
  dart::cli::AddTaskCommands(app);
  dart::cli::AddMonitorCommand(app);
  dart::cli::AddServeCommand(app);
  dart::cli::AddDiscoveryCommand(app);
  dart::cli::AddLaunchCommand(app);
  dart::cli::AddSecurityCommands(app);
  dart::cli::AddMotionCommands(app);
  dart::cli::AddRobotCommands(app);
  dart::cli::AddDeployCommands(app);
  dart::cli::AddTrackerCommands(app);

  dart::cli::RequireFiniteNumbers(app);
  return dart::cli::RunCommandLine(app, argc, argv);
}

// dart robot info|check: the G1 joint table, and the check of our MJCF model against a URDF.
#include <fmt/format.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "dart/core/error.h"
#include "dart/robot/joint_table_report.h"
#include "dart/robot/robot_model.h"
#include "dart/robot/urdf_compare.h"

namespace dart::cli {
namespace {

robot::RobotModel LoadModel(const std::string& path) {
  return path.empty() ? robot::RobotModel::Load() : robot::RobotModel::Load(path);
}

}  // namespace

void AddRobotCommands(CLI::App& app) {
  auto* group = app.add_subcommand("robot", "The G1 robot model: joint table, URDF check");
  group->require_subcommand(1);

  struct Options {
    std::string model;
    std::string urdf;
    bool json = false;
  };

  auto info_opts = std::make_shared<Options>();
  auto* info = group->add_subcommand("info", "Print the joint table read from the MuJoCo model");
  info->add_option("--model", info_opts->model, "MJCF file (default configs/robots/g1_29dof.xml)");
  info->add_flag("--json", info_opts->json, "Print JSON");
  info->callback([info_opts] {
    const robot::RobotModel robot = LoadModel(info_opts->model);
    if (info_opts->json) {
      fmt::print("{}\n", robot::JointTableJson(robot).dump(2));
    } else {
      fmt::print("{}", robot::JointTableText(robot));
    }
  });

  auto check_opts = std::make_shared<Options>();
  auto* check = group->add_subcommand(
      "check", "Compare the model with a URDF joint by joint and link by link; exit 1 on mismatch");
  check->add_option("--urdf", check_opts->urdf, "URDF file, e.g. Unitree's G1 URDF")->required();
  check->add_option("--model", check_opts->model,
                    "MJCF file (default configs/robots/g1_29dof.xml)");
  check->add_flag("--json", check_opts->json, "Print JSON");
  check->callback([check_opts] {
    const robot::RobotModel robot = LoadModel(check_opts->model);
    const robot::UrdfComparison result = robot::CompareWithUrdf(robot, check_opts->urdf);
    if (check_opts->json) {
      fmt::print("{}\n", result.ToJson().dump(2));
    } else {
      fmt::print("{}", result.ToTable());
    }
    if (!result.Agrees()) {
      Fail("{} mismatches between {} and {} beyond the tolerances", result.mismatches, robot.path(),
           check_opts->urdf);
    }
  });
}

}  // namespace dart::cli

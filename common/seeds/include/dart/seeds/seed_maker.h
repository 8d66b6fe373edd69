// Seed demonstrations: kinematic reference clips of every box task, authored from a small
// keyframe script per task (approach by walking, reach, grip or strike, carry or push, release,
// settle) and solved by whole-body IK on the G1:
//   1. the script gives footsteps (straight or sideways steps at a fixed heading, <= step_length),
//      swing-foot paths, the crouch, when the hands are on the box and the box's path;
//   2. the ZMP reference (on the stance sole in single support, moving between soles in double
//      support) through ZMP preview control (dart::balance) gives the CoM x-y (the robot's CoM is
//      offset by the box's weight while the box is carried);
//   3. whole-body IK per frame (dart::kinematics::SolveClip): soles flat at their footsteps, CoM,
//      pelvis upright, palms on the box faces while held (free palms near their default place);
//   4. the dynamics filter (dart::filter::FilterReference) over the IK clip (optional);
//   5. while carried, the box follows the palms the IK reached; it rests on the floor otherwise.
// Every stage's failure (goal outside the seed range, a keyframe the IK cannot reach, an achieved
// goal off the requested one) is a dart::Error naming the seed, the keyframe and the residual.
// docs/seeds.md describes the scripts.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "dart/motion/clip.h"
#include "dart/robot/robot_model.h"
#include "dart/seeds/seed_options.h"
#include "dart/seeds/seed_scripts.h"
#include "dart/tasks/task.h"

namespace dart::seeds {

struct Seed {
  std::string name;  // "push_00", file name without .npz
  std::string task;
  Eigen::VectorXd goal;      // requested, task axes order
  Eigen::VectorXd achieved;  // task->AchievedGoal(clip)
  motion::Clip clip;         // 50 fps (options.fps), with the box and contact columns
  int ik_iterations = 0;     // hand-off goal corrections used
  double wall_s = 0.0;
};

// The default goals of a task (options.goals) in the task's goal coordinates: push and kick
// world x, y = seed origin + distance (cos a, sin a); pick_place displacement = distance (cos a,
// sin a); handoff (height, distance).
std::vector<Eigen::VectorXd> DefaultSeedGoals(const tasks::Task& task, const SeedOptions& options);

// Throws dart::Error unless `goal` lies in the task's seed range (the message gives the axis or
// the distance and the range).
void RequireSeedGoal(const tasks::Task& task, const Eigen::VectorXd& goal);

// One seed clip for `goal`, with the task's options (options.ForTask). `index` names it
// (<task>_<index, 2 digits>).
Seed MakeSeed(const tasks::Task& task, const Eigen::VectorXd& goal, const robot::RobotModel& robot,
              const SeedOptions& options, int index = 0);

// Seeds for the given goals (or the defaults when `goals` is empty), in order.
std::vector<Seed> MakeSeeds(const tasks::Task& task, const std::vector<Eigen::VectorXd>& goals,
                            const robot::RobotModel& robot, const SeedOptions& options);

// The default seed set of a task (configs/tasks/<task>.yaml, configs/seeds/default.yaml or
// `options`), deterministic: what `dart run` writes on a fresh machine.
std::vector<Seed> MakeDefaultSeeds(const std::string& task_name,
                                   const SeedOptions& options = SeedOptions::Load());

// Writes <dir>/<name>.npz per seed (creates dir); returns the paths.
std::vector<std::filesystem::path> WriteSeeds(const std::vector<Seed>& seeds,
                                              const std::filesystem::path& dir);

}  // namespace dart::seeds

// The fitness function of the physics-based motion evaluator (Humanoid-DART):
//   Fitness = gate * R_pos * R_vel * R_contact * R_root,pos * R_root,ori * R_leg * R_obj
// scoring a tracked rollout against the reference it tracked. docs/fitness.md defines every
// term, its aggregation over bodies and time, and the gate.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "dart/fitness/fitness_options.h"
#include "dart/fitness/fitness_result.h"
#include "dart/motion/clip.h"

namespace dart::robot {
class RobotModel;
}

namespace dart::fitness {

// Which contacts the task expects and when, as plain data (the task supplies it).
struct ContactExpectation {
  // Contact names as the rollout's Clip::contact_names spells them, e.g. "left_hand_box".
  std::vector<std::string> names;
  // reference frames x names.size(); an entry > contact_threshold = expected at that frame.
  motion::RowMatrix mask;

  // Every name expected at every one of `frames` frames.
  static ContactExpectation Always(std::vector<std::string> names, int frames);
};

struct FitnessInputs {
  const motion::Clip* reference = nullptr;  // what was tracked
  // What the simulation did, same fps; frame t tracks reference frame t. It may be shorter than
  // the reference (early termination), never longer. Its contacts/contact_names hold the flags.
  const motion::Clip* rollout = nullptr;
  ContactExpectation contacts;
  bool fell = false;               // the rollout ended in a fall
  bool terminated_early = false;   // the tracker stopped before the reference ended
  std::string termination_reason;  // e.g. "anchor_z_error"; reported in gate_reason
  std::string task;                // the task's name: its threshold FitnessOptions::TauF(task)
};

class FitnessFunction {
 public:
  // `model` is the robot used for forward kinematics when a clip lacks body states (it must
  // outlive this object); nullptr loads dart::robot::RobotModel::Load() here. Evaluate() is
  // const and keeps no state, so one FitnessFunction may serve several threads.
  explicit FitnessFunction(FitnessOptions options = {}, const mjModel* model = nullptr);
  ~FitnessFunction();
  FitnessFunction(FitnessFunction&&) noexcept;
  FitnessFunction& operator=(FitnessFunction&&) noexcept;

  const FitnessOptions& options() const { return options_; }

  // Scores a rollout. Throws dart::Error on inputs that cannot be compared: a missing clip,
  // different fps, a joint count other than 29, mismatched array shapes, a rollout longer than
  // the reference, an expectation mask of the wrong shape, an expected contact the rollout has
  // no flags for, an object in the reference but not in the rollout.
  FitnessResult Evaluate(const FitnessInputs& inputs) const;

 private:
  FitnessOptions options_;
  std::unique_ptr<robot::RobotModel> owned_model_;
  const mjModel* model_ = nullptr;
};

}  // namespace dart::fitness

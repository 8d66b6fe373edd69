// PolicyTracker: the learned tracking policy behind the Tracker interface (`policy` in the
// registry): every control step it builds the actor observation (dart/policy/observation.h) from
// the scene and the reference, runs the MLP (dart/policy/mlp_policy.h) and commands
// q* = default_q + action_scale * a with the checkpoint's gains. Its configuration section:
//   checkpoint: PATH   the policy .npz (`dart tracker train` writes it; required)
// The observation set and network come from the checkpoint.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "dart/policy/mlp_policy.h"
#include "dart/policy/observation.h"
#include "dart/tracking/tracker.h"

namespace dart::tracking {

struct PolicyTrackerOptions {
  std::filesystem::path checkpoint;
  // Reads `checkpoint` (required; relative paths from the working directory). Throws dart::Error
  // naming the key when it is missing.
  static PolicyTrackerOptions FromConfig(const Config& section);
};

class PolicyTracker : public Tracker {
 public:
  explicit PolicyTracker(policy::MlpPolicy policy);
  explicit PolicyTracker(const PolicyTrackerOptions& options);
  std::string name() const override { return "policy"; }
  void Reset(const motion::Clip& reference, int start_frame, const sim::Scene& scene) override;
  sim::PdCommand Act(const sim::Scene& scene, int frame) override;
  nlohmann::json Diagnostics() const override;

  const policy::MlpPolicy& policy() const { return policy_; }
  // The observation of the last Act (for training and tests).
  const std::vector<float>& last_observation() const { return obs_; }
  const std::vector<float>& last_action() const { return action_; }

 private:
  policy::MlpPolicy policy_;
  policy::ReferenceTrack reference_;
  std::vector<float> obs_, action_;
  int steps_ = 0;
  double max_abs_action_ = 0;
};

}  // namespace dart::tracking

#include "dart/tracking/policy_tracker.h"

#include <algorithm>
#include <cmath>

#include "dart/core/error.h"

namespace dart::tracking {

PolicyTrackerOptions PolicyTrackerOptions::FromConfig(const Config& section) {
  PolicyTrackerOptions options;
  if (!section.Has("checkpoint")) {
    Fail(
        "{}: tracker 'policy' needs 'checkpoint: PATH' (a policy .npz from `dart tracker "
        "train`)",
        section.file());
  }
  options.checkpoint = section.GetString("checkpoint");
  section.CheckNoUnknownKeys();
  return options;
}

PolicyTracker::PolicyTracker(policy::MlpPolicy policy) : policy_(std::move(policy)) {
  obs_.assign(static_cast<size_t>(policy_.observation_size()), 0.0f);
  action_.assign(static_cast<size_t>(policy_.action_size()), 0.0f);
}

PolicyTracker::PolicyTracker(const PolicyTrackerOptions& options)
    : PolicyTracker(policy::MlpPolicy::Load(options.checkpoint)) {}

void PolicyTracker::Reset(const motion::Clip& reference, int /*start_frame*/,
                          const sim::Scene& scene) {
  reference_ = policy::ReferenceTrack(reference, scene);
  std::fill(action_.begin(), action_.end(), 0.0f);
  steps_ = 0;
  max_abs_action_ = 0;
}

sim::PdCommand PolicyTracker::Act(const sim::Scene& scene, int frame) {
  policy::BuildObservation(policy_.observation_set(), reference_, frame, scene, action_, obs_);
  policy_.Act(obs_, action_);
  for (float a : action_) max_abs_action_ = std::max(max_abs_action_, std::abs(double{a}));
  ++steps_;
  return policy_.Command(action_);
}

nlohmann::json PolicyTracker::Diagnostics() const {
  return {{"stage", policy_.stage},
          {"iterations", policy_.iterations},
          {"observation", policy::ToString(policy_.observation_set())},
          {"steps", steps_},
          {"max_abs_action", max_abs_action_}};
}

}  // namespace dart::tracking

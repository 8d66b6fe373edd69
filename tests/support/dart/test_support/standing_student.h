// A DAgger student of wbc on a standing reference, as the policy tests train it (header only: a
// test that includes it links dart::policy_train). 5-6 rounds of 4 episodes of at most 3 s,
// 128/128, the no_state_estimation observation, one thread, seed 1: it stands to the end.
#pragma once

#include <vector>

#include "dart/policy/mlp_policy.h"
#include "dart/policy_train/dagger.h"
#include "dart/sim/scene.h"

namespace dart::test_support {

inline policy_train::DaggerOptions StandingDaggerOptions(int rounds) {
  policy_train::DaggerOptions d;
  d.rounds = rounds;
  d.episodes = 4;
  d.max_episode_frames = 150;
  d.epochs = 20;
  d.hidden = {128, 128};
  d.threads = 1;
  d.seed = 1;
  return d;
}

// A fresh 128/128 policy trained by StandingDaggerOptions(rounds) on `clips`.
inline policy::MlpPolicy StandingStudent(const std::vector<policy_train::TrainingClip>& clips,
                                         int rounds = 5) {
  policy::MlpPolicy p = policy::MlpPolicy::Init(policy::ObservationSet::kNoStateEstimation,
                                                {128, 128}, sim::Scene().joints(), 1);
  policy_train::TrainDagger(p, clips, StandingDaggerOptions(rounds));
  return p;
}

}  // namespace dart::test_support

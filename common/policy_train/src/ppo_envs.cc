#include "ppo_envs.h"

namespace dart::policy_train {

using ppo_detail::Env;
using ppo_detail::kCriticExtra;
using ppo_detail::kJoints;
using ppo_detail::VecEnvs;

PolicyReturn EvaluateReturn(const policy::MlpPolicy& policy, const TrainingClip& clip,
                            const PpoOptions& options, int start_frame) {
  PpoOptions o = options;
  o.envs = 1;
  o.threads = 1;
  o.box_mass_scale_min = o.box_mass_scale_max = 1;
  o.box_friction_scale_min = o.box_friction_scale_max = 1;
  o.foot_friction_min = o.foot_friction_max = 0;
  o.push_interval_s = 0;
  o.max_episode_frames = clip.clip.frames();
  o.seed = options.seed + static_cast<uint64_t>(start_frame);
  policy::MlpPolicy copy = policy;
  if (start_frame < 0 || start_frame >= clip.clip.frames() - 1) {
    Fail("ppo: start frame {} outside the clip's {} frames", start_frame, clip.clip.frames());
  }
  VecEnvs trainer(copy, {clip}, o, start_frame);
  Env& e = trainer.envs()[0];
  std::vector<float> action(kJoints);
  while (e.ended.empty()) {
    trainer.Observe();
    copy.Act(e.obs, action);
    trainer.Act(action.data());
  }
  PolicyReturn r;
  r.total = e.ended[0][0];
  r.tracked_s = e.ended[0][1];
  r.fell = e.ended[0][2] > 0.5;
  return r;
}

int CriticObservationSize() {
  return policy::ObservationSize(policy::ObservationSet::kBeyondMimic) + kCriticExtra;
}

}  // namespace dart::policy_train

// The environments of PPO (private to dart::policy_train): `envs` scenes on training clips, the
// actor's and the critic's observations, the rewards (ppo.h lists them), the terminations and the
// per-episode randomisation, stepped on worker threads. ppo.cc runs the algorithm over them.
#pragma once

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "dart/core/error.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/policy/mlp_policy.h"
#include "dart/policy/observation.h"
#include "dart/policy_train/ppo.h"
#include "dart/policy_train/start_sampler.h"
#include "dart/robot/robot_model.h"
#include "dart/sim/fall_detector.h"
#include "dart/tasks/contact_pairs.h"

namespace dart::policy_train::ppo_detail {

constexpr int kJoints = sim::kNumJoints;
constexpr int kBodies = 14;
constexpr int kCriticExtra = kBodies * 9 + 6 + 6;

inline double QuatAngle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

// A training clip prepared once: its reference track (anchor by FK), the bodies' reference
// states, the expected hand-box contacts per frame. It keeps its own copy of the clip: a caller's
// vector may be a temporary (EvaluateReturn's was, and a pointer into it outlived it).
struct PreparedClip {
  TrainingClip source;
  policy::ReferenceTrack track;
  motion::Clip kinematic;                           // body states by FK on the scene's model
  std::vector<int> bodies;                          // BeyondMimic's 14 in `kinematic`
  std::vector<std::array<bool, 2>> hands_expected;  // left, right per frame
};

// One environment: a scene tracking a clip from some start frame.
struct Env {
  std::unique_ptr<sim::Scene> scene;
  const PreparedClip* clip = nullptr;
  std::vector<int> body_ids;  // the 14 bodies in the scene
  int frame = 0, start = 0, length = 0;
  double ret = 0;
  std::array<float, kJoints> last_action{};
  std::mt19937_64 rng;
  double next_push = 0;
  double base_box_mass = 0, base_box_friction = 0;
  std::vector<float> obs, critic_obs;
  // The step's outcome.
  float reward = 0;
  bool terminal = false, timeout = false;
  // Episodes that ended during the iteration (return, seconds, fell).
  std::vector<std::array<double, 3>> ended;
};

class VecEnvs {
 public:
  // `fixed_start` >= 0: every episode starts at that frame (an evaluation), else at a random one.
  VecEnvs(policy::MlpPolicy& policy, const std::vector<TrainingClip>& clips,
          const PpoOptions& options, int fixed_start = -1)
      : policy_(policy), options_(options), fall_(), fixed_start_(fixed_start) {
    for (const TrainingClip& c : clips) Prepare(c);
    starts_ = std::make_unique<StartSampler>(FrameCounts(clips), options.start);
    envs_.resize(static_cast<size_t>(options.envs));
    for (size_t i = 0; i < envs_.size(); ++i) {
      envs_[i].rng.seed(options.seed * 1000003ULL + i);
      Reset(envs_[i]);
    }
  }

  std::vector<Env>& envs() { return envs_; }
  const StartSampler& starts() const { return *starts_; }
  const PpoOptions& options() const { return options_; }

  // Builds both observations of every env (parallel).
  void Observe() {
    Parallel([&](Env& e) { ObserveEnv(e); });
  }

  // Applies actions (n_envs x 29, policy units) and steps physics (parallel).
  void Act(const float* actions) {
    Parallel([&](Env& e) {
      const size_t i = static_cast<size_t>(&e - envs_.data());
      StepEnv(e, actions + i * kJoints);
    });
    starts_->Step();
  }

 private:
  template <typename F>
  void Parallel(F&& f) {
    std::atomic<size_t> next{0};
    std::mutex m;
    std::string error;
    auto worker = [&] {
      for (size_t i = next++; i < envs_.size(); i = next++) {
        try {
          f(envs_[i]);
        } catch (const std::exception& ex) {
          std::lock_guard<std::mutex> lock(m);
          error = ex.what();
        }
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < std::max(1, options_.threads); ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
    if (!error.empty()) Fail("ppo: {}", error);
  }

  void Prepare(const TrainingClip& c) {
    PreparedClip p;
    p.source = c;
    const sim::Scene scene(c.scene);
    p.track = policy::ReferenceTrack(c.clip, scene);
    p.kinematic = motion::ModelBodies(scene.model(), c.clip);
    for (auto name : robot::TrackedBodyNames()) {
      const int b = p.kinematic.BodyIndex(std::string(name));
      if (b < 0) Fail("ppo: {}: no body '{}' in the model", c.name, name);
      p.bodies.push_back(b);
    }
    p.hands_expected.assign(static_cast<size_t>(c.clip.frames()), {false, false});
    if (c.task && c.task->has_box() && c.clip.has_object()) {
      const tasks::ContactSchedule s = c.task->ExpectedContacts(c.clip);
      for (size_t k = 0; k < s.pairs.size(); ++k) {
        const int hand = s.pairs[k].robot == "left_hand"    ? 0
                         : s.pairs[k].robot == "right_hand" ? 1
                                                            : -1;
        if (hand < 0) continue;
        for (int t = 0; t < c.clip.frames(); ++t) {
          if (s.expected(t, static_cast<Eigen::Index>(k)) > 0.5) {
            p.hands_expected[static_cast<size_t>(t)][static_cast<size_t>(hand)] = true;
          }
        }
      }
    }
    clips_.push_back(std::move(p));
  }

  void Reset(Env& e) {
    // A fixed start (an evaluation) on a drawn clip, else the sampler's clip and frame.
    const EpisodeStart drawn =
        fixed_start_ >= 0 ? EpisodeStart{static_cast<int>(std::uniform_int_distribution<size_t>(
                                             0, clips_.size() - 1)(e.rng)),
                                         fixed_start_}
                          : starts_->Sample(e.rng);
    const PreparedClip& c = clips_[static_cast<size_t>(drawn.clip)];
    if (!e.scene || e.clip != &c) {
      e.scene = std::make_unique<sim::Scene>(c.source.scene);
      e.body_ids.clear();
      for (auto name : robot::TrackedBodyNames())
        e.body_ids.push_back(e.scene->BodyId(std::string(name)));
      if (e.scene->has_box()) {
        const int b = e.scene->ids().box_body, g = e.scene->ids().box_geom;
        e.base_box_mass = e.scene->model()->body_mass[b];
        e.base_box_friction = e.scene->model()->geom_friction[static_cast<ptrdiff_t>(3) * g];
      }
    }
    e.clip = &c;
    e.start = drawn.frame;
    e.frame = e.start;
    e.length = 0;
    e.ret = 0;
    e.last_action.fill(0);
    Randomise(e);
    e.scene->SetState(c.source.clip, e.start);
    e.next_push = options_.push_interval_s;
  }

  void Randomise(Env& e) {
    mjModel* m = e.scene->mutable_model();
    auto draw = [&](double lo, double hi) {
      return lo >= hi ? lo : std::uniform_real_distribution<double>(lo, hi)(e.rng);
    };
    if (e.scene->has_box()) {
      const int b = e.scene->ids().box_body, g = e.scene->ids().box_geom;
      const double scale = draw(options_.box_mass_scale_min, options_.box_mass_scale_max);
      const double ratio = e.base_box_mass * scale / m->body_mass[b];
      m->body_mass[b] *= ratio;
      for (int k = 0; k < 3; ++k) m->body_inertia[static_cast<ptrdiff_t>(3) * b + k] *= ratio;
      m->geom_friction[static_cast<ptrdiff_t>(3) * g] =
          e.base_box_friction *
          draw(options_.box_friction_scale_min, options_.box_friction_scale_max);
    }
    if (options_.foot_friction_max <= 0) return;  // the model's own
    const double foot = draw(options_.foot_friction_min, options_.foot_friction_max);
    for (int g = 0; g < m->ngeom; ++g) {
      const sim::GeomRole r = e.scene->role(g);
      if (r == sim::GeomRole::kLeftFoot || r == sim::GeomRole::kRightFoot) {
        m->geom_friction[static_cast<ptrdiff_t>(3) * g] = foot;
      }
    }
  }

  void ObserveEnv(Env& e) {
    const sim::Scene& s = *e.scene;
    const policy::RobotSnapshot robot = policy::Snapshot(s);
    sim::JointVector default_q;
    for (int j = 0; j < kJoints; ++j) default_q[j] = s.joints()[j].default_q;
    const int target = e.frame + 1;
    e.obs.resize(static_cast<size_t>(policy_.observation_size()));
    policy::BuildObservation(policy_.observation_set(), e.clip->track, target, robot, default_q,
                             e.last_action, e.obs);
    // Privileged: BeyondMimic's 160, then the bodies in the anchor frame, the box, foot forces.
    const int n = policy::ObservationSize(policy::ObservationSet::kBeyondMimic);
    e.critic_obs.resize(static_cast<size_t>(n) + kCriticExtra);
    policy::BuildObservation(policy::ObservationSet::kBeyondMimic, e.clip->track, target, robot,
                             default_q, e.last_action, std::span<float>(e.critic_obs.data(), n));
    const Eigen::Matrix3d to_anchor = robot.anchor_quat.toRotationMatrix().transpose();
    size_t k = static_cast<size_t>(n);
    auto put = [&](double v) { e.critic_obs[k++] = static_cast<float>(v); };
    for (int b : e.body_ids) {
      const Eigen::Vector3d p = to_anchor * (s.BodyPos(b) - robot.anchor_pos);
      for (int i = 0; i < 3; ++i) put(p[i]);
      double six[6];
      policy::Rotation6D(to_anchor * s.BodyQuat(b).toRotationMatrix(), six);
      for (double v : six) put(v);
    }
    const mjData* d = s.data();
    if (s.has_box()) {
      const Eigen::Vector3d p = to_anchor * (s.BodyPos(s.ids().box_body) - robot.anchor_pos);
      const int dof = s.ids().box_dof;
      const Eigen::Vector3d v =
          to_anchor * Eigen::Vector3d(d->qvel[dof], d->qvel[dof + 1], d->qvel[dof + 2]);
      for (int i = 0; i < 3; ++i) put(p[i]);
      for (int i = 0; i < 3; ++i) put(v[i]);
    } else {
      for (int i = 0; i < 6; ++i) put(0);
    }
    Eigen::Vector3d feet[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      const sim::GeomRole r1 = s.role(con.geom1), r2 = s.role(con.geom2);
      const bool floor = r1 == sim::GeomRole::kFloor || r2 == sim::GeomRole::kFloor;
      const sim::GeomRole other = r1 == sim::GeomRole::kFloor ? r2 : r1;
      if (!floor || (other != sim::GeomRole::kLeftFoot && other != sim::GeomRole::kRightFoot)) {
        continue;
      }
      mjtNum f[6];
      mj_contactForce(s.model(), d, c, f);
      // The contact frame's rows are its axes in the world: normal first.
      const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> frame(con.frame);
      feet[other == sim::GeomRole::kLeftFoot ? 0 : 1] +=
          frame.transpose() * Eigen::Vector3d(f[0], f[1], f[2]);
    }
    for (const auto& f : feet) {
      for (int i = 0; i < 3; ++i) put(f[i] / 100.0);  // in 100 N
    }
  }

  void StepEnv(Env& e, const float* action) {
    sim::Scene& s = *e.scene;
    const PreparedClip& c = *e.clip;
    std::array<float, kJoints> a{};
    std::copy_n(action, kJoints, a.begin());
    const sim::PdCommand cmd = policy_.Command(a);
    if (options_.push_interval_s > 0 && s.time() >= e.next_push) {
      mjData* d = s.mutable_data();
      std::uniform_real_distribution<double> u(-options_.push_velocity, options_.push_velocity);
      for (int i = 0; i < 2; ++i) d->qvel[s.ids().root_dof + i] += u(e.rng);
      e.next_push = s.time() + options_.push_interval_s;
    }
    const sim::StepResult step = s.Step(cmd);
    ++e.frame;
    ++e.length;
    const int t = c.track.Clamp(e.frame);
    e.terminal = !step.status.ok();
    double r = 0;
    if (!e.terminal) {
      const motion::Clip& k = c.kinematic;
      const int torso = c.bodies[7];
      const Eigen::Vector3d ref_anchor = k.BodyPos(t, torso);
      const Eigen::Quaterniond ref_anchor_q = k.BodyQuat(t, torso);
      const Eigen::Vector3d anchor = s.BodyPos(e.body_ids[7]);
      const Eigen::Quaterniond anchor_q = s.BodyQuat(e.body_ids[7]);
      auto gauss = [](double err, double sigma) { return std::exp(-err / (sigma * sigma)); };
      r += 0.5 * gauss((ref_anchor - anchor).squaredNorm(), 0.3);
      r += 0.5 * gauss(std::pow(QuatAngle(ref_anchor_q, anchor_q), 2), 0.4);
      double pos = 0, ori = 0, lin = 0, ang = 0;
      const mjData* d = s.data();
      for (int i = 0; i < kBodies; ++i) {
        const int rb = c.bodies[static_cast<size_t>(i)], sb = e.body_ids[static_cast<size_t>(i)];
        pos += ((k.BodyPos(t, rb) - ref_anchor) - (s.BodyPos(sb) - anchor)).squaredNorm();
        ori += std::pow(QuatAngle(k.BodyQuat(t, rb), s.BodyQuat(sb)), 2);
        // MuJoCo's cvel: angular then linear, at the subtree CoM, in the world frame; the
        // reference's FK velocities are the bodies' frames': a fair proxy for tracking.
        const mjtNum* cv = d->cvel + static_cast<ptrdiff_t>(6) * sb;
        const Eigen::Vector3d w(cv[0], cv[1], cv[2]), v(cv[3], cv[4], cv[5]);
        lin +=
            (Eigen::Vector3d(k.body_lin_vel_w.block<1, 3>(t, Eigen::Index{3} * rb).transpose()) - v)
                .squaredNorm();
        ang +=
            (Eigen::Vector3d(k.body_ang_vel_w.block<1, 3>(t, Eigen::Index{3} * rb).transpose()) - w)
                .squaredNorm();
      }
      r += gauss(pos / kBodies, 0.3) + gauss(ori / kBodies, 0.4) + gauss(lin / kBodies, 1.0) +
           gauss(ang / kBodies, 3.14);
      double rate = 0;
      for (int j = 0; j < kJoints; ++j) rate += std::pow(a[j] - e.last_action[j], 2);
      r -= 0.1 * rate;
      const sim::JointVector q = s.pd().JointPositions(d);
      if (options_.reward_leg_weight > 0) {
        constexpr int kLegJoints = 12;  // the first 12 of the canonical order, as the fitness's
        double leg = 0;
        for (int j = 0; j < kLegJoints; ++j) leg += std::pow(q[j] - k.joint_pos(t, j), 2);
        r += options_.reward_leg_weight * gauss(leg / kLegJoints, options_.reward_leg_sigma);
      }
      double beyond = 0;
      for (int j = 0; j < kJoints; ++j) {
        const auto& jt = s.joints()[j];
        beyond += std::max(0.0, jt.lower + 0.02 - q[j]) + std::max(0.0, q[j] - (jt.upper - 0.02));
      }
      r -= 10.0 * beyond;
      if (s.has_box() && c.source.clip.has_object()) {
        r += gauss((c.source.clip.ObjectPos(t) - s.BodyPos(s.ids().box_body)).squaredNorm(), 0.3);
        const auto& want = c.hands_expected[static_cast<size_t>(t)];
        const int expected = want[0] + want[1];
        if (expected > 0) {
          r += 0.5 * ((want[0] && step.box_touched[0]) + (want[1] && step.box_touched[1])) /
               static_cast<double>(expected);
        }
      }
      r *= s.control_dt();
      e.terminal = fall_.Check(s, sim::FallReference::FromClip(c.kinematic, t)).fallen;
    }
    e.reward = static_cast<float>(r);
    e.ret += r;
    e.last_action = a;
    const bool end_of_clip = e.frame >= c.source.clip.frames() - 1;
    e.timeout = !e.terminal && (end_of_clip || e.length >= options_.max_episode_frames);
    if (e.terminal) starts_->RecordFailure(static_cast<int>(&c - clips_.data()), e.frame);
    if (e.terminal || e.timeout) {
      e.ended.push_back({e.ret, e.length * s.control_dt(), e.terminal ? 1.0 : 0.0});
      Reset(e);
    }
  }

  policy::MlpPolicy& policy_;
  PpoOptions options_;
  sim::FallDetector fall_;
  int fixed_start_ = -1;
  std::vector<PreparedClip> clips_;
  std::unique_ptr<StartSampler> starts_;
  std::vector<Env> envs_;
};

}  // namespace dart::policy_train::ppo_detail

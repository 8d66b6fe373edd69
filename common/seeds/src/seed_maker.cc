#include "dart/seeds/seed_maker.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <ranges>

#include "dart/balance/preview_controller.h"
#include "dart/core/config.h"
#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/filter/dynamics_filter.h"
#include "dart/kinematics/clip_ik.h"
#include "dart/kinematics/whole_body_ik.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/motion/object_metadata.h"
#include "dart/seeds/seed_scripts.h"
#include "dart/tasks/task_registry.h"
#include "script.h"

// The pipeline shared by every seed script: the script (scripts/, chosen through the registry),
// ZMP preview control of the CoM, the box and palm paths, whole-body IK per frame, the filter and
// the contact columns.
namespace dart::seeds {
namespace {

struct Synthesized {
  motion::Clip clip;
  std::vector<std::string> frame_phase;
  std::vector<bool> held;  // palms on the box (engage == 1)
  std::vector<bool> carried;
  std::vector<bool> stance[2];
};

std::string GoalText(const Eigen::VectorXd& g) {
  std::vector<std::string> v;
  for (int i = 0; i < g.size(); ++i) v.push_back(fmt::format("{:.3f}", g[i]));
  return fmt::format("({})", fmt::join(v, ", "));
}

Synthesized Synthesize(const ScriptContext& c, const SeedScript& script,
                       const std::string& seed_name) {
  const SeedOptions& o = c.o;
  const Nominal& n = c.nominal;
  Authored a;
  ComPath com;
  script.author(c, a, com);
  const Gait& g = *a.gait;
  const int frames = static_cast<int>(std::lround(a.duration * o.fps)) + 1;
  const double dt = 1.0 / o.fps;

  // CoM height per frame and the ZMP reference; preview control gives the total CoM x-y.
  Eigen::VectorXd com_z(frames);
  balance::Trajectory2 zmp(frames, 2);
  for (int k = 0; k < frames; ++k) {
    const double t = k * dt;
    com_z[k] = n.com.z() - a.ch.crouch.At(t);
    zmp.row(k) = (g.ZmpAt(t) + a.ch.lean.At(t) * g.Heading()).transpose();
  }
  balance::PreviewParams params;
  params.dt = dt;
  params.preview_time = o.gait.preview_time;
  params.com_height = n.com.z();
  Eigen::VectorXd heights = com_z;
  for (int k = 0; k < frames; ++k) heights[k] = std::round(heights[k] * 100.0) / 100.0;
  balance::AxisStates initial = balance::AxisStates::Zero();
  initial(0, 0) = zmp(0, 0);
  initial(0, 1) = zmp(0, 1);
  const balance::ComTrajectory total =
      balance::PreviewController(params).Filter(zmp, initial, heights);
  com.pos = total.pos;

  // Per frame: box, palms, feet, robot CoM.
  Synthesized s;
  motion::Clip& ref = s.clip;
  ref.fps = o.fps;
  ref.root_pos.resize(frames, 3);
  ref.root_quat.resize(frames, 4);
  ref.joint_pos.resize(frames, 29);
  ref.object_pos.resize(frames, 3);
  ref.object_quat.resize(frames, 4);
  const Eigen::Quaterniond q_yaw = YawQuat(g.yaw());
  const Eigen::Quaterniond box_q = YawQuat(a.ch.box_yaw);
  std::vector<Eigen::Vector3d> palm_target[2], sole_target[2];
  std::vector<double> sole_yaw[2];
  std::vector<double> engage(static_cast<size_t>(frames));
  std::vector<Eigen::Vector3d> robot_com(static_cast<size_t>(frames));
  s.frame_phase.resize(static_cast<size_t>(frames));
  s.held.resize(static_cast<size_t>(frames));
  s.carried.resize(static_cast<size_t>(frames));
  const double m_box = c.box.mass;
  for (int k = 0; k < frames; ++k) {
    const auto uk = static_cast<size_t>(k);
    const double t = k * dt;
    s.frame_phase[uk] = PhaseAt(g.phases(), t);
    const Eigen::Vector3d box = a.ch.box_pos(t, k);
    ref.object_pos.row(k) = box.transpose();
    motion::QuatToWxyz(box_q, &ref.object_quat(k, 0));
    s.carried[uk] = a.ch.carried(t);
    Eigen::Vector2d c_xy = com.At(k);
    {  // the robot's CoM balances the carried box: total = (M c_r + m b) / (M + m)
      const double m = a.ch.load.At(t) * m_box;
      c_xy = ((n.robot_mass + m) * c_xy - m * box.head<2>()) / n.robot_mass;
    }
    robot_com[uk] = Eigen::Vector3d(c_xy.x(), c_xy.y(), com_z[k]);
    const double e = a.ch.engage.At(t);
    engage[uk] = e;
    s.held[uk] = e > 0.999;
    for (int h = 0; h < 2; ++h) {
      const Eigen::Vector2d rel = Rot2(g.yaw()) * n.palm_rel[h].head<2>();
      const Eigen::Vector3d free(c_xy.x() + rel.x(), c_xy.y() + rel.y(),
                                 n.palm_rel[h].z() - a.ch.crouch.At(t));
      const Eigen::Vector3d on = box + box_q * a.ch.palm_on_box[h];
      // Half-way in (or out) the palm is body.pregrasp outside the face: it comes in along
      // the face's normal instead of cutting through the box.
      const Eigen::Vector3d away = o.body.pregrasp * (box_q * a.ch.palm_normal[h]);
      palm_target[h].push_back((1 - e) * free + e * on + 4.0 * e * (1 - e) * away);
      auto [p, stance] = g.FootAt(h, t);
      sole_yaw[h].push_back(g.FootYawAt(h, t));
      sole_target[h].push_back(p);
      s.stance[h].push_back(stance);
    }
    const Eigen::Vector2d pr = Rot2(g.yaw()) * n.pelvis_rel.head<2>();
    ref.root_pos.row(k) = Eigen::RowVector3d(c_xy.x() + pr.x(), c_xy.y() + pr.y(),
                                             n.pelvis_rel.z() - a.ch.crouch.At(t));
    const Eigen::Quaterniond q0(n.q0[3], n.q0[4], n.q0[5], n.q0[6]);
    motion::QuatToWxyz(q_yaw * q0, &ref.root_quat(k, 0));
    ref.joint_pos.row(k) = n.q0.segment<29>(7).transpose();
  }

  // Whole-body IK per frame.
  kinematics::IkOptions iko;
  iko.max_iterations = o.ik.max_iterations;
  const kinematics::WholeBodyIk ik(c.robot, iko);
  const SeedIkOptions& w = o.ik;
  const double hinge_max = a.ch.hinge.Max();
  auto problem = [&](int k, const Eigen::VectorXd& posture) {
    const auto uk = static_cast<size_t>(k);
    kinematics::IkProblem p;
    for (int f = 0; f < 2; ++f) {
      auto pos = kinematics::Target::SitePosition(kSole[f], sole_target[f][uk], w.foot_weight);
      pos.tolerance = w.foot_position_tolerance;
      auto rot = kinematics::Target::SiteOrientation(
          kSole[f], YawQuat(g.yaw() + sole_yaw[f][uk]) * n.sole_q[f], w.foot_weight);
      rot.tolerance = w.foot_orientation_tolerance;
      p.targets.push_back(pos);
      p.targets.push_back(rot);
    }
    auto cm = kinematics::Target::ComXY(robot_com[uk].head<2>(), w.com_weight);
    cm.tolerance = w.com_tolerance;
    p.targets.push_back(cm);
    // The crouch: the CoM height, a preference (the CoM x-y, feet and hands come first).
    auto height = kinematics::Target::Com(robot_com[uk], w.com_height_weight);
    height.tolerance = w.com_height_tolerance;
    p.targets.push_back(height);
    // Upright at the heading, or pitched forward by the script's hinge (its weight blended in).
    const double hinge = a.ch.hinge.At(k * dt);
    const double hinge_share = hinge_max > 0 ? hinge / hinge_max : 0.0;
    const Eigen::Quaterniond q_pelvis =
        q_yaw * Eigen::Quaterniond(Eigen::AngleAxisd(hinge, Eigen::Vector3d::UnitY()));
    auto pelvis = kinematics::Target::BodyOrientation(
        "pelvis", q_pelvis, w.pelvis_weight + hinge_share * (w.hinge_weight - w.pelvis_weight));
    pelvis.tolerance = 10.0;  // a preference, never a failure
    p.targets.push_back(pelvis);
    const double e = engage[uk];
    for (int h = 0; h < 2; ++h) {
      auto palm = kinematics::Target::SitePosition(
          kPalm[h], palm_target[h][uk],
          w.free_hand_weight + e * (w.hand_weight - w.free_hand_weight));
      palm.tolerance = s.held[uk] ? w.hand_tolerance : w.free_hand_tolerance;
      p.targets.push_back(palm);
      if (w.palm_orientation_weight > 0) {  // keeps the arm on one branch (no roll flips)
        auto roll = kinematics::Target::SiteOrientation(kPalm[h], q_yaw * n.palm_q[h],
                                                        w.palm_orientation_weight);
        roll.tolerance = 10.0;
        p.targets.push_back(roll);
      }
    }
    p.posture_reference = posture;
    p.posture_weight = w.posture_weight;
    return p;
  };
  // Frame by frame, warm-started, the posture term pulling towards the previous frame's
  // solution (continuity: one solution branch) moved a little towards the default pose.
  kinematics::ClipIkResult solved;
  solved.clip = ref;
  Eigen::VectorXd q = kinematics::ClipFrameQpos(c.robot, ref, 0);
  for (int k = 0; k < frames; ++k) {
    Eigen::VectorXd posture = q;
    if (k == 0) posture = kinematics::ClipFrameQpos(c.robot, ref, 0);
    posture.tail(29) += w.default_pull * (n.q0.tail(29) - posture.tail(29));
    // Every target is solved to the optimum (solver tolerances tiny: the solve runs until it
    // stalls, so that the motion is smooth rather than stopping at the first pose within
    // tolerance); success is then judged against the seed tolerances (soft targets: never).
    kinematics::IkProblem pr = problem(k, posture);
    std::vector<double> judge;
    for (auto& t : pr.targets) {
      judge.push_back(t.tolerance);
      t.tolerance = 1e-7;
    }
    kinematics::IkResult r = ik.Solve(pr, q);
    r.converged = true;
    for (size_t i = 0; i < r.residuals.size(); ++i) {
      r.residuals[i].tolerance = judge[i];
      r.converged = r.converged && r.residuals[i].met();
    }
    q = r.qpos;
    kinematics::SetClipFrame(c.robot, q, solved.clip, k);
    if (!r.converged) ++solved.failed_frames;
    solved.max_residual = std::max(solved.max_residual, r.MaxResidual());
    solved.frames.push_back(r);
  }
  if (solved.failed_frames > 0) {
    // The worst failed frame (largest residual / tolerance) names its keyframe.
    int worst = -1;
    double worst_ratio = 0.0;
    for (int k = 0; k < frames; ++k) {
      for (const auto& res : solved.frames[static_cast<size_t>(k)].residuals) {
        const double ratio = res.value / res.tolerance;
        if (!res.met() && ratio > worst_ratio) worst_ratio = ratio, worst = k;
      }
    }
    {
      const int k = worst;
      const kinematics::IkResult& r = solved.frames[static_cast<size_t>(k)];
      Fail(
          "seed {} (task {}, goal {}): keyframe '{}' (frame {}, t = {:.2f} s) is not reachable: "
          "IK did not converge after {} iterations: {} ({} of {} frames failed)",
          seed_name, c.task.name(), GoalText(c.goal), s.frame_phase[static_cast<size_t>(k)], k,
          k * dt, r.iterations, kinematics::FormatResiduals(r), solved.failed_frames, frames);
    }
  }
  s.clip = solved.clip;
  s.clip.object_pos = ref.object_pos;
  s.clip.object_quat = ref.object_quat;
  return s;
}

// The filter (optional), the contact columns and, while carried, the box following the palms.
motion::Clip Finish(const tasks::Task& task, const robot::RobotModel& robot,
                    const SeedOptions& options, const Synthesized& s) {
  motion::Clip clip = s.clip;
  clip.metadata["source"] = "dart seeds";
  clip.metadata["task"] = task.name();
  const tasks::BoxSpec& box = *task.spec().box;
  motion::WriteObjectProperties(box.size, box.mass, box.friction, clip);
  const int frames = clip.frames();
  if (options.filter) {
    filter::FilterOptions fo = filter::FilterOptions::FromConfig(
        Config::Load(options.filter_config.empty() ? ConfigPath("filter/default.yaml").string()
                                                   : options.filter_config));
    // The palms are already on the box faces (the script put them there): the filter keeps
    // them where they are instead of re-targeting them on its nearest face.
    fo.hands_on_box = false;
    fo.ik.hand_weight = std::max(fo.ik.hand_weight, options.ik.hand_weight);
    fo.ik.hand_tolerance = std::min(fo.ik.hand_tolerance, options.ik.hand_tolerance);
    clip = filter::FilterReference(clip, robot, fo, box).clip;
  }
  // Contact columns: the filter's stance (when it ran) and the script's holds.
  if (clip.contact_names != filter::FilterContactNames()) {
    clip.contact_names = filter::FilterContactNames();
    clip.contacts = motion::RowMatrix::Zero(frames, 4);
    for (int k = 0; k < frames; ++k) {
      clip.contacts(k, 0) = s.stance[kLeft][static_cast<size_t>(k)] ? 1.0 : 0.0;
      clip.contacts(k, 1) = s.stance[kRight][static_cast<size_t>(k)] ? 1.0 : 0.0;
    }
  }
  for (int k = 0; k < frames; ++k) {
    clip.contacts(k, 2) = clip.contacts(k, 3) = s.held[static_cast<size_t>(k)] ? 1.0 : 0.0;
  }
  // While carried, the box follows the palms (authored box + reached palms - IK palms); after
  // the carry it keeps the last shift in x-y (resting where it was put down).
  const kinematics::WholeBodyIk fk(robot);
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  bool carried_before = false;
  for (int k = 0; k < frames; ++k) {
    if (s.carried[static_cast<size_t>(k)]) {
      const Eigen::VectorXd q_out = kinematics::ClipFrameQpos(robot, clip, k);
      const Eigen::VectorXd q_ik = kinematics::ClipFrameQpos(robot, s.clip, k);
      shift.setZero();
      for (int h = 0; h < 2; ++h) {
        shift += 0.5 * (fk.SitePosition(q_out, kPalm[h]) - fk.SitePosition(q_ik, kPalm[h]));
      }
      carried_before = true;
      clip.object_pos.row(k) += shift.transpose();
    } else if (carried_before) {
      clip.object_pos.row(k).head<2>() += shift.head<2>().transpose();
    }
  }
  return clip;
}

}  // namespace

std::vector<Eigen::VectorXd> DefaultSeedGoals(const tasks::Task& task, const SeedOptions& o) {
  const SeedScript& script = FindSeedScript(task.name());
  std::vector<Eigen::VectorXd> goals;
  const std::vector<Eigen::Vector2d>& pairs = o.goals.Of(task.name());
  if (script.goal_form == GoalForm::kHeightDistance) {
    for (const auto& p : pairs) goals.push_back(Eigen::Vector2d(p.x(), p.y()));
    return goals;
  }
  const Eigen::Vector2d origin = task.spec().seed.origin.value_or(Eigen::Vector2d::Zero());
  for (const auto& p : pairs) {
    const double a = p.y() * std::numbers::pi / 180.0;
    goals.push_back(Eigen::Vector2d(origin + p.x() * Eigen::Vector2d(std::cos(a), std::sin(a))));
  }
  return goals;
}

void RequireSeedGoal(const tasks::Task& task, const Eigen::VectorXd& goal) {
  const tasks::SeedRange& r = task.spec().seed;
  if (goal.size() != task.dims()) {
    Fail("task {}: a goal has {} values ({}), got {}", task.name(), task.dims(),
         fmt::join(task.spec().axes | std::views::transform([](const auto& a) { return a.name; }),
                   ", "),
         goal.size());
  }
  for (int i = 0; i < goal.size(); ++i) {
    if (!std::isfinite(goal[i]) || goal[i] < r.min[i] || goal[i] > r.max[i]) {
      Fail("task {}: seed goal {} = {} is outside the seed range [{}, {}] ({})", task.name(),
           task.spec().axes[static_cast<size_t>(i)].name, goal[i], r.min[i], r.max[i],
           task.spec().file);
    }
  }
  if (r.origin) {
    const double d = (goal.head<2>() - *r.origin).norm();
    if (d < r.distance_min - 1e-9 || d > r.distance_max + 1e-9) {
      Fail(
          "task {}: seed goal {} is {:.3f} m from the seed origin ({}, {}), outside the seed "
          "distance range [{}, {}] m ({})",
          task.name(), GoalText(goal), d, r.origin->x(), r.origin->y(), r.distance_min,
          r.distance_max, task.spec().file);
    }
  }
}

Seed MakeSeed(const tasks::Task& task, const Eigen::VectorXd& goal, const robot::RobotModel& robot,
              const SeedOptions& shared_options, int index) {
  const auto start = std::chrono::steady_clock::now();
  const SeedOptions options = shared_options.ForTask(task.name());
  const SeedScript& script = FindSeedScript(task.name());
  RequireSeedGoal(task, goal);
  if (!task.spec().box) Fail("task {}: has no box; seeds need one", task.name());
  Seed seed;
  seed.name = fmt::format("{}_{:02d}", task.name(), index);
  seed.task = task.name();
  seed.goal = goal;
  const kinematics::WholeBodyIk ik(robot);
  const Nominal nominal = MakeNominal(robot, ik, options.gait);
  ScriptContext c{task, robot, options, nominal, *task.spec().box, goal, Eigen::Vector2d::Zero()};
  const std::unique_ptr<GoalCorrection> correction =
      script.correction ? script.correction() : nullptr;
  const int iterations = correction ? options.goal_iterations : 1;
  motion::Clip clip;
  for (int it = 0; it < iterations; ++it) {
    const Synthesized s = Synthesize(c, script, seed.name);
    clip = Finish(task, robot, options, s);
    seed.ik_iterations = it + 1;
    if (!correction || correction->Next(clip, goal, options, it, c)) break;
  }
  clip.metadata["seed"] = seed.name;
  clip.metadata["goal"] = GoalText(goal);
  motion::ComputeForwardKinematics(robot.model(), clip);
  motion::ValidateClip(clip, seed.name);
  seed.achieved = task.AchievedGoal(clip);
  const double err = (seed.achieved - goal).norm();
  if (err > options.goal_tolerance) {
    Fail(
        "seed {} (task {}): the clip achieves goal {}, {:.3f} m from the requested {} "
        "(tolerance {} m)",
        seed.name, task.name(), GoalText(seed.achieved), err, GoalText(goal),
        options.goal_tolerance);
  }
  seed.clip = std::move(clip);
  seed.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return seed;
}

std::vector<Seed> MakeSeeds(const tasks::Task& task, const std::vector<Eigen::VectorXd>& goals,
                            const robot::RobotModel& robot, const SeedOptions& options) {
  const std::vector<Eigen::VectorXd> g = goals.empty() ? DefaultSeedGoals(task, options) : goals;
  for (const auto& goal : g) RequireSeedGoal(task, goal);  // all bad goals before any work
  std::vector<Seed> seeds;
  for (size_t i = 0; i < g.size(); ++i) {
    seeds.push_back(MakeSeed(task, g[i], robot, options, static_cast<int>(i)));
  }
  return seeds;
}

std::vector<Seed> MakeDefaultSeeds(const std::string& task_name, const SeedOptions& options) {
  const std::unique_ptr<tasks::Task> task = tasks::LoadTask(task_name);
  const robot::RobotModel robot = robot::RobotModel::Load();
  return MakeSeeds(*task, {}, robot, options);
}

std::vector<std::filesystem::path> WriteSeeds(const std::vector<Seed>& seeds,
                                              const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) Fail("dart seeds: cannot create {}: {}", dir.string(), ec.message());
  std::vector<std::filesystem::path> paths;
  for (const Seed& s : seeds) {
    const std::filesystem::path p = dir / (s.name + ".npz");
    motion::WriteClipNpz(s.clip, p);
    paths.push_back(p);
  }
  return paths;
}

}  // namespace dart::seeds

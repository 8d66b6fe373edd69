// One generator on one goal set: sample, score, track, measure.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>

#include "dart/core/config.h"
#include "dart/core/error.h"
#include "dart/fitness/fitness_function.h"
#include "dart/generator_eval/protocol.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/tracking/evaluation.h"
#include "dart/tracking/tracker.h"

namespace dart::generator_eval {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

nlohmann::json VectorJson(const Eigen::VectorXd& v) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) j.push_back(v(i));
  return j;
}

// NaN is not JSON: null instead.
nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

PhysicsOutcome TrackClip(const tasks::Task& task, const motion::Clip& clip,
                         const Eigen::VectorXd& goal, const fitness::FitnessFunction& fit,
                         const EvalOptions& options) {
  PhysicsOutcome p;
  p.goal_error = std::numeric_limits<double>::quiet_NaN();
  const auto t0 = Clock::now();
  try {
    std::unique_ptr<tracking::Tracker> tracker =
        options.tracker_config.empty()
            ? tracking::MakeTracker(options.tracker, task)
            : tracking::MakeTracker(options.tracker, task, Config::Load(options.tracker_config));
    const tracking::EvalReport r = tracking::EvaluateReference(task, *tracker, clip, fit);
    p.completed = r.rollout.completed;
    p.fell = r.rollout.fell;
    p.reason = r.rollout.reason;
    p.tracked_s = r.rollout.tracked_duration;
    p.clip_s = clip.duration();
    p.fitness = r.fitness.fitness;
    p.product = r.fitness.product;
    p.elite = r.fitness.elite;
    p.achieved_goal = r.achieved_goal;
    if (r.achieved_goal.size() == goal.size()) p.goal_error = (r.achieved_goal - goal).norm();
    p.success =
        p.completed && std::isfinite(p.goal_error) && p.goal_error <= options.success_radius;
    p.box_lift = r.errors.box_max_lift;
  } catch (const Error& e) {
    p.error = e.what();
  }
  p.wall_s = Seconds(t0);
  return p;
}

// Physics and quality of every clip, on `options.threads` threads; results[i] filled in place.
void TrackAndMeasure(const std::vector<motion::Clip>& clips, const tasks::Task& task,
                     const robot::RobotModel& robot, const EvalOptions& options,
                     std::vector<GoalResult>& results, EvalSummary& summary,
                     const std::function<void(int, int)>& on_clip) {
  if (!options.physics && !options.quality) return;
  const int n = static_cast<int>(clips.size());
  std::optional<fitness::FitnessFunction> fit;
  if (options.physics) fit.emplace(options.fitness);
  std::atomic<int> next{0}, done{0};
  std::mutex mutex;
  std::string failure;
  double physics_s = 0.0, quality_s = 0.0;
  auto work = [&] {
    try {
      // Each thread its own model (the checks keep MuJoCo data per model).
      const robot::RobotModel own = robot::RobotModel::Load(robot.path());
      double ps = 0.0, qs = 0.0;
      for (int i = next++; i < n; i = next++) {
        GoalResult& r = results[static_cast<size_t>(i)];
        if (options.physics) {
          const auto t0 = Clock::now();
          r.physics = TrackClip(task, clips[static_cast<size_t>(i)], r.goal, *fit, options);
          ps += Seconds(t0);
        }
        if (options.quality) {
          const auto t0 = Clock::now();
          r.quality = MeasureQuality(clips[static_cast<size_t>(i)], task, own);
          qs += Seconds(t0);
        }
        const int d = ++done;
        const std::lock_guard<std::mutex> lock(mutex);
        if (on_clip) on_clip(d, n);
      }
      const std::lock_guard<std::mutex> lock(mutex);
      physics_s += ps;
      quality_s += qs;
    } catch (const std::exception& e) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (failure.empty()) failure = e.what();
      next = n;
    }
  };
  const int threads = std::clamp(options.threads, 1, std::max(1, n));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (!failure.empty()) Fail("generator protocol: {}", failure);
  // Per-thread sums of wall time over the threads: the CPU time given to each stage.
  summary.physics_s = physics_s;
  summary.quality_s = quality_s;
}

EvalSummary Summarise(const std::vector<GoalResult>& results) {
  EvalSummary s;
  s.clips = static_cast<int>(results.size());
  if (results.empty()) return s;
  std::vector<generator::ClipMetrics> kin;
  std::vector<ClipQuality> quality;
  int reached = 0;
  double frames = 0.0, duration = 0.0;
  for (const GoalResult& r : results) {
    kin.push_back(r.kinematic);
    frames += r.frames;
    duration += r.duration_s;
    if (r.quality) quality.push_back(*r.quality);
    if (!r.physics) continue;
    s.has_physics = true;
    const PhysicsOutcome& p = *r.physics;
    s.tracked_share += p.completed ? 1.0 : 0.0;
    s.physics_success += p.success ? 1.0 : 0.0;
    s.elite_share += p.elite ? 1.0 : 0.0;
    s.mean_fitness += p.fitness;
    s.mean_tracked_s += p.tracked_s;
    if (std::isfinite(p.goal_error)) {
      s.physics_goal_error += p.goal_error;
      ++reached;
    }
  }
  const double n = static_cast<double>(results.size());
  s.kinematic = generator::Summarise(kin);
  s.mean_frames = frames / n;
  s.mean_duration_s = duration / n;
  s.tracked_share /= n;
  s.physics_success /= n;
  s.elite_share /= n;
  s.mean_fitness /= n;
  s.mean_tracked_s /= n;
  s.physics_goal_error =
      reached > 0 ? s.physics_goal_error / reached : std::numeric_limits<double>::quiet_NaN();
  if (!quality.empty()) s.quality = MeanQuality(quality);
  return s;
}

}  // namespace

EvalSet EvaluateGenerator(const generator::Generator& gen, const tasks::Task& task,
                          const robot::RobotModel& robot, const std::vector<Eigen::VectorXd>& goals,
                          uint64_t seed, const EvalOptions& options,
                          const std::function<void(int, int)>& on_clip) {
  if (!task.has_box()) {
    Fail("generator protocol: task {} has no box; the Table II metrics need one", task.name());
  }
  if (gen.start_frames().empty()) Fail("generator protocol: the generator is not trained");
  EvalSet set;
  set.seed = seed;
  std::vector<motion::Clip> starts;
  std::vector<uint64_t> seeds;
  for (size_t i = 0; i < goals.size(); ++i) {
    starts.push_back(gen.start_frames()[i % gen.start_frames().size()]);
    seeds.push_back(seed + i);
  }
  const auto t0 = Clock::now();
  set.clips = gen.GenerateBatch(task, goals, starts, seeds);
  const double sample_s = Seconds(t0);
  for (size_t i = 0; i < goals.size(); ++i) {
    motion::Clip& clip = set.clips[i];
    generator::GroundGenerated(gen.options().sample, robot.model(), clip);
    motion::ComputeForwardKinematics(robot.model(), clip);
    GoalResult r;
    r.goal = goals[i];
    r.frames = clip.frames();
    r.duration_s = clip.duration();
    const auto seg = clip.metadata.find("generator_segments");
    r.segments = seg == clip.metadata.end() ? 0 : std::stoi(seg->second);
    r.kinematic = generator::ScoreGeneratedClip(task, goals[i], clip, options.success_radius);
    set.results.push_back(std::move(r));
  }
  EvalSummary timing;
  TrackAndMeasure(set.clips, task, robot, options, set.results, timing, on_clip);
  set.summary = Summarise(set.results);
  set.summary.sample_s = sample_s;
  set.summary.physics_s = timing.physics_s;
  set.summary.quality_s = timing.quality_s;
  return set;
}

EvalSet EvaluateClips(const std::vector<motion::Clip>& clips, const tasks::Task& task,
                      const robot::RobotModel& robot, const EvalOptions& options) {
  if (!task.has_box()) {
    Fail("generator protocol: task {} has no box; the Table II metrics need one", task.name());
  }
  EvalSet set;
  for (const motion::Clip& c : clips) {
    motion::Clip clip = c;
    motion::ComputeForwardKinematics(robot.model(), clip);
    GoalResult r;
    r.goal = task.AchievedGoal(clip);
    r.frames = clip.frames();
    r.duration_s = clip.duration();
    r.kinematic = generator::ScoreGeneratedClip(task, r.goal, clip, options.success_radius);
    set.results.push_back(std::move(r));
    set.clips.push_back(std::move(clip));
  }
  EvalSummary timing;
  TrackAndMeasure(set.clips, task, robot, options, set.results, timing, {});
  set.summary = Summarise(set.results);
  set.summary.physics_s = timing.physics_s;
  set.summary.quality_s = timing.quality_s;
  return set;
}

nlohmann::json PhysicsOutcome::ToJson() const {
  nlohmann::json j;
  if (!error.empty()) {
    j["error"] = error;
    return j;
  }
  j["completed"] = completed;
  j["fell"] = fell;
  j["reason"] = reason;
  j["tracked_s"] = tracked_s;
  j["clip_s"] = clip_s;
  j["fitness"] = fitness;
  j["product"] = product;
  j["elite"] = elite;
  j["achieved_goal"] = VectorJson(achieved_goal);
  j["goal_error"] = Number(goal_error);
  j["success"] = success;
  j["box_lift_m"] = box_lift;
  j["wall_s"] = wall_s;
  return j;
}

nlohmann::json GoalResult::ToJson() const {
  nlohmann::json j;
  j["goal"] = VectorJson(goal);
  j["frames"] = frames;
  j["duration_s"] = duration_s;
  j["segments"] = segments;
  j["kinematic"] = {{"goal_error", kinematic.goal_error},
                    {"success", kinematic.success},
                    {"straightness", kinematic.straightness},
                    {"path_length_m", kinematic.path_length},
                    {"hand_object_m", Number(kinematic.hand_object)},
                    {"airborne_frames", kinematic.airborne_frames},
                    {"contact_frames", kinematic.contact_frames},
                    {"untouched_frames", kinematic.untouched_frames}};
  if (physics) j["physics"] = physics->ToJson();
  if (quality) j["quality"] = quality->ToJson();
  return j;
}

nlohmann::json EvalSummary::ToJson() const {
  nlohmann::json j;
  j["clips"] = clips;
  j["goal_error"] = kinematic.goal_error;
  j["success"] = kinematic.success;
  j["straightness"] = kinematic.straightness;
  j["path_length_m"] = kinematic.path_length;
  j["hand_object_m"] = Number(kinematic.hand_object);
  j["contact_frames"] = kinematic.contact_frames;
  j["untouched_frames"] = kinematic.untouched_frames;
  j["mean_frames"] = mean_frames;
  j["mean_duration_s"] = mean_duration_s;
  if (has_physics) {
    j["tracked_share"] = tracked_share;
    j["physics_goal_error"] = Number(physics_goal_error);
    j["physics_success"] = physics_success;
    j["elite_share"] = elite_share;
    j["mean_fitness"] = mean_fitness;
    j["mean_tracked_s"] = mean_tracked_s;
  }
  if (quality) j["quality"] = quality->ToJson();
  j["sample_s"] = sample_s;
  j["physics_s"] = physics_s;
  j["quality_s"] = quality_s;
  return j;
}

}  // namespace dart::generator_eval

#include "dart/archive/clip_import.h"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "dart/archive/clip_codec.h"
#include "dart/core/error.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/forward_kinematics.h"

namespace dart::archive {
namespace {

std::string GoalText(const std::vector<double>& g) {
  std::string out = "(";
  for (size_t i = 0; i < g.size(); ++i) out += fmt::format("{}{:.4f}", i ? ", " : "", g[i]);
  return out + ")";
}

}  // namespace

std::string ClipJobId(const std::string& prefix, const std::string& task,
                      const motion::Clip& clip) {
  // FNV-1a over the encoded clip (float32 values, names, metadata).
  uint64_t h = 1469598103934665603ull;
  for (uint8_t byte : EncodeClip(clip)) {
    h ^= byte;
    h *= 1099511628211ull;
  }
  return fmt::format("{}:{}:{:016x}", prefix, task, h);
}

std::vector<double> MetadataGoal(const motion::Clip& clip) {
  const auto it = clip.metadata.find("goal");
  if (it == clip.metadata.end()) return {};
  std::string text = it->second;
  for (char& c : text) {
    if (c == '(' || c == ')' || c == ',' || c == '[' || c == ']') c = ' ';
  }
  std::istringstream in(text);
  std::vector<double> out;
  double v = 0;
  while (in >> v) out.push_back(v);
  if (!in.eof()) return {};
  for (double x : out) {
    if (!std::isfinite(x)) return {};
  }
  return out;
}

ResultRecord ImportedRecord(const tasks::Task& task, const motion::Clip& clip) {
  ResultRecord r;
  r.job_id = ClipJobId("import", task.name(), clip);
  r.task = task.name();
  r.tracker = "";
  r.evaluated = false;
  const Eigen::VectorXd goal = task.AchievedGoal(clip);
  r.achieved_goal.assign(goal.data(), goal.data() + goal.size());
  r.requested_goal = MetadataGoal(clip);
  if (r.requested_goal.size() != r.achieved_goal.size()) r.requested_goal = r.achieved_goal;
  r.clip_s = clip.duration();
  r.tracked_s = clip.duration();
  return r;
}

std::vector<ExportedElite> ExportElites(const Archive& archive, const EliteFilter& filter,
                                        const std::filesystem::path& dir, bool with_reference,
                                        const mjModel* model) {
  std::filesystem::create_directories(dir);
  std::vector<ExportedElite> out;
  archive.ForEachElite(filter, [&](const EliteRow& e, const EliteClips& clips) {
    ExportedElite x;
    x.elite_id = e.id;
    const std::string stem = fmt::format("{}_e{:06d}", e.task, e.id);
    motion::Clip rollout = clips.rollout;
    motion::ComputeForwardKinematics(model, rollout);
    rollout.metadata["task"] = e.task;
    rollout.metadata["goal"] = GoalText(e.goal);
    rollout.metadata["requested_goal"] = GoalText(e.requested_goal);
    rollout.metadata["source"] = fmt::format("dart archive ({})", ToString(e.source));
    rollout.metadata["elite_id"] = std::to_string(e.id);
    rollout.metadata["job_id"] = e.job_id;
    rollout.metadata["bin"] = std::to_string(e.bin);
    rollout.metadata["generation"] = std::to_string(e.generation);
    rollout.metadata["iteration"] = std::to_string(e.iteration);
    if (e.evaluated) rollout.metadata["fitness"] = fmt::format("{}", e.fitness);
    x.rollout = dir / (stem + ".npz");
    motion::WriteClipNpz(rollout, x.rollout);
    if (with_reference && clips.has_reference) {
      motion::Clip reference = clips.reference;
      motion::ComputeForwardKinematics(model, reference);
      reference.metadata["elite_id"] = std::to_string(e.id);
      x.reference = dir / (stem + "_reference.npz");
      motion::WriteClipNpz(reference, x.reference);
    }
    out.push_back(x);
  });
  return out;
}

}  // namespace dart::archive

#include "dart/deploy/reference.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "dart/archive/archive.h"
#include "dart/core/error.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/finite_difference.h"

namespace dart::deploy {

JointReference::JointReference(const motion::Clip& clip, const robot::JointTable& joints,
                               double soft_margin) {
  if (clip.frames() < 1) Fail("deploy: the clip has no frames");
  if (clip.joint_pos.cols() != kNumMotors) {
    Fail("deploy: the clip has {} joint columns, expected {}", clip.joint_pos.cols(), kNumMotors);
  }
  fps_ = clip.fps;
  frames_ = clip.frames();
  duration_ = clip.duration();
  const motion::RowMatrix dq = frames_ > 1 ? motion::Differentiate(clip.joint_pos, clip.fps)
                                           : motion::RowMatrix::Zero(1, kNumMotors);
  q_.resize(static_cast<size_t>(frames_));
  dq_.resize(static_cast<size_t>(frames_));
  for (int t = 0; t < frames_; ++t) {
    bool clamped = false;
    for (int j = 0; j < kNumMotors; ++j) {
      const double lo = joints[j].lower + soft_margin, hi = joints[j].upper - soft_margin;
      const double q = clip.joint_pos(t, j);
      const double c = std::clamp(q, lo, hi);
      clamped = clamped || c != q;
      q_[static_cast<size_t>(t)][static_cast<size_t>(j)] = c;
      dq_[static_cast<size_t>(t)][static_cast<size_t>(j)] = c != q ? 0.0 : dq(t, j);
    }
    if (clamped) ++clamped_frames_;
  }
}

void JointReference::Sample(double t, MotorArray& q, MotorArray& dq) const {
  const double f = std::clamp(t, 0.0, duration_) * fps_;
  const int k = std::min(static_cast<int>(std::floor(f)), frames_ - 1);
  const int k1 = std::min(k + 1, frames_ - 1);
  const double a = f - k;
  const auto& q0 = q_[static_cast<size_t>(k)];
  const auto& q1 = q_[static_cast<size_t>(k1)];
  const auto& d0 = dq_[static_cast<size_t>(k)];
  const auto& d1 = dq_[static_cast<size_t>(k1)];
  for (size_t j = 0; j < kNumMotors; ++j) {
    q[j] = q0[j] + a * (q1[j] - q0[j]);
    dq[j] = d0[j] + a * (d1[j] - d0[j]);
  }
}

void JointReference::First(MotorArray& q) const { q = q_.front(); }

namespace {

double Distance(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

std::string Goal(const std::vector<double>& g) {
  std::string out;
  for (double v : g) out += fmt::format("{}{:.3f}", out.empty() ? "" : ",", v);
  return out;
}

}  // namespace

LoadedClip LoadClipSource(const ClipSource& source) {
  namespace fs = std::filesystem;
  if (!fs::exists(source.path)) Fail("deploy: {} does not exist", source.path.string());
  if (!fs::is_directory(source.path)) {
    if (source.elite || !source.goal.empty()) {
      Fail("deploy: --elite and --goal need a run folder, not the clip file {}",
           source.path.string());
    }
    return {motion::ReadClip(source.path), "clip " + source.path.string()};
  }
  const fs::path db = source.path / "archive.sqlite";
  if (!fs::exists(db)) {
    Fail("deploy: {} is a folder without archive.sqlite (expected a run folder)",
         source.path.string());
  }
  if (source.elite.has_value() == !source.goal.empty()) {
    Fail("deploy: a run folder ({}) needs exactly one of --elite ID or --goal X,Y",
         source.path.string());
  }
  const archive::Archive arch = archive::Archive::Open(db);
  archive::EliteFilter filter;
  filter.task = source.task;
  const std::vector<archive::EliteRow> elites = arch.Elites(filter);
  if (elites.empty())
    Fail("deploy: {} holds no elites{}", db.string(),
         source.task.empty() ? "" : " of task " + source.task);
  const archive::EliteRow* chosen = nullptr;
  if (source.elite) {
    for (const auto& e : elites) {
      if (e.id == *source.elite) chosen = &e;
    }
    if (chosen == nullptr) {
      Fail("deploy: {} has no elite {} (ids {}..{})", db.string(), *source.elite, elites.front().id,
           elites.back().id);
    }
  } else {
    double best_d = std::numeric_limits<double>::infinity();
    for (const auto& e : elites) {
      const double d = Distance(e.goal, source.goal);
      if (d < best_d - 1e-9 ||
          (std::abs(d - best_d) <= 1e-9 && chosen != nullptr && e.fitness > chosen->fitness)) {
        best_d = d;
        chosen = &e;
      }
    }
    if (chosen == nullptr || !std::isfinite(best_d)) {
      Fail("deploy: no elite of {} has a goal of {} values like --goal {}", db.string(),
           source.goal.size(), Goal(source.goal));
    }
  }
  archive::EliteClips clips = arch.LoadClips(chosen->id);
  LoadedClip out;
  out.clip = clips.has_reference ? std::move(clips.reference) : std::move(clips.rollout);
  out.description = fmt::format("elite {} of {} (task {}, goal {}, fitness {:.3f}, {})", chosen->id,
                                source.path.string(), chosen->task, Goal(chosen->goal),
                                chosen->fitness, clips.has_reference ? "reference" : "rollout");
  return out;
}

}  // namespace dart::deploy

#include "dart/motion/resample.h"

#include <fmt/format.h>

#include <cmath>

#include "dart/core/error.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/finite_difference.h"
#include "dart/motion/forward_kinematics.h"

namespace dart::motion {
namespace {

constexpr double kTimeEps = 1e-9;

struct Sample {
  Eigen::Index i;  // lower frame
  Eigen::Index j;  // upper frame
  double s;        // weight of j
};

RowMatrix Lerp(const RowMatrix& m, const std::vector<Sample>& samples) {
  if (m.rows() == 0) return m;
  RowMatrix out(static_cast<Eigen::Index>(samples.size()), m.cols());
  for (size_t k = 0; k < samples.size(); ++k) {
    const Sample& p = samples[k];
    out.row(static_cast<Eigen::Index>(k)) = (1.0 - p.s) * m.row(p.i) + p.s * m.row(p.j);
  }
  return out;
}

RowMatrix SlerpRows(const RowMatrix& m, const std::vector<Sample>& samples) {
  if (m.rows() == 0) return m;
  RowMatrix out(static_cast<Eigen::Index>(samples.size()), m.cols());
  for (size_t k = 0; k < samples.size(); ++k) {
    const Sample& p = samples[k];
    for (Eigen::Index c = 0; c + 3 < m.cols(); c += 4) {
      const Eigen::Quaterniond q =
          Slerp(QuatFromWxyz(m.row(p.i).data() + c), QuatFromWxyz(m.row(p.j).data() + c), p.s);
      QuatToWxyz(q, out.row(static_cast<Eigen::Index>(k)).data() + c);
    }
  }
  return out;
}

RowMatrix Nearest(const RowMatrix& m, const std::vector<Sample>& samples) {
  if (m.rows() == 0) return m;
  RowMatrix out(static_cast<Eigen::Index>(samples.size()), m.cols());
  for (size_t k = 0; k < samples.size(); ++k) {
    const Sample& p = samples[k];
    out.row(static_cast<Eigen::Index>(k)) = m.row(p.s < 0.5 ? p.i : p.j);
  }
  return out;
}

}  // namespace

Clip Resample(const Clip& clip, double fps) {
  CheckFps(fps, "resample: target");
  CheckFps(clip.fps, "resample: source");
  if (std::abs(fps - clip.fps) < 1e-12 || clip.frames() == 0) return clip;
  const Eigen::Index t = clip.frames();
  const double frames = std::floor(static_cast<double>(t - 1) * fps / clip.fps + kTimeEps) + 1;
  if (frames > kMaxClipFrames) {
    Fail(
        "resample: {} frames at {} fps would make {} frames at {} fps, more than the {} a clip "
        "may have",
        t, clip.fps, frames, fps, kMaxClipFrames);
  }
  const auto n = static_cast<Eigen::Index>(frames);
  std::vector<Sample> samples;
  samples.reserve(static_cast<size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k) {
    const double u = static_cast<double>(k) * clip.fps / fps;
    Eigen::Index i = static_cast<Eigen::Index>(std::floor(u + kTimeEps));
    i = std::clamp<Eigen::Index>(i, 0, t - 1);
    const Eigen::Index j = std::min<Eigen::Index>(i + 1, t - 1);
    const double s = j == i ? 0.0 : std::clamp(u - static_cast<double>(i), 0.0, 1.0);
    samples.push_back({i, j, s});
  }
  Clip out = clip;
  out.fps = fps;
  out.root_pos = Lerp(clip.root_pos, samples);
  out.root_quat = SlerpRows(clip.root_quat, samples);
  out.joint_pos = Lerp(clip.joint_pos, samples);
  out.object_pos = Lerp(clip.object_pos, samples);
  out.object_quat = SlerpRows(clip.object_quat, samples);
  out.contacts = Nearest(clip.contacts, samples);
  out.body_pos_w = Lerp(clip.body_pos_w, samples);
  out.body_quat_w = SlerpRows(clip.body_quat_w, samples);
  out.body_lin_vel_w = Lerp(clip.body_lin_vel_w, samples);
  out.body_ang_vel_w = Lerp(clip.body_ang_vel_w, samples);
  return out;
}

Clip ImportClip(const std::filesystem::path& path, const ImportOptions& options,
                const mjModel* fk_model) {
  const std::string file = path.string();
  if (options.fps_in != 0) CheckFps(options.fps_in, file + ": input frame rate (--fps-in)");
  CheckFps(options.fps_out, file + ": output frame rate (--fps)");
  Clip clip = ReadClip(path, options.fps_in > 0 ? options.fps_in : 30.0);
  if (options.fps_in > 0) clip.fps = options.fps_in;
  const int t = clip.frames();

  const bool by_time = options.start_s || options.end_s;
  const bool by_frame = options.first_frame || options.last_frame;
  if (by_time && by_frame) Fail("{}: give either a time window or a frame window, not both", file);
  int a = 0;
  int b = t;
  if (by_time) {
    const double start = options.start_s.value_or(0.0);
    const double end = options.end_s.value_or(static_cast<double>(t) / clip.fps);
    if (start < 0 || end <= start) {
      Fail("{}: bad time window [{}, {}) s: need 0 <= start < end", file, start, end);
    }
    a = static_cast<int>(std::ceil(start * clip.fps - kTimeEps));
    b = static_cast<int>(std::min<double>(t, std::ceil(end * clip.fps - kTimeEps)));
  } else if (by_frame) {
    a = options.first_frame.value_or(0);
    b = options.last_frame.value_or(t);
  }
  if (a < 0 || b > t || a >= b) {
    Fail(
        "{}: window of frames [{}, {}) is empty or outside the clip's {} frames ({:.3f} s at {} "
        "fps)",
        file, a, b, t, clip.duration(), clip.fps);
  }
  const double window = static_cast<double>(b - a) / clip.fps;
  // Keep frame b (when there is one) as the right neighbour for the last interpolated samples.
  Clip cut = SliceFrames(clip, a, std::min(b + 1, t));
  Clip out = Resample(cut, options.fps_out);
  int keep = 0;
  while (keep < out.frames() && static_cast<double>(keep) / out.fps < window - kTimeEps) ++keep;
  out = SliceFrames(out, 0, keep);
  if (a != 0 || b != t) out.metadata["frame_range"] = fmt::format("{}:{}", a, b);
  if (!out.metadata.contains("source")) out.metadata["source"] = path.filename().string();
  if (!out.metadata.contains("source_fps"))
    out.metadata["source_fps"] = fmt::format("{}", clip.fps);
  if (fk_model) ComputeForwardKinematics(fk_model, out);
  ValidateClip(out, file);
  return out;
}

}  // namespace dart::motion

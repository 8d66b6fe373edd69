#include "dart/motion/smooth.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace dart::motion {
namespace {

RowMatrix Gaussian(const RowMatrix& m, const std::vector<double>& w) {
  if (m.rows() == 0) return m;
  const int r = static_cast<int>(w.size() / 2);
  const int rows = static_cast<int>(m.rows());
  RowMatrix out = RowMatrix::Zero(m.rows(), m.cols());
  for (int t = 0; t < rows; ++t) {
    double sum = 0.0;
    for (int k = -r; k <= r; ++k) {
      const int u = std::clamp(t + k, 0, rows - 1);
      out.row(t) += w[static_cast<size_t>(k + r)] * m.row(u);
      sum += w[static_cast<size_t>(k + r)];
    }
    out.row(t) /= sum;
  }
  return out;
}

RowMatrix SmoothQuats(const RowMatrix& q, const std::vector<double>& w) {
  if (q.rows() == 0) return q;
  RowMatrix aligned = q;
  for (int t = 1; t < aligned.rows(); ++t) {
    if (aligned.row(t).dot(aligned.row(t - 1)) < 0.0) aligned.row(t) *= -1.0;
  }
  RowMatrix out = Gaussian(aligned, w);
  for (int t = 0; t < out.rows(); ++t) out.row(t).normalize();
  return out;
}

}  // namespace

Clip SmoothClip(const Clip& clip, double sigma_frames) {
  if (!(sigma_frames > 0.0)) return clip;
  const int r = std::max(1, static_cast<int>(std::ceil(3.0 * sigma_frames)));
  std::vector<double> w;
  for (int k = -r; k <= r; ++k)
    w.push_back(std::exp(-0.5 * (k / sigma_frames) * (k / sigma_frames)));
  Clip out;
  out.fps = clip.fps;
  out.root_pos = Gaussian(clip.root_pos, w);
  out.root_quat = SmoothQuats(clip.root_quat, w);
  out.joint_pos = Gaussian(clip.joint_pos, w);
  out.object_pos = Gaussian(clip.object_pos, w);
  out.object_quat = SmoothQuats(clip.object_quat, w);
  out.contacts = clip.contacts;
  out.contact_names = clip.contact_names;
  out.metadata = clip.metadata;
  return out;
}

}  // namespace dart::motion

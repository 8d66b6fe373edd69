#include "dart/motion/clip_stats.h"

#include <limits>

#include "dart/motion/g1_joints.h"

namespace dart::motion {

PathStats ComputePathStats(const RowMatrix& p) {
  PathStats s;
  if (p.rows() == 0) return s;
  s.start = p.row(0).transpose();
  s.end = p.row(p.rows() - 1).transpose();
  s.min_z = p.col(2).minCoeff();
  s.max_z = p.col(2).maxCoeff();
  for (Eigen::Index t = 1; t < p.rows(); ++t) {
    s.path_length_xy += (p.block<1, 2>(t, 0) - p.block<1, 2>(t - 1, 0)).norm();
  }
  s.displacement_xy = (s.end - s.start).head<2>().norm();
  return s;
}

ClipStats ComputeClipStats(const Clip& clip, const JointLimits* limits) {
  ClipStats s;
  s.frames = clip.frames();
  s.fps = clip.fps;
  s.duration = clip.duration();
  s.root = ComputePathStats(clip.root_pos);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int j = 0; j < kG1NumJoints; ++j) {
    JointStats js;
    js.name = std::string(kG1JointNames[j]);
    js.lower = limits ? limits->lower[j] : -kInf;
    js.upper = limits ? limits->upper[j] : kInf;
    if (clip.frames() > 0) {
      js.min = clip.joint_pos.col(j).minCoeff();
      js.max = clip.joint_pos.col(j).maxCoeff();
    }
    for (int t = 0; t < clip.frames(); ++t) {
      const double q = clip.joint_pos(t, j);
      const double excess = std::max(js.lower - q, q - js.upper);
      if (excess > 0) {
        ++js.violation_frames;
        js.worst_excess = std::max(js.worst_excess, excess);
      }
    }
    s.joints.push_back(js);
  }
  if (clip.has_object()) s.object = ComputePathStats(clip.object_pos);
  for (Eigen::Index c = 0; c < clip.contacts.cols(); ++c) {
    ContactStats cs;
    cs.name = static_cast<size_t>(c) < clip.contact_names.size()
                  ? clip.contact_names[static_cast<size_t>(c)]
                  : "contact" + std::to_string(c);
    cs.fraction =
        clip.frames() > 0 ? (clip.contacts.col(c).array() > 0.5).cast<double>().mean() : 0;
    s.contacts.push_back(cs);
  }
  return s;
}

}  // namespace dart::motion

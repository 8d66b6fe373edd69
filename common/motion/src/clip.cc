#include "dart/motion/clip.h"

#include <cmath>

#include "dart/core/error.h"
#include "dart/motion/g1_joints.h"
#include "dart/motion/object_metadata.h"

namespace dart::motion {
namespace {

void CheckFinite(const RowMatrix& m, const char* name, const std::string& source) {
  for (Eigen::Index t = 0; t < m.rows(); ++t) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (!std::isfinite(m(t, c))) {
        Fail("{}: {} has a non-finite value ({}) at frame {}, column {}", source, name, m(t, c), t,
             c);
      }
    }
  }
}

void CheckShape(const RowMatrix& m, const char* name, Eigen::Index rows, Eigen::Index cols,
                const std::string& source) {
  if (m.rows() != rows || m.cols() != cols) {
    Fail("{}: {} is {}x{}, expected {}x{}", source, name, m.rows(), m.cols(), rows, cols);
  }
}

// Normalises every quaternion (4 columns each) of `m`; zero ones are an error.
void NormalizeQuats(RowMatrix& m, const char* name, const std::string& source) {
  for (Eigen::Index t = 0; t < m.rows(); ++t) {
    for (Eigen::Index c = 0; c + 3 < m.cols(); c += 4) {
      auto q = m.block<1, 4>(t, c);
      const double n = q.norm();
      if (n < 1e-6)
        Fail("{}: {} has a zero quaternion at frame {} (column {})", source, name, t, c);
      q /= n;
    }
  }
}

}  // namespace

int Clip::BodyIndex(const std::string& name) const {
  for (size_t i = 0; i < body_names.size(); ++i) {
    if (body_names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

Eigen::Quaterniond QuatFromWxyz(const double* wxyz) {
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
}

void QuatToWxyz(const Eigen::Quaterniond& q, double* wxyz) {
  wxyz[0] = q.w();
  wxyz[1] = q.x();
  wxyz[2] = q.y();
  wxyz[3] = q.z();
}

Eigen::Quaterniond Clip::RootQuat(int t) const { return QuatFromWxyz(root_quat.row(t).data()); }
Eigen::Quaterniond Clip::ObjectQuat(int t) const { return QuatFromWxyz(object_quat.row(t).data()); }
Eigen::Vector3d Clip::BodyPos(int t, int b) const {
  return body_pos_w.block<1, 3>(t, 3 * b).transpose();
}
Eigen::Quaterniond Clip::BodyQuat(int t, int b) const {
  return QuatFromWxyz(body_quat_w.row(t).data() + 4 * b);
}

void CheckFps(double fps, const std::string& what) {
  if (!std::isfinite(fps) || fps < kMinFps || fps > kMaxFps) {
    Fail("{}: frame rate {} is outside the accepted range [{}, {}] fps", what, fps, kMinFps,
         kMaxFps);
  }
}

void ValidateClip(Clip& clip, const std::string& source) {
  CheckFps(clip.fps, source);
  const Eigen::Index t = clip.joint_pos.rows();
  if (t == 0) Fail("{}: empty clip (0 frames)", source);
  if (t > kMaxClipFrames) {
    Fail("{}: {} frames, more than the {} a clip may have", source, t, kMaxClipFrames);
  }
  if (clip.body_pos_w.cols() > 3 * kMaxClipBodies) {
    Fail("{}: {} bodies, more than the {} a clip may have", source, clip.body_pos_w.cols() / 3,
         kMaxClipBodies);
  }
  if (clip.contacts.cols() > kMaxClipContacts) {
    Fail("{}: {} contact columns, more than the {} a clip may have", source, clip.contacts.cols(),
         kMaxClipContacts);
  }
  ReadObjectProperties(clip, source);
  CheckShape(clip.joint_pos, "joint_pos", t, kG1NumJoints, source);
  CheckShape(clip.root_pos, "root_pos", t, 3, source);
  CheckShape(clip.root_quat, "root_quat", t, 4, source);
  if (clip.object_pos.rows() > 0 || clip.object_quat.rows() > 0) {
    CheckShape(clip.object_pos, "object_pos_w", t, 3, source);
    CheckShape(clip.object_quat, "object_quat_w", t, 4, source);
  }
  if (clip.contacts.cols() > 0) {
    CheckShape(clip.contacts, "contacts", t, clip.contacts.cols(), source);
    if (!clip.contact_names.empty() &&
        clip.contact_names.size() != static_cast<size_t>(clip.contacts.cols())) {
      Fail("{}: contacts has {} columns but contact_names has {} names", source,
           clip.contacts.cols(), clip.contact_names.size());
    }
  }
  if (clip.body_pos_w.cols() > 0 || clip.body_quat_w.cols() > 0) {
    const Eigen::Index b = clip.body_pos_w.cols() / 3;
    if (clip.body_pos_w.cols() % 3 != 0) Fail("{}: body_pos_w is not [T, B, 3]", source);
    CheckShape(clip.body_pos_w, "body_pos_w", t, 3 * b, source);
    CheckShape(clip.body_quat_w, "body_quat_w", t, 4 * b, source);
    if (clip.body_lin_vel_w.size() > 0) {
      CheckShape(clip.body_lin_vel_w, "body_lin_vel_w", t, 3 * b, source);
    }
    if (clip.body_ang_vel_w.size() > 0) {
      CheckShape(clip.body_ang_vel_w, "body_ang_vel_w", t, 3 * b, source);
    }
    if (!clip.body_names.empty() && clip.body_names.size() != static_cast<size_t>(b)) {
      Fail("{}: body_pos_w has {} bodies but body_names has {} names", source, b,
           clip.body_names.size());
    }
  }
  CheckFinite(clip.root_pos, "root position", source);
  CheckFinite(clip.root_quat, "root quaternion", source);
  CheckFinite(clip.joint_pos, "joint_pos", source);
  CheckFinite(clip.object_pos, "object_pos_w", source);
  CheckFinite(clip.object_quat, "object_quat_w", source);
  CheckFinite(clip.contacts, "contacts", source);
  CheckFinite(clip.body_pos_w, "body_pos_w", source);
  CheckFinite(clip.body_quat_w, "body_quat_w", source);
  CheckFinite(clip.body_lin_vel_w, "body_lin_vel_w", source);
  CheckFinite(clip.body_ang_vel_w, "body_ang_vel_w", source);
  NormalizeQuats(clip.root_quat, "root quaternion", source);
  NormalizeQuats(clip.object_quat, "object_quat_w", source);
  NormalizeQuats(clip.body_quat_w, "body_quat_w", source);
}

Clip SliceFrames(const Clip& clip, int first, int last) {
  if (first < 0 || last > clip.frames() || first >= last) {
    Fail("frame range {}:{} is empty or outside the clip's {} frames", first, last, clip.frames());
  }
  const int n = last - first;
  auto rows = [&](const RowMatrix& m) -> RowMatrix {
    if (m.rows() == 0) return m;
    return m.middleRows(first, n);
  };
  Clip out = clip;
  out.root_pos = rows(clip.root_pos);
  out.root_quat = rows(clip.root_quat);
  out.joint_pos = rows(clip.joint_pos);
  out.object_pos = rows(clip.object_pos);
  out.object_quat = rows(clip.object_quat);
  out.contacts = rows(clip.contacts);
  out.body_pos_w = rows(clip.body_pos_w);
  out.body_quat_w = rows(clip.body_quat_w);
  out.body_lin_vel_w = rows(clip.body_lin_vel_w);
  out.body_ang_vel_w = rows(clip.body_ang_vel_w);
  return out;
}

}  // namespace dart::motion

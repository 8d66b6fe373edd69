// A motion clip: the reference that trackers follow and generators produce. Frame t is at time
// t / fps. Every per-frame quantity is one row of a row-major matrix, so a [T, B, 3] npy array
// maps to a T x 3B matrix with body b in columns 3b..3b+2 (the npy C-order layout as it is).
// Quaternions are w, x, y, z (MuJoCo); positions in metres, world frame, z up; angles in rad.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

namespace dart::motion {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// What a clip may be: every reader, the resampler and ValidateClip hold clips to these.
inline constexpr double kMinFps = 1.0, kMaxFps = 1000.0;  // frames per second
inline constexpr int kMaxClipFrames = 360'000;            // 2 h at 50 fps
inline constexpr int kMaxClipBodies = 256;
inline constexpr int kMaxClipContacts = 64;

struct Clip {
  double fps = 50.0;

  RowMatrix root_pos;   // T x 3: pelvis (free joint) position
  RowMatrix root_quat;  // T x 4: pelvis orientation, w x y z
  RowMatrix joint_pos;  // T x 29: G1 joint angles in kG1JointNames order

  // Optional manipulated object (e.g. the box): 0 rows when the clip has none.
  RowMatrix object_pos;   // T x 3
  RowMatrix object_quat;  // T x 4, w x y z

  // Optional contact flags, 1 = in contact: T x C, one column per contact_names entry
  // (e.g. left_foot, right_foot, left_hand, right_hand). 0 columns when absent.
  RowMatrix contacts;
  std::vector<std::string> contact_names;

  // Optional body states (from the source file or from ForwardKinematics): T x 3B / T x 4B.
  std::vector<std::string> body_names;  // B names; may be empty when a file had data but no names
  RowMatrix body_pos_w;                 // T x 3B
  RowMatrix body_quat_w;                // T x 4B, w x y z
  RowMatrix body_lin_vel_w;             // T x 3B, m/s, world frame
  RowMatrix body_ang_vel_w;             // T x 3B, rad/s, world frame

  // Free-form string key/values (source, task, object_size, ...; docs/formats.md).
  std::map<std::string, std::string> metadata;

  int frames() const { return static_cast<int>(joint_pos.rows()); }
  // Time of the last frame, (T - 1) / fps.
  double duration() const { return frames() > 0 ? (frames() - 1) / fps : 0.0; }
  bool has_object() const { return object_pos.rows() > 0; }
  bool has_contacts() const { return contacts.cols() > 0; }
  bool has_bodies() const { return body_pos_w.cols() > 0; }
  int num_bodies() const { return static_cast<int>(body_pos_w.cols() / 3); }
  // Index of a body name, or -1.
  int BodyIndex(const std::string& name) const;

  Eigen::Vector3d RootPos(int t) const { return root_pos.row(t).transpose(); }
  Eigen::Quaterniond RootQuat(int t) const;
  Eigen::Vector3d ObjectPos(int t) const { return object_pos.row(t).transpose(); }
  Eigen::Quaterniond ObjectQuat(int t) const;
  Eigen::Vector3d BodyPos(int t, int b) const;
  Eigen::Quaterniond BodyQuat(int t, int b) const;
};

// Reads a w x y z row segment as a quaternion and back.
Eigen::Quaterniond QuatFromWxyz(const double* wxyz);
void QuatToWxyz(const Eigen::Quaterniond& q, double* wxyz);

// Checks fps and sizes against the limits above, shapes, finiteness, unit quaternions
// (normalising small drift) and the object's metadata (object_metadata.h). `source` names the
// clip in the dart::Error (usually the file).
void ValidateClip(Clip& clip, const std::string& source);

// Throws dart::Error unless kMinFps <= fps <= kMaxFps; `what` names the value (file, flag).
void CheckFps(double fps, const std::string& what);

// Frames [first, last) of a clip (all per-frame arrays sliced; metadata kept).
Clip SliceFrames(const Clip& clip, int first, int last);

}  // namespace dart::motion

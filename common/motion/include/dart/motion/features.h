// The paper's Eq. (1) frame features (humanoid_dart.tex, "Motion Representation"): the egocentric,
// yaw-aligned representation the motion generator learns, its exact inverse back to world clip
// frames, the segmentation of a clip into history + horizon windows, and the stitching of
// (predicted) windows back into one continuous clip. docs/formats.md, "Frame features (Eq. 1)".
//
// Per frame t of a window whose anchor frame is t0 (root position p0, root yaw psi0), in order:
//
//   group         size  stream  entries (units)
//   root_xy        2    global  Rz(psi0)^T (p_t - p0), x and y only (m): displacement in the
//                               yaw-aligned (heading) frame at t0
//   root_height    1    global  p_t,z, absolute root height in the world (m)
//   root_yaw       1    global  psi_t - psi0, unwrapped along the window (rad; may leave [-pi, pi])
//   joints        29    local   q_t - default_q, the 29 G1 joints in kG1JointNames order (rad)
//   root_tilt6d    6    local   6D (first two columns, column-major: R00 R10 R20 R01 R11 R21) of
//                               the root rotation with its yaw removed, Rz(psi_t)^T R_t
//   object_pos     3    global  R_t^T (o_t - p_t): object position in the robot base frame at t (m)
//   object_rot6d   6    global  6D of R_t^T O_t: object orientation in the robot base frame at t
//
// Yaw is the twist about world z of the swing–twist decomposition q = Rz(psi) * swing (swing about
// a horizontal axis): psi = 2 atan2(q.z, q.w). It is defined for every orientation except a root
// turned exactly upside down (tilt 180 deg, q.w = q.z = 0, where psi = 0 is used), so a pelvis
// bent 99 deg forward (the shared demo) has a well-defined, continuous yaw; the usual
// atan2(R10, R00) heading flips by pi when the pelvis x axis passes the vertical.
//
// The "robot base frame" of the object groups is the full root (pelvis) frame at time t, not its
// yaw frame: the paper says base frame, and the pose relative to the pelvis is what hands and box
// share when the robot bends over the box (the floating/penetration artefacts the paper cites).
//
// Everything is deterministic and Eigen-based; angles are radians, lengths metres.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dart/motion/clip.h"
#include "dart/robot/joint_table.h"

namespace dart::motion {

// ---- Rotation helpers ------------------------------------------------------------------------

using Vector6d = Eigen::Matrix<double, 6, 1>;

// `a` wrapped into (-pi, pi].
double WrapAngle(double a);

// Rotation about world z by `yaw` rad.
Eigen::Quaterniond YawQuat(double yaw);

// Swing–twist decomposition about world z: q = YawQuat(yaw) * tilt, tilt a rotation about a
// horizontal axis (tilt.z() == 0, tilt.w() >= 0). yaw in (-pi, pi]; yaw = 0 and tilt = q when q
// is (within 1e-12) a 180 deg rotation about a horizontal axis, where yaw is undefined.
struct YawTilt {
  double yaw = 0.0;
  Eigen::Quaterniond tilt = Eigen::Quaterniond::Identity();
};
YawTilt SplitYaw(const Eigen::Quaterniond& q);

// 6D rotation representation (Zhou et al. 2019): the first two columns of the matrix, column 0
// then column 1. The inverse orthonormalises by Gram–Schmidt, so any 6-vector whose two halves
// are non-zero and not parallel gives a rotation; a degenerate one gives the identity.
Vector6d Rot6dFromMatrix(const Eigen::Matrix3d& r);
Eigen::Matrix3d MatrixFromRot6d(const Vector6d& v);

// ---- Layout ----------------------------------------------------------------------------------

enum class FeatureGroup {
  kRootXy,
  kRootHeight,
  kRootYaw,
  kJoints,
  kRootTilt6d,
  kObjectPos,
  kObjectRot6d
};
// The generator's dual-branch split (paper, "Network Architecture"): the global stream carries
// root motion and the object-relative pose, the local stream the body pose.
enum class FeatureStream { kGlobal, kLocal };

struct GroupSpan {
  FeatureGroup group;
  std::string_view name;  // root_xy, root_height, root_yaw, joints, root_tilt6d, object_pos, ...
  int offset = 0;         // first dimension in the feature vector
  int size = 0;
  FeatureStream stream = FeatureStream::kGlobal;
};

// Where each group sits in the feature vector. With objects: the 7 groups above in Eq. (1) order,
// 48 dimensions; without: the 5 robot groups, 39 dimensions.
class FeatureLayout {
 public:
  explicit FeatureLayout(bool with_object = true);

  int dim() const { return dim_; }
  bool with_object() const { return with_object_; }
  const std::vector<GroupSpan>& groups() const { return groups_; }

  std::optional<GroupSpan> Find(FeatureGroup group) const;
  // Throws dart::Error when the layout lacks the group (an object group without objects).
  const GroupSpan& Get(FeatureGroup group) const;
  // By name; throws dart::Error naming the nearest valid name.
  const GroupSpan& Get(std::string_view name) const;

  // 1.0 on the dimensions of `groups`, 0.0 elsewhere (size dim()). Groups the layout lacks are an
  // error. MaskBool is the same as booleans.
  Eigen::VectorXd Mask(std::span<const FeatureGroup> groups) const;
  Eigen::VectorXd Mask(const std::vector<std::string>& group_names) const;
  Eigen::Array<bool, Eigen::Dynamic, 1> MaskBool(std::span<const FeatureGroup> groups) const;
  // The dimensions of every group of one stream.
  Eigen::VectorXd StreamMask(FeatureStream stream) const;

  // One name per dimension, e.g. "root_xy.x", "joints.left_knee_joint", "object_rot6d.r01".
  std::vector<std::string> DimNames() const;

 private:
  bool with_object_;
  int dim_ = 0;
  std::vector<GroupSpan> groups_;
};

// ---- Encoding and decoding -------------------------------------------------------------------

// The yaw-aligned frame at t0 that a window's features are relative to.
struct AnchorPose {
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();  // root position at t0, world (m); x, y used
  double yaw = 0.0;                               // root yaw at t0 (SplitYaw), rad
};
// The anchor pose of clip frame `frame` (throws dart::Error when out of range).
AnchorPose AnchorAt(const Clip& clip, int frame);

class FrameFeatures {
 public:
  // `default_q`: the 29 joint angles the joint features are relative to (rad).
  FrameFeatures(FeatureLayout layout, Eigen::VectorXd default_q);
  // The default pose of the model's joint table (keyframe "default").
  static FrameFeatures FromJointTable(const robot::JointTable& joints, bool with_object = true);

  const FeatureLayout& layout() const { return layout_; }
  const Eigen::VectorXd& default_q() const { return default_q_; }

  // Features [frames.size(), dim()] of clip frames `frames` (any valid indices, repeats allowed)
  // relative to `anchor`. Yaw is unwrapped along the rows outwards from `anchor_row` (whose value
  // is WrapAngle(psi - anchor.yaw), 0 when the anchor is that frame's pose). A layout with object
  // groups and a clip without an object gives zeros there (see Window::has_object); a layout
  // without them ignores the clip's object.
  RowMatrix Encode(const Clip& clip, std::span<const int> frames, const AnchorPose& anchor,
                   int anchor_row) const;

  // The exact inverse: world root position, quaternion (w >= 0 in the first row, then the sign
  // nearest the previous row), joints and, when `has_object` (and the layout has the groups),
  // the object pose; one clip frame per row, at `fps`. Yaw comes from root_yaw alone: any twist
  // about z in a (predicted) root_tilt6d is dropped. Throws dart::Error on a wrong column count
  // or a non-finite feature (naming row and dimension).
  Clip Decode(const RowMatrix& features, const AnchorPose& anchor, double fps,
              bool has_object) const;

 private:
  FeatureLayout layout_;
  Eigen::VectorXd default_q_;
};

// ---- Windows ---------------------------------------------------------------------------------

// Which window row is t0. The paper conditions on tau_{(t0-t_h):t0} and generates
// tau_{(t0-t_h):(t0+t_p)}: t0 closes the history, so its pose (the frame the features are
// relative to) is known when the horizon is predicted. kLastHistory (the default) follows that;
// kFirstPrediction puts t0 on the first predicted row instead.
enum class AnchorConvention { kLastHistory, kFirstPrediction };

struct WindowSpec {
  int history = 10;  // h >= 1 frames (>= 0 with kFirstPrediction)
  int horizon = 40;  // H >= 1 frames
  int stride = 40;   // >= 1 frames between consecutive anchors
  AnchorConvention anchor = AnchorConvention::kLastHistory;
  // false: only windows whose frames all lie inside the clip. true: the first anchor is frame 0
  // and windows continue while their first predicted frame is inside the clip; rows outside the
  // clip repeat its first or last frame.
  bool pad = false;

  int rows() const { return history + horizon; }
  int AnchorRow() const { return anchor == AnchorConvention::kLastHistory ? history - 1 : history; }
  // Throws dart::Error naming the bad value.
  void Validate() const;
};

struct Window {
  RowMatrix features;       // [h + H, dim]: rows 0..h-1 history, h..h+H-1 prediction
  AnchorPose anchor;        // the world yaw frame at t0
  int anchor_frame = 0;     // source frame of t0 (row spec.AnchorRow())
  int first_frame = 0;      // logical frame of row 0 (anchor_frame - AnchorRow(); < 0 if padded)
  std::vector<int> frames;  // source frame of each row (clamped into the clip when padded)
  bool has_object = false;  // false: the object groups are zeros and mean nothing
  double fps = 50.0;
};

// Cuts a clip into windows with anchors stride frames apart (first anchor AnchorRow(), or 0 with
// pad). Throws dart::Error when the clip is shorter than one window (without pad).
std::vector<Window> SegmentClip(const Clip& clip, const FrameFeatures& codec,
                                const WindowSpec& spec);

// A window's rows as world clip frames (Decode with its anchor).
Clip DecodeWindow(const Window& window, const FrameFeatures& codec);

struct StitchOptions {
  // true: every window after the first is decoded relative to the pose of its anchor frame in
  // the clip stitched so far (autoregressive generation: consecutive windows share t0 root
  // poses), ignoring its stored anchor; its anchor frame must be one an earlier window produced
  // (always so with kLastHistory and stride <= horizon; kFirstPrediction needs stride < horizon).
  // false: each window's own anchor is used.
  bool chain_anchors = true;
};

// Joins windows (in generation order) into one clip over logical frames
// [max(0, smallest first_frame), largest frame]: a frame takes the prediction rows of the latest
// window that predicts it, else the history rows of the earliest window that has it. Quaternion
// signs are made continuous. metadata "frame_offset" is the logical frame of output frame 0.
// Throws dart::Error on no windows, a gap, a chained anchor frame not yet stitched, or windows
// whose fps, width or object flag differ.
Clip StitchWindows(const std::vector<Window>& windows, const FrameFeatures& codec,
                   const WindowSpec& spec, const StitchOptions& options = {});

}  // namespace dart::motion

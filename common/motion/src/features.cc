#include "dart/motion/features.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "dart/core/error.h"
#include "dart/motion/g1_joints.h"

namespace dart::motion {
namespace {

constexpr double kPi = std::numbers::pi;

struct GroupDef {
  FeatureGroup group;
  std::string_view name;
  int size;
  FeatureStream stream;
  bool object;
};

// Eq. (1) order.
constexpr std::array<GroupDef, 7> kGroupDefs = {{
    {FeatureGroup::kRootXy, "root_xy", 2, FeatureStream::kGlobal, false},
    {FeatureGroup::kRootHeight, "root_height", 1, FeatureStream::kGlobal, false},
    {FeatureGroup::kRootYaw, "root_yaw", 1, FeatureStream::kGlobal, false},
    {FeatureGroup::kJoints, "joints", kG1NumJoints, FeatureStream::kLocal, false},
    {FeatureGroup::kRootTilt6d, "root_tilt6d", 6, FeatureStream::kLocal, false},
    {FeatureGroup::kObjectPos, "object_pos", 3, FeatureStream::kGlobal, true},
    {FeatureGroup::kObjectRot6d, "object_rot6d", 6, FeatureStream::kGlobal, true},
}};

constexpr std::array<std::string_view, 6> kRot6dNames = {"r00", "r10", "r20", "r01", "r11", "r21"};

std::string_view GroupName(FeatureGroup group) {
  for (const auto& d : kGroupDefs) {
    if (d.group == group) return d.name;
  }
  return "?";
}

// Makes consecutive quaternion rows (4 columns) the same hemisphere, the first with w >= 0, so
// that interpolating between frames takes the short way.
void MakeQuatSignsContinuous(RowMatrix& q) {
  for (Eigen::Index t = 0; t < q.rows(); ++t) {
    const bool flip = t == 0 ? q(t, 0) < 0 : q.row(t).dot(q.row(t - 1)) < 0;
    if (flip) q.row(t) *= -1.0;
  }
}

Eigen::Quaterniond QuatFromMatrix(const Eigen::Matrix3d& r) {
  Eigen::Quaterniond q(r);
  q.normalize();
  return q;
}

}  // namespace

// ---- Rotation helpers ------------------------------------------------------------------------

double WrapAngle(double a) {
  double w = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
  if (w <= -kPi) w += 2.0 * kPi;
  return w;
}

Eigen::Quaterniond YawQuat(double yaw) {
  return Eigen::Quaterniond(std::cos(0.5 * yaw), 0.0, 0.0, std::sin(0.5 * yaw));
}

YawTilt SplitYaw(const Eigen::Quaterniond& q_in) {
  const Eigen::Quaterniond q = q_in.normalized();
  YawTilt out;
  // The twist about z is the normalised (w, 0, 0, z) part; it vanishes only for a 180 deg swing.
  if (std::hypot(q.w(), q.z()) < 1e-12) {
    out.yaw = 0.0;
    out.tilt = q;
  } else {
    out.yaw = WrapAngle(2.0 * std::atan2(q.z(), q.w()));
    out.tilt = YawQuat(out.yaw).conjugate() * q;
  }
  // The swing has no z component by construction; clear the rounding so it is exactly yaw-free.
  out.tilt.z() = 0.0;
  if (out.tilt.w() < 0) out.tilt.coeffs() *= -1.0;
  out.tilt.normalize();
  return out;
}

Vector6d Rot6dFromMatrix(const Eigen::Matrix3d& r) {
  Vector6d v;
  v << r.col(0), r.col(1);
  return v;
}

Eigen::Matrix3d MatrixFromRot6d(const Vector6d& v) {
  const Eigen::Vector3d a = v.head<3>();
  const Eigen::Vector3d b = v.tail<3>();
  const double na = a.norm();
  if (!(na > 1e-9)) return Eigen::Matrix3d::Identity();
  const Eigen::Vector3d c0 = a / na;
  const Eigen::Vector3d b_perp = b - c0.dot(b) * c0;
  const double nb = b_perp.norm();
  if (!(nb > 1e-9)) return Eigen::Matrix3d::Identity();
  const Eigen::Vector3d c1 = b_perp / nb;
  Eigen::Matrix3d r;
  r << c0, c1, c0.cross(c1);
  return r;
}

// ---- Layout ----------------------------------------------------------------------------------

FeatureLayout::FeatureLayout(bool with_object) : with_object_(with_object) {
  for (const auto& d : kGroupDefs) {
    if (d.object && !with_object) continue;
    groups_.push_back(GroupSpan{d.group, d.name, dim_, d.size, d.stream});
    dim_ += d.size;
  }
}

std::optional<GroupSpan> FeatureLayout::Find(FeatureGroup group) const {
  for (const auto& g : groups_) {
    if (g.group == group) return g;
  }
  return std::nullopt;
}

const GroupSpan& FeatureLayout::Get(FeatureGroup group) const {
  for (const auto& g : groups_) {
    if (g.group == group) return g;
  }
  Fail("feature layout ({} dims, {}) has no group '{}'", dim_,
       with_object_ ? "with object" : "without object", GroupName(group));
}

const GroupSpan& FeatureLayout::Get(std::string_view name) const {
  std::vector<std::string> names;
  for (const auto& g : groups_) {
    if (g.name == name) return g;
    names.emplace_back(g.name);
  }
  const std::string nearest = NearestName(std::string(name), names);
  Fail("unknown feature group '{}'{}; the groups are {}", name,
       nearest.empty() ? "" : fmt::format(" (did you mean '{}'?)", nearest),
       fmt::join(names, ", "));
}

Eigen::VectorXd FeatureLayout::Mask(std::span<const FeatureGroup> groups) const {
  Eigen::VectorXd m = Eigen::VectorXd::Zero(dim_);
  for (FeatureGroup group : groups) {
    const GroupSpan& g = Get(group);
    m.segment(g.offset, g.size).setOnes();
  }
  return m;
}

Eigen::VectorXd FeatureLayout::Mask(const std::vector<std::string>& group_names) const {
  std::vector<FeatureGroup> groups;
  for (const auto& n : group_names) groups.push_back(Get(std::string_view(n)).group);
  return Mask(groups);
}

Eigen::Array<bool, Eigen::Dynamic, 1> FeatureLayout::MaskBool(
    std::span<const FeatureGroup> groups) const {
  return Mask(groups).array() > 0.5;
}

Eigen::VectorXd FeatureLayout::StreamMask(FeatureStream stream) const {
  std::vector<FeatureGroup> groups;
  for (const auto& g : groups_) {
    if (g.stream == stream) groups.push_back(g.group);
  }
  return Mask(groups);
}

std::vector<std::string> FeatureLayout::DimNames() const {
  std::vector<std::string> names;
  names.reserve(static_cast<size_t>(dim_));
  for (const auto& g : groups_) {
    const std::string prefix = std::string(g.name) + ".";
    switch (g.group) {
      case FeatureGroup::kRootXy:
        names.push_back(prefix + "x");
        names.push_back(prefix + "y");
        break;
      case FeatureGroup::kRootHeight:
        names.push_back(prefix + "z");
        break;
      case FeatureGroup::kRootYaw:
        names.push_back(prefix + "dyaw");
        break;
      case FeatureGroup::kJoints:
        for (const auto& j : kG1JointNames) names.push_back(prefix + std::string(j));
        break;
      case FeatureGroup::kObjectPos:
        for (const char* c : {"x", "y", "z"}) names.push_back(prefix + c);
        break;
      case FeatureGroup::kRootTilt6d:
      case FeatureGroup::kObjectRot6d:
        for (const auto& r : kRot6dNames) names.push_back(prefix + std::string(r));
        break;
    }
  }
  return names;
}

// ---- Encoding and decoding -------------------------------------------------------------------

AnchorPose AnchorAt(const Clip& clip, int frame) {
  if (frame < 0 || frame >= clip.frames() || clip.root_pos.rows() != clip.frames() ||
      clip.root_quat.rows() != clip.frames()) {
    Fail("anchor frame {} is outside the clip's {} frames (or the clip has no root)", frame,
         clip.frames());
  }
  return AnchorPose{clip.RootPos(frame), SplitYaw(clip.RootQuat(frame)).yaw};
}

FrameFeatures::FrameFeatures(FeatureLayout layout, Eigen::VectorXd default_q)
    : layout_(std::move(layout)), default_q_(std::move(default_q)) {
  if (default_q_.size() != kG1NumJoints) {
    Fail("default pose has {} joint angles, expected {}", default_q_.size(), kG1NumJoints);
  }
  if (!default_q_.allFinite()) Fail("default pose has a non-finite joint angle");
}

FrameFeatures FrameFeatures::FromJointTable(const robot::JointTable& joints, bool with_object) {
  return FrameFeatures(FeatureLayout(with_object), joints.DefaultQ());
}

RowMatrix FrameFeatures::Encode(const Clip& clip, std::span<const int> frames,
                                const AnchorPose& anchor, int anchor_row) const {
  const int n = static_cast<int>(frames.size());
  const int total = clip.frames();
  if (clip.root_pos.rows() != total || clip.root_quat.rows() != total ||
      clip.joint_pos.cols() != kG1NumJoints) {
    Fail("clip is not a G1 clip: root {}x{}, quaternions {}x{}, joints {}x{}", clip.root_pos.rows(),
         clip.root_pos.cols(), clip.root_quat.rows(), clip.root_quat.cols(), clip.joint_pos.rows(),
         clip.joint_pos.cols());
  }
  if (n > 0 && (anchor_row < 0 || anchor_row >= n)) {
    Fail("anchor row {} is outside the {} rows to encode", anchor_row, n);
  }
  for (int r = 0; r < n; ++r) {
    const int f = frames[static_cast<size_t>(r)];
    if (f < 0 || f >= total) Fail("frame {} (row {}) is outside the clip's {} frames", f, r, total);
  }
  const bool object = layout_.with_object() && clip.has_object();

  RowMatrix out = RowMatrix::Zero(n, layout_.dim());
  const Eigen::Matrix3d r0 = YawQuat(anchor.yaw).toRotationMatrix();
  const int xy = layout_.Get(FeatureGroup::kRootXy).offset;
  const int height = layout_.Get(FeatureGroup::kRootHeight).offset;
  const int yaw = layout_.Get(FeatureGroup::kRootYaw).offset;
  const int joints = layout_.Get(FeatureGroup::kJoints).offset;
  const int tilt = layout_.Get(FeatureGroup::kRootTilt6d).offset;
  std::vector<double> raw_yaw(static_cast<size_t>(n));
  for (int r = 0; r < n; ++r) {
    const int f = frames[static_cast<size_t>(r)];
    const Eigen::Vector3d p = clip.RootPos(f);
    const Eigen::Quaterniond q = clip.RootQuat(f).normalized();
    const YawTilt yt = SplitYaw(q);
    raw_yaw[static_cast<size_t>(r)] = yt.yaw;
    const Eigen::Vector3d d = r0.transpose() * (p - anchor.pos);
    out(r, xy) = d.x();
    out(r, xy + 1) = d.y();
    out(r, height) = p.z();
    out.row(r).segment(joints, kG1NumJoints) = clip.joint_pos.row(f) - default_q_.transpose();
    out.row(r).segment<6>(tilt) = Rot6dFromMatrix(yt.tilt.toRotationMatrix()).transpose();
    if (object) {
      const Eigen::Matrix3d rb = q.toRotationMatrix();
      const Eigen::Vector3d po = rb.transpose() * (clip.ObjectPos(f) - p);
      const Eigen::Matrix3d ro =
          rb.transpose() * clip.ObjectQuat(f).normalized().toRotationMatrix();
      out.row(r).segment<3>(layout_.Get(FeatureGroup::kObjectPos).offset) = po.transpose();
      out.row(r).segment<6>(layout_.Get(FeatureGroup::kObjectRot6d).offset) =
          Rot6dFromMatrix(ro).transpose();
    }
  }
  // Unwrap outwards from the anchor row so that the yaw change is continuous along the window.
  if (n > 0) {
    const auto a = static_cast<size_t>(anchor_row);
    out(anchor_row, yaw) = WrapAngle(raw_yaw[a] - anchor.yaw);
    for (int r = anchor_row + 1; r < n; ++r) {
      const auto i = static_cast<size_t>(r);
      out(r, yaw) = out(r - 1, yaw) + WrapAngle(raw_yaw[i] - raw_yaw[i - 1]);
    }
    for (int r = anchor_row - 1; r >= 0; --r) {
      const auto i = static_cast<size_t>(r);
      out(r, yaw) = out(r + 1, yaw) + WrapAngle(raw_yaw[i] - raw_yaw[i + 1]);
    }
  }
  return out;
}

Clip FrameFeatures::Decode(const RowMatrix& features, const AnchorPose& anchor, double fps,
                           bool has_object) const {
  if (features.cols() != layout_.dim()) {
    Fail("features have {} columns, the layout has {} dimensions", features.cols(), layout_.dim());
  }
  for (Eigen::Index r = 0; r < features.rows(); ++r) {
    for (Eigen::Index c = 0; c < features.cols(); ++c) {
      if (!std::isfinite(features(r, c))) {
        Fail("feature row {}, dimension {} ({}) is not finite ({})", r, c,
             layout_.DimNames()[static_cast<size_t>(c)], features(r, c));
      }
    }
  }
  const int n = static_cast<int>(features.rows());
  const bool object = has_object && layout_.with_object();
  Clip clip;
  clip.fps = fps;
  clip.root_pos.resize(n, 3);
  clip.root_quat.resize(n, 4);
  clip.joint_pos.resize(n, kG1NumJoints);
  if (object) {
    clip.object_pos.resize(n, 3);
    clip.object_quat.resize(n, 4);
  }
  const Eigen::Matrix2d r0 = YawQuat(anchor.yaw).toRotationMatrix().topLeftCorner<2, 2>();
  const int xy = layout_.Get(FeatureGroup::kRootXy).offset;
  const int height = layout_.Get(FeatureGroup::kRootHeight).offset;
  const int yaw = layout_.Get(FeatureGroup::kRootYaw).offset;
  const int joints = layout_.Get(FeatureGroup::kJoints).offset;
  const int tilt = layout_.Get(FeatureGroup::kRootTilt6d).offset;
  for (int r = 0; r < n; ++r) {
    const Eigen::Vector2d p_xy =
        anchor.pos.head<2>() + r0 * Eigen::Vector2d(features(r, xy), features(r, xy + 1));
    const Eigen::Vector3d p(p_xy.x(), p_xy.y(), features(r, height));
    const Vector6d tilt6 = features.row(r).segment<6>(tilt).transpose();
    const Eigen::Quaterniond swing = SplitYaw(QuatFromMatrix(MatrixFromRot6d(tilt6))).tilt;
    const Eigen::Quaterniond q = (YawQuat(anchor.yaw + features(r, yaw)) * swing).normalized();
    clip.root_pos.row(r) = p.transpose();
    QuatToWxyz(q, clip.root_quat.row(r).data());
    clip.joint_pos.row(r) = features.row(r).segment(joints, kG1NumJoints) + default_q_.transpose();
    if (object) {
      const Eigen::Matrix3d rb = q.toRotationMatrix();
      const Eigen::Vector3d po =
          features.row(r).segment<3>(layout_.Get(FeatureGroup::kObjectPos).offset).transpose();
      const Vector6d ro6 =
          features.row(r).segment<6>(layout_.Get(FeatureGroup::kObjectRot6d).offset).transpose();
      clip.object_pos.row(r) = (p + rb * po).transpose();
      QuatToWxyz(QuatFromMatrix(rb * MatrixFromRot6d(ro6)), clip.object_quat.row(r).data());
    }
  }
  MakeQuatSignsContinuous(clip.root_quat);
  MakeQuatSignsContinuous(clip.object_quat);
  return clip;
}

// ---- Windows ---------------------------------------------------------------------------------

void WindowSpec::Validate() const {
  const int min_history = anchor == AnchorConvention::kLastHistory ? 1 : 0;
  if (history < min_history) {
    Fail("window history must be >= {} frames with t0 on the {}, got {}", min_history,
         anchor == AnchorConvention::kLastHistory ? "last history frame" : "first predicted frame",
         history);
  }
  if (horizon < 1) Fail("window horizon must be >= 1 frame, got {}", horizon);
  if (stride < 1) Fail("window stride must be >= 1 frame, got {}", stride);
}

std::vector<Window> SegmentClip(const Clip& clip, const FrameFeatures& codec,
                                const WindowSpec& spec) {
  spec.Validate();
  const int total = clip.frames();
  const int rows = spec.rows();
  const int off = spec.AnchorRow();
  if (total == 0) Fail("cannot cut windows from an empty clip");
  if (!spec.pad && total < rows) {
    Fail("clip has {} frames, fewer than one window of {} (history {} + horizon {})", total, rows,
         spec.history, spec.horizon);
  }
  std::vector<Window> windows;
  std::vector<int> frames(static_cast<size_t>(rows));
  for (int a = spec.pad ? 0 : off;; a += spec.stride) {
    const int first = a - off;
    const bool fits = spec.pad ? first + spec.history <= total - 1 : first + rows - 1 <= total - 1;
    if (!fits) break;
    for (int r = 0; r < rows; ++r)
      frames[static_cast<size_t>(r)] = std::clamp(first + r, 0, total - 1);
    Window w;
    w.anchor = AnchorAt(clip, a);
    w.anchor_frame = a;
    w.first_frame = first;
    w.frames = frames;
    w.has_object = clip.has_object() && codec.layout().with_object();
    w.fps = clip.fps;
    w.features = codec.Encode(clip, frames, w.anchor, off);
    windows.push_back(std::move(w));
  }
  return windows;
}

Clip DecodeWindow(const Window& window, const FrameFeatures& codec) {
  return codec.Decode(window.features, window.anchor, window.fps, window.has_object);
}

Clip StitchWindows(const std::vector<Window>& windows, const FrameFeatures& codec,
                   const WindowSpec& spec, const StitchOptions& options) {
  spec.Validate();
  if (windows.empty()) Fail("no windows to stitch");
  const int rows = spec.rows();
  const int off = spec.AnchorRow();
  const Window& w0 = windows.front();
  int lo = w0.first_frame;
  int hi = w0.first_frame + rows - 1;
  for (size_t k = 0; k < windows.size(); ++k) {
    const Window& w = windows[k];
    if (w.features.rows() != rows || w.features.cols() != codec.layout().dim()) {
      Fail("window {} is {}x{}, expected {}x{} (history {} + horizon {}, layout {})", k,
           w.features.rows(), w.features.cols(), rows, codec.layout().dim(), spec.history,
           spec.horizon, codec.layout().dim());
    }
    if (w.fps != w0.fps) Fail("window {} is at {} fps, window 0 at {}", k, w.fps, w0.fps);
    if (w.has_object != w0.has_object)
      Fail("window {} differs from window 0 in having an object", k);
    lo = std::min(lo, w.first_frame);
    hi = std::max(hi, w.first_frame + rows - 1);
  }
  lo = std::max(lo, 0);
  if (hi < lo) Fail("the windows cover no frame >= 0");
  const int n = hi - lo + 1;
  const bool object = w0.has_object && codec.layout().with_object();

  Clip out;
  out.fps = w0.fps;
  out.root_pos = RowMatrix::Zero(n, 3);
  out.root_quat = RowMatrix::Zero(n, 4);
  out.joint_pos = RowMatrix::Zero(n, kG1NumJoints);
  if (object) {
    out.object_pos = RowMatrix::Zero(n, 3);
    out.object_quat = RowMatrix::Zero(n, 4);
  }
  // 0 unset, 1 from a history row, 2 from a prediction row.
  std::vector<int> source(static_cast<size_t>(n), 0);
  for (size_t k = 0; k < windows.size(); ++k) {
    const Window& w = windows[k];
    AnchorPose anchor = w.anchor;
    if (options.chain_anchors && k > 0) {
      const int a = w.first_frame + off - lo;
      if (a < 0 || a >= n || source[static_cast<size_t>(a)] == 0) {
        Fail("window {}: its anchor frame {} is not produced by an earlier window", k,
             w.first_frame + off);
      }
      anchor = AnchorAt(out, a);
    }
    const Clip decoded = codec.Decode(w.features, anchor, w.fps, w.has_object);
    for (int r = 0; r < rows; ++r) {
      const int i = w.first_frame + r - lo;
      if (i < 0) continue;
      int& src = source[static_cast<size_t>(i)];
      const bool predicted = r >= spec.history;
      if (!predicted && src != 0) continue;
      src = predicted ? 2 : 1;
      out.root_pos.row(i) = decoded.root_pos.row(r);
      out.root_quat.row(i) = decoded.root_quat.row(r);
      out.joint_pos.row(i) = decoded.joint_pos.row(r);
      if (object) {
        out.object_pos.row(i) = decoded.object_pos.row(r);
        out.object_quat.row(i) = decoded.object_quat.row(r);
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    if (source[static_cast<size_t>(i)] == 0) {
      Fail("the windows leave frame {} uncovered (a gap between windows)", i + lo);
    }
  }
  MakeQuatSignsContinuous(out.root_quat);
  MakeQuatSignsContinuous(out.object_quat);
  out.metadata["frame_offset"] = std::to_string(lo);
  return out;
}

}  // namespace dart::motion

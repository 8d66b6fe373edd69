#include "dart/render/clip_renderer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "dart/core/error.h"
#include "dart/motion/object_metadata.h"

namespace dart::render {
namespace {

constexpr double kElevation = 20.0 * std::numbers::pi / 180.0;
constexpr double kViewSpan = 2.3;         // metres across a view
constexpr double kTargetHeight = 0.6;     // the camera aims this high above the floor (m)
constexpr double kSmoothingWindow = 1.0;  // s, centred moving average of the root x-y
constexpr double kGridStep = 0.5;         // m
constexpr double kGridExtent = 4.0;       // m around the camera target
constexpr int kShift = 4;                 // OpenCV sub-pixel bits for anti-aliased drawing

cv::Scalar Scale(const cv::Scalar& c, double f) {
  return {std::clamp(c[0] * f, 0.0, 255.0), std::clamp(c[1] * f, 0.0, 255.0),
          std::clamp(c[2] * f, 0.0, 255.0)};
}

cv::Scalar Lighten(const cv::Scalar& c, double amount) {
  return {c[0] + (255 - c[0]) * amount, c[1] + (255 - c[1]) * amount, c[2] + (255 - c[2]) * amount};
}

// An orthographic camera tilted down by kElevation, looking along azimuth `azimuth`.
struct Camera {
  cv::Vec3d target, forward, right, up;
  double scale;  // pixels per metre
  cv::Point2d centre;

  Camera(const cv::Vec3d& t, double azimuth, cv::Size size) : target(t) {
    forward = {std::cos(kElevation) * std::cos(azimuth), std::cos(kElevation) * std::sin(azimuth),
               -std::sin(kElevation)};
    right = cv::normalize(forward.cross(cv::Vec3d(0, 0, 1)));
    up = right.cross(forward);
    scale = size.width / kViewSpan;
    centre = {size.width / 2.0, size.height / 2.0};
  }
  cv::Point2d Project(const cv::Vec3d& p) const {
    const cv::Vec3d d = p - target;
    return {centre.x + scale * d.dot(right), centre.y - scale * d.dot(up)};
  }
  double Depth(const cv::Vec3d& p) const { return (p - target).dot(forward); }
  // Fixed-point pixel for OpenCV's anti-aliased drawing.
  cv::Point Pixel(const cv::Vec3d& p) const { return Fixed(Project(p)); }
  static cv::Point Fixed(const cv::Point2d& q) {
    return {static_cast<int>(std::lround(q.x * (1 << kShift))),
            static_cast<int>(std::lround(q.y * (1 << kShift)))};
  }
};

// Depth shading: nearer is brighter.
double DepthFactor(double depth) { return std::clamp(1.0 - 0.6 * depth, 0.55, 1.2); }

void ThickSegment(cv::Mat& img, cv::Point a, cv::Point b, double radius_px, const cv::Scalar& c) {
  const int thickness = std::max(1, static_cast<int>(std::lround(2.0 * radius_px)));
  const int r = static_cast<int>(std::lround(radius_px * (1 << kShift)));
  cv::line(img, a, b, c, thickness, cv::LINE_AA, kShift);
  cv::circle(img, a, r, c, cv::FILLED, cv::LINE_AA, kShift);
  cv::circle(img, b, r, c, cv::FILLED, cv::LINE_AA, kShift);
}

cv::Vec3d Column(const cv::Matx33d& m, int k) { return {m(0, k), m(1, k), m(2, k)}; }

std::vector<cv::Vec3d> BoxCorners(const cv::Vec3d& pos, const cv::Matx33d& rot,
                                  const cv::Vec3d& half) {
  std::vector<cv::Vec3d> corners;
  for (int i = 0; i < 8; ++i) {
    const cv::Vec3d local((i & 1 ? 1 : -1) * half[0], (i & 2 ? 1 : -1) * half[1],
                          (i & 4 ? 1 : -1) * half[2]);
    corners.push_back(pos + rot * local);
  }
  return corners;
}

std::vector<cv::Vec3d> CylinderRims(const cv::Vec3d& pos, const cv::Matx33d& rot, double radius,
                                    double half_length) {
  std::vector<cv::Vec3d> points;
  for (int end : {-1, 1}) {
    for (int i = 0; i < 16; ++i) {
      const double a = 2.0 * std::numbers::pi * i / 16.0;
      points.push_back(
          pos + rot * cv::Vec3d(radius * std::cos(a), radius * std::sin(a), end * half_length));
    }
  }
  return points;
}

cv::Vec3d BoxSize(const motion::Clip& clip, const std::string& label) {
  if (const auto size = motion::ReadObjectProperties(clip, label).size) {
    return {size->x(), size->y(), size->z()};
  }
  return {kDefaultBoxSize[0], kDefaultBoxSize[1], kDefaultBoxSize[2]};
}

int FrameAt(const motion::Clip& clip, double time) {
  const int f = static_cast<int>(std::lround(time * clip.fps));
  return std::clamp(f, 0, clip.frames() - 1);
}

}  // namespace

struct ClipRenderer::Primitive {
  int type = mjGEOM_SPHERE;  // mjGEOM_CAPSULE, mjGEOM_SPHERE, mjGEOM_BOX, mjGEOM_CYLINDER
  cv::Vec3d pos;
  cv::Matx33d rot;
  cv::Vec3d size;  // MuJoCo geom_size: radius / half-length / half extents
  cv::Scalar colour;
};

ClipRenderer::ClipRenderer(const robot::RobotModel& model, std::vector<RenderPanel> panels,
                           int view_width)
    : model_(model),
      data_(model.MakeDefaultData()),
      panels_(std::move(panels)),
      view_width_(view_width) {
  if (panels_.empty()) Fail("render: nothing to draw (no clip)");
  if (view_width_ < 64 || view_width_ > 4096) {
    Fail("render: view width {} px is out of range (64..4096)", view_width_);
  }
  const mjModel* m = model_.model();
  for (const RenderPanel& panel : panels_) {
    const motion::Clip& clip = *panel.clip;
    if (clip.frames() == 0) Fail("{}: the clip has no frames", panel.label);
    if (clip.joint_pos.cols() != model_.joints().size()) {
      Fail("{}: the clip has {} joint columns but the model {} has {} joints", panel.label,
           clip.joint_pos.cols(), model_.path(), model_.joints().size());
    }
    if (clip.root_pos.rows() != clip.frames() || clip.root_quat.rows() != clip.frames()) {
      Fail("{}: root_pos/root_quat have {}/{} rows, joint_pos {}", panel.label,
           clip.root_pos.rows(), clip.root_quat.rows(), clip.frames());
    }
    // Centred moving average of the root x-y: the camera follows without jitter.
    const int half = std::max(0, static_cast<int>(std::lround(0.5 * kSmoothingWindow * clip.fps)));
    std::vector<cv::Vec3d> targets;
    for (int t = 0; t < clip.frames(); ++t) {
      const int lo = std::max(0, t - half), hi = std::min(clip.frames() - 1, t + half);
      double x = 0, y = 0;
      int n = 0;
      for (int k = lo; k <= hi; ++k) {
        if (!std::isfinite(clip.root_pos(k, 0) + clip.root_pos(k, 1))) continue;
        x += clip.root_pos(k, 0);
        y += clip.root_pos(k, 1);
        ++n;
      }
      // Without a finite root nearby, keep the previous target (or the origin).
      if (n > 0) {
        targets.emplace_back(x / n, y / n, kTargetHeight);
      } else {
        targets.push_back(targets.empty() ? cv::Vec3d(0, 0, kTargetHeight) : targets.back());
      }
    }
    camera_targets_.push_back(std::move(targets));
    if (&panel == &panels_.front()) {
      // The mean heading of the root's x axis (circular mean over the clip).
      double c = 0, s = 0;
      for (int t = 0; t < clip.frames(); ++t) {
        const Eigen::Vector3d x_axis = clip.RootQuat(t) * Eigen::Vector3d::UnitX();
        const double norm = std::hypot(x_axis.x(), x_axis.y());
        if (norm < 1e-6) continue;
        c += x_axis.x() / norm;
        s += x_axis.y() / norm;
      }
      heading_ = (c == 0 && s == 0) ? 0.0 : std::atan2(s, c);
    }
    box_sizes_.push_back(BoxSize(clip, panel.label));
  }
  // The robot's collision geoms (group 3), coloured by side.
  for (int g = 0; g < m->ngeom; ++g) {
    const int type = m->geom_type[g];
    const bool drawable = type == mjGEOM_CAPSULE || type == mjGEOM_SPHERE || type == mjGEOM_BOX ||
                          type == mjGEOM_CYLINDER;
    const int body = m->geom_bodyid[g];
    if (!drawable || m->geom_group[g] != 3 || body == 0) {
      geom_colours_.emplace_back(0, 0, 0, 0);
      continue;
    }
    const char* name = mj_id2name(m, mjOBJ_BODY, body);
    const std::string body_name = name ? name : "";
    cv::Scalar c = kTrunkColour;
    if (body_name.find("left") != std::string::npos) c = kLeftColour;
    if (body_name.find("right") != std::string::npos) c = kRightColour;
    c[3] = 255;
    geom_colours_.push_back(c);
  }
}

double ClipRenderer::duration() const {
  double d = 0.0;
  for (const RenderPanel& panel : panels_) d = std::max(d, panel.clip->duration());
  return d;
}

void ClipRenderer::PoseModel(const motion::Clip& clip, int frame) const {
  const mjModel* m = model_.model();
  mjData* d = data_.get();
  const int base = model_.BaseQposAdr();
  for (int k = 0; k < 3; ++k) d->qpos[base + k] = clip.root_pos(frame, k);
  for (int k = 0; k < 4; ++k) d->qpos[base + 3 + k] = clip.root_quat(frame, k);
  for (const robot::JointInfo& joint : model_.joints()) {
    d->qpos[joint.qpos_adr] = clip.joint_pos(frame, joint.index);
  }
  mj_kinematics(m, d);
}

std::vector<ClipRenderer::Primitive> ClipRenderer::CollectPrimitives(const motion::Clip& clip,
                                                                     int frame) const {
  PoseModel(clip, frame);
  const mjModel* m = model_.model();
  const mjData* d = data_.get();
  std::vector<Primitive> prims;
  for (int g = 0; g < m->ngeom; ++g) {
    if (geom_colours_[static_cast<size_t>(g)][3] == 0) continue;
    Primitive p;
    p.type = m->geom_type[g];
    p.pos = {d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]};
    for (int i = 0; i < 9; ++i) p.rot.val[i] = d->geom_xmat[9 * g + i];
    p.size = {m->geom_size[3 * g], m->geom_size[3 * g + 1], m->geom_size[3 * g + 2]};
    p.colour = geom_colours_[static_cast<size_t>(g)];
    // A rollout that blew up can hold NaNs; such geoms are left out rather than drawn anywhere.
    if (!std::isfinite(p.pos[0] + p.pos[1] + p.pos[2])) continue;
    prims.push_back(p);
  }
  return prims;
}

void ClipRenderer::DrawView(cv::Mat& view, const std::vector<Primitive>& prims,
                            const cv::Vec3d& target, double azimuth) const {
  const Camera cam(target, azimuth, view.size());
  view.setTo(kBackground);

  // Floor: a square around the target, grid lines on world multiples of kGridStep.
  const double x0 = std::floor((target[0] - kGridExtent) / kGridStep) * kGridStep;
  const double y0 = std::floor((target[1] - kGridExtent) / kGridStep) * kGridStep;
  const double x1 = x0 + 2 * kGridExtent, y1 = y0 + 2 * kGridExtent;
  const std::vector<cv::Point> floor = {cam.Pixel({x0, y0, 0}), cam.Pixel({x1, y0, 0}),
                                        cam.Pixel({x1, y1, 0}), cam.Pixel({x0, y1, 0})};
  cv::fillConvexPoly(view, floor, kFloorColour, cv::LINE_AA, kShift);
  const cv::Scalar grid = Scale(kFloorColour, 0.82);
  for (double x = x0; x <= x1 + 1e-9; x += kGridStep) {
    cv::line(view, cam.Pixel({x, y0, 0}), cam.Pixel({x, y1, 0}), grid, 1, cv::LINE_AA, kShift);
  }
  for (double y = y0; y <= y1 + 1e-9; y += kGridStep) {
    cv::line(view, cam.Pixel({x0, y, 0}), cam.Pixel({x1, y, 0}), grid, 1, cv::LINE_AA, kShift);
  }

  // Shadows: every geom dropped straight onto the floor, darkening it.
  cv::Mat mask(view.size(), CV_8U, cv::Scalar(0));
  auto flat = [](cv::Vec3d p) { return cv::Vec3d(p[0], p[1], 0.0); };
  for (const Primitive& p : prims) {
    if (p.type == mjGEOM_CAPSULE) {
      const cv::Vec3d axis = Column(p.rot, 2) * p.size[1];
      ThickSegment(mask, cam.Pixel(flat(p.pos - axis)), cam.Pixel(flat(p.pos + axis)),
                   p.size[0] * cam.scale, cv::Scalar(255));
    } else if (p.type == mjGEOM_SPHERE) {
      ThickSegment(mask, cam.Pixel(flat(p.pos)), cam.Pixel(flat(p.pos)), p.size[0] * cam.scale,
                   cv::Scalar(255));
    } else {
      const std::vector<cv::Vec3d> pts = p.type == mjGEOM_BOX
                                             ? BoxCorners(p.pos, p.rot, p.size)
                                             : CylinderRims(p.pos, p.rot, p.size[0], p.size[1]);
      std::vector<cv::Point> px, hull;
      for (const cv::Vec3d& q : pts) px.push_back(cam.Pixel(flat(q)));
      cv::convexHull(px, hull);
      cv::fillConvexPoly(mask, hull, cv::Scalar(255), cv::LINE_AA, kShift);
    }
  }
  cv::Mat darker;
  view.convertTo(darker, -1, 0.72);
  darker.copyTo(view, mask);

  // The geoms, far to near.
  std::vector<const Primitive*> order;
  for (const Primitive& p : prims) order.push_back(&p);
  std::stable_sort(order.begin(), order.end(), [&](const Primitive* a, const Primitive* b) {
    return cam.Depth(a->pos) > cam.Depth(b->pos);
  });
  const cv::Vec3d light = cv::normalize(-cam.forward + cam.up * 0.8 - cam.right * 0.4);
  for (const Primitive* p : order) {
    const double shade = DepthFactor(cam.Depth(p->pos));
    const cv::Scalar fill = Scale(p->colour, shade);
    const cv::Scalar edge = Scale(p->colour, 0.35);
    if (p->type == mjGEOM_CAPSULE || p->type == mjGEOM_SPHERE) {
      const cv::Vec3d axis =
          p->type == mjGEOM_CAPSULE ? Column(p->rot, 2) * p->size[1] : cv::Vec3d(0, 0, 0);
      const cv::Point2d a = cam.Project(p->pos - axis), b = cam.Project(p->pos + axis);
      const double r = p->size[0] * cam.scale;
      ThickSegment(view, Camera::Fixed(a), Camera::Fixed(b), r + 1.0, edge);
      ThickSegment(view, Camera::Fixed(a), Camera::Fixed(b), r, fill);
      // A highlight toward the light makes the tube read as round.
      const cv::Point2d offset(-0.35 * r, -0.35 * r);
      ThickSegment(view, Camera::Fixed(a + offset), Camera::Fixed(b + offset), 0.35 * r,
                   Lighten(fill, 0.35));
    } else if (p->type == mjGEOM_BOX) {
      const std::vector<cv::Vec3d> corners = BoxCorners(p->pos, p->rot, p->size);
      // Faces as corner indices (bit k of the index is the sign along axis k).
      static const int kFaces[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                       {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
      for (int f = 0; f < 6; ++f) {
        const int axis = f / 2;
        const cv::Vec3d normal = Column(p->rot, axis) * (f % 2 == 0 ? -1.0 : 1.0);
        if (normal.dot(cam.forward) >= 0) continue;  // faces away: hidden by the front faces
        std::vector<cv::Point> poly;
        for (int k : kFaces[f]) poly.push_back(cam.Pixel(corners[static_cast<size_t>(k)]));
        const double lambert = 0.55 + 0.45 * std::max(0.0, normal.dot(light));
        cv::fillConvexPoly(view, poly, Scale(p->colour, shade * lambert), cv::LINE_AA, kShift);
        cv::polylines(view, poly, true, edge, 1, cv::LINE_AA, kShift);
      }
    } else {  // cylinder: the hull of its rims, then the cap that faces the camera
      const std::vector<cv::Vec3d> rims = CylinderRims(p->pos, p->rot, p->size[0], p->size[1]);
      std::vector<cv::Point> px, hull;
      for (const cv::Vec3d& q : rims) px.push_back(cam.Pixel(q));
      cv::convexHull(px, hull);
      cv::fillConvexPoly(view, hull, fill, cv::LINE_AA, kShift);
      cv::polylines(view, hull, true, edge, 1, cv::LINE_AA, kShift);
      const bool top_visible = Column(p->rot, 2).dot(cam.forward) < 0;
      std::vector<cv::Point> cap(px.begin() + (top_visible ? 16 : 0),
                                 px.begin() + (top_visible ? 32 : 16));
      cv::fillConvexPoly(view, cap, Lighten(fill, 0.2), cv::LINE_AA, kShift);
      cv::polylines(view, cap, true, edge, 1, cv::LINE_AA, kShift);
    }
  }
}

cv::Mat ClipRenderer::Render(double time) const {
  cv::Mat out(size(), CV_8UC3, kBackground);
  const double font = view_width_ / 800.0;
  const int text_thickness = std::max(1, view_width_ / 400);
  for (size_t i = 0; i < panels_.size(); ++i) {
    const motion::Clip& clip = *panels_[i].clip;
    const int frame = FrameAt(clip, time);
    std::vector<Primitive> prims = CollectPrimitives(clip, frame);
    if (clip.has_object()) {
      Primitive box;
      box.type = mjGEOM_BOX;
      box.pos = {clip.object_pos(frame, 0), clip.object_pos(frame, 1), clip.object_pos(frame, 2)};
      const Eigen::Matrix3d r = clip.ObjectQuat(frame).toRotationMatrix();
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) box.rot(a, b) = r(a, b);
      }
      box.size = box_sizes_[i] * 0.5;
      box.colour = kBoxColour;
      if (std::isfinite(box.pos[0] + box.pos[1] + box.pos[2])) prims.push_back(box);
    }
    const cv::Vec3d& target = camera_targets_[i][static_cast<size_t>(frame)];
    const int x0 = static_cast<int>(i) * 2 * view_width_;
    for (int v = 0; v < 2; ++v) {
      cv::Mat view = out(cv::Rect(x0 + v * view_width_, 0, view_width_, view_width_));
      // Side: from the robot's right, its front to the screen's right. Front: facing it.
      DrawView(view, prims, target, heading_ + (v == 0 ? 0.5 : 1.0) * std::numbers::pi);
      // The view's name bottom right, clear of the panel caption at the top.
      const std::string name = v == 0 ? "side" : "front";
      int baseline = 0;
      const cv::Size text =
          cv::getTextSize(name, cv::FONT_HERSHEY_SIMPLEX, font * 0.8, text_thickness, &baseline);
      cv::putText(view, name,
                  cv::Point(view_width_ - text.width - static_cast<int>(10 * font),
                            view_width_ - static_cast<int>(10 * font)),
                  cv::FONT_HERSHEY_SIMPLEX, font * 0.8, cv::Scalar(90, 90, 90), text_thickness,
                  cv::LINE_AA);
    }
    const std::string caption = fmt::format("{}  t={:.2f}s  frame {}/{}", panels_[i].label,
                                            frame / clip.fps, frame, clip.frames() - 1);
    cv::putText(
        out, caption, cv::Point(x0 + static_cast<int>(10 * font), static_cast<int>(24 * font)),
        cv::FONT_HERSHEY_SIMPLEX, font * 0.8, cv::Scalar(40, 40, 40), text_thickness, cv::LINE_AA);
    // Separators: thin between views, thick between panels.
    cv::line(out, cv::Point(x0 + view_width_, 0), cv::Point(x0 + view_width_, view_width_),
             cv::Scalar(190, 190, 190), 1);
    if (i > 0) {
      cv::line(out, cv::Point(x0, 0), cv::Point(x0, view_width_), cv::Scalar(60, 60, 60), 3);
    }
  }
  return out;
}

}  // namespace dart::render

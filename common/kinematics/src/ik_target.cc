#include "dart/kinematics/ik_target.h"

namespace dart::kinematics {

const char* ToString(TargetKind kind) {
  switch (kind) {
    case TargetKind::kPosition:
      return "position";
    case TargetKind::kOrientation:
      return "orientation";
    case TargetKind::kCom:
      return "com";
    case TargetKind::kComXY:
      return "com xy";
  }
  return "?";
}

std::string Target::Label() const {
  if (kind == TargetKind::kCom || kind == TargetKind::kComXY) return ToString(kind);
  return name + " " + ToString(kind);
}

namespace {
Target Make(TargetKind kind, FrameType frame, const std::string& name, double w) {
  Target t;
  t.kind = kind;
  t.frame = frame;
  t.name = name;
  t.weight = w;
  return t;
}
}  // namespace

Target Target::SitePosition(const std::string& site, const Eigen::Vector3d& p, double w) {
  Target t = Make(TargetKind::kPosition, FrameType::kSite, site, w);
  t.position = p;
  return t;
}

Target Target::SiteOrientation(const std::string& site, const Eigen::Quaterniond& q, double w) {
  Target t = Make(TargetKind::kOrientation, FrameType::kSite, site, w);
  t.orientation = q.normalized();
  return t;
}

Target Target::BodyPosition(const std::string& body, const Eigen::Vector3d& p, double w) {
  Target t = Make(TargetKind::kPosition, FrameType::kBody, body, w);
  t.position = p;
  return t;
}

Target Target::BodyOrientation(const std::string& body, const Eigen::Quaterniond& q, double w) {
  Target t = Make(TargetKind::kOrientation, FrameType::kBody, body, w);
  t.orientation = q.normalized();
  return t;
}

Target Target::Com(const Eigen::Vector3d& p, double w) {
  Target t = Make(TargetKind::kCom, FrameType::kBody, "", w);
  t.position = p;
  return t;
}

Target Target::ComXY(const Eigen::Vector2d& xy, double w) {
  Target t = Make(TargetKind::kComXY, FrameType::kBody, "", w);
  t.position = Eigen::Vector3d(xy.x(), xy.y(), 0.0);
  return t;
}

}  // namespace dart::kinematics

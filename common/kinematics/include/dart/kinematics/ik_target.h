// The targets of whole-body inverse kinematics: what a frame (a body or a site) or the centre of
// mass should do. A target names its frame; the solver resolves the name against the model and
// fails with the nearest valid name. Residuals are reported per target in its own unit (m, rad).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace dart::kinematics {

enum class TargetKind {
  kPosition,     // a frame's origin to a world point (3 rows, m)
  kOrientation,  // a frame's orientation to a world orientation (3 rows, log map, rad)
  kCom,          // the robot's centre of mass to a world point (3 rows, m)
  kComXY,        // the centre of mass's x-y only (2 rows, m): balance over a support polygon
};
const char* ToString(TargetKind kind);

enum class FrameType { kBody, kSite };

struct Target {
  TargetKind kind = TargetKind::kPosition;
  FrameType frame = FrameType::kSite;                  // kPosition / kOrientation only
  std::string name;                                    // body or site name; unused for the CoM
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // kPosition, kCom; kComXY uses x, y
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // kOrientation
  // Weight of the target in the least-squares cost (per squared residual unit). Orientation
  // errors in rad are weighed against positions in m: 1 rad counts as 1 m at equal weights.
  double weight = 1.0;
  // Below this residual (m or rad) the target counts as met.
  double tolerance = 1e-4;

  // "left_foot position", "com xy", ...: names the target in reports.
  std::string Label() const;

  static Target SitePosition(const std::string& site, const Eigen::Vector3d& p, double w = 1.0);
  static Target SiteOrientation(const std::string& site, const Eigen::Quaterniond& q,
                                double w = 1.0);
  static Target BodyPosition(const std::string& body, const Eigen::Vector3d& p, double w = 1.0);
  static Target BodyOrientation(const std::string& body, const Eigen::Quaterniond& q,
                                double w = 1.0);
  static Target Com(const Eigen::Vector3d& p, double w = 1.0);
  static Target ComXY(const Eigen::Vector2d& xy, double w = 1.0);
};

}  // namespace dart::kinematics

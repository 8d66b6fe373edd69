// Compares the project's MJCF model with a URDF of the same robot (Unitree's), joint by joint
// (presence, type, parent/child, axis, origin, limits, effort, velocity) and link by link (mass,
// centre of mass, inertia tensor). URDF links attached by fixed joints that the model folds into
// a body (head, logo, rubber hands, sensor frames) are composed into that body's inertial and
// reported as "merged into <body>"; a sensor frame with a site of the same name is also checked
// for position. Fields the model declares as deliberate deviations (<custom> text
// "urdf_deviation.<joint>") are reported as "declared" and do not count as mismatches.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dart/robot/robot_model.h"

namespace dart::robot {

struct UrdfTolerances {
  double angle = 1e-4;        // rad: joint limits, axis direction, frame orientation
  double length = 1e-4;       // m: joint origins, centres of mass, sites
  double mass_rel = 1e-3;     // relative: body mass after merging fixed links
  double inertia_rel = 1e-3;  // of the largest principal moment: each inertia-tensor entry
  double limit_rel = 1e-6;    // relative: effort and velocity limits
};

enum class CheckStatus { kOk, kDeclared, kMerged, kMismatch };
const char* ToString(CheckStatus s);

struct FieldCheck {
  std::string field;  // presence, type, parent, axis, origin_pos, origin_rot, lower, ...
  CheckStatus status = CheckStatus::kOk;
  std::string urdf;    // the URDF's value, formatted
  std::string model;   // the model's value, formatted
  double error = 0.0;  // in the unit of the tolerance
  double tolerance = 0.0;
};

struct ItemReport {
  std::string name;
  CheckStatus status = CheckStatus::kOk;
  std::string note;  // e.g. "merged into torso_link"
  std::vector<FieldCheck> checks;
};

struct UrdfComparison {
  std::string urdf_path;
  std::string model_path;
  UrdfTolerances tolerances;
  std::vector<ItemReport> joints;
  std::vector<ItemReport> links;
  int mismatches = 0;  // failed field checks (declared deviations excluded)
  int declared = 0;    // field checks that differ as the model declares
  int merged = 0;      // URDF links folded into a model body

  bool Agrees() const { return mismatches == 0; }
  nlohmann::json ToJson() const;
  // Human-readable report: one line per joint and link, failures with both values.
  std::string ToTable() const;
};

// Throws dart::Error naming the file if the URDF does not exist or does not parse.
UrdfComparison CompareWithUrdf(const RobotModel& model, const std::string& urdf_path,
                               const UrdfTolerances& tolerances = {});

}  // namespace dart::robot

#include "dart/tasks/contact_pairs.h"

#include <Eigen/Geometry>
#include <algorithm>

#include "dart/core/error.h"

namespace dart::tasks {

const std::vector<ContactBody>& ContactBodies() {
  // Probe points are the collision geoms' centres (classes "hand" and "foot" of the MJCF).
  static const std::vector<ContactBody> kBodies = {
      {"left_hand", "left_wrist_yaw_link", "left_hand_collision", {0.095, 0.0, 0.002}},
      {"right_hand", "right_wrist_yaw_link", "right_hand_collision", {0.095, 0.0, 0.002}},
      {"left_foot", "left_ankle_roll_link", "left_foot_collision", {0.035, 0.0, -0.029}},
      {"right_foot", "right_ankle_roll_link", "right_foot_collision", {0.035, 0.0, -0.029}},
  };
  return kBodies;
}

const ContactBody& FindContactBody(const std::string& name) {
  std::vector<std::string> names;
  for (const auto& b : ContactBodies()) {
    if (name == b.name) return b;
    names.push_back(b.name);
  }
  const std::string near = NearestName(name, names);
  Fail("unknown contact body '{}'{}", name,
       near.empty() ? std::string() : fmt::format("; did you mean '{}'?", near));
}

int ContactSchedule::Count(int p) const {
  return static_cast<int>((expected.col(p).array() > 0.5).count());
}

double PointBoxDistance(const Eigen::Vector3d& point, const Eigen::Vector3d& centre,
                        const Eigen::Quaterniond& orientation, const Eigen::Vector3d& size) {
  const Eigen::Vector3d local = orientation.conjugate() * (point - centre);
  const Eigen::Vector3d outside = (local.cwiseAbs() - 0.5 * size).cwiseMax(0.0);
  return outside.norm();
}

namespace {

int ColumnOf(const motion::Clip& clip, const std::string& name) {
  const auto it = std::find(clip.contact_names.begin(), clip.contact_names.end(), name);
  return it == clip.contact_names.end() ? -1 : static_cast<int>(it - clip.contact_names.begin());
}

}  // namespace

ContactSchedule ExpectContacts(const motion::Clip& reference, const std::vector<ContactPair>& pairs,
                               const Eigen::Vector3d& box_size, const ContactRule& rule) {
  const int frames = reference.frames();
  ContactSchedule out;
  out.pairs = pairs;
  out.expected = motion::RowMatrix::Zero(frames, static_cast<int>(pairs.size()));
  for (size_t p = 0; p < pairs.size(); ++p) {
    const ContactPair& pair = pairs[p];
    const int col = static_cast<int>(p);
    const int flag = reference.has_contacts() ? ColumnOf(reference, pair.Label()) : -1;
    if (flag >= 0) {
      for (int t = 0; t < frames; ++t)
        out.expected(t, col) = reference.contacts(t, flag) > 0.5 ? 1.0 : 0.0;
      continue;
    }
    // Derived from the poses.
    if (!reference.has_object()) {
      Fail(
          "expected contact {}: the reference has neither a '{}' contact column nor an object "
          "trajectory to derive it from",
          pair.Label(), pair.Label());
    }
    const ContactBody& body = FindContactBody(pair.robot);
    const int b = reference.BodyIndex(body.body);
    if (b < 0) {
      Fail(
          "expected contact {}: the reference has no body poses for '{}' (dart import fills "
          "body poses by forward kinematics)",
          pair.Label(), body.body);
    }
    const Eigen::Vector3d probe(body.probe[0], body.probe[1], body.probe[2]);
    const double rest_z = reference.ObjectPos(0).z();
    for (int t = 0; t < frames; ++t) {
      const Eigen::Vector3d point = reference.BodyPos(t, b) + reference.BodyQuat(t, b) * probe;
      const bool near = PointBoxDistance(point, reference.ObjectPos(t), reference.ObjectQuat(t),
                                         box_size) <= rule.distance;
      const bool airborne = reference.ObjectPos(t).z() - rest_z > rule.airborne_margin;
      out.expected(t, col) = near && (pair.phase == ContactPhase::kNear || airborne) ? 1.0 : 0.0;
    }
  }
  return out;
}

}  // namespace dart::tasks

// The robot–object contacts a task expects, as named pairs the simulator can query, and when
// they are expected along a reference clip.
//
// Robot-side names map to bodies (and their collision geoms) of configs/robots/g1_29dof.xml:
//   left_hand  -> body left_wrist_yaw_link,   geom left_hand_collision
//   right_hand -> body right_wrist_yaw_link,  geom right_hand_collision
//   left_foot  -> body left_ankle_roll_link,  geom left_foot_collision
//   right_foot -> body right_ankle_roll_link, geom right_foot_collision
// The object is the free body "box" that a scene adds.
//
// A pair is expected at frame t of a reference when the reference has a contact column named
// "<robot>_<object>" (e.g. "left_hand_box") set at t; otherwise it is derived from the reference
// poses: the probe point of the robot body (its collision geom centre) lies within `distance` of
// the task's box surface, and, for pairs marked `airborne`, the box is more than
// `airborne_margin` above its height at frame 0 (held, not resting on the floor).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dart/motion/clip.h"

namespace dart::tasks {

// A robot body that can touch an object.
struct ContactBody {
  const char* name;  // contact name, e.g. "left_hand"
  const char* body;  // MuJoCo body, e.g. "left_wrist_yaw_link"
  const char* geom;  // its collision geom, e.g. "left_hand_collision"
  double probe[3];   // the geom centre in the body frame (m)
};

// Every robot-side contact name, in a fixed order.
const std::vector<ContactBody>& ContactBodies();
// The entry for a name; throws dart::Error naming the nearest valid name.
const ContactBody& FindContactBody(const std::string& name);

// The one object the tasks manipulate: body "box" of the scene.
inline constexpr const char* kBoxBody = "box";

enum class ContactPhase {
  kNear,      // whenever the reference brings the body near the box
  kAirborne,  // near the box while the box is lifted
};

struct ContactPair {
  std::string robot;   // a ContactBodies() name
  std::string object;  // "box"
  ContactPhase phase = ContactPhase::kNear;
  // "left_hand_box": the reference-clip contact column and the fitness term's label.
  std::string Label() const { return robot + "_" + object; }
};

struct ContactRule {
  double distance = 0.05;         // m, probe point to box surface
  double airborne_margin = 0.03;  // m above the box's frame-0 height
};

// Expected flags, T x P (1 = expected), one column per pair.
struct ContactSchedule {
  std::vector<ContactPair> pairs;
  motion::RowMatrix expected;
  // Frames where pair p is expected.
  int Count(int p) const;
};

// The schedule of `pairs` along `reference`. `box_size` is the full box extent (m). Throws
// dart::Error when a pair needs derived flags and the reference lacks the object or the body.
ContactSchedule ExpectContacts(const motion::Clip& reference, const std::vector<ContactPair>& pairs,
                               const Eigen::Vector3d& box_size, const ContactRule& rule);

// Distance (m) from a world point to the surface of a box (0 inside), box given by centre,
// orientation and full size.
double PointBoxDistance(const Eigen::Vector3d& point, const Eigen::Vector3d& centre,
                        const Eigen::Quaterniond& orientation, const Eigen::Vector3d& size);

}  // namespace dart::tasks

// Contact queries over mjData::contact, by the geom roles of the Scene: hands (collision geoms of
// the wrist pitch and wrist yaw links) and feet (ankle roll links) against the box and the floor,
// any other robot geom against the floor (a fall or a knee down), and the box on the floor.
// Forces are the contact-frame normal components of mj_contactForce (N).
#pragma once

#include <string>
#include <vector>

#include "dart/sim/scene.h"

namespace dart::sim {

struct ContactSummary {
  int total = 0;  // mjData::ncon

  int left_hand_box = 0;  // contact points
  int right_hand_box = 0;
  double left_hand_box_force = 0.0;
  double right_hand_box_force = 0.0;

  int left_foot_box = 0;
  int right_foot_box = 0;

  int left_foot_floor = 0;
  int right_foot_floor = 0;
  double left_foot_force = 0.0;  // normal force of the floor on the sole
  double right_foot_force = 0.0;

  int non_foot_floor = 0;                 // robot geoms other than the soles on the floor
  std::vector<int> non_foot_floor_geoms;  // their geom ids (unique, ascending)

  int box_floor = 0;
  double box_floor_force = 0.0;

  bool hand_box() const { return left_hand_box + right_hand_box > 0; }
  bool both_hands_box() const { return left_hand_box > 0 && right_hand_box > 0; }
  bool foot_box() const { return left_foot_box + right_foot_box > 0; }
  bool both_feet_floor() const { return left_foot_floor > 0 && right_foot_floor > 0; }
  bool any_non_foot_floor() const { return non_foot_floor > 0; }
};

// From the scene's current mjData (contacts are those of the last mj_forward / mj_step).
ContactSummary QueryContacts(const Scene& scene);

// Names of geoms, for messages ("left_shin_collision, pelvis_collision").
std::string GeomNames(const Scene& scene, const std::vector<int>& geoms);

}  // namespace dart::sim

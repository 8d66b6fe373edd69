#include "dart/sim/contacts.h"

#include <algorithm>
#include <utility>

namespace dart::sim {

ContactSummary QueryContacts(const Scene& scene) {
  const mjModel* m = scene.model();
  const mjData* d = scene.data();
  ContactSummary s;
  s.total = d->ncon;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    // Contacts inside the margin but not active carry no force and are not touching.
    if (con.exclude != 0 || con.efc_address < 0) continue;
    GeomRole a = scene.role(con.geom1);
    GeomRole b = scene.role(con.geom2);
    if (a > b) std::swap(a, b);
    auto normal = [&] {
      mjtNum f[6];
      mj_contactForce(m, d, c, f);
      return static_cast<double>(f[0]);
    };
    if (a == GeomRole::kFloor) {
      switch (b) {
        case GeomRole::kBox:
          ++s.box_floor;
          s.box_floor_force += normal();
          break;
        case GeomRole::kLeftFoot:
          ++s.left_foot_floor;
          s.left_foot_force += normal();
          break;
        case GeomRole::kRightFoot:
          ++s.right_foot_floor;
          s.right_foot_force += normal();
          break;
        case GeomRole::kLeftHand:
        case GeomRole::kRightHand:
        case GeomRole::kRobotOther:
          ++s.non_foot_floor;
          s.non_foot_floor_geoms.push_back(con.geom1 == scene.ids().floor_geom ? con.geom2
                                                                               : con.geom1);
          break;
        default:
          break;
      }
    } else if (a == GeomRole::kBox) {
      switch (b) {
        case GeomRole::kLeftHand:
          ++s.left_hand_box;
          s.left_hand_box_force += normal();
          break;
        case GeomRole::kRightHand:
          ++s.right_hand_box;
          s.right_hand_box_force += normal();
          break;
        case GeomRole::kLeftFoot:
          ++s.left_foot_box;
          break;
        case GeomRole::kRightFoot:
          ++s.right_foot_box;
          break;
        default:
          break;
      }
    }
  }
  std::sort(s.non_foot_floor_geoms.begin(), s.non_foot_floor_geoms.end());
  s.non_foot_floor_geoms.erase(
      std::unique(s.non_foot_floor_geoms.begin(), s.non_foot_floor_geoms.end()),
      s.non_foot_floor_geoms.end());
  return s;
}

std::string GeomNames(const Scene& scene, const std::vector<int>& geoms) {
  std::string out;
  for (int g : geoms) {
    if (!out.empty()) out += ", ";
    const char* name = mj_id2name(scene.model(), mjOBJ_GEOM, g);
    out += name ? name : "geom " + std::to_string(g);
  }
  return out;
}

}  // namespace dart::sim

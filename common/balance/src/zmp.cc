#include "dart/balance/zmp.h"

#include <cmath>

#include "dart/core/error.h"

namespace dart::balance {

Trajectory2 ZmpOfComPath(const Trajectory2& com_xy, double dt, double com_height, double gravity) {
  const Eigen::Index t_count = com_xy.rows();
  if (t_count < 4) Fail("ZMP of a CoM path: needs at least 4 samples, got {}", t_count);
  if (!(std::isfinite(dt) && dt > 0)) Fail("ZMP of a CoM path: dt must be > 0, got {}", dt);
  if (!(std::isfinite(com_height) && com_height > 0)) {
    Fail("ZMP of a CoM path: CoM height must be > 0, got {}", com_height);
  }
  if (!(std::isfinite(gravity) && gravity > 0)) Fail("ZMP of a CoM path: gravity must be > 0");
  if (!com_xy.allFinite()) Fail("ZMP of a CoM path: the CoM path is not finite");
  const double k = com_height / gravity / (dt * dt);
  Trajectory2 zmp(t_count, 2);
  for (Eigen::Index t = 1; t + 1 < t_count; ++t) {
    zmp.row(t) = com_xy.row(t) - k * (com_xy.row(t + 1) - 2 * com_xy.row(t) + com_xy.row(t - 1));
  }
  const Eigen::Index e = t_count - 1;
  zmp.row(0) = com_xy.row(0) -
               k * (2 * com_xy.row(0) - 5 * com_xy.row(1) + 4 * com_xy.row(2) - com_xy.row(3));
  zmp.row(e) = com_xy.row(e) - k * (2 * com_xy.row(e) - 5 * com_xy.row(e - 1) +
                                    4 * com_xy.row(e - 2) - com_xy.row(e - 3));
  return zmp;
}

}  // namespace dart::balance

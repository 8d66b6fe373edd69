// ZMP of a CoM path under the cart-table model, by finite differences, for checking a filter's
// output or measuring how far a kinematic reference is from balance.
#pragma once

#include "dart/balance/types.h"

namespace dart::balance {

// p = c_xy - (z_c/g) cddot_xy, cddot by central differences (x[k+1] - 2x[k] + x[k-1]) / dt^2 and,
// at the two ends, the one-sided 4-point formula (exact for cubics). Needs T >= 4 rows.
Trajectory2 ZmpOfComPath(const Trajectory2& com_xy, double dt, double com_height,
                         double gravity = kGravity);

}  // namespace dart::balance

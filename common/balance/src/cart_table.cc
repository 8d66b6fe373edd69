#include "dart/balance/cart_table.h"

#include <cmath>

#include "dart/core/error.h"

namespace dart::balance {

CartTableModel::CartTableModel(double dt, double com_height, double gravity)
    : dt_(dt), com_height_(com_height), gravity_(gravity) {
  if (!(std::isfinite(dt) && dt > 0)) Fail("cart-table model: dt must be > 0 s, got {}", dt);
  if (!(std::isfinite(com_height) && com_height > 0)) {
    Fail("cart-table model: CoM height must be > 0 m, got {}", com_height);
  }
  if (!(std::isfinite(gravity) && gravity > 0)) {
    Fail("cart-table model: gravity must be > 0 m/s^2, got {}", gravity);
  }
  a_ << 1, dt, dt * dt / 2, 0, 1, dt, 0, 0, 1;
  b_ << dt * dt * dt / 6, dt * dt / 2, dt;
  c_ << 1, 0, -com_height / gravity;
}

}  // namespace dart::balance

// The cart-table model (linear inverted pendulum with a jerk input) for one horizontal axis,
// discretised exactly with zero-order-hold jerk (Kajita et al. 2003, eq. 7-8):
//   state s = (x, xdot, xddot), s[k+1] = A s[k] + B u[k], ZMP p[k] = C s[k] = x - (z_c/g) xddot.
#pragma once

#include <Eigen/Core>

namespace dart::balance {

class CartTableModel {
 public:
  // dt > 0 (s), com_height z_c > 0 (m), gravity g > 0 (m/s^2); throws dart::Error otherwise.
  CartTableModel(double dt, double com_height, double gravity);

  const Eigen::Matrix3d& A() const { return a_; }
  const Eigen::Vector3d& B() const { return b_; }
  const Eigen::RowVector3d& C() const { return c_; }

  double dt() const { return dt_; }
  double com_height() const { return com_height_; }
  double gravity() const { return gravity_; }

  // One step with jerk u held over the interval.
  Eigen::Vector3d Step(const Eigen::Vector3d& state, double jerk) const {
    return a_ * state + b_ * jerk;
  }
  double Zmp(const Eigen::Vector3d& state) const { return c_ * state; }

 private:
  double dt_;
  double com_height_;
  double gravity_;
  Eigen::Matrix3d a_;
  Eigen::Vector3d b_;
  Eigen::RowVector3d c_;
};

}  // namespace dart::balance

// ZMP preview control (Kajita et al. 2003; Katayama et al. 1985): a CoM path whose ZMP follows a
// reference ZMP trajectory, using the reference N steps ahead. The optimal gains come from the
// DARE of the augmented system with state (ZMP error e = p - p_ref, state increment dx):
//   cost J = sum Qe e[k]^2 + dx[k]' Qx dx[k] + R du[k]^2, u = CoM jerk.
// Control law (incremental form, summed): u[k] = u[k-1] - Gi e[k] - Gx (x[k] - x[k-1])
//   - sum_{j=1..N} Gp(j) (p_ref[k+j] - p_ref[k+j-1]).
#pragma once

#include <Eigen/Core>

#include "dart/balance/cart_table.h"
#include "dart/balance/types.h"

namespace dart::balance {

struct PreviewParams {
  double dt = 0.02;           // s, sampling period (50 Hz)
  double com_height = 0.68;   // m, z_c (constant over a run; see docs/balance.md)
  double gravity = kGravity;  // m/s^2
  double preview_time = 1.6;  // s, N = round(preview_time / dt) preview steps
  double qe = 1.0;            // weight of the ZMP tracking error
  double qx = 0.0;            // weight of the state increment (Kajita: 0)
  double r = 1e-8;            // weight of the jerk increment (docs/balance.md)
};

struct PreviewGains {
  double gi = 0;          // integral (ZMP error) gain
  Eigen::RowVector3d gx;  // state gain
  Eigen::VectorXd gp;     // preview gains Gp(1..N), gp[j-1] = Gp(j)
  Eigen::Matrix4d p;      // DARE solution of the augmented system
  Eigen::Matrix4d a_aug;  // augmented system, for checks
  Eigen::Vector4d b_aug;
  Eigen::Matrix4d closed_loop;  // A_aug - B_aug K, K = [Gi Gx]
  double spectral_radius = 0;   // of closed_loop; < 1 means stable
  int dare_iterations = 0;
  double dare_residual = 0;
};

// Per-axis initial state (x, xdot, xddot) as columns: initial.col(0) is the x axis, col(1) y.
using AxisStates = Eigen::Matrix<double, 3, 2>;

struct ComTrajectory {
  Trajectory2 pos;   // CoM x, y at each sample (m)
  Trajectory2 vel;   // m/s
  Trajectory2 acc;   // m/s^2
  Trajectory2 jerk;  // m/s^3, the input held over [k, k+1)
  Trajectory2 zmp;   // resulting ZMP p = c - (z_c/g) cddot (m)
};

// Solves the augmented DARE and the preview gains; throws dart::Error on bad parameters.
PreviewGains ComputePreviewGains(const PreviewParams& params);

class PreviewController {
 public:
  explicit PreviewController(const PreviewParams& params = {});

  const PreviewParams& params() const { return params_; }
  const PreviewGains& gains() const { return gains_; }
  const CartTableModel& model() const { return model_; }
  int preview_steps() const { return static_cast<int>(gains_.gp.size()); }

  // Filters a T x 2 ZMP reference (T >= 1, finite) into a CoM trajectory of T samples starting
  // at `initial` (per axis: position, velocity, acceleration). Past the end the last reference
  // row is held for the preview window. The state before the start is taken as `initial` held.
  ComTrajectory Filter(const Trajectory2& zmp_ref, const AxisStates& initial) const;

  // Same, starting at rest with the ZMP on the first reference row.
  ComTrajectory Filter(const Trajectory2& zmp_ref) const;

  // Time-varying CoM height z_c[k] (T values > 0): the gains are re-solved for each distinct
  // height (gain scheduling; each solve assumes z_c constant over its preview window) and the ZMP
  // output uses z_c[k]. The vertical CoM acceleration is neglected (valid for |zddot| << g).
  ComTrajectory Filter(const Trajectory2& zmp_ref, const AxisStates& initial,
                       const Eigen::VectorXd& com_heights) const;

 private:
  // The common loop; gains_for(k) and c_for(k) give the gains and output row at sample k.
  template <typename GainsFor, typename OutputFor>
  ComTrajectory Run(const Trajectory2& zmp_ref, const AxisStates& initial, GainsFor gains_for,
                    OutputFor c_for) const;

  PreviewParams params_;
  CartTableModel model_;
  PreviewGains gains_;
};

}  // namespace dart::balance

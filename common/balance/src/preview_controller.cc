#include "dart/balance/preview_controller.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "dart/balance/dare.h"
#include "dart/core/error.h"

namespace dart::balance {
namespace {

void CheckParams(const PreviewParams& params) {
  // dt, z_c and g are checked by CartTableModel.
  if (!(std::isfinite(params.preview_time) && params.preview_time >= params.dt)) {
    Fail("preview control: preview_time must be >= dt ({} s), got {}", params.dt,
         params.preview_time);
  }
  if (!(std::isfinite(params.qe) && params.qe > 0))
    Fail("preview control: Qe must be > 0, got {}", params.qe);
  if (!(std::isfinite(params.qx) && params.qx >= 0))
    Fail("preview control: Qx must be >= 0, got {}", params.qx);
  if (!(std::isfinite(params.r) && params.r > 0))
    Fail("preview control: R must be > 0, got {}", params.r);
}

}  // namespace

PreviewGains ComputePreviewGains(const PreviewParams& params) {
  const CartTableModel model(params.dt, params.com_height, params.gravity);
  CheckParams(params);
  const Eigen::Matrix3d& a = model.A();
  const Eigen::Vector3d& b = model.B();
  const Eigen::RowVector3d& c = model.C();

  PreviewGains gains;
  // Augmented system (e, dx): e[k+1] = e[k] + CA dx[k] + CB du[k] - dp_ref[k+1].
  gains.a_aug.setZero();
  gains.a_aug(0, 0) = 1;
  gains.a_aug.block<1, 3>(0, 1) = c * a;
  gains.a_aug.block<3, 3>(1, 1) = a;
  gains.b_aug << c.dot(b), b;
  Eigen::Matrix4d q = Eigen::Matrix4d::Zero();
  q(0, 0) = params.qe;
  q.block<3, 3>(1, 1) = params.qx * Eigen::Matrix3d::Identity();
  Eigen::MatrixXd r(1, 1);
  r(0, 0) = params.r;

  const DareResult dare = SolveDare(gains.a_aug, gains.b_aug, q, r);
  gains.p = dare.p;
  gains.dare_iterations = dare.iterations;
  gains.dare_residual = dare.residual;

  const Eigen::Matrix4d& p = gains.p;
  const Eigen::Vector4d& bt = gains.b_aug;
  const double s = params.r + bt.dot(p * bt);  // R + B'PB
  const Eigen::RowVector4d k = (bt.transpose() * p * gains.a_aug) / s;
  Eigen::Vector4d i_aug = Eigen::Vector4d::Zero();
  i_aug(0) = 1;
  gains.gi = k(0);
  gains.gx = k.tail<3>();
  gains.closed_loop = gains.a_aug - bt * k;
  gains.spectral_radius = SpectralRadius(gains.closed_loop);

  // Gp(j) = -(R + B'PB)^-1 B' (Ac')^(j-1) P I: the response to a reference increment j steps on.
  const int n = std::max(1, static_cast<int>(std::lround(params.preview_time / params.dt)));
  gains.gp.resize(n);
  Eigen::Vector4d x = p * i_aug;
  for (int j = 0; j < n; ++j) {
    gains.gp(j) = -bt.dot(x) / s;
    x = gains.closed_loop.transpose() * x;
  }
  return gains;
}

PreviewController::PreviewController(const PreviewParams& params)
    : params_(params),
      model_(params.dt, params.com_height, params.gravity),
      gains_(ComputePreviewGains(params)) {}

ComTrajectory PreviewController::Filter(const Trajectory2& zmp_ref) const {
  if (zmp_ref.rows() == 0) Fail("preview control: the ZMP reference is empty");
  AxisStates initial = AxisStates::Zero();
  initial(0, 0) = zmp_ref(0, 0);
  initial(0, 1) = zmp_ref(0, 1);
  return Filter(zmp_ref, initial);
}

namespace {

void CheckReference(const Trajectory2& zmp_ref, const AxisStates& initial) {
  const Eigen::Index t_count = zmp_ref.rows();
  if (t_count == 0) Fail("preview control: the ZMP reference is empty");
  if (!zmp_ref.allFinite()) {
    for (Eigen::Index t = 0; t < t_count; ++t) {
      if (!zmp_ref.row(t).allFinite())
        Fail("preview control: ZMP reference row {} is not finite", t);
    }
  }
  if (!initial.allFinite()) Fail("preview control: the initial CoM state is not finite");
}

}  // namespace

ComTrajectory PreviewController::Filter(const Trajectory2& zmp_ref,
                                        const AxisStates& initial) const {
  CheckReference(zmp_ref, initial);
  return Run(
      zmp_ref, initial, [this](Eigen::Index) -> const PreviewGains& { return gains_; },
      [this](Eigen::Index) -> const Eigen::RowVector3d& { return model_.C(); });
}

ComTrajectory PreviewController::Filter(const Trajectory2& zmp_ref, const AxisStates& initial,
                                        const Eigen::VectorXd& com_heights) const {
  CheckReference(zmp_ref, initial);
  if (com_heights.size() != zmp_ref.rows()) {
    Fail("preview control: {} CoM heights for {} reference rows", com_heights.size(),
         zmp_ref.rows());
  }
  std::map<double, PreviewGains> cache;
  std::vector<const PreviewGains*> gains(static_cast<size_t>(com_heights.size()));
  std::vector<Eigen::RowVector3d> outputs(gains.size());
  for (Eigen::Index k = 0; k < com_heights.size(); ++k) {
    const double h = com_heights(k);
    if (!(std::isfinite(h) && h > 0))
      Fail("preview control: CoM height {} at row {} must be > 0", h, k);
    auto it = cache.find(h);
    if (it == cache.end()) {
      PreviewParams params = params_;
      params.com_height = h;
      it = cache.emplace(h, ComputePreviewGains(params)).first;
    }
    gains[static_cast<size_t>(k)] = &it->second;
    outputs[static_cast<size_t>(k)] << 1, 0, -h / params_.gravity;
  }
  return Run(
      zmp_ref, initial,
      [&](Eigen::Index k) -> const PreviewGains& { return *gains[static_cast<size_t>(k)]; },
      [&](Eigen::Index k) -> const Eigen::RowVector3d& { return outputs[static_cast<size_t>(k)]; });
}

template <typename GainsFor, typename OutputFor>
ComTrajectory PreviewController::Run(const Trajectory2& zmp_ref, const AxisStates& initial,
                                     GainsFor gains_for, OutputFor c_for) const {
  const Eigen::Index t_count = zmp_ref.rows();
  const int n = preview_steps();
  // Reference with the last row held for the preview window past the end.
  auto ref = [&](Eigen::Index t, int axis) { return zmp_ref(std::min(t, t_count - 1), axis); };

  ComTrajectory out;
  out.pos.resize(t_count, 2);
  out.vel.resize(t_count, 2);
  out.acc.resize(t_count, 2);
  out.jerk.resize(t_count, 2);
  out.zmp.resize(t_count, 2);
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::Vector3d state = initial.col(axis);
    Eigen::Vector3d prev_state = state;  // the state before the start: `initial` held
    double u = 0;                        // jerk before the start
    for (Eigen::Index k = 0; k < t_count; ++k) {
      const PreviewGains& g = gains_for(k);
      const double zmp = c_for(k).dot(state);
      const double e = zmp - ref(k, axis);
      double du = -g.gi * e - g.gx.dot(state - prev_state);
      for (int j = 1; j <= n; ++j) {
        du -= g.gp(j - 1) * (ref(k + j, axis) - ref(k + j - 1, axis));
      }
      u += du;
      out.pos(k, axis) = state(0);
      out.vel(k, axis) = state(1);
      out.acc(k, axis) = state(2);
      out.jerk(k, axis) = u;
      out.zmp(k, axis) = zmp;
      prev_state = state;
      state = model_.Step(state, u);
    }
  }
  return out;
}

}  // namespace dart::balance

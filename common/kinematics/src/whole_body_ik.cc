#include "dart/kinematics/whole_body_ik.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "dart/core/error.h"

namespace dart::kinematics {
namespace {

using JacRows = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>;

// A target resolved against the model.
struct Resolved {
  const Target* target = nullptr;
  int id = -1;  // body or site id
  int rows = 3;
};

// Rotation vector r with exp(r) = q (world frame), shortest way round.
Eigen::Vector3d LogMap(Eigen::Quaterniond q) {
  if (q.w() < 0.0) q.coeffs() *= -1.0;
  const double s = q.vec().norm();
  if (s < 1e-12) return 2.0 * q.vec();
  const double angle = 2.0 * std::atan2(s, q.w());
  return q.vec() * (angle / s);
}

Eigen::Quaterniond QuatAt(const double* wxyz) {
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
}

Eigen::Quaterniond QuatFromMat(const double* xmat) {
  double wxyz[4];
  mju_mat2Quat(wxyz, xmat);
  return QuatAt(wxyz);
}

}  // namespace

double IkResult::MaxResidual() const {
  double m = 0.0;
  for (const TargetResidual& r : residuals) m = std::max(m, r.value);
  return m;
}

std::string FormatResiduals(const IkResult& result) {
  std::string out;
  for (const TargetResidual& r : result.residuals) {
    if (!out.empty()) out += ", ";
    out += fmt::format("{} {:.5f} {}", r.label, r.value, r.unit());
    out += r.met() ? " (ok)" : fmt::format(" (tolerance {:g})", r.tolerance);
  }
  return out.empty() ? "no targets" : out;
}

void RequireConverged(const IkResult& result, const std::string& context) {
  if (result.converged) return;
  Fail("{}: IK did not converge after {} iterations: {}", context, result.iterations,
       FormatResiduals(result));
}

WholeBodyIk::WholeBodyIk(const robot::RobotModel& robot, IkOptions options)
    : robot_(&robot), options_(options), data_(mj_makeData(robot.model())) {
  if (!data_) Fail("{}: mj_makeData failed", robot.path());
}

void WholeBodyIk::Forward(const Eigen::VectorXd& qpos) const {
  const mjModel* m = robot_->model();
  if (qpos.size() != m->nq) {
    Fail("{}: IK qpos has size {}, the model needs nq = {}", robot_->path(), qpos.size(), m->nq);
  }
  mjData* d = data_.get();
  std::copy(qpos.data(), qpos.data() + m->nq, d->qpos);
  mj_kinematics(m, d);
  mj_comPos(m, d);
}

Eigen::Vector3d WholeBodyIk::SitePosition(const Eigen::VectorXd& qpos,
                                          const std::string& site) const {
  const int id = robot_->SiteId(site);
  Forward(qpos);
  return Eigen::Vector3d(data_->site_xpos + 3 * id);
}

Eigen::Quaterniond WholeBodyIk::SiteOrientation(const Eigen::VectorXd& qpos,
                                                const std::string& site) const {
  const int id = robot_->SiteId(site);
  Forward(qpos);
  return QuatFromMat(data_->site_xmat + 9 * id);
}

Eigen::Vector3d WholeBodyIk::BodyPosition(const Eigen::VectorXd& qpos,
                                          const std::string& body) const {
  const int id = robot_->BodyId(body);
  Forward(qpos);
  return Eigen::Vector3d(data_->xpos + 3 * id);
}

Eigen::Quaterniond WholeBodyIk::BodyOrientation(const Eigen::VectorXd& qpos,
                                                const std::string& body) const {
  const int id = robot_->BodyId(body);
  Forward(qpos);
  return QuatAt(data_->xquat + 4 * id);
}

Eigen::Vector3d WholeBodyIk::Com(const Eigen::VectorXd& qpos) const {
  Forward(qpos);
  return Eigen::Vector3d(data_->subtree_com + 3 * robot_->bodies().pelvis);
}

std::vector<Target> WholeBodyIk::HoldSitePose(const Eigen::VectorXd& qpos, const std::string& site,
                                              double weight) const {
  return {Target::SitePosition(site, SitePosition(qpos, site), weight),
          Target::SiteOrientation(site, SiteOrientation(qpos, site), weight)};
}

std::vector<int> WholeBodyIk::RootDofs() const {
  const int adr = robot_->model()->jnt_dofadr[robot_->BaseJoint()];
  return {adr, adr + 1, adr + 2, adr + 3, adr + 4, adr + 5};
}

int WholeBodyIk::JointDof(const std::string& joint) const {
  return robot_->joints().Get(joint).dof_adr;
}

IkResult WholeBodyIk::Solve(const IkProblem& problem, const Eigen::VectorXd& initial_qpos) const {
  const mjModel* m = robot_->model();
  mjData* d = data_.get();
  const int nv = m->nv;
  if (initial_qpos.size() != m->nq) {
    Fail("{}: IK initial qpos has size {}, the model needs nq = {}", robot_->path(),
         initial_qpos.size(), m->nq);
  }
  const Eigen::VectorXd& reference =
      problem.posture_reference.size() == 0 ? initial_qpos : problem.posture_reference;
  if (reference.size() != m->nq) {
    Fail("{}: IK posture reference has size {}, the model needs nq = {}", robot_->path(),
         reference.size(), m->nq);
  }

  // Resolve names first, so a typo fails before any work.
  std::vector<Resolved> targets;
  int rows = 0;
  for (size_t i = 0; i < problem.targets.size(); ++i) {
    const Target& t = problem.targets[i];
    Resolved r;
    r.target = &t;
    if (!(t.weight > 0.0) || !std::isfinite(t.weight)) {
      Fail("IK target {} ({}): weight must be positive and finite, got {}", i, t.Label(), t.weight);
    }
    if (t.kind == TargetKind::kPosition || t.kind == TargetKind::kOrientation) {
      try {
        r.id = t.frame == FrameType::kSite ? robot_->SiteId(t.name) : robot_->BodyId(t.name);
      } catch (const Error& e) {
        Fail("IK target {} ({}): {}", i, t.Label(), e.what());
      }
    } else {
      r.id = robot_->bodies().pelvis;
    }
    r.rows = t.kind == TargetKind::kComXY ? 2 : 3;
    rows += r.rows;
    targets.push_back(r);
  }

  std::vector<bool> locked(static_cast<size_t>(nv), false);
  for (int dof : problem.locked_dofs) {
    if (dof < 0 || dof >= nv) Fail("IK locked dof {} is out of range 0..{}", dof, nv - 1);
    locked[static_cast<size_t>(dof)] = true;
  }

  // Limited 1-dof joints: (qpos address, dof address, lower, upper).
  struct Limit {
    int qadr, dadr;
    double lo, hi;
  };
  std::vector<Limit> limits;
  for (int j = 0; j < m->njnt; ++j) {
    const int type = m->jnt_type[j];
    if (!m->jnt_limited[j] || (type != mjJNT_HINGE && type != mjJNT_SLIDE)) continue;
    limits.push_back(
        {m->jnt_qposadr[j], m->jnt_dofadr[j], m->jnt_range[2 * j], m->jnt_range[2 * j + 1]});
  }
  auto clamp = [&](Eigen::VectorXd& q) {
    for (const Limit& l : limits) q[l.qadr] = std::clamp(q[l.qadr], l.lo, l.hi);
  };

  // The posture weight in use: set to zero once the regularised solve stalls (see below).
  double wp = std::max(problem.posture_weight, 0.0);
  Eigen::VectorXd e(rows);        // weighted residual rows
  Eigen::MatrixXd jac(rows, nv);  // weighted Jacobian rows
  Eigen::VectorXd posture(nv);    // tangent-space error towards the reference
  JacRows jp(3, nv);
  std::vector<TargetResidual> residuals(targets.size());

  // Residuals (and Jacobians when asked) at q; returns the cost.
  auto evaluate = [&](const Eigen::VectorXd& q, bool with_jacobian) {
    Forward(q);
    int row = 0;
    for (size_t i = 0; i < targets.size(); ++i) {
      const Resolved& r = targets[i];
      const Target& t = *r.target;
      const double sw = std::sqrt(t.weight);
      Eigen::Vector3d err = Eigen::Vector3d::Zero();
      const bool site = t.frame == FrameType::kSite;
      switch (t.kind) {
        case TargetKind::kPosition: {
          const double* x = site ? d->site_xpos + 3 * r.id : d->xpos + 3 * r.id;
          err = t.position - Eigen::Vector3d(x);
          if (with_jacobian) {
            if (site) {
              mj_jacSite(m, d, jp.data(), nullptr, r.id);
            } else {
              mj_jacBody(m, d, jp.data(), nullptr, r.id);
            }
          }
          break;
        }
        case TargetKind::kOrientation: {
          const Eigen::Quaterniond cur =
              site ? QuatFromMat(d->site_xmat + 9 * r.id) : QuatAt(d->xquat + 4 * r.id);
          err = LogMap(t.orientation * cur.conjugate());
          if (with_jacobian) {
            if (site) {
              mj_jacSite(m, d, nullptr, jp.data(), r.id);
            } else {
              mj_jacBody(m, d, nullptr, jp.data(), r.id);
            }
          }
          break;
        }
        case TargetKind::kCom:
        case TargetKind::kComXY: {
          err = t.position - Eigen::Vector3d(d->subtree_com + 3 * r.id);
          if (t.kind == TargetKind::kComXY) err.z() = 0.0;
          if (with_jacobian) mj_jacSubtreeCom(m, d, jp.data(), r.id);
          break;
        }
      }
      residuals[i] = {t.Label(), t.kind, err.norm(), t.tolerance};
      e.segment(row, r.rows) = sw * err.head(r.rows);
      if (with_jacobian) jac.middleRows(row, r.rows) = sw * jp.topRows(r.rows);
      row += r.rows;
    }
    mj_differentiatePos(m, posture.data(), 1.0, q.data(), reference.data());
    for (int k = 0; k < nv; ++k) {
      if (locked[static_cast<size_t>(k)]) posture[k] = 0.0;
    }
    return e.squaredNorm() + wp * posture.squaredNorm();
  };
  auto all_met = [&] {
    return std::all_of(residuals.begin(), residuals.end(),
                       [](const TargetResidual& r) { return r.met(); });
  };

  IkResult result;
  Eigen::VectorXd q = initial_qpos;
  clamp(q);
  double cost = evaluate(q, true);
  double lambda = options_.damping;
  Eigen::VectorXd q_new(m->nq), dq(nv);
  Eigen::VectorXd e_saved = e, posture_saved = posture;
  Eigen::MatrixXd jac_saved = jac;
  std::vector<TargetResidual> residuals_saved = residuals;
  bool stop = false;
  while (!stop && !all_met() && result.iterations < options_.max_iterations) {
    ++result.iterations;
    // Normal equations of  min |J dq - e|^2 + wp |dq - posture|^2 + lambda |dq|^2  over the
    // free dofs; a joint on a limit that the step pushes outward is frozen and the step redone.
    std::vector<bool> frozen = locked;
    const Eigen::MatrixXd jtj = jac.transpose() * jac;
    const Eigen::VectorXd jte = jac.transpose() * e + wp * posture;
    for (;;) {  // LM attempts
      for (int pass = 0; pass < 8; ++pass) {
        std::vector<int> free;
        for (int k = 0; k < nv; ++k) {
          if (!frozen[static_cast<size_t>(k)]) free.push_back(k);
        }
        const int nf = static_cast<int>(free.size());
        Eigen::MatrixXd a(nf, nf);
        Eigen::VectorXd b(nf);
        for (int r = 0; r < nf; ++r) {
          b[r] = jte[free[static_cast<size_t>(r)]];
          for (int c = 0; c < nf; ++c) {
            a(r, c) = jtj(free[static_cast<size_t>(r)], free[static_cast<size_t>(c)]);
          }
        }
        a.diagonal().array() += lambda + wp;
        const Eigen::VectorXd x = a.llt().solve(b);
        dq.setZero();
        for (int r = 0; r < nf; ++r) dq[free[static_cast<size_t>(r)]] = x[r];
        bool changed = false;
        for (const Limit& l : limits) {
          const double qk = q[l.qadr];
          const bool out =
              (qk <= l.lo + 1e-12 && dq[l.dadr] < 0.0) || (qk >= l.hi - 1e-12 && dq[l.dadr] > 0.0);
          if (out && !frozen[static_cast<size_t>(l.dadr)]) {
            frozen[static_cast<size_t>(l.dadr)] = true;
            changed = true;
          }
        }
        if (!changed) break;
      }
      const double norm = dq.norm();
      if (norm > options_.max_step) dq *= options_.max_step / norm;
      q_new = q;
      mj_integratePos(m, q_new.data(), dq.data(), 1.0);
      clamp(q_new);
      const double cost_new = evaluate(q_new, true);
      if (cost_new < cost) {
        const double gain = cost - cost_new;
        const bool slow = gain < 1e-4 * cost || dq.norm() < options_.step_tolerance;
        q = q_new;
        cost = cost_new;
        lambda = std::max(lambda / 10.0, options_.min_damping);
        e_saved = e;
        posture_saved = posture;
        jac_saved = jac;
        residuals_saved = residuals;
        if (slow && !all_met()) {
          // The posture term pulls a converged solve off its targets by about wp |q - q_ref| /
          // |J|^2: once progress stalls, drop it and polish with the targets alone (the
          // solution stays near the one the regulariser chose).
          if (wp > 0.0) {
            wp = 0.0;
            cost = e.squaredNorm();
            lambda = options_.damping;
          } else if (dq.norm() < options_.step_tolerance ||
                     gain < options_.stall_tolerance * cost) {
            stop = true;
          }
        }
        break;
      }
      // Rejected: restore the linearisation at q and damp harder.
      e = e_saved;
      posture = posture_saved;
      jac = jac_saved;
      residuals = residuals_saved;
      lambda *= 10.0;
      if (lambda > options_.max_damping) {
        stop = true;
        break;
      }
    }
  }
  result.qpos = q;
  result.residuals = residuals;
  result.converged = all_met();
  return result;
}

}  // namespace dart::kinematics

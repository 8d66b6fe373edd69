#include "dart/deploy/state_machine.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace dart::deploy {

const char* ToString(DeployState state) {
  switch (state) {
    case DeployState::kWaitState:
      return "wait_state";
    case DeployState::kZeroTorque:
      return "zero_torque";
    case DeployState::kSoftStart:
      return "soft_start";
    case DeployState::kHold:
      return "hold";
    case DeployState::kStream:
      return "stream";
    case DeployState::kHoldLast:
      return "hold_last";
    case DeployState::kDamping:
      return "damping";
    case DeployState::kDone:
      return "done";
  }
  return "unknown";
}

StateMachine::StateMachine(const DeployConfig& config, const robot::JointTable& joints,
                           const JointReference& reference)
    : config_(config), reference_(reference) {
  for (int j = 0; j < kNumMotors; ++j) {
    const auto i = static_cast<size_t>(j);
    const bool leg = j < kNumLegMotors;
    kp_[i] = joints[j].kp * config.gains.kp_scale * (leg ? config.gains.leg_kp_scale : 1.0);
    kd_[i] = joints[j].kd * config.gains.kd_scale * (leg ? config.gains.leg_kd_scale : 1.0);
    lower_[i] = joints[j].lower + config.limits.soft_limit_margin;
    upper_[i] = joints[j].upper - config.limits.soft_limit_margin;
    torque_bound_[i] = joints[j].effort * config.limits.max_torque_fraction;
  }
  reference_.First(first_q_);
}

void StateMachine::OnLowState(double now, const RobotState& state) {
  if (!have_state_) {
    first_tick_ = state.tick;
  } else if (state.tick != first_tick_) {
    tick_advanced_ = true;
  }
  // A sample whose tick did not move is not fresh: a robot whose controller hangs repeats it.
  if (!have_state_ || state.tick != robot_.tick) state_time_ = now;
  have_state_ = true;
  robot_ = state;
}

void StateMachine::Enter(DeployState to, double now, bool fault, const char* format, ...) {
  Transition& t = transitions_[static_cast<size_t>(std::min(new_transitions_, 1))];
  t.from = state_;
  t.to = to;
  t.time = now;
  t.tick = robot_.tick;
  t.fault = fault;
  va_list args;
  va_start(args, format);
  std::vsnprintf(t.reason.data(), t.reason.size(), format, args);
  va_end(args);
  new_transitions_ = std::min(new_transitions_ + 1, 2);
  faulted_ = faulted_ || fault;
  state_ = to;
  entered_ = now;
  if (to == DeployState::kSoftStart) start_q_ = robot_.q;
  if (to == DeployState::kStream) {
    stream_start_ = now;
    stream_start_tick_ = robot_.tick;
    stream_time_ = 0;
    if (policy_) policy_->Start(robot_);
  }
}

bool StateMachine::CheckBounds(double /*now*/) {
  const LimitConfig& l = config_.limits;
  for (size_t j = 0; j < kNumMotors; ++j) {
    const double q = robot_.q[j], dq = robot_.dq[j], tau = robot_.tau_est[j];
    if (!std::isfinite(q) || !std::isfinite(dq) || !std::isfinite(tau)) {
      std::snprintf(reason_.data(), reason_.size(), "motor %zu: non-finite state", j);
      return false;
    }
    if (q < lower_[j] || q > upper_[j]) {
      std::snprintf(reason_.data(), reason_.size(),
                    "motor %zu (%.*s): q %.3f rad beyond its soft limits [%.3f, %.3f]", j,
                    static_cast<int>(robot::kJointNames[j].size()), robot::kJointNames[j].data(), q,
                    lower_[j], upper_[j]);
      return false;
    }
    if (std::abs(dq) > l.max_joint_velocity) {
      std::snprintf(reason_.data(), reason_.size(),
                    "motor %zu (%.*s): velocity %.2f rad/s beyond %.2f", j,
                    static_cast<int>(robot::kJointNames[j].size()), robot::kJointNames[j].data(),
                    dq, l.max_joint_velocity);
      return false;
    }
    if (std::abs(tau) > torque_bound_[j]) {
      std::snprintf(reason_.data(), reason_.size(), "motor %zu (%.*s): torque %.1f N m beyond %.1f",
                    j, static_cast<int>(robot::kJointNames[j].size()), robot::kJointNames[j].data(),
                    tau, torque_bound_[j]);
      return false;
    }
  }
  const auto& qw = robot_.quat;
  const double norm = std::sqrt(qw[0] * qw[0] + qw[1] * qw[1] + qw[2] * qw[2] + qw[3] * qw[3]);
  if (!std::isfinite(norm) || norm < 0.5) {
    std::snprintf(reason_.data(), reason_.size(), "IMU quaternion invalid (norm %.3f)", norm);
    return false;
  }
  const double x = qw[1] / norm, y = qw[2] / norm;
  const double tilt = std::acos(std::clamp(1.0 - 2.0 * (x * x + y * y), -1.0, 1.0));
  if (tilt > l.max_tilt) {
    std::snprintf(reason_.data(), reason_.size(), "tilt %.2f rad beyond %.2f", tilt, l.max_tilt);
    return false;
  }
  const auto& g = robot_.gyro;
  const double w = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  if (!(w <= l.max_angular_velocity)) {
    std::snprintf(reason_.data(), reason_.size(), "angular velocity %.2f rad/s beyond %.2f", w,
                  l.max_angular_velocity);
    return false;
  }
  return true;
}

void StateMachine::Hold(const MotorArray& q) {
  output_.targets.q = q;
  output_.targets.dq.fill(0);
  output_.targets.kp = kp_;
  output_.targets.kd = kd_;
  output_.targets.tau.fill(0);
}

const Output& StateMachine::Step(double now, const Inputs& inputs) {
  new_transitions_ = 0;
  if (entered_ < 0) entered_ = now;
  const PhaseConfig& p = config_.phases;
  const double timeout = config_.limits.state_timeout_s;
  const bool active = state_ != DeployState::kWaitState && state_ != DeployState::kDamping &&
                      state_ != DeployState::kDone;
  if (active) {
    if (inputs.estop) {
      Enter(DeployState::kDamping, now, true, "e-stop");
    } else if (inputs.interrupt) {
      Enter(DeployState::kDamping, now, true, "interrupted (SIGINT/SIGTERM)");
    } else if (now - state_time_ > timeout) {
      Enter(DeployState::kDamping, now, true, "lowstate stale: %.3f s old > %.3f s",
            now - state_time_, timeout);
    } else if (state_ != DeployState::kZeroTorque && !CheckBounds(now)) {
      Enter(DeployState::kDamping, now, true, "%s", reason_.data());
    }
  }
  switch (state_) {
    case DeployState::kWaitState:
      if (inputs.interrupt || inputs.estop) {
        Enter(DeployState::kDone, now, true, "%s before any LowState",
              inputs.estop ? "e-stop" : "interrupted");
      } else if (tick_advanced_ && now - state_time_ <= timeout) {
        Enter(DeployState::kZeroTorque, now, false, "LowState with an advancing tick (tick %u)",
              robot_.tick);
      } else if (now - entered_ > p.wait_state_s) {
        Enter(DeployState::kDone, now, true, "no LowState with an advancing tick in %.1f s",
              p.wait_state_s);
      }
      break;
    case DeployState::kZeroTorque:
      if (inputs.confirm) Enter(DeployState::kSoftStart, now, false, "operator confirmed");
      break;
    case DeployState::kSoftStart:
      if (now - entered_ >= p.soft_start_s) {
        Enter(DeployState::kHold, now, false, "at the first frame after %.2f s", p.soft_start_s);
      }
      break;
    case DeployState::kHold:
      confirmed_ = confirmed_ || inputs.confirm;
      if (confirmed_ && now - entered_ >= p.hold_min_s) {
        Enter(DeployState::kStream, now, false, "operator started");
      }
      break;
    case DeployState::kStream:
      stream_time_ = now - stream_start_;
      if (stream_time_ >= reference_.duration()) {
        stream_time_ = reference_.duration();
        Enter(DeployState::kHoldLast, now, false, "clip ended after %.2f s", reference_.duration());
      }
      break;
    case DeployState::kHoldLast:
      if (now - entered_ >= p.hold_last_s) {
        Enter(DeployState::kDamping, now, false, "held the last frame %.2f s", p.hold_last_s);
      }
      break;
    case DeployState::kDamping:
      if (now - entered_ >= p.damping_s) {
        Enter(DeployState::kDone, now, false, "damped %.2f s", p.damping_s);
      }
      break;
    case DeployState::kDone:
      break;
  }

  output_.publish = have_state_ && state_ != DeployState::kWaitState;
  output_.mode_machine = robot_.mode_machine;
  switch (state_) {
    case DeployState::kWaitState:
    case DeployState::kZeroTorque:
      output_.targets.q = robot_.q;
      output_.targets.dq.fill(0);
      output_.targets.kp.fill(0);
      output_.targets.kd.fill(0);
      output_.targets.tau.fill(0);
      break;
    case DeployState::kSoftStart: {
      const double a = std::clamp((now - entered_) / p.soft_start_s, 0.0, 1.0);
      Hold(start_q_);
      for (size_t j = 0; j < kNumMotors; ++j) {
        output_.targets.q[j] = start_q_[j] + a * (first_q_[j] - start_q_[j]);
      }
      break;
    }
    case DeployState::kHold:
      Hold(first_q_);
      break;
    case DeployState::kStream:
      if (policy_) {
        policy_->Targets(stream_time_, robot_, output_.targets);
      } else {
        Hold(first_q_);
        reference_.Sample(stream_time_, output_.targets.q, output_.targets.dq);
      }
      break;
    case DeployState::kHoldLast: {
      MotorArray dq;
      Hold(first_q_);
      reference_.Sample(reference_.duration(), output_.targets.q, dq);
      break;
    }
    case DeployState::kDamping:
    case DeployState::kDone:
      output_.targets.q = robot_.q;
      output_.targets.dq.fill(0);
      output_.targets.kp.fill(0);
      output_.targets.kd.fill(p.damping_kd);
      output_.targets.tau.fill(0);
      break;
  }
  return output_;
}

}  // namespace dart::deploy

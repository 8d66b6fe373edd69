// The deploy's settings (configs/deploy/g1.yaml, docs/deploy.md has every key): the network, the
// loop, every phase's duration and every safety bound of the state machine. Loaded with
// dart::Config, so a bad key or value is an error naming the file, the key and what was expected.
#pragma once

#include <string>

#include "dart/core/config.h"

namespace dart::deploy {

struct NetworkConfig {
  int domain = 0;         // DDS domain: 0 on the robot (unitree_sdk2), 1 for unitree_mujoco
  std::string interface;  // network interface (resolved to its IPv4 address); "" = all
  std::string profile = "default";  // DDS profile (participant.h) when no interface is named
};

struct LoopConfig {
  double rate_hz = 500.0;   // LowCmd rate (unitree_sdk2 examples: 2 ms)
  bool lock_memory = true;  // mlockall (a warning when not permitted)
  int fifo_priority = 0;    // > 0: SCHED_FIFO at this priority (1..99); 0: the normal scheduler
  int cpu = -1;             // >= 0: pin the loop thread to this CPU
};

struct PhaseConfig {
  double wait_state_s = 10.0;  // LowState with an advancing tick must arrive within this
  double soft_start_s = 3.0;   // measured pose -> first frame (unitree_sdk2 example: 3 s)
  double hold_min_s = 1.0;     // shortest hold at the first frame before streaming
  double hold_last_s = 2.0;    // the last frame held after the clip
  double damping_s = 2.0;      // damping published before the deploy exits
  double damping_kd = 8.0;     // N m s / rad (unitree_rl_gym's damping)
};

struct GainConfig {
  double kp_scale = 1.0;  // x the joint table's kp (configs/robots, docs/robot.md)
  double kd_scale = 1.0;  // x the joint table's kd
  // Further factors on the legs and waist (motors 0..14): the table's gains (BeyondMimic's, made
  // for a policy) do not hold the G1 standing under plain PD in MuJoCo; kp x10 does
  // (tests/integration/deploy).
  double leg_kp_scale = 1.0;
  double leg_kd_scale = 1.0;
};

// Bounds that send the deploy to damping at once (SDK terminations, facts.md).
struct LimitConfig {
  double state_timeout_s = 0.05;      // LowState older than this: stale
  double target_margin = 0.05;        // rad: targets are clamped this far inside each range
  double soft_limit_margin = 0.02;    // rad: a measured joint this far inside its range's ends
  double max_joint_velocity = 10.0;   // rad/s, any joint
  double max_torque_fraction = 0.95;  // |tau_est| beyond this fraction of the joint's effort
  double max_tilt = 1.0;              // rad between the pelvis z axis and the vertical
  double max_angular_velocity = 6.0;  // rad/s, IMU gyroscope norm
};

struct DeployConfig {
  NetworkConfig network;
  LoopConfig loop;
  PhaseConfig phases;
  GainConfig gains;
  LimitConfig limits;

  // Reads every section (all keys optional over the defaults above) and rejects unknown keys.
  static DeployConfig FromConfig(const Config& root);
  // configs/deploy/g1.yaml when `path` is empty.
  static DeployConfig Load(const std::string& path = "");
};

}  // namespace dart::deploy

#include "dart/deploy/deploy_config.h"

#include "dart/core/error.h"
#include "dart/core/paths.h"

namespace dart::deploy {

DeployConfig DeployConfig::FromConfig(const Config& root) {
  DeployConfig c;
  const Config net = root.Section("network", true);
  c.network.domain =
      static_cast<int>(net.GetInt("domain", c.network.domain, Range::Between(0, 232)));
  c.network.interface = net.GetString("interface", c.network.interface);
  c.network.profile = net.GetString("profile", c.network.profile);

  const Config loop = root.Section("loop", true);
  c.loop.rate_hz = loop.GetDouble("rate_hz", c.loop.rate_hz, Range::Between(50, 2000));
  c.loop.lock_memory = loop.GetBool("lock_memory", c.loop.lock_memory);
  c.loop.fifo_priority =
      static_cast<int>(loop.GetInt("fifo_priority", c.loop.fifo_priority, Range::Between(0, 99)));
  c.loop.cpu = static_cast<int>(loop.GetInt("cpu", c.loop.cpu, Range::Between(-1, 1023)));

  const Config ph = root.Section("phases", true);
  PhaseConfig& p = c.phases;
  p.wait_state_s = ph.GetDouble("wait_state_s", p.wait_state_s, Range::Between(0.1, 600));
  p.soft_start_s = ph.GetDouble("soft_start_s", p.soft_start_s, Range::Between(0.01, 60));
  p.hold_min_s = ph.GetDouble("hold_min_s", p.hold_min_s, Range::Between(0, 60));
  p.hold_last_s = ph.GetDouble("hold_last_s", p.hold_last_s, Range::Between(0, 600));
  p.damping_s = ph.GetDouble("damping_s", p.damping_s, Range::Between(0, 600));
  p.damping_kd = ph.GetDouble("damping_kd", p.damping_kd, Range::Between(0, 50));

  const Config g = root.Section("gains", true);
  c.gains.kp_scale = g.GetDouble("kp_scale", c.gains.kp_scale, Range::Between(0, 4));
  c.gains.kd_scale = g.GetDouble("kd_scale", c.gains.kd_scale, Range::Between(0, 4));
  c.gains.leg_kp_scale = g.GetDouble("leg_kp_scale", c.gains.leg_kp_scale, Range::Between(0, 10));
  c.gains.leg_kd_scale = g.GetDouble("leg_kd_scale", c.gains.leg_kd_scale, Range::Between(0, 10));

  const Config l = root.Section("limits", true);
  LimitConfig& b = c.limits;
  b.state_timeout_s = l.GetDouble("state_timeout_s", b.state_timeout_s, Range::Between(0.004, 2));
  b.target_margin = l.GetDouble("target_margin", b.target_margin, Range::Between(0, 0.5));
  b.soft_limit_margin =
      l.GetDouble("soft_limit_margin", b.soft_limit_margin, Range::Between(-0.2, 0.5));
  b.max_joint_velocity =
      l.GetDouble("max_joint_velocity", b.max_joint_velocity, Range::Between(0.1, 100));
  b.max_torque_fraction =
      l.GetDouble("max_torque_fraction", b.max_torque_fraction, Range::Between(0.05, 2));
  b.max_tilt = l.GetDouble("max_tilt", b.max_tilt, Range::Between(0.05, 3.2));
  b.max_angular_velocity =
      l.GetDouble("max_angular_velocity", b.max_angular_velocity, Range::Between(0.1, 100));
  root.CheckNoUnknownKeys();
  return c;
}

DeployConfig DeployConfig::Load(const std::string& path) {
  const std::string file = path.empty() ? ConfigPath("deploy/g1.yaml").string() : path;
  return FromConfig(Config::Load(file));
}

}  // namespace dart::deploy

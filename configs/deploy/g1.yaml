# dart deploy on a Unitree G1 (29 DoF): every bound of the state machine (docs/deploy.md has each
# key, the state machine and the safe first test). Flags override network.*; every key is
# optional (the defaults are these values) and an unknown key is an error.
network:
  domain: 0            # the robot's DDS domain (unitree_sdk2); unitree_mujoco / dart sim-bridge: 1
  interface: ""        # the robot-facing interface, e.g. enp3s0 (resolved to its IPv4 address)
  profile: default     # DDS profile when no interface is named (configs/dds/)
loop:
  rate_hz: 500         # LowCmd rate (unitree_sdk2's examples: every 2 ms)
  lock_memory: true    # mlockall; a warning when not permitted (ulimit -l, CAP_IPC_LOCK)
  fifo_priority: 0     # > 0: SCHED_FIFO priority of the loop thread (needs CAP_SYS_NICE)
  cpu: -1              # >= 0: pin the loop thread to this CPU
phases:
  wait_state_s: 10.0   # LowState with an advancing tick must arrive within this, else exit
  soft_start_s: 3.0    # measured pose -> the clip's first frame (unitree_sdk2's example: 3 s)
  hold_min_s: 1.0      # at least this long at the first frame before streaming starts
  hold_last_s: 2.0     # the last frame held after the clip
  damping_s: 2.0       # damping published before the deploy exits
  damping_kd: 8.0      # N m s / rad, kp 0 (unitree_rl_gym's damping)
gains:
  kp_scale: 1.0        # x the joint table's kp (configs/robots/g1_29dof_robot.xml, docs/robot.md)
  kd_scale: 1.0        # x the joint table's kd
  leg_kp_scale: 1.0    # further x on legs and waist (motors 0-14): in MuJoCo plain PD holds the
  leg_kd_scale: 1.0    #   G1 standing with kp x10, not with x1 or x3 (docs/deploy.md)
limits:                # any of these sends the robot to damping at once
  state_timeout_s: 0.05       # LowState older than this (its tick not advancing) is stale
  target_margin: 0.05         # rad: targets are clamped this far inside each joint's range
  soft_limit_margin: 0.02     # rad: a measured joint closer than this to its range's ends (< 0: beyond)
  max_joint_velocity: 10.0    # rad/s, any joint (SDK termination: 10)
  max_torque_fraction: 0.95   # |tau_est| beyond this fraction of the joint's effort limit
  max_tilt: 1.0               # rad between the pelvis z axis and the vertical (SDK: 1 rad)
  max_angular_velocity: 6.0   # rad/s, IMU gyroscope norm (SDK: 6)

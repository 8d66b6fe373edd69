# dart::deploy: streaming motions to the G1 over unitree_sdk2's low-level topics (rt/lowcmd,
# rt/lowstate): LowCmd_ construction, clip sources and their 500 Hz sampling, the pure state
# machine, the real-time loop helpers, the DDS runner, and the simulated G1 on the same topics
# (the sim bridge), and the tracking policy acting on the stream (policy_streamer.h).
# docs/deploy.md. deploy/systemd/ holds the services' systemd units.
dart_library(deploy
  SOURCES src/deploy_config.cc src/low_cmd.cc src/reference.cc src/state_machine.cc
          src/realtime.cc src/network.cc src/deploy_runner.cc src/sim_bridge.cc
          src/policy_streamer.cc
  DEPS dart::core dart::robot dart::motion dart::sim dart::dds dart::archive dart::policy
       dart::idl_unitree_hg dart::idl_deploy Threads::Threads
  PRIVATE_DEPS spdlog::spdlog fmt::fmt)

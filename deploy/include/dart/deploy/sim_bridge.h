// The simulated G1 on the robot's own topics (as unitree_mujoco's bridge): the project's MuJoCo
// scene (sim::Scene) steps in real time; at every physics step it applies
//   tau_j = clamp(tau + kp (q* - q) + kd (dq* - dq), +-effort)
// from the last valid LowCmd (mode 0 motors get no torque, nothing before the first command),
// and at rate_hz it publishes LowState_ (IMU from the pelvis, motor states with the applied
// torque as tau_est, tick = simulated ms, mode_machine 5 as the 29-DoF G1, the CRC). A LowCmd
// whose CRC is wrong is ignored and counted. Optional: unitree_mujoco's elastic band (a spring
// and damper pulling the torso towards an anchor), and a recording of what the robot did at
// 50 fps written as an npz rollout that `dart render` draws.
#pragma once

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "dart/dds/participant.h"
#include "dart/motion/clip.h"
#include "dart/sim/scene.h"

namespace dart::deploy {

struct ElasticBand {
  bool enabled = false;
  std::string body = "torso_link";  // where it pulls (unitree_mujoco: the torso)
  Eigen::Vector3d anchor{0, 0, 3};  // m, world (unitree_mujoco's point)
  double length = 0.0;              // m, rest length
  double stiffness = 200.0;         // N/m
  double damping = 100.0;           // N s/m
};

struct SimBridgeOptions {
  sim::SceneOptions scene;  // timestep = the evaluator's 0.005 s unless set
  double rate_hz = 500.0;   // LowState rate
  uint8_t mode_machine = 5;
  ElasticBand band;
  // Start at frame 0 of this clip (root, joints, velocities, box; Scene::SetState); null: the
  // default standing pose at rest.
  const motion::Clip* initial = nullptr;
  // Holds the robot in its initial state (physics not stepped, the tick still advancing with the
  // wall clock) until the first valid LowCmd: as if it were set down when the deploy starts,
  // instead of standing limp while the deploy discovers the bridge.
  bool hold_until_command = false;
  double duration_s = 0.0;       // > 0: stop after this much simulated time
  std::filesystem::path record;  // non-empty: write the rollout here at the end
  double record_fps = 50.0;
  // Called by the physics loop when a LowCmd is first applied, with the command's reserve words
  // (as its writer left them) and the monotonic seconds (MonotonicSeconds) of its arrival and of
  // the step that applies it: how benchmarks/deploy_bench.cc measures write-to-apply latency.
  std::function<void(const std::array<uint32_t, 4>& reserve, double arrival_s, double applied_s)>
      on_apply;
};

struct SimBridgeStats {
  uint64_t lowstate_published = 0;
  uint64_t lowcmd_received = 0, lowcmd_bad_crc = 0, lowcmd_applied = 0;
  uint64_t physics_steps = 0;
  int64_t late_cycles = 0;  // cycles whose physics could not keep up with the wall clock
  double sim_time = 0;      // s
  double held_s = 0;        // s of wall clock held before the first LowCmd (hold_until_command);
                            // tick = 1000 (held_s + simulated time)
  std::string sim_error;    // the simulation error that stopped it, if any
  // Wall-clock latency from a LowCmd's arrival to the first physics step applying it (max, s).
  double max_apply_latency_s = 0;
};

class SimBridge {
 public:
  SimBridge(std::shared_ptr<dds::Participant> participant, SimBridgeOptions options);
  ~SimBridge();
  SimBridge(const SimBridge&) = delete;
  SimBridge& operator=(const SimBridge&) = delete;

  // Runs until `stop` is set, the duration passed or the simulation failed; writes the
  // recording when asked. Throws dart::Error only for a recording that cannot be written.
  SimBridgeStats Run(const std::atomic<bool>& stop);
  // The recording so far (50 fps rollout clip).
  motion::Clip Recording() const;
  const sim::Scene& scene() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dart::deploy

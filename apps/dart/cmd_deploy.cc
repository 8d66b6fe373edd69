// dart deploy CLIP|RUN_DIR [--elite ID | --goal X,Y] --domain D --interface IF [--yes]: streams a
// clip to a G1 (or a simulated one) over rt/lowcmd / rt/lowstate; dart sim-bridge: the MuJoCo G1
// on the same topics. Thin fronts over dart::deploy (deploy/, docs/deploy.md); the same two
// commands are the standalone executables dart-deploy and dart-sim-bridge.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <memory>
#include <thread>

#include "cli_checks.h"
#include "commands.h"
#include "dart/core/config.h"
#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/dds/shutdown_signal.h"
#include "dart/deploy/deploy_runner.h"
#include "dart/deploy/network.h"
#include "dart/deploy/policy_streamer.h"
#include "dart/deploy/sim_bridge.h"
#include "dart/motion/clip_io.h"
#include "dart/policy/mlp_policy.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task_registry.h"
#include "dart/tracking/evaluation.h"

namespace dart::cli {
namespace {

struct DeployArgs {
  std::string source, config, interface, task, policy;
  std::optional<int64_t> elite;
  std::vector<double> goal;
  std::optional<int> domain;
  std::vector<std::string> sets;
  bool yes = false;
};

struct BridgeArgs {
  int domain = 1;
  std::string interface = "lo", task = "none", init, record;
  double timestep = 0.005, rate = 500, duration = 0;
  bool band = false, hold = false;
  std::vector<double> band_anchor;
  double band_length = 0, band_stiffness = 200, band_damping = 100;
};

void RunDeployCommand(const DeployArgs& a) {
  Config cfg = a.config.empty() ? Config::Load(ConfigPath("deploy/g1.yaml").string())
                                : Config::Load(a.config);
  for (const auto& s : a.sets) cfg.ApplyOverride(s);
  deploy::RunOptions options;
  options.config = deploy::DeployConfig::FromConfig(cfg);
  if (a.domain) options.config.network.domain = *a.domain;
  if (!a.interface.empty()) options.config.network.interface = a.interface;
  options.auto_confirm = a.yes;
  options.stdin_confirm = !a.yes;
  if (a.yes && options.config.network.domain == 0) {
    Fail(
        "--yes is refused on domain 0 (the robot's): confirm at the robot (Enter or "
        "DEPLOY_CONFIRM on {})",
        deploy::kCommandTopic);
  }
  deploy::ClipSource source;
  source.path = a.source;
  source.elite = a.elite;
  source.goal = a.goal;
  source.task = a.task;
  const deploy::LoadedClip loaded = deploy::LoadClipSource(source);
  const robot::RobotModel robot = robot::RobotModel::Load();
  const deploy::JointReference reference(loaded.clip, robot.joints(),
                                         options.config.limits.target_margin);
  spdlog::info(
      "deploy: {}: {} frames at {} fps ({:.2f} s){}", loaded.description, reference.frames(),
      loaded.clip.fps, reference.duration(),
      reference.clamped_frames() > 0
          ? fmt::format(", {} frames clamped into the soft limits", reference.clamped_frames())
          : "");
  spdlog::info(
      "deploy: domain {}, interface {}; {}", options.config.network.domain,
      options.config.network.interface.empty() ? "(all)" : options.config.network.interface,
      a.yes ? "--yes answers the confirmations"
            : "press Enter (or publish DEPLOY_CONFIRM) to leave zero torque, again to "
              "start");
  if (!a.policy.empty()) {
    options.policy = std::make_shared<deploy::PolicyStreamer>(policy::MlpPolicy::Load(a.policy),
                                                              loaded.clip, robot.model());
    spdlog::info("deploy: streaming with the policy {} ({}, stage {}, {} iterations) at 50 Hz",
                 a.policy, policy::ToString(options.policy->policy().observation_set()),
                 options.policy->policy().stage, options.policy->policy().iterations);
  }
  dds::ShutdownSignal::Install();
  const deploy::RunResult r = deploy::RunDeploy(reference, robot.joints(), options);
  fmt::print(
      "deploy: {} cycles, {} LowCmds, {} LowStates ({} with a bad CRC dropped), {} "
      "missed deadlines, latest wake-up {:.0f} us\n",
      r.cycles, r.published, r.lowstate_received, r.lowstate_bad_crc, r.overruns,
      r.max_latency_ns / 1e3);
  if (r.faulted) {
    std::string why = "unknown";
    for (const auto& t : r.transitions) {
      if (t.fault) {
        why = t.reason.data();
        break;
      }
    }
    Fail("deploy ended in damping after a fault: {}", why);
  }
}

void RunBridgeCommand(const BridgeArgs& a) {
  deploy::SimBridgeOptions options;
  options.scene.timestep = a.timestep;
  options.rate_hz = a.rate;
  options.duration_s = a.duration;
  options.hold_until_command = a.hold;
  options.record = a.record;
  options.band.enabled = a.band;
  if (!a.band_anchor.empty()) {
    options.band.anchor = Eigen::Vector3d(a.band_anchor[0], a.band_anchor[1], a.band_anchor[2]);
  }
  options.band.length = a.band_length;
  options.band.stiffness = a.band_stiffness;
  options.band.damping = a.band_damping;
  motion::Clip initial;
  if (!a.init.empty()) {
    initial = motion::ReadClip(a.init);
    options.initial = &initial;
  }
  const std::unique_ptr<tasks::Task> task = tasks::LoadTask(a.task);
  options.scene.with_box = task->has_box();
  if (task->has_box()) {
    if (a.init.empty()) Fail("sim-bridge: task {} has a box: --init CLIP places it", a.task);
    const tasks::BoxSpec box = tracking::ResolveBox(*task, initial, {});
    options.scene.box_size = box.size;
    options.scene.box_mass = box.mass;
    options.scene.box_friction = box.friction;
  }
  deploy::NetworkConfig network;
  network.domain = a.domain;
  network.interface = a.interface;
  auto participant = deploy::MakeParticipant(network, "dart-sim-bridge");
  deploy::SimBridge bridge(participant, options);
  spdlog::info("sim-bridge: G1 on domain {}, interface {}, physics dt {} s, LowState at {} Hz{}",
               a.domain, a.interface, a.timestep, a.rate, a.band ? ", elastic band" : "");
  dds::ShutdownSignal::Install();
  std::atomic<bool> stop{false};
  std::thread watcher([&stop] {
    while (!stop.load() && !dds::ShutdownSignal::WaitFor(std::chrono::milliseconds(50))) {
    }
    stop.store(true);
  });
  const deploy::SimBridgeStats s = bridge.Run(stop);
  stop.store(true);
  watcher.join();
  fmt::print(
      "sim-bridge: {:.2f} simulated s, {} LowStates, {} LowCmds ({} applied, {} with a bad "
      "CRC ignored), {} late cycles, latest apply {:.2f} ms{}\n",
      s.sim_time, s.lowstate_published, s.lowcmd_received, s.lowcmd_applied, s.lowcmd_bad_crc,
      s.late_cycles, s.max_apply_latency_s * 1e3,
      s.sim_error.empty() ? "" : "; stopped: " + s.sim_error);
}

}  // namespace

void AddDeployCommands(CLI::App& app) {
  auto* d = app.add_subcommand("deploy",
                               "Stream a clip or an elite to a G1 over rt/lowcmd (docs/deploy.md)");
  auto a = std::make_shared<DeployArgs>();
  d->add_option("source", a->source, "A clip (.npz, .csv) or a run folder (archive.sqlite)")
      ->required();
  d->add_option("--elite", a->elite, "Elite id of the run's archive");
  d->add_option("--goal", a->goal, "The best elite nearest this goal, e.g. 1.0,0.5")
      ->delimiter(',');
  d->add_option("--task", a->task, "Only elites of this task (with --goal)");
  d->add_option("--config", a->config, "Deploy YAML (default configs/deploy/g1.yaml)");
  d->add_option("--policy", a->policy,
                "Stream with this tracking policy (.npz, no_state_estimation) acting at 50 Hz on "
                "the clip, at its own gains, instead of the clip's joint targets")
      ->check(CLI::ExistingFile);
  d->add_option("--set", a->sets, "Override a key, e.g. --set phases.soft_start_s=5");
  d->add_option("--domain", a->domain, "DDS domain (robot 0, simulation 1)")
      ->check(Between(0, 232));
  d->add_option("--interface", a->interface, "Network interface to the robot (e.g. enp3s0, lo)");
  d->add_flag("--yes", a->yes,
              "Answer the operator confirmations (simulation only; refused on "
              "domain 0)");
  d->callback([a] { RunDeployCommand(*a); });

  auto* b = app.add_subcommand("sim-bridge",
                               "The MuJoCo G1 on rt/lowcmd / rt/lowstate (as unitree_mujoco)");
  auto ba = std::make_shared<BridgeArgs>();
  b->add_option("--domain", ba->domain, "DDS domain")
      ->capture_default_str()
      ->check(Between(0, 232));
  b->add_option("--interface", ba->interface, "Network interface")->capture_default_str();
  b->add_option("--task", ba->task, "Task whose box is in the scene")->capture_default_str();
  b->add_option("--init", ba->init, "Start at frame 0 of this clip (default: standing)");
  b->add_option("--timestep", ba->timestep, "Physics step (s)")
      ->capture_default_str()
      ->check(Between(1e-4, 0.01, "s"));
  b->add_option("--rate", ba->rate, "LowState rate (Hz)")
      ->capture_default_str()
      ->check(Between(10, 2000, "Hz"));
  b->add_option("--duration", ba->duration, "Stop after this much simulated time (0: SIGINT)")
      ->check(Between(0, 1e6, "s"));
  b->add_option("--record", ba->record, "Write what the robot did as an npz rollout");
  b->add_flag("--hold-until-lowcmd", ba->hold,
              "Hold the initial state (no physics, tick advancing) until the first LowCmd");
  b->add_flag("--elastic-band", ba->band, "Hang the pelvis from unitree_mujoco's elastic band");
  b->add_option("--band-anchor", ba->band_anchor, "Band anchor x y z (m)")->expected(3);
  b->add_option("--band-length", ba->band_length, "Band rest length (m)")
      ->check(Between(0, 10, "m"));
  b->add_option("--band-stiffness", ba->band_stiffness, "N/m")->check(Between(0, 1e5));
  b->add_option("--band-damping", ba->band_damping, "N s/m")->check(Between(0, 1e4));
  b->callback([ba] { RunBridgeCommand(*ba); });
}

}  // namespace dart::cli

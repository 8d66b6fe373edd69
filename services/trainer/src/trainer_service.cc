#include "dart/trainer/trainer_service.h"

#include <fmt/format.h>

#include <chrono>
#include <functional>
#include <regex>

#include "dart/archive/archive.h"
#include "dart/core/config.h"
#include "dart/core/error.h"
#include "dart/core/log.h"
#include "dart/dds/topics.h"
#include "dart/generator/allocator.h"
#include "dart/generator/generator.h"
#include "dart/motion/features.h"
#include "dart/policy/mlp_policy.h"
#include "dart/report/run_report.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task_registry.h"
#include "dart/tracking/policy_tracker.h"
#include "dart/trainer/training_set.h"
#include "dart/wire/model_message.h"

namespace dart::trainer {
namespace fs = std::filesystem;

std::optional<std::pair<uint32_t, fs::path>> LatestCheckpoint(const fs::path& dir,
                                                              const std::string& prefix,
                                                              const std::string& ext) {
  std::optional<std::pair<uint32_t, fs::path>> best;
  if (!fs::is_directory(dir)) return best;
  auto escaped = [](const std::string& text) {
    return std::regex_replace(text, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)");
  };
  const std::regex name(escaped(prefix) + "_v([0-9]{1,9})" + escaped(ext));
  for (const auto& e : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string file = e.path().filename().string();
    if (!e.is_regular_file() || !std::regex_match(file, m, name)) continue;
    const auto v = static_cast<uint32_t>(std::stoul(m[1].str()));
    if (!best || v > best->first) best = std::make_pair(v, e.path());
  }
  return best;
}

namespace {

// The policy the run starts from: the `checkpoint:` of its tracker options, as the tracker reads
// it.
fs::path InitialPolicy(const std::string& tracker_config) {
  return tracking::PolicyTrackerOptions::FromConfig(
             Config::Parse(tracker_config, "eval.tracker_options"))
      .checkpoint;
}

// A checkpoint file as the ModelUpdate that carries it (its bytes and SHA-256).
dart::msg::ModelUpdate CheckpointUpdate(dart::msg::ModelKind kind, uint32_t version,
                                        const std::string& format, const fs::path& file) {
  dart::msg::ModelUpdate u;
  u.kind(kind);
  u.version(version);
  u.format(format);
  wire::SetModelBytes(file, u);
  return u;
}

// Writes <dir>/<prefix>_v<version><ext> through `save` (to a .part file first, then renamed, so
// that LatestCheckpoint never sees half a file).
fs::path SaveVersioned(const fs::path& dir, const std::string& prefix, const std::string& ext,
                       uint32_t version, const std::function<void(const fs::path&)>& save) {
  const fs::path file = dir / fmt::format("{}_v{}{}", prefix, version, ext);
  const fs::path part = dir / fmt::format("{}_v{}.part{}", prefix, version, ext);
  save(part);
  fs::rename(part, file);
  return file;
}

// "4 rollouts", "4 references", "3 references and 1 rollouts" (the last: imported elites).
std::string ClipsText(const TrainingSet& set) {
  const int64_t rollouts = static_cast<int64_t>(set.clips.size()) - set.references;
  if (set.references == 0) return fmt::format("{} rollouts", rollouts);
  if (rollouts == 0) return fmt::format("{} references", set.references);
  return fmt::format("{} references and {} rollouts", set.references, rollouts);
}

}  // namespace

TrainerService::TrainerService(dds::ServiceOptions service, TrainerOptions options)
    : Service(std::move(service)), options_(std::move(options)) {
  if (options_.max_per_bin < 1) Fail("trainer {}: max_per_bin must be >= 1", id());
  options_.generator.Validate();
  // The allocator settings of the generator commands (docs/generator.md "Speed"), for the
  // process this trainer trains in; before its first tensor.
  const std::string malloc = generator::TuneMallocForTensors();
  if (!malloc.empty()) spdlog::debug("trainer {}: malloc {}", id(), malloc);
}

TrainerService::~TrainerService() { Shutdown(); }

void TrainerService::OnConfigure() {
  fs::create_directories(options_.run_dir / "checkpoints");
  models_ = std::make_unique<dds::Publisher<dart::msg::ModelUpdatePubSubType>>(
      participant_ptr(), dds::topics::kModels, dds::TopicClass::kModels);
  RepublishLatest();
}

// A restarted run: the latest checkpoints go out again for generators and evaluators that start
// later.
void TrainerService::RepublishLatest() {
  const fs::path dir = options_.run_dir / "checkpoints";
  auto republish = [&](dart::msg::ModelUpdate u, const fs::path& file) {
    u.run_name(options_.run_name);
    u.created_ns(dds::NowNs());
    u.note("republished at start: " + file.filename().string());
    Publish(u);
  };
  if (auto latest = LatestCheckpoint(dir, "policy", ".npz");
      latest && options_.tracker == "policy") {
    republish(CheckpointUpdate(dart::msg::ModelKind::MODEL_TRACKER, latest->first, "dart-policy",
                               latest->second),
              latest->second);
  }
  if (auto latest = LatestCheckpoint(dir)) {
    dart::msg::ModelUpdate u = CheckpointUpdate(dart::msg::ModelKind::MODEL_GENERATOR,
                                                latest->first, "dart-generator", latest->second);
    u.task(generator::Generator::Load(latest->second).task_name());
    republish(u, latest->second);
    SetMessage(fmt::format("latest model version {}", latest->first));
  }
}

void TrainerService::OnActivate() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = false;
  }
  worker_ = std::thread([this] { Work(); });
  dds::Subscriber<dart::msg::TrainRequestPubSubType>::Callbacks cb;
  cb.on_sample = [this](const dart::msg::TrainRequest& r, const dds::fdds::SampleInfo&) {
    if (r.run_name() != options_.run_name) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!seen_.insert(r.request_id()).second) return;
      queue_.push_back(r);
    }
    cv_.notify_all();
  };
  requests_ = std::make_unique<dds::Subscriber<dart::msg::TrainRequestPubSubType>>(
      participant_ptr(), dds::topics::kTrainRequests, dds::TopicClass::kGoals, cb);
}

void TrainerService::Work() {
  while (true) {
    dart::msg::TrainRequest request;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      request = queue_.front();
      queue_.pop_front();
    }
    const auto start = std::chrono::steady_clock::now();
    dart::msg::ModelUpdate update;
    try {
      update = request.kind() == dart::msg::ModelKind::MODEL_GENERATOR ? TrainGenerator(request)
                                                                       : TrainTracker(request);
    } catch (const std::exception& e) {
      update = dart::msg::ModelUpdate();
      update.kind(request.kind());
      update.error(e.what());
      Count("errors");
      spdlog::error("trainer {}: request {}: {}", id(), request.request_id(), e.what());
    }
    update.run_name(request.run_name());
    update.task(request.task());
    update.request_id(request.request_id());
    update.generation(request.generation());
    update.iteration(request.iteration());
    update.created_ns(dds::NowNs());
    Count("train_ms", static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                                std::chrono::steady_clock::now() - start)
                                                .count()));
    Publish(update);
  }
}

dart::msg::ModelUpdate TrainerService::TrainGenerator(const dart::msg::TrainRequest& request) {
  const std::unique_ptr<tasks::Task> task = tasks::LoadTask(request.task());
  const archive::Archive archive = archive::Archive::Open(report::ArchivePath(options_.run_dir));
  const TrainingSet set =
      SelectTrainingSet(archive, task->name(), options_.max_per_bin, options_.generator_clips);
  const fs::path dir = options_.run_dir / "checkpoints";
  const auto latest = LatestCheckpoint(dir);
  const int steps = std::max<int>(1, static_cast<int>(request.steps()));
  std::unique_ptr<generator::Generator> gen;
  if (request.fresh() || !latest) {
    generator::GeneratorOptions o = options_.generator;
    o.train.steps = steps;
    const robot::RobotModel robot = robot::RobotModel::Load();
    gen = std::make_unique<generator::Generator>(
        o, motion::FrameFeatures::FromJointTable(robot.joints(), task->has_box()), *task);
  } else {
    gen = std::make_unique<generator::Generator>(generator::Generator::Load(latest->second));
    if (gen->task_name() != task->name()) {
      Fail("{} was trained for task {}, not {}", latest->second.string(), gen->task_name(),
           task->name());
    }
    gen->SetTrainSteps(steps);
  }
  const std::string clips = ClipsText(set);
  spdlog::info("trainer {}: {} the {} generator on {} ({} elites in {} bins), {} steps", id(),
               request.fresh() || !latest ? "pretraining" : "retraining", task->name(), clips,
               set.elites, set.bins, steps);
  const generator::TrainReport report = gen->Train(set.clips, *task);
  const uint32_t version = latest ? latest->first + 1 : 1;
  const fs::path file = SaveVersioned(dir, "generator", ".pt", version,
                                      [&](const fs::path& part) { gen->Save(part); });
  dart::msg::ModelUpdate u =
      CheckpointUpdate(dart::msg::ModelKind::MODEL_GENERATOR, version, "dart-generator", file);
  u.note(
      fmt::format("{} of {} elites in {} bins (at most {} per bin), {} steps{}, loss "
                  "{:.4g} -> {:.4g}, {:.1f} s",
                  clips, set.elites, set.bins, options_.max_per_bin, steps,
                  request.fresh() || !latest ? " from scratch"
                                             : " from version " + std::to_string(latest->first),
                  report.first_loss, report.last_loss, report.seconds));
  Count("generator_trainings");
  SetMessage(fmt::format("model version {}: {}", version, u.note()));
  spdlog::info("trainer {}: version {}: {}", id(), version, u.note());
  return u;
}

dart::msg::ModelUpdate TrainerService::TrainTracker(const dart::msg::TrainRequest& request) {
  if (options_.tracker != "policy") {
    dart::msg::ModelUpdate u;
    u.kind(dart::msg::ModelKind::MODEL_TRACKER);
    u.version(0);
    u.format("none");
    u.note(fmt::format(
        "tracker training skipped (generation {}): the {} tracker has no trainable parameters",
        request.generation(), options_.tracker));
    Count("tracker_skipped");
    spdlog::info("trainer {}: {}", id(), u.note());
    return u;
  }
  const std::shared_ptr<const tasks::Task> task = tasks::LoadTask(request.task());
  const archive::Archive archive = archive::Archive::Open(report::ArchivePath(options_.run_dir));
  const TrainingSet set = SelectTrainingSet(archive, task->name(), options_.max_per_bin);
  const fs::path dir = options_.run_dir / "checkpoints";
  const auto latest = LatestCheckpoint(dir, "policy", ".npz");
  const fs::path from = latest ? latest->second : InitialPolicy(options_.tracker_config);
  policy::MlpPolicy policy = policy::MlpPolicy::Load(from);
  const int64_t rounds_before = policy.iterations;
  std::vector<policy_train::TrainingClip> clips;
  for (size_t i = 0; i < set.clips.size(); ++i) {
    clips.push_back(policy_train::TaskTrainingClip(fmt::format("elite {}", set.elite_ids[i]),
                                                   set.clips[i], task));
  }
  spdlog::info("trainer {}: retraining the policy ({}) on {} rollouts, {} DAgger rounds", id(),
               from.filename().string(), clips.size(), options_.dagger.rounds);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<policy_train::DaggerRound> rows =
      policy_train::TrainDagger(policy, clips, options_.dagger);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const uint32_t version = latest ? latest->first + 1 : 1;
  const fs::path file = SaveVersioned(dir, "policy", ".npz", version,
                                      [&](const fs::path& part) { policy.Save(part); });
  dart::msg::ModelUpdate u =
      CheckpointUpdate(dart::msg::ModelKind::MODEL_TRACKER, version, "dart-policy", file);
  const policy_train::DaggerRound& last = rows.back();
  u.note(fmt::format(
      "{} DAgger rounds on {} rollouts of {} elites in {} bins, from {} ({} rounds before): "
      "{}/{} episodes to the end in the last round, loss {:.4g}, {:.1f} s",
      rows.size(), clips.size(), set.elites, set.bins, from.filename().string(), rounds_before,
      last.to_end, last.episodes, last.loss, seconds));
  Count("tracker_trainings");
  SetMessage(fmt::format("policy version {}: {}", version, u.note()));
  spdlog::info("trainer {}: policy version {}: {}", id(), version, u.note());
  return u;
}

void TrainerService::Publish(const dart::msg::ModelUpdate& update) {
  try {
    models_->Write(update);
  } catch (const Error& e) {
    spdlog::error("trainer {}: {}", id(), e.what());
  }
}

void TrainerService::OnDeactivate() {
  requests_.reset();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void TrainerService::OnShutdown() {
  if (worker_.joinable()) OnDeactivate();
  if (models_) models_->WaitForAcknowledgments(std::chrono::milliseconds(2000));
  models_.reset();
}

}  // namespace dart::trainer

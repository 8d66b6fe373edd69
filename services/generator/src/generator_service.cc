#include "dart/generator_service/generator_service.h"

#include <fmt/format.h>

#include <chrono>
#include <nlohmann/json.hpp>

#include "dart/core/error.h"
#include "dart/core/log.h"
#include "dart/dds/topics.h"
#include "dart/generator/allocator.h"
#include "dart/tasks/task_registry.h"
#include "dart/wire/clip_message.h"
#include "dart/wire/model_message.h"
#include "dart/wire/result_message.h"

namespace dart::generator_service {

uint64_t CandidateSeed(uint64_t seed, const std::string& job_id) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  for (const unsigned char c : job_id) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h ^ (seed * 0x9E3779B97F4A7C15ull);
}

GeneratorService::GeneratorService(dds::ServiceOptions service, GeneratorServiceOptions options)
    : Service(std::move(service)), options_(std::move(options)) {
  generator::TuneMallocForTensors();  // as the trainer does (docs/generator.md "Speed")
  if (options_.batch < 1 || options_.batch > 4096) {
    Fail("generator service {}: batch {} must be in [1, 4096]", id(), options_.batch);
  }
}

GeneratorService::~GeneratorService() { Shutdown(); }

uint32_t GeneratorService::model_version() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return version_;
}

void GeneratorService::OnConfigure() {
  if (!options_.checkpoint.empty()) {
    generator_ = std::make_shared<const generator::Generator>(
        generator::Generator::Load(options_.checkpoint));
    have_model_ = true;
    SetMessage(fmt::format("model {} (version 0)", options_.checkpoint.string()));
  }
  candidates_ = std::make_unique<dds::Publisher<dart::msg::EvalJobPubSubType>>(
      participant_ptr(), dds::topics::kCandidates, dds::TopicClass::kWork);
}

void GeneratorService::OnActivate() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = false;
  }
  worker_ = std::thread([this] { Work(); });
  dds::Subscriber<dart::msg::ModelUpdatePubSubType>::Callbacks mcb;
  mcb.on_sample = [this](const dart::msg::ModelUpdate& m, const dds::fdds::SampleInfo&) {
    OnModel(m);
  };
  models_ = std::make_unique<dds::Subscriber<dart::msg::ModelUpdatePubSubType>>(
      participant_ptr(), dds::topics::kModels, dds::TopicClass::kModels, mcb);
  dds::Subscriber<dart::msg::GoalBatchPubSubType>::Callbacks gcb;
  gcb.on_sample = [this](const dart::msg::GoalBatch& b, const dds::fdds::SampleInfo&) {
    if (b.run_name() != options_.run_name || !b.error().empty()) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      batches_.push_back(b);
    }
    cv_.notify_all();
  };
  goals_ = std::make_unique<dds::Subscriber<dart::msg::GoalBatchPubSubType>>(
      participant_ptr(), dds::topics::kGoals, dds::TopicClass::kGoals, gcb);
}

void GeneratorService::OnModel(const dart::msg::ModelUpdate& update) {
  if (update.kind() != dart::msg::ModelKind::MODEL_GENERATOR || update.version() == 0 ||
      !update.error().empty() || update.run_name() != options_.run_name) {
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (have_model_ && update.version() <= version_) return;
  }
  try {
    const std::filesystem::path file =
        options_.work_dir / fmt::format("generator_v{}.pt", update.version());
    wire::WriteVerifiedModel(update, file);
    auto gen = std::make_shared<const generator::Generator>(generator::Generator::Load(file));
    {
      std::lock_guard<std::mutex> lock(mutex_);
      generator_ = std::move(gen);
      version_ = update.version();
      have_model_ = true;
    }
    Count("models_loaded");
    SetMessage(fmt::format("model version {} ({} bytes, sha256 {})", update.version(),
                           update.bytes().size(), update.sha256().to_string().substr(0, 12)));
    spdlog::info("generator {}: loaded model version {} ({} bytes)", id(), update.version(),
                 update.bytes().size());
  } catch (const std::exception& e) {
    spdlog::error("generator {}: model update {} rejected: {}", id(), update.version(), e.what());
    SetMessage(fmt::format("model update {} rejected: {}", update.version(), e.what()));
  }
  cv_.notify_all();
}

void GeneratorService::Work() {
  while (true) {
    dart::msg::GoalBatch batch;
    std::shared_ptr<const generator::Generator> gen;
    uint32_t version = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      // A batch waits for the model version it asks for.
      cv_.wait(lock, [this] {
        return stop_ || (!batches_.empty() && have_model_ &&
                         version_ >= batches_.front().generator_version());
      });
      if (stop_) return;
      batch = std::move(batches_.front());
      batches_.pop_front();
      gen = generator_;
      version = version_;
    }
    Generate(batch, *gen, version);
    Count("batches");
  }
}

void GeneratorService::Generate(const dart::msg::GoalBatch& batch, const generator::Generator& gen,
                                uint32_t version) {
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<tasks::Task> task;
  std::string task_error;
  try {
    task = tasks::LoadTask(batch.task());
    if (gen.task_name() != task->name()) {
      Fail("the model (version {}) was trained for task {}, not {}", version, gen.task_name(),
           task->name());
    }
    if (gen.start_frames().empty()) Fail("the model (version {}) has no start frames", version);
  } catch (const std::exception& e) {
    task_error = e.what();
  }
  const auto& goals = batch.goals();
  for (size_t first = 0; first < goals.size(); first += static_cast<size_t>(options_.batch)) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stop_) return;
    }
    const size_t count = std::min(goals.size() - first, static_cast<size_t>(options_.batch));
    std::vector<std::string> ids;
    std::vector<curriculum::SampledGoal> sampled;
    std::vector<Eigen::VectorXd> targets;
    std::vector<motion::Clip> starts;
    std::vector<uint64_t> seeds;
    std::string error = task_error;
    for (size_t i = first; i < first + count; ++i) {
      ids.push_back(fmt::format("{}/c{:04d}", batch.job_prefix(), i));
      seeds.push_back(CandidateSeed(options_.seed, ids.back()));
      try {
        sampled.push_back(wire::GoalFromMessage(goals[i], task ? task->dims() : 0, ids.back()));
      } catch (const std::exception& e) {
        if (error.empty()) error = e.what();
        sampled.emplace_back();
      }
      targets.push_back(sampled.back().goal);
      if (task) starts.push_back(gen.start_frames()[i % gen.start_frames().size()]);
    }
    std::vector<motion::Clip> clips;
    if (error.empty()) {
      try {
        clips = gen.GenerateBatch(*task, targets, starts, seeds);
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    for (size_t k = 0; k < count; ++k) {
      dart::msg::EvalJob job;
      job.job_id(ids[k]);
      job.run_name(batch.run_name());
      job.task(batch.task());
      job.generator_version(version);
      job.generation(batch.generation());
      job.iteration(batch.iteration());
      job.goal(goals[first + k].goal());
      job.zone(goals[first + k].zone());
      job.source(dart::msg::ClipSource::SOURCE_GENERATED);
      job.issued_ns(dds::NowNs());
      if (error.empty()) {
        job.clip(wire::ToMessage(clips[k]));
      } else {
        job.clip().metadata_json(nlohmann::json{{"error", "generator: " + error}}.dump());
      }
      try {
        candidates_->Write(job);
        Count("candidates");
      } catch (const Error& e) {
        spdlog::error("generator {}: {}", id(), e.what());
      }
    }
    if (!error.empty()) {
      spdlog::error("generator {}: candidates {}..{} not generated: {}", id(), ids.front(),
                    ids.back(), error);
    }
  }
  Count("generation_ms",
        static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                  std::chrono::steady_clock::now() - start)
                                  .count()));
}

void GeneratorService::OnDeactivate() {
  goals_.reset();
  models_.reset();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void GeneratorService::OnShutdown() {
  if (worker_.joinable()) OnDeactivate();
  candidates_.reset();
}

}  // namespace dart::generator_service

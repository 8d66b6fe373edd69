#include "dart/evaluator/evaluator_service.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>

#include "dart/core/error.h"
#include "dart/core/log.h"
#include "dart/dds/topics.h"
#include "dart/evaluator/job_evaluation.h"
#include "dart/policy/mlp_policy.h"
#include "dart/wire/model_message.h"

namespace dart::evaluator {
namespace {

// A service id or run name as one path component.
std::string SafeName(const std::string& name) {
  std::string out = name;
  for (char& c : out) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  }
  return out;
}

}  // namespace

EvaluatorService::EvaluatorService(dds::ServiceOptions service, EvaluatorOptions options)
    : Service(std::move(service)), options_(std::move(options)) {
  workers_ = options_.workers > 0
                 ? options_.workers
                 : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  if (workers_ > 1024) Fail("evaluator {}: {} workers is too many (at most 1024)", id(), workers_);
  if (options_.work_dir.empty()) {
    own_work_dir_ = true;
    options_.work_dir = std::filesystem::temp_directory_path() /
                        fmt::format("dart-evaluator-{}-{}", getpid(), SafeName(id()));
  }
}

EvaluatorService::~EvaluatorService() { Shutdown(); }

void EvaluatorService::OnConfigure() {
  // Fail now on a bad fitness or robot file, before taking jobs.
  JobEvaluator probe(options_.fitness_config, options_.robot_model);
  results_ = std::make_unique<dds::Publisher<dart::msg::EvalResultPubSubType>>(
      participant_ptr(), dds::topics::kEvalResults, dds::TopicClass::kWork);
  UpdateSlots();
}

void EvaluatorService::UpdateSlots() {
  SetSlots(static_cast<uint32_t>(workers_ - busy_), static_cast<uint32_t>(busy_));
}

void EvaluatorService::OnActivate() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = false;
  }
  for (int i = 0; i < workers_; ++i) threads_.emplace_back([this, i] { Work(i); });
  dds::Subscriber<dart::msg::EvalJobPubSubType>::Callbacks cb;
  cb.on_sample = [this](const dart::msg::EvalJob& job, const dds::fdds::SampleInfo&) {
    OnJob(job);
  };
  jobs_ = std::make_unique<dds::Subscriber<dart::msg::EvalJobPubSubType>>(
      participant_ptr(), dds::topics::kEvalJobs, dds::TopicClass::kWork, cb);
  dds::Subscriber<dart::msg::ModelUpdatePubSubType>::Callbacks mcb;
  mcb.on_sample = [this](const dart::msg::ModelUpdate& m, const dds::fdds::SampleInfo&) {
    OnModel(m);
  };
  models_ = std::make_unique<dds::Subscriber<dart::msg::ModelUpdatePubSubType>>(
      participant_ptr(), dds::topics::kModels, dds::TopicClass::kModels, mcb);
}

void EvaluatorService::OnModel(const dart::msg::ModelUpdate& update) {
  if (update.kind() != dart::msg::ModelKind::MODEL_TRACKER || update.version() == 0 ||
      !update.error().empty() || update.format() != "dart-policy") {
    return;
  }
  const std::pair<std::string, uint32_t> key{update.run_name(), update.version()};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (policies_.count(key) > 0) return;
  }
  try {
    const std::filesystem::path file = options_.work_dir / SafeName(update.run_name()) /
                                       fmt::format("policy_v{}.npz", update.version());
    wire::WriteVerifiedModel(update, file);
    policy::MlpPolicy::Load(file);  // a policy this dart reads, before a job names it
    {
      std::lock_guard<std::mutex> lock(mutex_);
      policies_[key] = file;
    }
    Count("models_loaded");
    SetMessage(fmt::format("policy version {} of run {} ({} bytes, sha256 {})", update.version(),
                           update.run_name(), update.bytes().size(),
                           update.sha256().to_string().substr(0, 12)));
    spdlog::info("evaluator {}: policy version {} of run {} ({} bytes)", id(), update.version(),
                 update.run_name(), update.bytes().size());
  } catch (const std::exception& e) {
    spdlog::error("evaluator {}: policy update {} rejected: {}", id(), update.version(), e.what());
    SetMessage(fmt::format("policy update {} rejected: {}", update.version(), e.what()));
  }
  models_cv_.notify_all();
}

TrackerModel EvaluatorService::ModelFor(const dart::msg::EvalJob& job) {
  TrackerModel m;
  if (job.tracker() != "policy" || job.tracker_version() == 0) return m;
  const std::pair<std::string, uint32_t> key{job.run_name(), job.tracker_version()};
  std::unique_lock<std::mutex> lock(mutex_);
  models_cv_.wait_for(lock, std::chrono::duration<double>(options_.model_wait_s),
                      [&] { return stop_ || policies_.count(key) > 0; });
  if (const auto it = policies_.find(key); it != policies_.end()) {
    m.checkpoint = it->second.string();
  } else {
    m.error =
        fmt::format("policy version {} of run {} did not arrive on dart/models within {:.0f} s",
                    job.tracker_version(), job.run_name(), options_.model_wait_s);
  }
  return m;
}

void EvaluatorService::OnJob(const dart::msg::EvalJob& job) {
  if (job.worker_id() != id()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!seen_.emplace(job.job_id(), job.attempt()).second) return;
    queue_.push_back(job);
  }
  Count("jobs_received");
  cv_.notify_one();
}

void EvaluatorService::Work(int index) {
  std::unique_ptr<JobEvaluator> evaluator;
  try {
    evaluator = std::make_unique<JobEvaluator>(options_.fitness_config, options_.robot_model);
  } catch (const std::exception& e) {
    spdlog::error("evaluator {} worker {}: {}", id(), index, e.what());
    SetMessage(e.what());
    return;
  }
  while (true) {
    dart::msg::EvalJob job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      ++busy_;
      UpdateSlots();
    }
    const auto start = std::chrono::steady_clock::now();
    const dart::msg::EvalResult result = evaluator->Evaluate(job, id(), ModelFor(job));
    const auto busy_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                             std::chrono::steady_clock::now() - start)
                             .count();
    if (!result.error().empty()) {
      Count("errors");
      spdlog::warn("evaluator {}: job {}: {}", id(), result.job_id(), result.error());
    }
    if (!result.rollout().empty()) Count("elite_candidates");
    Count("rollout_ms", static_cast<uint64_t>(result.tracked_duration_s() * 1000.0));
    Count("busy_ms", static_cast<uint64_t>(busy_ms));
    try {
      results_->Write(result);
      Count("results_sent");
    } catch (const Error& e) {
      spdlog::error("evaluator {}: {}", id(), e.what());
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --busy_;
      UpdateSlots();
    }
  }
}

void EvaluatorService::OnDeactivate() {
  jobs_.reset();
  models_.reset();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    queue_.clear();
  }
  cv_.notify_all();
  models_cv_.notify_all();
  for (auto& t : threads_) t.join();
  threads_.clear();
}

void EvaluatorService::OnShutdown() {
  if (!threads_.empty()) OnDeactivate();
  results_.reset();
  if (own_work_dir_) {
    std::error_code ec;
    std::filesystem::remove_all(options_.work_dir, ec);
  }
}

}  // namespace dart::evaluator

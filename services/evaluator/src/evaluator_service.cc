#include "dart/evaluator/evaluator_service.h"

#include <algorithm>
#include <chrono>

#include "dart/core/error.h"
#include "dart/core/log.h"
#include "dart/dds/topics.h"
#include "dart/evaluator/job_evaluation.h"

namespace dart::evaluator {

EvaluatorService::EvaluatorService(dds::ServiceOptions service, EvaluatorOptions options)
    : Service(std::move(service)), options_(std::move(options)) {
  workers_ = options_.workers > 0
                 ? options_.workers
                 : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  if (workers_ > 1024) Fail("evaluator {}: {} workers is too many (at most 1024)", id(), workers_);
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
    const dart::msg::EvalResult result = evaluator->Evaluate(job, id());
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
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    queue_.clear();
  }
  cv_.notify_all();
  for (auto& t : threads_) t.join();
  threads_.clear();
}

void EvaluatorService::OnShutdown() {
  if (!threads_.empty()) OnDeactivate();
  results_.reset();
}

}  // namespace dart::evaluator

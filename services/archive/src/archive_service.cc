#include "dart/archive_service/archive_service.h"

#include <fmt/format.h>

#include "dart/core/error.h"
#include "dart/core/log.h"
#include "dart/dds/topics.h"
#include "dart/report/run_report.h"
#include "dart/wire/result_message.h"

namespace dart::archive_service {
namespace {

// A result whose message does not convert is still recorded, with the reason as its error.
wire::ResultWithClips Convert(const dart::msg::EvalResult& m) {
  try {
    return wire::FromMessage(m);
  } catch (const std::exception& e) {
    wire::ResultWithClips out;
    dart::msg::EvalResult bare = m;
    bare.rollout().clear();
    bare.reference().clear();
    try {
      out = wire::FromMessage(bare);
    } catch (const std::exception&) {
      out.record.job_id = m.job_id();
      out.record.worker = m.worker_id();
      out.record.attempt = static_cast<int>(m.attempt());
      out.record.task = m.task();
    }
    out.rollout.reset();
    out.reference.reset();
    out.record.error = fmt::format("archive: {}", e.what());
    return out;
  }
}

}  // namespace

ArchiveService::ArchiveService(dds::ServiceOptions service, ArchiveServiceOptions options)
    : Service(std::move(service)), options_(std::move(options)) {
  if (options_.keeper.archive.empty()) {
    options_.keeper.archive = report::ArchivePath(options_.run_dir);
  }
  if (options_.max_batch < 1) Fail("archive service {}: max_batch must be >= 1", id());
}

ArchiveService::~ArchiveService() { Shutdown(); }

void ArchiveService::OnConfigure() {
  std::filesystem::create_directories(options_.keeper.archive.parent_path());
  keeper_ = std::make_unique<ArchiveKeeper>(options_.keeper);
  acks_ = std::make_unique<dds::Publisher<dart::msg::EvalAckPubSubType>>(
      participant_ptr(), dds::topics::kEvalAcks, dds::TopicClass::kWork);
  goals_ = std::make_unique<dds::Publisher<dart::msg::GoalBatchPubSubType>>(
      participant_ptr(), dds::topics::kGoals, dds::TopicClass::kGoals);
  stats_ = std::make_unique<dds::Publisher<dart::msg::ArchiveStatsPubSubType>>(
      participant_ptr(), dds::topics::kArchiveStats, dds::TopicClass::kControl);
  std::vector<std::string> tasks;
  {
    std::lock_guard<std::mutex> lock(keeper_mutex_);
    for (const std::string& t : options_.tasks) keeper_->Stats(t);  // known from the start
    tasks = keeper_->Tasks();
    last_resume_json_ = keeper_->PipelineState(options_.run_name);
  }
  for (const std::string& task : tasks) PublishStats(task);
  SetMessage(fmt::format("{} ({} tasks)", options_.keeper.archive.string(), tasks.size()));
}

void ArchiveService::OnActivate() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = false;
  }
  ingest_ = std::thread([this] { IngestLoop(); });
  reporter_ = std::thread([this] { ReportLoop(); });
  dds::Subscriber<dart::msg::EvalResultPubSubType>::Callbacks rcb;
  rcb.on_sample = [this](const dart::msg::EvalResult& r, const dds::fdds::SampleInfo&) {
    Count("results_received");
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(r);
    }
    cv_.notify_all();
  };
  results_ = std::make_unique<dds::Subscriber<dart::msg::EvalResultPubSubType>>(
      participant_ptr(), dds::topics::kEvalResults, dds::TopicClass::kWork, rcb);
  dds::Subscriber<dart::msg::GoalRequestPubSubType>::Callbacks qcb;
  qcb.on_sample = [this](const dart::msg::GoalRequest& q, const dds::fdds::SampleInfo&) {
    OnGoalRequest(q);
  };
  requests_ = std::make_unique<dds::Subscriber<dart::msg::GoalRequestPubSubType>>(
      participant_ptr(), dds::topics::kGoalRequests, dds::TopicClass::kGoals, qcb);
  dds::Subscriber<dart::msg::PipelineStatePubSubType>::Callbacks pcb;
  pcb.on_sample = [this](const dart::msg::PipelineState& s, const dds::fdds::SampleInfo&) {
    OnPipelineState(s);
  };
  pipeline_ = std::make_unique<dds::Subscriber<dart::msg::PipelineStatePubSubType>>(
      participant_ptr(), dds::topics::kPipelineState, dds::TopicClass::kControl, pcb);
}

void ArchiveService::IngestLoop() {
  while (true) {
    std::vector<dart::msg::EvalResult> batch;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait_for(lock, std::chrono::milliseconds(500),
                   [this] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      while (!queue_.empty() && static_cast<int>(batch.size()) < options_.max_batch) {
        batch.push_back(std::move(queue_.front()));
        queue_.pop_front();
      }
    }
    std::set<std::string> tasks;
    if (!batch.empty()) {
      std::vector<wire::ResultWithClips> converted;
      converted.reserve(batch.size());
      for (const auto& m : batch) converted.push_back(Convert(m));
      std::vector<IngestOutcome> outcomes;
      try {
        std::lock_guard<std::mutex> lock(keeper_mutex_);
        outcomes = keeper_->Ingest(converted);
      } catch (const std::exception& e) {
        // Nothing of the batch is acknowledged: the dispatcher reissues those jobs.
        spdlog::error("archive {}: a batch of {} results was not stored: {}", id(), batch.size(),
                      e.what());
        SetMessage(e.what());
        continue;
      }
      for (size_t i = 0; i < outcomes.size(); ++i) {
        const IngestOutcome& o = outcomes[i];
        dart::msg::EvalAck ack;
        ack.job_id(o.job_id);
        ack.attempt(o.stored_attempt);
        ack.worker_id(o.stored_worker);
        ack.archive_id(id());
        ack.inserted(o.inserted);
        ack.elite(o.elite);
        ack.result_id(o.result_id);
        ack.elite_id(o.elite_id);
        ack.error(o.error);
        try {
          acks_->Write(ack);
          Count("acks_sent");
        } catch (const Error& e) {
          spdlog::error("archive {}: {}", id(), e.what());
        }
        Count(o.inserted ? "results_stored" : "duplicates");
        if (o.inserted && o.elite_id >= 0) Count("elites");
        tasks.insert(converted[i].record.task);
      }
    }
    // Stats of the tasks just changed, at most every stats period each; every task is
    // refreshed when the period passed with no results.
    const auto now = std::chrono::steady_clock::now();
    std::vector<std::string> due;
    {
      std::lock_guard<std::mutex> lock(keeper_mutex_);
      for (const std::string& t : keeper_->Tasks()) {
        auto& sent = stats_sent_[t];
        if ((tasks.count(t) > 0 || batch.empty()) && now - sent >= options_.stats_period) {
          due.push_back(t);
          sent = now;
        }
      }
    }
    for (const std::string& t : due) PublishStats(t);
  }
}

void ArchiveService::OnGoalRequest(const dart::msg::GoalRequest& q) {
  if (q.run_name() != options_.run_name) return;
  dart::msg::GoalBatch batch;
  batch.batch_id(q.request_id());
  batch.run_name(q.run_name());
  batch.task(q.task());
  batch.generation(q.generation());
  batch.iteration(q.iteration());
  batch.job_prefix(q.job_prefix());
  batch.generator_version(q.generator_version());
  try {
    std::lock_guard<std::mutex> lock(keeper_mutex_);
    for (const auto& g : keeper_->Sample(q.task(), static_cast<int>(q.count()), q.seed())) {
      batch.goals().push_back(wire::ToMessage(g));
    }
  } catch (const std::exception& e) {
    batch.goals().clear();
    batch.error(e.what());
    spdlog::error("archive {}: goal request {}: {}", id(), q.request_id(), e.what());
  }
  try {
    goals_->Write(batch);
    Count("goal_batches");
  } catch (const Error& e) {
    spdlog::error("archive {}: {}", id(), e.what());
  }
  if (batch.error().empty()) PublishStats(q.task());
}

void ArchiveService::OnPipelineState(const dart::msg::PipelineState& s) {
  if (s.run_name() != options_.run_name || s.resume_json().empty()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (s.resume_json() == last_resume_json_) return;
    last_resume_json_ = s.resume_json();
  }
  try {
    std::lock_guard<std::mutex> lock(keeper_mutex_);
    keeper_->SetPipelineState(options_.run_name, s.resume_json());
  } catch (const std::exception& e) {
    spdlog::error("archive {}: the pipeline state was not stored: {}", id(), e.what());
    return;
  }
  if (!s.task().empty()) PublishStats(s.task());
  if (options_.reports) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      report_wanted_ = true;
    }
    cv_.notify_all();
  }
}

void ArchiveService::ReportLoop() {
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] { return stop_ || report_wanted_; });
      if (stop_) return;
      report_wanted_ = false;
    }
    try {
      report::WriteRunReport(options_.run_dir);
      Count("reports");
    } catch (const std::exception& e) {
      spdlog::warn("archive {}: report: {}", id(), e.what());
    }
  }
}

void ArchiveService::PublishStats(const std::string& task) {
  dart::msg::ArchiveStats m;
  try {
    std::lock_guard<std::mutex> lock(keeper_mutex_);
    const TaskStats s = keeper_->Stats(task);
    m.run_name(options_.run_name);
    m.task(task);
    m.generation(static_cast<uint32_t>(s.generation));
    m.iteration(static_cast<uint32_t>(s.iteration));
    m.elites(static_cast<uint32_t>(s.elites));
    m.bins_total(static_cast<uint32_t>(s.counts.bins));
    m.target_bins(static_cast<uint32_t>(s.counts.target_bins));
    m.covered_bins(static_cast<uint32_t>(s.counts.covered_bins));
    m.occupied_bins(static_cast<uint32_t>(s.counts.occupied_bins));
    m.coverage(s.counts.Coverage());
    m.refine_bins(static_cast<uint32_t>(s.zone_bins[0]));
    m.explore_bins(static_cast<uint32_t>(s.zone_bins[1]));
    m.frontier_bins(static_cast<uint32_t>(s.zone_bins[2]));
    m.evaluated(static_cast<uint64_t>(s.results));
    m.accepted(static_cast<uint64_t>(s.elites));
    m.out_of_grid(static_cast<uint64_t>(s.out_of_grid));
    m.mean_fitness(s.mean_fitness);
    m.pipeline_json(keeper_->PipelineState(options_.run_name));
    m.updated_ns(dds::NowNs());
  } catch (const std::exception& e) {
    spdlog::warn("archive {}: stats of {}: {}", id(), task, e.what());
    return;
  }
  try {
    stats_->Write(m);
  } catch (const Error& e) {
    spdlog::error("archive {}: {}", id(), e.what());
  }
}

void ArchiveService::OnDeactivate() {
  results_.reset();
  requests_.reset();
  pipeline_.reset();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (ingest_.joinable()) ingest_.join();
  if (reporter_.joinable()) reporter_.join();
}

void ArchiveService::OnShutdown() {
  if (ingest_.joinable() || reporter_.joinable()) OnDeactivate();
  stats_.reset();
  goals_.reset();
  acks_.reset();
  std::lock_guard<std::mutex> lock(keeper_mutex_);
  keeper_.reset();
}

}  // namespace dart::archive_service

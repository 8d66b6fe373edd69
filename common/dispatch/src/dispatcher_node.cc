#include "dart/dispatch/dispatcher_node.h"

#include <fmt/format.h>

#include "dart/core/error.h"
#include "dart/core/log.h"
#include "dart/dds/service.h"
#include "dart/dds/topics.h"

namespace dart::dispatch {
namespace {

double ClipSeconds(const dart::msg::MotionClip& clip) {
  return clip.fps() > 0 && clip.num_frames() > 0 ? (clip.num_frames() - 1) / clip.fps() : 0.0;
}

// The failure record of a job: a result with the job's identity and the reasons as its error.
dart::msg::EvalResult FailureRecord(const dart::msg::EvalJob& job, const Failure& failure,
                                    const std::string& owner) {
  dart::msg::EvalResult r;
  r.job_id(job.job_id());
  r.worker_id(owner);
  r.attempt(static_cast<uint32_t>(failure.attempts));
  r.run_name(job.run_name());
  r.task(job.task());
  r.tracker(job.tracker());
  r.generator_version(job.generator_version());
  r.tracker_version(job.tracker_version());
  r.generation(job.generation());
  r.iteration(job.iteration());
  r.goal(job.goal());
  r.zone(job.zone());
  r.source(job.source());
  r.evaluated(true);
  r.clip_duration_s(ClipSeconds(job.clip()));
  r.error(
      fmt::format("dispatcher: failed after {} attempts: {}", failure.attempts, failure.reason));
  return r;
}

}  // namespace

DispatcherNode::DispatcherNode(std::shared_ptr<dds::Participant> participant,
                               DispatcherNodeOptions options, Callbacks callbacks)
    : options_(std::move(options)),
      callbacks_(std::move(callbacks)),
      participant_(std::move(participant)),
      dispatcher_(options_.dispatch) {
  if (options_.owner_id.empty()) Fail("dispatcher: no owner id given");
  jobs_ = std::make_unique<dds::Publisher<dart::msg::EvalJobPubSubType>>(
      participant_, dds::topics::kEvalJobs, dds::TopicClass::kWork);
  records_ = std::make_unique<dds::Publisher<dart::msg::EvalResultPubSubType>>(
      participant_, dds::topics::kEvalResults, dds::TopicClass::kWork);
  dds::Subscriber<dart::msg::EvalResultPubSubType>::Callbacks rcb;
  rcb.on_sample = [this](const dart::msg::EvalResult& r, const dds::fdds::SampleInfo&) {
    OnResult(r);
  };
  results_ = std::make_unique<dds::Subscriber<dart::msg::EvalResultPubSubType>>(
      participant_, dds::topics::kEvalResults, dds::TopicClass::kWork, rcb);
  dds::Subscriber<dart::msg::EvalAckPubSubType>::Callbacks acb;
  acb.on_sample = [this](const dart::msg::EvalAck& a, const dds::fdds::SampleInfo&) { OnAck(a); };
  acks_ = std::make_unique<dds::Subscriber<dart::msg::EvalAckPubSubType>>(
      participant_, dds::topics::kEvalAcks, dds::TopicClass::kWork, acb);
  dds::Subscriber<dart::msg::ServiceStatusPubSubType>::Callbacks scb;
  scb.on_sample = [this](const dart::msg::ServiceStatus& s, const dds::fdds::SampleInfo& i) {
    OnStatus(s, i);
  };
  scb.on_instance = [this](const dds::fdds::SampleInfo& i) {
    if (i.instance_state != dds::fdds::ALIVE_INSTANCE_STATE) {
      OnStatusGone(i.instance_handle, false,
                   i.instance_state == dds::fdds::NOT_ALIVE_DISPOSED_INSTANCE_STATE
                       ? "disposed its status"
                       : "has no status writer left");
    }
  };
  scb.on_liveliness = [this](const dds::fdds::LivelinessChangedStatus& s) {
    if (s.not_alive_count_change > 0) {
      OnStatusGone(s.last_publication_handle, true, "lost liveliness");
    }
  };
  status_ = std::make_unique<dds::Subscriber<dart::msg::ServiceStatusPubSubType>>(
      participant_, dds::topics::kStatus, dds::TopicClass::kStatus, scb);
  poller_ = std::thread([this] { PollLoop(); });
}

DispatcherNode::~DispatcherNode() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (poller_.joinable()) poller_.join();
  status_.reset();
  acks_.reset();
  results_.reset();
  records_.reset();
  jobs_.reset();
}

void DispatcherNode::Submit(dart::msg::EvalJob job) {
  const std::string id = job.job_id().to_string();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    dispatcher_.AddJob(id, ClipSeconds(job.clip()));
    job.worker_id("");
    payloads_.emplace(id, std::move(job));
  }
  cv_.notify_all();
}

void DispatcherNode::SubmitFailed(dart::msg::EvalJob job, const std::string& reason) {
  const std::string id = job.job_id().to_string();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    dispatcher_.AddFailing(id, reason);
    job.worker_id("");
    payloads_.emplace(id, std::move(job));
  }
  cv_.notify_all();
}

void DispatcherNode::OnStatus(const dart::msg::ServiceStatus& status,
                              const dds::fdds::SampleInfo& info) {
  const std::string kind = status.kind().to_string();
  const bool worker = kind == options_.worker_kind;
  if (!worker && kind != options_.archive_kind) return;
  const std::string id = status.service_id().to_string();
  const auto state = status.state();
  const auto now = Clock::now();
  // The status writer and the worker's job reader live on the same participant (its GUID
  // prefix): only once the job writer has matched that reader does a job written reach it.
  const bool matched =
      worker && jobs_->MatchedReaderIn(
                    eprosima::fastrtps::rtps::iHandle2GUID(info.publication_handle).guidPrefix);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    by_instance_[info.instance_handle] = Service{id, kind};
    by_writer_[info.publication_handle] = Service{id, kind};
    bool active = state == dart::msg::ServiceState::SERVICE_ACTIVE;
    const bool gone = state == dart::msg::ServiceState::SERVICE_FINALIZED ||
                      state == dart::msg::ServiceState::SERVICE_ERROR;
    if (worker) {
      if (active && !matched) {
        if (unmatched_.insert(id).second) {
          spdlog::info("dispatcher {}: {} {} is active; waiting for its job reader to match",
                       options_.owner_id, kind, id);
        }
        active = false;
      } else if (active && unmatched_.erase(id) > 0) {
        spdlog::info("dispatcher {}: {} {} takes jobs", options_.owner_id, kind, id);
      }
      dispatcher_.OnWorkerStatus(
          WorkerReport{id, active, gone, status.free_slots(), status.busy_slots()}, now);
    } else if (gone) {
      dispatcher_.OnArchiveLost(id, now);
    } else {
      dispatcher_.OnArchiveStatus(id, active, now);
    }
  }
  cv_.notify_all();
}

void DispatcherNode::OnStatusGone(const eprosima::fastrtps::rtps::InstanceHandle_t& handle,
                                  bool writer, const std::string& why) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto& index = writer ? by_writer_ : by_instance_;
    auto it = index.find(handle);
    if (it == index.end()) return;
    const Service service = it->second;
    const auto now = Clock::now();
    if (service.kind == options_.worker_kind) {
      dispatcher_.OnWorkerLost(service.id, why, now);
    } else {
      dispatcher_.OnArchiveLost(service.id, now);
    }
    spdlog::info("dispatcher {}: {} {} {}", options_.owner_id, service.kind, service.id, why);
  }
  cv_.notify_all();
}

void DispatcherNode::OnResult(const dart::msg::EvalResult& result) {
  const std::string worker = result.worker_id().to_string();
  if (worker != options_.owner_id) {
    std::lock_guard<std::mutex> lock(mutex_);
    dispatcher_.OnResult(result.job_id().to_string(), worker, static_cast<int>(result.attempt()),
                         Clock::now());
  }
  if (callbacks_.on_result) callbacks_.on_result(result);
  cv_.notify_all();
}

void DispatcherNode::OnAck(const dart::msg::EvalAck& ack) {
  const std::string id = ack.job_id().to_string();
  JobState state;
  std::optional<dart::msg::EvalJob> finished;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state = dispatcher_.OnAck(id, ack.worker_id().to_string() == options_.owner_id, Clock::now());
    auto it = payloads_.find(id);
    if (it != payloads_.end() && (state == JobState::kRetired || state == JobState::kFailed)) {
      finished = std::move(it->second);
      payloads_.erase(it);
    }
  }
  // Retired or failed: readers may free the instance. Outside the lock: a write may deliver to
  // readers of this process at once, in this thread.
  if (finished) jobs_->Dispose(*finished);
  if (callbacks_.on_ack) callbacks_.on_ack(ack, state);
  cv_.notify_all();
}

void DispatcherNode::PollLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    cv_.wait_for(lock, options_.poll_period);
    if (stop_) break;
    lock.unlock();
    PollOnce();
    lock.lock();
  }
}

void DispatcherNode::PollOnce() {
  std::vector<dart::msg::EvalJob> assigned;
  std::vector<dart::msg::EvalResult> records;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const Dispatcher::Step step = dispatcher_.Poll(Clock::now());
    for (const Assignment& a : step.assignments) {
      dart::msg::EvalJob& job = payloads_.at(a.job_id);
      job.worker_id(a.worker);
      job.attempt(static_cast<uint32_t>(a.attempt));
      job.issued_ns(dds::NowNs());
      assigned.push_back(job);
    }
    for (const Failure& f : step.failures) {
      records.push_back(FailureRecord(payloads_.at(f.job_id), f, options_.owner_id));
      spdlog::warn("dispatcher {}: job {} failed: {}", options_.owner_id, f.job_id, f.reason);
    }
  }
  // Outside the lock: Fast DDS delivers to readers of this process in the writing thread, and
  // their callbacks may come back here.
  for (const auto& job : assigned) {
    try {
      jobs_->Write(job);
    } catch (const Error& e) {
      spdlog::error("dispatcher {}: {}", options_.owner_id, e.what());
    }
  }
  for (const auto& record : records) {
    try {
      records_->Write(record);
    } catch (const Error& e) {
      spdlog::error("dispatcher {}: {}", options_.owner_id, e.what());
    }
  }
  if (!assigned.empty() || !records.empty()) cv_.notify_all();
}

bool DispatcherNode::WaitUntilDone(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return cv_.wait_for(lock, timeout, [this] { return stop_ || dispatcher_.Done(); }) &&
         dispatcher_.Done();
}

bool DispatcherNode::WaitForWorkers(int n, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return cv_.wait_for(lock, timeout, [&] {
    int live = 0;
    for (const WorkerLoad& w : dispatcher_.Workers(Clock::now())) live += w.alive && w.active;
    return live >= n;
  });
}

bool DispatcherNode::Done() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dispatcher_.Done();
}

bool DispatcherNode::ArchiveAlive() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dispatcher_.ArchiveAlive(Clock::now());
}

DispatchCounts DispatcherNode::Counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dispatcher_.Counts();
}

std::vector<WorkerLoad> DispatcherNode::Workers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dispatcher_.Workers(Clock::now());
}

std::vector<Failure> DispatcherNode::Failures() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dispatcher_.failed();
}

void DispatcherNode::SetPaused(bool paused) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    dispatcher_.SetPaused(paused);
  }
  cv_.notify_all();
}

void DispatcherNode::Clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  dispatcher_.Clear();
  payloads_.clear();
}

}  // namespace dart::dispatch

#include "dart/dispatch/dispatcher.h"

#include <fmt/format.h>

#include <algorithm>

#include "dart/core/error.h"

namespace dart::dispatch {
namespace {

double Seconds(TimePoint from, TimePoint to) {
  return std::chrono::duration<double>(to - from).count();
}

}  // namespace

DispatcherOptions DispatcherOptions::FromConfig(const Config& cfg) {
  DispatcherOptions o;
  o.max_attempts =
      static_cast<int>(cfg.GetInt("max_attempts", o.max_attempts, Range::Between(1, 100)));
  o.deadline_base_s =
      cfg.GetDouble("deadline_base_s", o.deadline_base_s, Range::Between(0.1, 86400));
  o.deadline_per_clip_s =
      cfg.GetDouble("deadline_per_clip_s", o.deadline_per_clip_s, Range::Between(0, 3600));
  o.ack_timeout_s = cfg.GetDouble("ack_timeout_s", o.ack_timeout_s, Range::Between(0.1, 86400));
  o.worker_lease_s = cfg.GetDouble("worker_lease_s", o.worker_lease_s, Range::Between(0.1, 3600));
  o.Validate();
  return o;
}

void DispatcherOptions::Validate() const {
  if (max_attempts < 1) Fail("dispatcher: max_attempts {} must be at least 1", max_attempts);
  if (!(deadline_base_s > 0)) Fail("dispatcher: deadline_base_s {} must be > 0", deadline_base_s);
  if (!(deadline_per_clip_s >= 0)) {
    Fail("dispatcher: deadline_per_clip_s {} must be >= 0", deadline_per_clip_s);
  }
  if (!(ack_timeout_s > 0)) Fail("dispatcher: ack_timeout_s {} must be > 0", ack_timeout_s);
  if (!(worker_lease_s > 0)) Fail("dispatcher: worker_lease_s {} must be > 0", worker_lease_s);
}

const char* ToString(JobState state) {
  switch (state) {
    case JobState::kQueued:
      return "queued";
    case JobState::kAssigned:
      return "assigned";
    case JobState::kAwaitingAck:
      return "awaiting_ack";
    case JobState::kFailing:
      return "failing";
    case JobState::kRetired:
      return "retired";
    case JobState::kFailed:
      return "failed";
  }
  return "unknown";
}

Dispatcher::Dispatcher(DispatcherOptions options) : options_(options) { options_.Validate(); }

void Dispatcher::AddJob(const std::string& job_id, double clip_s) {
  if (job_id.empty()) Fail("dispatcher: a job needs an id");
  if (jobs_.count(job_id) > 0) Fail("dispatcher: job '{}' was already added", job_id);
  Job& job = jobs_[job_id];
  job.id = job_id;
  job.clip_s = std::max(0.0, clip_s);
  order_.push_back(job_id);
}

void Dispatcher::AddFailing(const std::string& job_id, const std::string& reason) {
  AddJob(job_id, 0);
  Job& job = jobs_.at(job_id);
  job.state = JobState::kFailing;
  job.reasons.push_back(reason);
}

const Dispatcher::Job* Dispatcher::FindOrNull(const std::string& job_id) const {
  auto it = jobs_.find(job_id);
  return it == jobs_.end() ? nullptr : &it->second;
}

void Dispatcher::Release(Job& job) {
  if (job.state != JobState::kAssigned) return;
  auto it = workers_.find(job.worker);
  if (it != workers_.end() && it->second.in_flight > 0) --it->second.in_flight;
}

void Dispatcher::Strike(Job& job, const std::string& reason, TimePoint now) {
  Release(job);
  job.reasons.push_back(reason);
  ++job.strikes;
  ++strikes_;
  job.since = now;
  if (job.strikes >= options_.max_attempts) {
    job.state = JobState::kFailing;
    job.record_sent = false;
  } else {
    job.state = JobState::kQueued;
  }
}

void Dispatcher::LoseWorker(const std::string& id, const std::string& why, TimePoint now) {
  WorkerState& w = workers_[id];
  w.alive = false;
  w.active = false;
  for (const std::string& job_id : order_) {
    Job& job = jobs_.at(job_id);
    if (job.state == JobState::kAssigned && job.worker == id) {
      Strike(job, fmt::format("worker {} {}", id, why), now);
    }
  }
  w.in_flight = 0;
}

void Dispatcher::OnWorkerStatus(const WorkerReport& report, TimePoint now) {
  if (report.finalized) {
    if (workers_[report.id].alive) LoseWorker(report.id, "finalized", now);
    workers_[report.id].heard = now;
    return;
  }
  WorkerState& w = workers_[report.id];
  w.heard = now;
  w.alive = true;
  w.active = report.active;
  w.capacity = static_cast<int>(report.free_slots + report.busy_slots);
}

void Dispatcher::OnWorkerLost(const std::string& worker, const std::string& why, TimePoint now) {
  auto it = workers_.find(worker);
  if (it == workers_.end() || !it->second.alive) return;
  LoseWorker(worker, why, now);
}

void Dispatcher::OnArchiveStatus(const std::string& archive, bool active, TimePoint now) {
  ArchiveState& a = archives_[archive];
  a.heard = now;
  a.alive = true;
  a.active = active;
}

void Dispatcher::OnArchiveLost(const std::string& archive, TimePoint) {
  auto it = archives_.find(archive);
  if (it != archives_.end()) it->second.alive = false;
}

bool Dispatcher::ArchiveAlive(TimePoint now) const {
  for (const auto& [id, a] : archives_) {
    if (a.alive && a.active && Seconds(a.heard, now) <= options_.worker_lease_s) return true;
  }
  return false;
}

void Dispatcher::OnResult(const std::string& job_id, const std::string& worker, int attempt,
                          TimePoint now) {
  (void)attempt;  // any attempt's result counts: results are idempotent by job id
  if (auto it = workers_.find(worker); it != workers_.end()) ++it->second.results;
  auto it = jobs_.find(job_id);
  if (it == jobs_.end()) return;
  Job& job = it->second;
  if (job.state != JobState::kAssigned && job.state != JobState::kQueued) return;
  Release(job);
  job.state = JobState::kAwaitingAck;
  job.since = now;
}

JobState Dispatcher::OnAck(const std::string& job_id, bool failure_record, TimePoint) {
  auto it = jobs_.find(job_id);
  if (it == jobs_.end()) return JobState::kQueued;
  Job& job = it->second;
  if (job.state == JobState::kRetired || job.state == JobState::kFailed) return job.state;
  Release(job);
  if (failure_record) {
    job.state = JobState::kFailed;
    std::string reasons;
    for (const std::string& r : job.reasons) reasons += (reasons.empty() ? "" : "; ") + r;
    failed_.push_back(Failure{job.id, job.next_attempt, reasons});
  } else {
    job.state = JobState::kRetired;
  }
  return job.state;
}

Dispatcher::Step Dispatcher::Poll(TimePoint now) {
  Step step;
  // Workers not heard within the lease are lost.
  for (auto& [id, w] : workers_) {
    if (w.alive && Seconds(w.heard, now) > options_.worker_lease_s) {
      LoseWorker(id, fmt::format("not heard for {:.1f} s", Seconds(w.heard, now)), now);
    }
  }
  const bool archive = ArchiveAlive(now);
  for (const std::string& job_id : order_) {
    Job& job = jobs_.at(job_id);
    switch (job.state) {
      case JobState::kAssigned: {
        const double limit = options_.Deadline(job.clip_s);
        if (Seconds(job.since, now) > limit) {
          Strike(job, fmt::format("deadline {:.1f} s passed on worker {}", limit, job.worker), now);
        }
        break;
      }
      case JobState::kAwaitingAck:
        if (!archive) {
          job.state = JobState::kQueued;  // its result went to no archive: reissue, no strike
          ++archive_reissues_;
        } else if (Seconds(job.since, now) > options_.ack_timeout_s) {
          Strike(job,
                 fmt::format("no acknowledgement of the result of worker {} within {:.1f} s",
                             job.worker, options_.ack_timeout_s),
                 now);
        }
        break;
      default:
        break;
    }
  }
  // Failure records: sent while an archive is alive, again after the ack timeout.
  for (const std::string& job_id : order_) {
    Job& job = jobs_.at(job_id);
    if (job.state != JobState::kFailing) continue;
    if (!archive) {
      job.record_sent = false;
    } else if (!job.record_sent || Seconds(job.since, now) > options_.ack_timeout_s) {
      std::string reasons;
      for (const std::string& r : job.reasons) reasons += (reasons.empty() ? "" : "; ") + r;
      step.failures.push_back(Failure{job.id, job.next_attempt, reasons});
      job.record_sent = true;
      job.since = now;
    }
  }
  if (!archive || paused_) return step;
  for (const std::string& job_id : order_) {
    Job& job = jobs_.at(job_id);
    if (job.state != JobState::kQueued) continue;
    WorkerState* best = nullptr;
    const std::string* best_id = nullptr;
    for (auto& [id, w] : workers_) {
      if (!w.alive || !w.active || w.in_flight >= w.capacity) continue;
      if (best == nullptr || w.capacity - w.in_flight > best->capacity - best->in_flight) {
        best = &w;
        best_id = &id;
      }
    }
    if (best == nullptr) break;  // every slot is taken
    job.state = JobState::kAssigned;
    job.worker = *best_id;
    job.since = now;
    ++best->in_flight;
    ++assignments_;
    step.assignments.push_back(Assignment{job.id, job.worker, job.next_attempt++});
  }
  return step;
}

bool Dispatcher::Done() const {
  return std::all_of(jobs_.begin(), jobs_.end(), [](const auto& j) {
    return j.second.state == JobState::kRetired || j.second.state == JobState::kFailed;
  });
}

DispatchCounts Dispatcher::Counts() const {
  DispatchCounts c;
  c.jobs = static_cast<int64_t>(jobs_.size());
  for (const auto& [id, job] : jobs_) {
    switch (job.state) {
      case JobState::kQueued:
        ++c.queued;
        break;
      case JobState::kAssigned:
        ++c.assigned;
        break;
      case JobState::kAwaitingAck:
        ++c.awaiting_ack;
        break;
      case JobState::kFailing:
        ++c.failing;
        break;
      case JobState::kRetired:
        ++c.retired;
        break;
      case JobState::kFailed:
        ++c.failed;
        break;
    }
  }
  c.assignments = assignments_;
  c.strikes = strikes_;
  c.archive_reissues = archive_reissues_;
  return c;
}

std::vector<WorkerLoad> Dispatcher::Workers(TimePoint now) const {
  std::map<std::string, double> oldest;
  for (const auto& [id, job] : jobs_) {
    if (job.state == JobState::kAssigned) {
      double& o = oldest[job.worker];
      o = std::max(o, Seconds(job.since, now));
    }
  }
  std::vector<WorkerLoad> out;
  for (const auto& [id, w] : workers_) {
    out.push_back(WorkerLoad{id, w.alive, w.active, w.capacity, w.in_flight, w.results,
                             Seconds(w.heard, now), oldest.count(id) ? oldest.at(id) : 0.0});
  }
  return out;
}

JobState Dispatcher::State(const std::string& job_id) const {
  const Job* job = FindOrNull(job_id);
  if (job == nullptr) Fail("dispatcher: unknown job '{}'", job_id);
  return job->state;
}

int Dispatcher::Attempt(const std::string& job_id) const {
  const Job* job = FindOrNull(job_id);
  if (job == nullptr) Fail("dispatcher: unknown job '{}'", job_id);
  return job->next_attempt - 1;
}

std::string Dispatcher::Worker(const std::string& job_id) const {
  const Job* job = FindOrNull(job_id);
  if (job == nullptr) Fail("dispatcher: unknown job '{}'", job_id);
  return job->worker;
}

void Dispatcher::Clear() {
  if (!Done()) Fail("dispatcher: cannot clear a set with jobs still open");
  jobs_.clear();
  order_.clear();
  failed_.clear();
  for (auto& [id, w] : workers_) w.in_flight = 0;
}

}  // namespace dart::dispatch

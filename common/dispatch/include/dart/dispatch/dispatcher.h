// The dispatcher of the evaluation job protocol (docs/topics.md, "Job protocol") as a pure class:
// no DDS, no clock of its own (every call takes the time), so that its rules are unit-tested
// step by step. DispatcherNode (dispatcher_node.h) wires it to the topics.
//
// A job goes
//   queued -> assigned (one live worker, attempt n) -> awaiting ack (its result was published)
//          -> retired (the archive acknowledged storing a result for it)
// and back to queued with attempt n + 1 when its worker is lost (status not heard for the lease,
// its status instance gone, or `finalized`), when its deadline passes, or when its result is not
// acknowledged in time. Each of those is a strike; after max_attempts strikes the job is
// failing: the owner publishes a failure record (an EvalResult with the reason as its error) and
// the job is failed once the archive acknowledges that record. While no archive is alive nothing
// is assigned, and a result that no archive acknowledged is reissued when one is back without a
// strike (the result was lost with the archive, not the worker's fault). A job's result may come
// from a stale attempt (a worker thought lost that answers after all): it counts, since results
// are idempotent by job id. The set is done when every job is retired or failed.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dart/core/config.h"

namespace dart::dispatch {

using Clock = std::chrono::steady_clock;
using TimePoint = Clock::time_point;

struct DispatcherOptions {
  int max_attempts = 3;         // strikes before a job fails
  double deadline_base_s = 60;  // a worker has base + per_clip_s x clip seconds for a job
  double deadline_per_clip_s = 10;
  double ack_timeout_s = 30;  // result published, no acknowledgement: reissue (a strike)
  double worker_lease_s = 3;  // a worker (or archive) not heard for this long is lost

  // Reads the keys above from a section (all optional); the caller checks for unknown keys.
  static DispatcherOptions FromConfig(const Config& cfg);
  // Throws dart::Error naming the bad value.
  void Validate() const;
  double Deadline(double clip_s) const { return deadline_base_s + deadline_per_clip_s * clip_s; }
};

enum class JobState { kQueued, kAssigned, kAwaitingAck, kFailing, kRetired, kFailed };
const char* ToString(JobState state);  // "queued", "assigned", ...

// What the dispatcher needs of a worker's ServiceStatus.
struct WorkerReport {
  std::string id;
  bool active = false;     // state active: it may take jobs
  bool finalized = false;  // finalized or error: gone
  uint32_t free_slots = 0, busy_slots = 0;
};

struct Assignment {
  std::string job_id, worker;
  int attempt = 0;
};

struct Failure {
  std::string job_id;
  int attempts = 0;    // assignments made
  std::string reason;  // every strike, "; "-separated
};

struct WorkerLoad {
  std::string id;
  bool alive = false, active = false;
  int capacity = 0;     // free + busy slots it reported
  int in_flight = 0;    // jobs assigned to it by this dispatcher and not answered
  int64_t results = 0;  // results seen from it
  double age_s = 0;     // since it was last heard
  double oldest_s = 0;  // age of its oldest job in flight (0 when none)
};

struct DispatchCounts {
  int64_t jobs = 0, queued = 0, assigned = 0, awaiting_ack = 0, failing = 0, retired = 0,
          failed = 0;
  int64_t assignments = 0;       // attempts made over every job
  int64_t strikes = 0;           // reassignments after a lost worker, a deadline or a missing ack
  int64_t archive_reissues = 0;  // reissues because the archive was lost (no strike)
};

class Dispatcher {
 public:
  explicit Dispatcher(DispatcherOptions options = {});
  const DispatcherOptions& options() const { return options_; }

  // A new job, queued; `clip_s` (the reference's length) sets its deadline. Throws dart::Error for
  // an id already in the set.
  void AddJob(const std::string& job_id, double clip_s);
  // A job that cannot run (e.g. its reference never came): it is failing at once with the
  // reason, so that its failure record is sent and it is accounted for like any other.
  void AddFailing(const std::string& job_id, const std::string& reason);

  void OnWorkerStatus(const WorkerReport& report, TimePoint now);
  // Its status instance left (no writer, disposed) or its writer lost liveliness.
  void OnWorkerLost(const std::string& worker, const std::string& why, TimePoint now);
  // An archive's status: `active` false (or finalized) makes it unusable; OnArchiveLost when its
  // status instance or liveliness went.
  void OnArchiveStatus(const std::string& archive, bool active, TimePoint now);
  void OnArchiveLost(const std::string& archive, TimePoint now);
  bool ArchiveAlive(TimePoint now) const;

  // A result of `job_id` (attempt `attempt`) was published by `worker`.
  void OnResult(const std::string& job_id, const std::string& worker, int attempt, TimePoint now);
  // The archive acknowledged storing a result of `job_id`; `failure_record`: the stored one is
  // this dispatcher's failure record. Returns the job's state afterwards (kRetired or kFailed
  // when this ack ended it; its unchanged state for an ack it had already had or an unknown id).
  JobState OnAck(const std::string& job_id, bool failure_record, TimePoint now);

  struct Step {
    std::vector<Assignment> assignments;  // publish each: the job to its worker
    std::vector<Failure> failures;        // publish each job's failure record (again)
  };
  // Time passes: leases, deadlines and ack timeouts expire; queued jobs go to free slots
  // (FIFO; each to the live active worker with the most free slots, ties by id) unless paused.
  Step Poll(TimePoint now);
  // Pause: nothing new is assigned (jobs in flight finish).
  void SetPaused(bool paused) { paused_ = paused; }
  bool paused() const { return paused_; }

  bool Done() const;  // every job retired or failed
  DispatchCounts Counts() const;
  std::vector<WorkerLoad> Workers(TimePoint now) const;
  JobState State(const std::string& job_id) const;  // throws for an unknown id
  int Attempt(const std::string& job_id) const;     // the latest assignment's attempt, -1 if none
  std::string Worker(const std::string& job_id) const;  // the latest assignee, "" if none
  const std::vector<Failure>& failed() const { return failed_; }
  // Forgets every job (a new set); workers and archives are kept. Throws unless Done().
  void Clear();

 private:
  struct Job {
    std::string id;
    double clip_s = 0;
    JobState state = JobState::kQueued;
    int next_attempt = 0;  // the attempt number of the next assignment
    int strikes = 0;
    std::string worker;        // the current (or last) assignee
    TimePoint since{};         // assigned at / result seen at / failure record sent at
    bool record_sent = false;  // failing: its failure record went out (since = when)
    std::vector<std::string> reasons;
  };
  struct WorkerState {
    bool alive = false, active = false;
    int capacity = 0, in_flight = 0;
    int64_t results = 0;
    TimePoint heard{};
  };
  struct ArchiveState {
    bool alive = false, active = false;
    TimePoint heard{};
  };

  const Job* FindOrNull(const std::string& job_id) const;
  void Release(Job& job);  // frees the assignee's slot of an assigned job
  // Requeues the job (or, at max_attempts strikes, makes it failing), with the reason.
  void Strike(Job& job, const std::string& reason, TimePoint now);
  void LoseWorker(const std::string& id, const std::string& why, TimePoint now);

  DispatcherOptions options_;
  std::map<std::string, Job> jobs_;
  std::vector<std::string> order_;  // job ids in the order added (FIFO)
  std::map<std::string, WorkerState> workers_;
  std::map<std::string, ArchiveState> archives_;
  std::vector<Failure> failed_;
  bool paused_ = false;
  int64_t assignments_ = 0, strikes_ = 0, archive_reissues_ = 0;
};

}  // namespace dart::dispatch

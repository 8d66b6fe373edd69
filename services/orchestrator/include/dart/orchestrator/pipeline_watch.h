// What a person watching a run sees: the orchestrator's PipelineState (dart/pipeline/state) and
// the archive's ArchiveStats of the run's task (dart/archive/stats), from the topics, so that
// `dart run` (embedded or --processes) and `dart monitor --pipeline` show the same thing.
#pragma once

#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "archivePubSubTypes.h"
#include "dart/dds/participant.h"
#include "dart/dds/pubsub.h"
#include "pipelinePubSubTypes.h"

namespace dart::orchestrator {

struct PipelineView {
  std::optional<dart::msg::PipelineState> state;
  std::optional<dart::msg::ArchiveStats> stats;
};

// "seeding", "evaluating", ... (the PipelinePhase without its prefix, lower case).
std::string PhaseName(dart::msg::PipelinePhase phase);
bool Finished(dart::msg::PipelinePhase phase);  // done or failed

// One line: generation and iteration, phase, candidates, jobs queued / in flight / done /
// failed, jobs per worker, elites, coverage, elapsed and estimated time.
std::string ProgressLine(const PipelineView& view, double elapsed_s);
// Several lines: the same with one line per worker (in flight, capacity, results, oldest job).
std::string ProgressText(const PipelineView& view, double elapsed_s);

class PipelineWatcher {
 public:
  // `run` "" watches whichever run publishes.
  PipelineWatcher(std::shared_ptr<dds::Participant> participant, std::string run);
  PipelineView View() const;

 private:
  std::string run_;
  mutable std::mutex mutex_;
  PipelineView view_;
  std::unique_ptr<dds::Subscriber<dart::msg::PipelineStatePubSubType>> state_;
  std::unique_ptr<dds::Subscriber<dart::msg::ArchiveStatsPubSubType>> stats_;
};

}  // namespace dart::orchestrator

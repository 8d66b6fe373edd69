// Where a run is, as the orchestrator keeps it in the archive (PipelineState.resume_json, stored
// by the archive service and returned in ArchiveStats.pipeline_json): enough to continue after
// any restart from the last completed step.
#pragma once

#include <cstdint>
#include <string>

namespace dart::orchestrator {

struct RunState {
  int epoch = 0;            // orchestrator starts on this run (job ids carry it: no collisions)
  bool seeded = false;      // Algorithm 1, lines 1-7 done
  bool pretrained = false;  // line 8 done
  uint32_t generator_version = 0;  // the model the next iteration generates with
  uint32_t tracker_version = 0;    // the policy jobs name (0: eval.tracker_options' checkpoint)
  int next_generation = 0, next_iteration = 0;  // the first step not yet completed
  bool tracker_pending = false;  // the tracker step of generation next_generation - 1 is due
  int completed_iterations = 0;  // over the whole run
  double elapsed_s = 0;          // wall time of the completed steps, over every epoch
  bool done = false;

  std::string ToJson() const;
  // "" gives a fresh state. Throws dart::Error for text that is not such a state.
  static RunState FromJson(const std::string& json);
};

}  // namespace dart::orchestrator

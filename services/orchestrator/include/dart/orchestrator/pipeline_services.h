// The services of the loop, built from one pipeline configuration: the explicit registry that
// `dart run` (every service in one process, or each as its own process with --processes) and
// `dart serve <service> --config FILE` share, so that a service is the same object whichever
// way it runs.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dart/dds/service.h"
#include "dart/orchestrator/pipeline_options.h"

namespace dart::orchestrator {

// "archive", "trainer", "generator", "evaluator", "orchestrator": the order they start in.
const std::vector<std::string>& PipelineServiceNames();

// The service id of `name` in run `run` ("<run>/<name>", evaluators "<run>/evaluator-<index>").
std::string PipelineServiceId(const PipelineOptions& options, const std::string& name,
                              int index = 0);

// A new service `name` of the run (index: which evaluator). Throws dart::Error for an unknown
// name, naming the known ones. `id` "" uses PipelineServiceId.
std::unique_ptr<dds::Service> MakePipelineService(const PipelineOptions& options,
                                                  const std::string& name, int index = 0,
                                                  const std::string& id = "");

// Worker threads of each evaluator: options.workers, or the cores shared out among them.
int EvaluatorWorkers(const PipelineOptions& options);

}  // namespace dart::orchestrator

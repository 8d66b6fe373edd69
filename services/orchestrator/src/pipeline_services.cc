#include "dart/orchestrator/pipeline_services.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <functional>
#include <map>
#include <thread>

#include "dart/archive_service/archive_service.h"
#include "dart/core/error.h"
#include "dart/evaluator/evaluator_service.h"
#include "dart/generator_service/generator_service.h"
#include "dart/orchestrator/orchestrator_service.h"
#include "dart/trainer/trainer_service.h"

namespace dart::orchestrator {
namespace {

using Factory =
    std::function<std::unique_ptr<dds::Service>(const PipelineOptions&, const std::string& id)>;

const std::vector<std::pair<std::string, Factory>>& Registry() {
  static const std::vector<std::pair<std::string, Factory>> registry = {
      {"archive",
       [](const PipelineOptions& o, const std::string& id) {
         archive_service::ArchiveServiceOptions a;
         a.run_dir = o.run_dir;
         a.run_name = o.run_name;
         a.tasks = {o.task};
         a.keeper.curriculum_config = o.curriculum_config;
         a.keeper.fitness_config = o.fitness_config;
         a.keeper.deterministic = o.deterministic;
         return std::make_unique<archive_service::ArchiveService>(
             dds::ServiceOptions{.id = id, .kind = "archive"}, a);
       }},
      {"trainer",
       [](const PipelineOptions& o, const std::string& id) {
         trainer::TrainerOptions t;
         t.run_dir = o.run_dir;
         t.run_name = o.run_name;
         t.generator = o.generator;
         t.max_per_bin = o.max_per_bin;
         t.generator_clips = o.generator_clips;
         t.tracker = o.tracker;
         t.tracker_config = o.tracker_config;
         t.dagger = o.policy_training;
         return std::make_unique<trainer::TrainerService>(
             dds::ServiceOptions{.id = id, .kind = "trainer"}, t);
       }},
      {"generator",
       [](const PipelineOptions& o, const std::string& id) {
         generator_service::GeneratorServiceOptions g;
         g.run_name = o.run_name;
         g.work_dir = o.run_dir / "checkpoints" / "received";
         g.batch = o.generator_batch;
         g.seed = o.seed;
         return std::make_unique<generator_service::GeneratorService>(
             dds::ServiceOptions{.id = id, .kind = "generator"}, g);
       }},
      {"evaluator",
       [](const PipelineOptions& o, const std::string& id) {
         evaluator::EvaluatorOptions e;
         e.workers = EvaluatorWorkers(o);
         e.fitness_config = o.fitness_config;
         return std::make_unique<evaluator::EvaluatorService>(
             dds::ServiceOptions{.id = id, .kind = "evaluator"}, e);
       }},
      {"orchestrator",
       [](const PipelineOptions& o, const std::string& id) {
         return std::make_unique<OrchestratorService>(
             dds::ServiceOptions{.id = id, .kind = "orchestrator"}, o);
       }},
  };
  return registry;
}

}  // namespace

const std::vector<std::string>& PipelineServiceNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [name, factory] : Registry()) n.push_back(name);
    return n;
  }();
  return names;
}

std::string PipelineServiceId(const PipelineOptions& options, const std::string& name, int index) {
  return name == "evaluator" ? fmt::format("{}/evaluator-{}", options.run_name, index)
                             : fmt::format("{}/{}", options.run_name, name);
}

std::unique_ptr<dds::Service> MakePipelineService(const PipelineOptions& options,
                                                  const std::string& name, int index,
                                                  const std::string& id) {
  for (const auto& [known, factory] : Registry()) {
    if (known == name)
      return factory(options, id.empty() ? PipelineServiceId(options, name, index) : id);
  }
  Fail("no pipeline service '{}' (one of {})", name, fmt::join(PipelineServiceNames(), ", "));
}

int EvaluatorWorkers(const PipelineOptions& options) {
  if (options.workers > 0) return options.workers;
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return std::max(1, cores / options.evaluators);
}

}  // namespace dart::orchestrator

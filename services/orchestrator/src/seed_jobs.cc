#include "dart/orchestrator/seed_jobs.h"

#include "dart/archive/clip_import.h"
#include "dart/core/paths.h"
#include "dart/dds/service.h"
#include "dart/motion/clip_io.h"
#include "dart/robot/robot_model.h"
#include "dart/seeds/seed_set.h"
#include "dart/tasks/task_registry.h"
#include "dart/wire/clip_message.h"
#include "dart/wire/result_message.h"

namespace dart::orchestrator {

dart::msg::EvalJob SeedJob(const PipelineOptions& options, const motion::Clip& clip,
                           const std::string& tracker_config, uint32_t generator_version) {
  dart::msg::EvalJob job;
  job.job_id(archive::ClipJobId("seed", options.task, clip));
  job.run_name(options.run_name);
  job.task(options.task);
  job.tracker(options.tracker);
  job.tracker_config(tracker_config);
  job.tau_f(options.tau_f);
  job.generator_version(generator_version);
  job.generation(0);
  job.iteration(0);
  job.goal(archive::MetadataGoal(clip));
  job.zone(dart::msg::GoalZone::ZONE_NONE);
  job.source(dart::msg::ClipSource::SOURCE_SEED);
  job.issued_ns(dds::NowNs());
  job.clip(wire::ToMessage(clip));
  return job;
}

SeedMessages LoadSeeds(const PipelineOptions& options, uint32_t generator_version) {
  SeedMessages out;
  const std::unique_ptr<tasks::Task> task = tasks::LoadTask(options.task);
  if (options.authored_seeds) {
    const seeds::SeedSet set = seeds::EnsureDefaultSeedSet(
        options.task, seeds::SeedOptions::Load(ConfigPath(options.seeds_config).string()),
        options.run_dir / "seeds");
    out.reused = set.reused;
    out.authored = set.files.size();
    for (const auto& f : set.files) {
      out.kinematic.push_back(
          SeedJob(options, motion::ReadClip(f), options.tracker_config, generator_version));
    }
  }
  if (options.seed_files.empty()) return out;
  const robot::RobotModel robot = robot::RobotModel::Load();
  for (const SeedFile& f : options.seed_files) {
    motion::Clip clip = motion::ImportClip(f.file, f.import, robot.model());
    clip.metadata["source"] = f.file.filename().string();
    clip.metadata["task"] = options.task;
    if (f.feasible == Feasibility::kDynamic) {
      // Archived as it is, its own rollout.
      const archive::ResultRecord r = archive::ImportedRecord(*task, clip);
      out.dynamic.push_back(wire::ToMessage(r, archive::EliteSource::kImported, &clip, nullptr));
    } else {
      out.kinematic.push_back(SeedJob(
          options, clip, f.tracker_config.empty() ? options.tracker_config : f.tracker_config,
          generator_version));
    }
  }
  return out;
}

}  // namespace dart::orchestrator

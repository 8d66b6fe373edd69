#include "eval_flags.h"

#include "dart/core/config.h"
#include "dart/core/paths.h"

namespace dart::cli {

std::unique_ptr<tracking::Tracker> TrackerFromFlags(const std::string& name,
                                                    const std::string& config_file,
                                                    const tasks::Task& task) {
  return config_file.empty() ? tracking::MakeTracker(name, task)
                             : tracking::MakeTracker(name, task, Config::Load(config_file));
}

fitness::FitnessFunction FitnessFromFlag(const std::string& config_file) {
  return fitness::FitnessFunction(fitness::FitnessOptions::Load(
      config_file.empty() ? ConfigPath("fitness/default.yaml").string() : config_file));
}

}  // namespace dart::cli

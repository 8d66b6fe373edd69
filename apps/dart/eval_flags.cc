#include "eval_flags.h"

#include "dart/core/config.h"
#include "dart/core/paths.h"

namespace dart::cli {

std::unique_ptr<tracking::Tracker> TrackerFromFlags(const std::string& name,
                                                    const std::string& config_file) {
  return config_file.empty() ? tracking::MakeTracker(name)
                             : tracking::MakeTracker(name, Config::Load(config_file));
}

fitness::FitnessFunction FitnessFromFlag(const std::string& config_file) {
  return fitness::FitnessFunction(fitness::FitnessOptions::Load(
      config_file.empty() ? ConfigPath("fitness/default.yaml").string() : config_file));
}

}  // namespace dart::cli

// What `dart eval` and `dart seeds panel` share: the tracker and the fitness function from the
// --tracker, --tracker-config and --fitness-config flags.
#pragma once

#include <memory>
#include <string>

#include "dart/fitness/fitness_function.h"
#include "dart/tracking/tracker.h"

namespace dart::cli {

// The named tracker with its defaults, or with the options of `config_file` when not empty.
std::unique_ptr<tracking::Tracker> TrackerFromFlags(const std::string& name,
                                                    const std::string& config_file);
// configs/fitness/default.yaml, or `config_file` when not empty.
fitness::FitnessFunction FitnessFromFlag(const std::string& config_file);

}  // namespace dart::cli

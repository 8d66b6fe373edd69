// What `dart eval` and `dart seeds panel` share: the tracker and the fitness function from the
// --tracker, --tracker-config and --fitness-config flags.
#pragma once

#include <memory>
#include <string>

#include "dart/fitness/fitness_function.h"
#include "dart/tasks/task.h"
#include "dart/tracking/tracker.h"

namespace dart::cli {

// The named tracker as `task`'s references are tracked (its tracker_options over the tracker's
// defaults), with the options of `config_file` over those when it is not empty.
std::unique_ptr<tracking::Tracker> TrackerFromFlags(const std::string& name,
                                                    const std::string& config_file,
                                                    const tasks::Task& task);
// configs/fitness/default.yaml, or `config_file` when not empty.
fitness::FitnessFunction FitnessFromFlag(const std::string& config_file);

}  // namespace dart::cli

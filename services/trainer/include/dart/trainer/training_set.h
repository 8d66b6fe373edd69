// What the trainer trains the generator on (Algorithm 1, lines 9 and 14): the elites' physics
// rollouts (the archive's E holds the rollouts, which is how kinematic seeds become dynamically
// feasible data), each labelled by the generator with the goal it achieved, balanced per bin: at
// most `max_per_bin` elites of a bin, the fittest first, so that the crowded bins around the
// seeds do not drown the few elites of the frontier.
#pragma once

#include <vector>

#include "dart/archive/archive.h"
#include "dart/motion/clip.h"

namespace dart::trainer {

struct TrainingSet {
  std::vector<motion::Clip> clips;  // the rollouts, in (bin, fitness desc, id) order
  std::vector<int64_t> elite_ids;
  int64_t elites = 0;  // elites of the task in the archive
  int64_t bins = 0;    // bins they occupy
};

// Throws dart::Error when the task has no elites.
TrainingSet SelectTrainingSet(const archive::Archive& archive, const std::string& task,
                              int max_per_bin);

}  // namespace dart::trainer

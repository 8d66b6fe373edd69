// What the trainer trains the generator on (Algorithm 1, lines 9 and 14): the elites' clips, each
// labelled by the generator with the goal it achieves, balanced per bin: at most `max_per_bin`
// elites of a bin, the fittest first, so that the crowded bins around the seeds do not drown the
// few elites of the frontier. Which clip of an elite (`ClipSource`): its physics rollout (the
// paper's E holds the rollouts, how kinematic seeds become dynamically feasible data) or the
// reference that the tracker followed to it (an elite without one, an imported clip, gives its
// rollout): docs/pipeline.md, "What the trainer learns from", has why both exist.
#pragma once

#include <string>
#include <vector>

#include "dart/archive/archive.h"
#include "dart/motion/clip.h"

namespace dart::trainer {

enum class ClipSource { kRollout, kReference };
ClipSource ParseClipSource(const std::string& name);  // "rollout" | "reference"

struct TrainingSet {
  std::vector<motion::Clip> clips;  // in (bin, fitness desc, id) order
  std::vector<int64_t> elite_ids;
  int64_t references = 0;  // clips that are references (the rest are rollouts)
  int64_t elites = 0;      // elites of the task in the archive
  int64_t bins = 0;        // bins they occupy
};

// Throws dart::Error when the task has no elites.
TrainingSet SelectTrainingSet(const archive::Archive& archive, const std::string& task,
                              int max_per_bin, ClipSource source = ClipSource::kRollout);

}  // namespace dart::trainer

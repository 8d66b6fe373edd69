// sample.ground: the contact clean-up of a generated clip (torch-free).
#include <string>

#include "dart/generator/generator.h"

namespace dart::generator {

void GroundGenerated(const SampleOptions& sample, const mjModel* model, motion::Clip& clip) {
  if (!sample.ground) return;
  clip = motion::GroundClip(model, clip).clip;
  clip.metadata.insert_or_assign("generator_ground", std::string(1, '1'));
}

}  // namespace dart::generator

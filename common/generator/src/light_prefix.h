// Internal to the generator library: a clip cut to its first frames, without the body tracks.
#pragma once

#include "dart/motion/clip.h"

namespace dart::generator {

// The root, joint, object and contact tracks only (what conditions and task metrics read).
motion::Clip LightPrefix(const motion::Clip& clip, int frames);

}  // namespace dart::generator

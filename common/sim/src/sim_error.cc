#include "dart/sim/sim_error.h"

namespace dart::sim {

const char* ToString(SimError e) {
  switch (e) {
    case SimError::kNone:
      return "none";
    case SimError::kNonFinite:
      return "non_finite";
    case SimError::kExploding:
      return "exploding";
    case SimError::kMujocoReset:
      return "mujoco_reset";
    case SimError::kBadCommand:
      return "bad_command";
  }
  return "unknown";
}

}  // namespace dart::sim

// What went wrong in a simulation step. Physics blow-ups are reported, never thrown: an evaluator
// scores a diverged rollout as a failure and moves on.
#pragma once

#include <string>

namespace dart::sim {

enum class SimError {
  kNone,
  kNonFinite,    // NaN or Inf in qpos, qvel, qacc or ctrl
  kExploding,    // |qvel| or |qacc| beyond the scene's limits
  kMujocoReset,  // MuJoCo detected a bad value itself (mjWARN_BAD*) and reset mjData
  kBadCommand,   // a PD command with a non-finite value or a negative gain
};

const char* ToString(SimError e);

struct SimStatus {
  SimError error = SimError::kNone;
  std::string message;  // which quantity, which dof, its value, the simulated time
  bool ok() const { return error == SimError::kNone; }
};

}  // namespace dart::sim

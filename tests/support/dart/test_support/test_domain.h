// Each test process gets its own DDS domain id (as Fast DDS's own tests do), so parallel tests on
// one host never hear each other; the loopback profile keeps them off the network.
#pragma once

#include <unistd.h>

#include "dart/dds/participant.h"

namespace dart::dds::testing {

inline int TestDomain() { return static_cast<int>(getpid() % 200) + 10; }

inline std::shared_ptr<Participant> LoopbackParticipant(const std::string& name) {
  return Participant::Create({.domain_id = TestDomain(), .profile = "loopback", .name = name});
}

}  // namespace dart::dds::testing

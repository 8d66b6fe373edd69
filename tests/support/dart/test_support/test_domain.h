// Each test process gets its own DDS domain id (domain_id.h), so parallel tests on one host never
// hear each other; the loopback profile keeps them off the network.
#pragma once

#include <memory>
#include <string>

#include "dart/dds/participant.h"
#include "dart/test_support/domain_id.h"

namespace dart::dds::testing {

inline std::shared_ptr<Participant> LoopbackParticipant(const std::string& name) {
  return Participant::Create({.domain_id = TestDomain(), .profile = "loopback", .name = name});
}

}  // namespace dart::dds::testing

// Which network the deploy's participant uses. Fast DDS 2.9's interface whitelist takes
// addresses, not names, so an interface name is resolved to its IPv4 address and a small
// profile (UDPv4 whitelisted to that address, no shared memory) is written for it.
#pragma once

#include <memory>
#include <string>

#include "dart/dds/participant.h"
#include "dart/deploy/deploy_config.h"

namespace dart::deploy {

// The first IPv4 address of interface `name`; throws dart::Error naming the interfaces that
// have one when it has none.
std::string InterfaceAddress(const std::string& name);

// The participant profile for `network`: its `profile` without an interface; "loopback"
// (configs/dds/loopback.xml) for an interface on 127.0.0.0/8; else a profile file written under
// the temporary folder that whitelists the interface's address.
std::string ProfileFor(const NetworkConfig& network);

std::shared_ptr<dds::Participant> MakeParticipant(const NetworkConfig& network,
                                                  const std::string& name);

}  // namespace dart::deploy

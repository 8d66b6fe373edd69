// DDS Security (Fast DDS's builtin plugins: authentication PKI-DH, access control
// Access-Permissions, cryptography AES-GCM-GMAC). InitSecurity makes a security folder: a CA
// (ECDSA prime256v1), one identity certificate per service or host signed by it, and the
// governance and permissions documents signed by the CA (every topic encrypted, discovery
// protected, unauthenticated participants refused, each identity granted the dart domains).
// SetSecurity makes every participant this process creates from then on use one identity of such
// a folder ($DART_SECURITY_DIR and $DART_SECURITY_IDENTITY do the same, for the processes a
// command starts). The openssl steps follow facts.md; `openssl` must be on the PATH.
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dart::dds {

struct SecurityIdentity {
  std::filesystem::path dir;  // the folder InitSecurity made
  std::string name;           // one of its identities
};

// Makes `dir` (created; an existing CA there is kept, so identities can be added later):
// ca.pem/ca.key, identities/<name>/{cert.pem,key.pem}, governance.xml/.p7s,
// permissions.xml/.p7s (one grant per identity: every identity made so far). Throws dart::Error
// naming the step that failed.
void InitSecurity(const std::filesystem::path& dir, const std::vector<std::string>& identities);

// Every identity of a security folder (identities/*).
std::vector<std::string> SecurityIdentities(const std::filesystem::path& dir);

// The security properties of `identity` on `qos`. Throws dart::Error for a missing file.
void ApplySecurity(const SecurityIdentity& identity,
                   eprosima::fastdds::dds::DomainParticipantQos& qos);

// The process's identity (and $DART_SECURITY_DIR / $DART_SECURITY_IDENTITY exported).
void SetSecurity(const SecurityIdentity& identity);
// SetSecurity's, else the environment's; nullopt: no security.
std::optional<SecurityIdentity> ProcessSecurity();

}  // namespace dart::dds

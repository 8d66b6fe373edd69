#include "dart/dds/security.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <set>

#include "dart/core/child_process.h"
#include "dart/core/error.h"

namespace dart::dds {
namespace fs = std::filesystem;
namespace {

// The dart domain ids (kMaxDomainId).
constexpr const char* kDomains =
    "<domains><id_range><min>0</min><max>232</max></id_range></domains>";

void Run(const std::vector<std::string>& argv, const fs::path& dir, const std::string& step) {
  std::vector<std::string> full = {"/usr/bin/env"};
  full.insert(full.end(), argv.begin(), argv.end());
  ChildProcess child(full, dir / "openssl.log");
  const int code = child.Wait(std::chrono::seconds(60));
  if (code != 0) {
    Fail("dart security: {} failed (openssl exit {}): {}", step, code, child.Log());
  }
}

std::string Subject(const std::string& name) { return "/O=dart/CN=" + name; }

void Write(const fs::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  if (!out) Fail("dart security: cannot write {}", file.string());
}

std::string Governance() {
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      {}
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)",
                     kDomains);
}

std::string Permissions(const std::vector<std::string>& identities) {
  std::string grants;
  for (const std::string& name : identities) {
    grants += fmt::format(R"(    <grant name="{0}">
      <subject_name>CN={0},O=dart</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2100-01-01T00:00:00</not_after></validity>
      <allow_rule>
        {1}
        <publish><topics><topic>*</topic></topics></publish>
        <subscribe><topics><topic>*</topic></topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
)",
                          name, kDomains);
  }
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
)" + grants +
         "  </permissions>\n</dds>\n";
}

bool ValidName(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
  });
}

std::mutex& Mutex() {
  static std::mutex m;
  return m;
}
std::optional<SecurityIdentity>& Value() {
  static std::optional<SecurityIdentity> v;
  return v;
}

std::string Uri(const fs::path& file) {
  if (!fs::exists(file))
    Fail("DDS security: {} does not exist (dart security init)", file.string());
  return "file://" + fs::absolute(file).string();
}

}  // namespace

std::vector<std::string> SecurityIdentities(const fs::path& dir) {
  std::vector<std::string> out;
  if (!fs::is_directory(dir / "identities")) return out;
  for (const auto& e : fs::directory_iterator(dir / "identities")) {
    if (e.is_directory()) out.push_back(e.path().filename().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

void InitSecurity(const fs::path& dir, const std::vector<std::string>& identities) {
  for (const std::string& name : identities) {
    if (!ValidName(name)) {
      Fail("dart security: identity '{}': expected letters, digits, '-' or '_'", name);
    }
  }
  fs::create_directories(dir / "identities");
  if (!fs::exists(dir / "ca.pem")) {
    Run({"openssl", "ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out",
         (dir / "ca.key").string()},
        dir, "the CA key");
    Run({"openssl", "req", "-x509", "-new", "-key", (dir / "ca.key").string(), "-out",
         (dir / "ca.pem").string(), "-days", "3650", "-sha256", "-subj", Subject("dart CA")},
        dir, "the CA certificate");
  }
  for (const std::string& name : identities) {
    const fs::path id = dir / "identities" / name;
    fs::create_directories(id);
    Run({"openssl", "ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out",
         (id / "key.pem").string()},
        dir, "the key of " + name);
    Run({"openssl", "req", "-new", "-key", (id / "key.pem").string(), "-out",
         (id / "cert.csr").string(), "-subj", Subject(name)},
        dir, "the request of " + name);
    Run({"openssl", "x509", "-req", "-in", (id / "cert.csr").string(), "-CA",
         (dir / "ca.pem").string(), "-CAkey", (dir / "ca.key").string(), "-CAcreateserial", "-out",
         (id / "cert.pem").string(), "-days", "3650", "-sha256"},
        dir, "the certificate of " + name);
  }
  Write(dir / "governance.xml", Governance());
  Write(dir / "permissions.xml", Permissions(SecurityIdentities(dir)));
  for (const char* doc : {"governance", "permissions"}) {
    Run({"openssl", "smime", "-sign", "-text", "-in", (dir / (std::string(doc) + ".xml")).string(),
         "-out", (dir / (std::string(doc) + ".p7s")).string(), "-signer", (dir / "ca.pem").string(),
         "-inkey", (dir / "ca.key").string()},
        dir, std::string("signing ") + doc);
  }
}

void ApplySecurity(const SecurityIdentity& identity,
                   eprosima::fastdds::dds::DomainParticipantQos& qos) {
  const fs::path id = identity.dir / "identities" / identity.name;
  auto& p = qos.properties().properties();
  auto set = [&p](const std::string& name, const std::string& value) {
    p.emplace_back(name, value);
  };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", Uri(identity.dir / "ca.pem"));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", Uri(id / "cert.pem"));
  set("dds.sec.auth.builtin.PKI-DH.private_key", Uri(id / "key.pem"));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", Uri(identity.dir / "ca.pem"));
  set("dds.sec.access.builtin.Access-Permissions.governance", Uri(identity.dir / "governance.p7s"));
  set("dds.sec.access.builtin.Access-Permissions.permissions",
      Uri(identity.dir / "permissions.p7s"));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

void SetSecurity(const SecurityIdentity& identity) {
  std::lock_guard<std::mutex> lock(Mutex());
  Value() = identity;
  setenv("DART_SECURITY_DIR", identity.dir.c_str(), 1);
  setenv("DART_SECURITY_IDENTITY", identity.name.c_str(), 1);
}

std::optional<SecurityIdentity> ProcessSecurity() {
  {
    std::lock_guard<std::mutex> lock(Mutex());
    if (Value()) return Value();
  }
  const char* dir = std::getenv("DART_SECURITY_DIR");
  const char* name = std::getenv("DART_SECURITY_IDENTITY");
  if (dir == nullptr || *dir == '\0') return std::nullopt;
  if (name == nullptr || *name == '\0') {
    Fail("DART_SECURITY_DIR={} is set but DART_SECURITY_IDENTITY is not", dir);
  }
  return SecurityIdentity{dir, name};
}

}  // namespace dart::dds

#include "dart/dds/participant.h"

#include <tinyxml2.h>
#include <unistd.h>

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <set>
#include <vector>

#include "dart/core/error.h"
#include "dart/core/log.h"
#include "dart/core/paths.h"
#include "dart/dds/initial_peers.h"
#include "dart/dds/security.h"
#include "dart/dds/statistics.h"

namespace dart::dds {
namespace {

using eprosima::fastrtps::types::ReturnCode_t;

const std::vector<std::string> kBuiltinProfiles = {"default", "loopback", "udp", "secure",
                                                   "discovery_server"};

struct XmlParticipants {
  std::vector<std::string> names;
  std::string default_name;
};

XmlParticipants ScanParticipantProfiles(const std::filesystem::path& file) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS) {
    Fail("DDS profile {}: not valid XML: {} (line {})", file.string(), doc.ErrorStr(),
         doc.ErrorLineNum());
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (root == nullptr || std::string(root->Name()) != "dds") {
    Fail("DDS profile {}: expected a <dds> root element", file.string());
  }
  XmlParticipants found;
  const tinyxml2::XMLElement* profiles = root->FirstChildElement("profiles");
  for (; profiles != nullptr; profiles = profiles->NextSiblingElement("profiles")) {
    for (const auto* p = profiles->FirstChildElement("participant"); p != nullptr;
         p = p->NextSiblingElement("participant")) {
      const char* name = p->Attribute("profile_name");
      if (name == nullptr)
        Fail("DDS profile {}: a <participant> has no profile_name", file.string());
      found.names.emplace_back(name);
      if (p->BoolAttribute("is_default_profile", false)) found.default_name = name;
    }
  }
  return found;
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

void SetProperty(fdds::DomainParticipantQos& qos, const std::string& name,
                 const std::string& value) {
  for (auto& property : qos.properties().properties()) {
    if (property.name() == name) {
      property.value(value);
      property.propagate(true);
      return;
    }
  }
  qos.properties().properties().emplace_back(name, value, true);
}

// Removes a property that dart reads from a profile (not Fast DDS's) and returns its value.
std::string TakeProperty(fdds::DomainParticipantQos& qos, const std::string& name) {
  auto& properties = qos.properties().properties();
  for (auto it = properties.begin(); it != properties.end(); ++it) {
    if (it->name() == name) {
      std::string value = it->value();
      properties.erase(it);
      return value;
    }
  }
  return "";
}

}  // namespace

// $DART_HOST (what `dart launch` names the host: network namespaces share one host name), else
// the host name.
std::string HostName() {
  if (const char* host = std::getenv("DART_HOST"); host != nullptr && *host != '\0') return host;
  char buffer[256] = {};
  if (gethostname(buffer, sizeof(buffer) - 1) != 0) return "unknown";
  return buffer;
}

int DomainIdFromEnv(int fallback) {
  const char* env = std::getenv("DART_DOMAIN");
  if (env == nullptr || *env == '\0') return fallback;
  char* end = nullptr;
  const long value = std::strtol(env, &end, 10);
  if (end == env || *end != '\0' || value < 0 || value > kMaxDomainId) {
    Fail("DART_DOMAIN='{}': expected a DDS domain id in 0..{}", env, kMaxDomainId);
  }
  return static_cast<int>(value);
}

ProfileRef ResolveProfile(const std::string& spec) {
  std::string file_part = spec;
  std::string name_part;
  if (const auto hash = spec.find('#'); hash != std::string::npos) {
    file_part = spec.substr(0, hash);
    name_part = spec.substr(hash + 1);
  }
  if (file_part.empty()) Fail("DDS profile '{}': no file or profile name", spec);
  std::filesystem::path file;
  const bool looks_like_path = file_part.find('/') != std::string::npos ||
                               std::filesystem::path(file_part).extension() == ".xml";
  if (looks_like_path) {
    file = file_part;
    if (!std::filesystem::exists(file)) Fail("DDS profile file {}: does not exist", file.string());
  } else {
    file = ConfigsDir() / "dds" / (file_part + ".xml");
    if (!std::filesystem::exists(file)) {
      const std::string nearest = NearestName(file_part, kBuiltinProfiles);
      Fail("DDS profile '{}': no file {}; known profiles: {}{}", file_part, file.string(),
           Join(kBuiltinProfiles), nearest.empty() ? "" : " (did you mean '" + nearest + "'?)");
    }
  }
  const XmlParticipants found = ScanParticipantProfiles(file);
  ProfileRef ref{file, name_part};
  if (!name_part.empty()) {
    if (std::find(found.names.begin(), found.names.end(), name_part) == found.names.end()) {
      const std::string nearest = NearestName(name_part, found.names);
      Fail("DDS profile file {}: no participant profile '{}' (it has: {}){}", file.string(),
           name_part, Join(found.names),
           nearest.empty() ? "" : "; did you mean '" + nearest + "'?");
    }
  } else if (!found.default_name.empty()) {
    ref.participant_profile = found.default_name;
  } else if (found.names.size() == 1) {
    ref.participant_profile = found.names.front();
  } else if (found.names.empty()) {
    Fail("DDS profile file {}: holds no <participant> profile", file.string());
  } else {
    Fail(
        "DDS profile file {}: holds several participant profiles ({}); choose one with "
        "{}#<name>",
        file.string(), Join(found.names), file.string());
  }
  return ref;
}

bool LoadQosProfiles() {
  static std::once_flag once;
  static bool loaded = false;
  std::call_once(once, [] {
    std::filesystem::path file;
    try {
      file = ConfigsDir() / "dds" / "qos.xml";
    } catch (const std::exception&) {
      return;
    }
    if (!std::filesystem::exists(file)) {
      spdlog::debug("dds: {} not found, using the code defaults of qos.h", file.string());
      return;
    }
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    if (factory->load_XML_profiles_file(file.string()) != ReturnCode_t::RETCODE_OK) {
      Fail("DDS QoS profiles {}: Fast DDS could not load the file (see its log above)",
           file.string());
    }
    loaded = true;
  });
  return loaded;
}

std::shared_ptr<Participant> Participant::Create(const ParticipantOptions& options) {
  if (options.domain_id < 0 || options.domain_id > kMaxDomainId) {
    Fail("DDS domain id {}: expected 0..{}", options.domain_id, kMaxDomainId);
  }
  LoadQosProfiles();
  const ProfileRef ref = ResolveProfile(options.profile);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Loading the same file twice is a no-op in Fast DDS.
  if (factory->load_XML_profiles_file(ref.file.string()) != ReturnCode_t::RETCODE_OK) {
    Fail("DDS profile file {}: Fast DDS could not load it (see its log above)", ref.file.string());
  }
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(ref.participant_profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    Fail("DDS profile file {}: Fast DDS has no participant profile '{}'", ref.file.string(),
         ref.participant_profile);
  }
  qos.name(options.name);
  const DiscoveryChoice discovery = ResolveDiscovery(options.discovery_servers);
  auto& protocol = qos.wire_protocol().builtin.discovery_config.discoveryProtocol;
  if (discovery.servers) {
    ApplyDiscoveryServers(*discovery.servers, options.discovery_role, qos);
    spdlog::debug("dds: participant '{}' is a {} of the Discovery Server(s) {} ({})", options.name,
                  options.discovery_role == DiscoveryRole::kSuperClient ? "super client" : "client",
                  discovery.servers->ToString(), ToString(discovery.source));
  } else if (options.discovery_role == DiscoveryRole::kSuperClient &&
             protocol == eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT) {
    protocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::SUPER_CLIENT;
  }
  // Unicast discovery to listed hosts (--initial-peers, $DART_INITIAL_PEERS, initial_peers.h).
  if (const auto peers = ProcessInitialPeers()) {
    if (discovery.servers) {
      Fail(
          "DDS participant '{}': both initial peers ({}) and Discovery Servers ({}, {}) are "
          "given; a Discovery Server client ignores initial peers: choose one",
          options.name, peers->ToString(), discovery.servers->ToString(),
          ToString(discovery.source));
    }
    ApplyInitialPeers(*peers, options.profile, qos);
    spdlog::debug("dds: participant '{}' announces itself to the initial peers {}", options.name,
                  peers->ToString());
  }
  // Propagated so that a monitor can show where a participant runs.
  SetProperty(qos, "fastdds.physical_data.host", HostName());
  SetProperty(qos, "fastdds.physical_data.process", std::to_string(getpid()));
  if (StatisticsEnabled()) SetProperty(qos, "fastdds.statistics", kAllStatisticsTopics);
  // A profile that requires DDS Security (configs/dds/secure.xml) never joins in clear.
  const std::string security_rule = TakeProperty(qos, "dart.security");
  const auto security = ProcessSecurity();
  if (security_rule == "required" && !security) {
    Fail(
        "DDS profile '{}' ({}) requires DDS Security: give an identity with --security DIR "
        "--identity NAME (or DART_SECURITY_DIR and DART_SECURITY_IDENTITY); `dart security init "
        "DIR` makes one (docs/security.md)",
        options.profile, ref.file.string());
  }
  if (!security_rule.empty() && security_rule != "required") {
    Fail("DDS profile file {}: property dart.security is '{}'; expected 'required'",
         ref.file.string(), security_rule);
  }
  if (security) ApplySecurity(*security, qos);

  std::shared_ptr<Participant> self(new Participant());
  self->domain_id_ = options.domain_id;
  self->name_ = options.name;
  self->profile_ = ref;
  self->discovery_source_ = discovery.source;
  self->participant_ = factory->create_participant(
      static_cast<fdds::DomainId_t>(options.domain_id), qos, options.listener,
      options.listener != nullptr ? fdds::StatusMask::none() : fdds::StatusMask::all());
  if (self->participant_ == nullptr) {
    Fail("DDS: could not create a participant on domain {} with profile '{}' of {}",
         options.domain_id, ref.participant_profile, ref.file.string());
  }
  self->publisher_ = self->participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  self->subscriber_ = self->participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (self->publisher_ == nullptr || self->subscriber_ == nullptr) {
    Fail("DDS: could not create the publisher/subscriber of participant '{}'", options.name);
  }
  spdlog::debug("dds: participant '{}' on domain {} ({}#{})", options.name, options.domain_id,
                ref.file.string(), ref.participant_profile);
  return self;
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->set_listener(nullptr);
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

std::string Participant::GuidPrefix() const {
  return FormatGuidPrefix(participant_->guid().guidPrefix);
}

fdds::Topic* Participant::GetTopic(const std::string& name, const fdds::TypeSupport& type) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name()) {
      Fail("DDS topic '{}': already used with type {}, not {}", name, it->second->get_type_name(),
           type.get_type_name());
    }
    return it->second;
  }
  if (participant_->find_type(type.get_type_name()).empty()) {
    fdds::TypeSupport copy = type;
    if (copy.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      Fail("DDS: could not register type {}", type.get_type_name());
    }
  }
  fdds::Topic* topic =
      participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) Fail("DDS: could not create topic '{}' ({})", name, type.get_type_name());
  topics_[name] = topic;
  return topic;
}

std::string FormatGuidPrefix(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  std::string out;
  for (std::size_t i = 0; i < eprosima::fastrtps::rtps::GuidPrefix_t::size; ++i) {
    out += fmt::format("{}{:02x}", i == 0 ? "" : ".", prefix.value[i]);
  }
  return out;
}

}  // namespace dart::dds

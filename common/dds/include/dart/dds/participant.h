// Participant: one Fast DDS DomainParticipant built from an XML profile in configs/dds/, with
// the process's default Publisher/Subscriber and a cache of its topics (a participant may
// create a topic name only once). Share it through std::shared_ptr: every typed Publisher /
// Subscriber keeps its participant alive.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "dart/dds/discovery.h"

namespace dart::dds {

namespace fdds = eprosima::fastdds::dds;

// DDS domain ids usable with the default port mapping (RTPS: 7400 + 250 * domain < 65536).
inline constexpr int kMaxDomainId = 232;

// The domain id to use: $DART_DOMAIN when set (0..232), else `fallback`. Throws dart::Error on a
// malformed value.
int DomainIdFromEnv(int fallback = 0);

// The host name shown for this process's participants and services: $DART_HOST when set (what
// `dart launch` names the host; network namespaces share one host name), else gethostname().
std::string HostName();

// A resolved profile: the XML file and the participant profile inside it.
struct ProfileRef {
  std::filesystem::path file;
  std::string participant_profile;
};

// Resolves a profile spec: "default", "loopback", "discovery_server" (configs/dds/<name>.xml)
// or a path to an XML file, optionally followed by "#<participant profile name>". Without a
// name the file must hold exactly one <participant> profile (or one marked
// is_default_profile="true"). Throws dart::Error naming the file and what was wrong.
ProfileRef ResolveProfile(const std::string& spec);

// Loads configs/dds/qos.xml (the per-topic-class writer/reader profiles, qos.h) once per
// process; a no-op when it is not found. Returns true when loaded.
bool LoadQosProfiles();

struct ParticipantOptions {
  int domain_id = 0;
  std::string profile = "default";  // see ResolveProfile
  std::string name = "dart";        // participant name shown by `dart monitor`
  // Optional discovery listener (not owned; must outlive the participant).
  fdds::DomainParticipantListener* listener = nullptr;
  // Discovery Servers of this participant; nullopt: --discovery-server, else
  // $ROS_DISCOVERY_SERVER, else the profile's discovery (discovery.h).
  std::optional<DiscoveryServers> discovery_servers = std::nullopt;
  // A monitor is a SUPER_CLIENT: it learns the whole graph, not only what it matches.
  DiscoveryRole discovery_role = DiscoveryRole::kClient;
};

class Participant {
 public:
  // Throws dart::Error when the profile cannot be loaded or the participant not created.
  static std::shared_ptr<Participant> Create(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  fdds::DomainParticipant* get() const { return participant_; }
  fdds::Publisher* publisher() const { return publisher_; }
  fdds::Subscriber* subscriber() const { return subscriber_; }
  int domain_id() const { return domain_id_; }
  const std::string& name() const { return name_; }
  const ProfileRef& profile() const { return profile_; }
  // Where its discovery setting came from (discovery.h).
  DiscoverySource discovery_source() const { return discovery_source_; }
  // The GUID prefix as dotted hex, as the monitor prints it.
  std::string GuidPrefix() const;

  // The topic `name` of type `type`, registering the type and creating the topic on first use.
  // Throws if the name was already created with another type.
  fdds::Topic* GetTopic(const std::string& name, const fdds::TypeSupport& type);

 private:
  Participant() = default;

  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  int domain_id_ = 0;
  std::string name_;
  ProfileRef profile_;
  DiscoverySource discovery_source_ = DiscoverySource::kProfile;
  std::mutex mutex_;
  std::map<std::string, fdds::Topic*> topics_;
};

// The GUID prefix formatted like 01.0f.ab.... (12 bytes).
std::string FormatGuidPrefix(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix);

}  // namespace dart::dds

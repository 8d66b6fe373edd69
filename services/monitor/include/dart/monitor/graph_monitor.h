// GraphMonitor: what is alive on a DDS domain. It joins the domain with its own participant
// and collects
//   - services, from their ServiceStatus on dart/status (transient-local: a late monitor still
//     gets every live service's latest status) and their writers' liveliness;
//   - the DDS graph from Fast DDS discovery callbacks: participants (name, GUID prefix, host),
//     topics with their type and the number of writers/readers;
//   - message rates for the topics whose types it knows (best-effort readers counting samples).
// It publishes nothing, so it does not appear in what it reports.
#pragma once

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dart/dds/participant.h"
#include "dart/dds/pubsub.h"
#include "statusPubSubTypes.h"

namespace dart::monitor {

namespace fdds = eprosima::fastdds::dds;

struct MonitorOptions {
  int domain_id = 0;
  std::string profile = "default";
  std::string name = "dart monitor";
};

struct ServiceView {
  std::string id, kind, host, state, message;
  int pid = 0;
  uint32_t free_slots = 0, busy_slots = 0;
  uint64_t heartbeat = 0;
  double age_s = 0;   // since the service's last status update
  bool alive = true;  // false once its status writer lost liveliness
  std::map<std::string, uint64_t> counters;
};

struct ParticipantView {
  std::string name, guid_prefix, host, process;
};

struct TopicView {
  std::string name, type;
  int writers = 0, readers = 0;
  std::optional<double> rate_hz;  // only for topics the monitor subscribes to
};

struct GraphSnapshot {
  int domain_id = 0;
  double window_s = 0;  // the time the rates were measured over
  std::vector<ServiceView> services;
  std::vector<ParticipantView> participants;
  std::vector<TopicView> topics;
};

nlohmann::json ToJson(const GraphSnapshot& snapshot);
std::string ToText(const GraphSnapshot& snapshot);

class GraphMonitor {
 public:
  explicit GraphMonitor(const MonitorOptions& options);
  ~GraphMonitor();
  GraphMonitor(const GraphMonitor&) = delete;
  GraphMonitor& operator=(const GraphMonitor&) = delete;

  // The current view; rates are over the time since the previous Snapshot (or construction).
  GraphSnapshot Snapshot();

 private:
  class Listener;
  struct Endpoint {
    std::string topic, type, participant;
  };
  struct ServiceEntry {
    dart::msg::ServiceStatus status;
    eprosima::fastrtps::rtps::InstanceHandle_t writer;
    bool alive = true;
  };
  struct RateReader;

  void OnParticipant(const std::string& prefix, ParticipantView view, bool removed);
  void OnEndpoint(bool writer, const std::string& guid, Endpoint endpoint, bool removed);
  void OnStatus(const dart::msg::ServiceStatus& status, const fdds::SampleInfo& info);
  void OnStatusInstance(const fdds::SampleInfo& info);
  void OnLiveliness(const fdds::LivelinessChangedStatus& status);
  void CountSample(const std::string& topic);

  std::mutex mutex_;
  std::map<std::string, ParticipantView> participants_;
  std::map<std::string, Endpoint> writers_, readers_;
  std::map<std::string, ServiceEntry> services_;
  std::map<eprosima::fastrtps::rtps::InstanceHandle_t, std::string> instance_ids_;
  std::map<std::string, uint64_t> counts_;
  std::chrono::steady_clock::time_point window_start_;
  int domain_id_ = 0;
  std::string own_prefix_;

  std::unique_ptr<Listener> listener_;
  std::shared_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Subscriber<dart::msg::ServiceStatusPubSubType>> status_reader_;
  std::vector<std::shared_ptr<void>> rate_readers_;
};

}  // namespace dart::monitor

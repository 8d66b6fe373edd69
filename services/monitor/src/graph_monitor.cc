#include "dart/monitor/graph_monitor.h"

#include <fastdds/rtps/builtin/data/ParticipantProxyData.h>
#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fmt/format.h>

#include <algorithm>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <sstream>

#include "archivePubSubTypes.h"
#include "dart/dds/qos.h"
#include "dart/dds/service.h"
#include "dart/dds/topics.h"
#include "evalPubSubTypes.h"
#include "goalPubSubTypes.h"
#include "modelPubSubTypes.h"
#include "pipelinePubSubTypes.h"
#include "unitree_hgPubSubTypes.h"

namespace dart::monitor {
namespace {

namespace rtps = eprosima::fastrtps::rtps;

std::string GuidString(const rtps::GUID_t& guid) {
  std::ostringstream out;
  out << guid;
  return out.str();
}

std::string Property(const rtps::ParticipantProxyData& data, const std::string& name) {
  for (const auto& property : data.m_properties) {
    if (property.first() == name) return property.second();
  }
  return "";
}

// Counting readers must not disturb the writers: best effort, volatile, latest sample only.
fdds::DataReaderQos CountingQos() {
  fdds::DataReaderQos qos = dds::DefaultReaderQos(dds::TopicClass::kRealtime);
  return qos;
}

}  // namespace

class GraphMonitor::Listener : public fdds::DomainParticipantListener {
 public:
  explicit Listener(GraphMonitor* owner) : owner_(owner) {}

  void on_participant_discovery(fdds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    const auto& data = info.info;
    ParticipantView view;
    view.name = data.m_participantName.to_string();
    view.guid_prefix = dds::FormatGuidPrefix(data.m_guid.guidPrefix);
    view.host = Property(data, "fastdds.physical_data.host");
    view.process = Property(data, "fastdds.physical_data.process");
    const bool removed = info.status == rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT ||
                         info.status == rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT;
    owner_->OnParticipant(view.guid_prefix, view, removed);
  }

  void on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    const auto& data = info.info;
    const bool removed = info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER;
    owner_->OnEndpoint(true, GuidString(data.guid()),
                       {data.topicName().to_string(), data.typeName().to_string(),
                        dds::FormatGuidPrefix(data.guid().guidPrefix)},
                       removed);
  }

  void on_subscriber_discovery(fdds::DomainParticipant*,
                               rtps::ReaderDiscoveryInfo&& info) override {
    const auto& data = info.info;
    const bool removed = info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER;
    owner_->OnEndpoint(false, GuidString(data.guid()),
                       {data.topicName().to_string(), data.typeName().to_string(),
                        dds::FormatGuidPrefix(data.guid().guidPrefix)},
                       removed);
  }

 private:
  GraphMonitor* owner_;
};

GraphMonitor::GraphMonitor(const MonitorOptions& options)
    : window_start_(std::chrono::steady_clock::now()), domain_id_(options.domain_id) {
  listener_ = std::make_unique<Listener>(this);
  participant_ = dds::Participant::Create({.domain_id = options.domain_id,
                                           .profile = options.profile,
                                           .name = options.name,
                                           .listener = listener_.get(),
                                           .discovery_role = dds::DiscoveryRole::kSuperClient});
  {
    // Fast DDS reports the monitor's own readers too; they are not part of the graph it shows.
    std::lock_guard<std::mutex> lock(mutex_);
    own_prefix_ = participant_->GuidPrefix();
    std::erase_if(readers_, [&](const auto& e) { return e.second.participant == own_prefix_; });
  }

  dds::Subscriber<dart::msg::ServiceStatusPubSubType>::Callbacks status_cb;
  status_cb.on_sample = [this](const dart::msg::ServiceStatus& s, const fdds::SampleInfo& i) {
    OnStatus(s, i);
  };
  status_cb.on_instance = [this](const fdds::SampleInfo& i) { OnStatusInstance(i); };
  status_cb.on_liveliness = [this](const fdds::LivelinessChangedStatus& s) { OnLiveliness(s); };
  status_reader_ = std::make_unique<dds::Subscriber<dart::msg::ServiceStatusPubSubType>>(
      participant_, dds::topics::kStatus, dds::TopicClass::kStatus, status_cb);

  // One counting reader per known topic.
  auto add = [this]<typename PubSubT>(const char* topic, PubSubT*) {
    typename dds::Subscriber<PubSubT>::Callbacks cb;
    const std::string name = topic;
    cb.on_sample = [this, name](const typename PubSubT::type&, const fdds::SampleInfo&) {
      CountSample(name);
    };
    rate_readers_.push_back(
        std::make_shared<dds::Subscriber<PubSubT>>(participant_, topic, CountingQos(), cb));
  };
  add(dds::topics::kPipelineCommand, static_cast<dart::msg::PipelineCommandPubSubType*>(nullptr));
  add(dds::topics::kPipelineState, static_cast<dart::msg::PipelineStatePubSubType*>(nullptr));
  add(dds::topics::kGoals, static_cast<dart::msg::GoalBatchPubSubType*>(nullptr));
  add(dds::topics::kEvalJobs, static_cast<dart::msg::EvalJobPubSubType*>(nullptr));
  add(dds::topics::kEvalResults, static_cast<dart::msg::EvalResultPubSubType*>(nullptr));
  add(dds::topics::kArchiveStats, static_cast<dart::msg::ArchiveStatsPubSubType*>(nullptr));
  add(dds::topics::kModels, static_cast<dart::msg::ModelUpdatePubSubType*>(nullptr));
  add(dds::topics::kLowCmd, static_cast<unitree_hg::msg::dds_::LowCmd_PubSubType*>(nullptr));
  add(dds::topics::kLowState, static_cast<unitree_hg::msg::dds_::LowState_PubSubType*>(nullptr));
}

GraphMonitor::~GraphMonitor() {
  rate_readers_.clear();
  status_reader_.reset();
  participant_.reset();
}

void GraphMonitor::OnParticipant(const std::string& prefix, ParticipantView view, bool removed) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!removed) {
    participants_[prefix] = std::move(view);
    return;
  }
  participants_.erase(prefix);
  for (auto* endpoints : {&writers_, &readers_}) {
    std::erase_if(*endpoints, [&](const auto& e) { return e.second.participant == prefix; });
  }
}

void GraphMonitor::OnEndpoint(bool writer, const std::string& guid, Endpoint endpoint,
                              bool removed) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto& endpoints = writer ? writers_ : readers_;
  if (endpoint.participant == own_prefix_) return;
  if (removed) {
    endpoints.erase(guid);
  } else {
    endpoints[guid] = std::move(endpoint);
  }
}

void GraphMonitor::OnStatus(const dart::msg::ServiceStatus& status, const fdds::SampleInfo& info) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string id = status.service_id().c_str();
  auto& entry = services_[id];
  entry.status = status;
  entry.writer = info.publication_handle;
  entry.alive = true;
  instance_ids_[info.instance_handle] = id;
  counts_[dds::topics::kStatus]++;
}

void GraphMonitor::OnStatusInstance(const fdds::SampleInfo& info) {
  // Disposed, or no writer left (the service's process is gone): forget it.
  if (info.instance_state == fdds::ALIVE_INSTANCE_STATE) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = instance_ids_.find(info.instance_handle); it != instance_ids_.end()) {
    services_.erase(it->second);
    instance_ids_.erase(it);
  }
}

void GraphMonitor::OnLiveliness(const fdds::LivelinessChangedStatus& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [id, entry] : services_) {
    if (entry.writer == status.last_publication_handle) {
      if (status.not_alive_count_change > 0) entry.alive = false;
      if (status.alive_count_change > 0) entry.alive = true;
    }
  }
}

void GraphMonitor::CountSample(const std::string& topic) {
  std::lock_guard<std::mutex> lock(mutex_);
  counts_[topic]++;
}

GraphSnapshot GraphMonitor::Snapshot() {
  std::lock_guard<std::mutex> lock(mutex_);
  GraphSnapshot snap;
  snap.domain_id = domain_id_;
  const auto now = std::chrono::steady_clock::now();
  snap.window_s = std::chrono::duration<double>(now - window_start_).count();
  window_start_ = now;
  const int64_t now_ns = dds::NowNs();
  for (const auto& [id, entry] : services_) {
    const auto& s = entry.status;
    ServiceView view;
    view.id = id;
    view.kind = s.kind().c_str();
    view.host = s.host().c_str();
    view.pid = s.pid();
    view.state = dds::StateName(s.state());
    view.message = s.message();
    view.free_slots = s.free_slots();
    view.busy_slots = s.busy_slots();
    view.heartbeat = s.heartbeat();
    view.age_s = static_cast<double>(now_ns - s.updated_ns()) * 1e-9;
    view.alive = entry.alive;
    for (const auto& c : s.counters()) view.counters[c.name().c_str()] = c.value();
    snap.services.push_back(std::move(view));
  }
  for (const auto& [prefix, participant] : participants_) snap.participants.push_back(participant);
  std::map<std::string, TopicView> topics;
  auto add_endpoints = [&](const std::map<std::string, Endpoint>& endpoints, bool writer) {
    for (const auto& [guid, e] : endpoints) {
      auto& topic = topics[e.topic];
      topic.name = e.topic;
      if (topic.type.empty()) topic.type = e.type;
      (writer ? topic.writers : topic.readers)++;
    }
  };
  add_endpoints(writers_, true);
  add_endpoints(readers_, false);
  // Rates for the topics the monitor subscribes to (dart/status always).
  std::vector<std::string> known = {dds::topics::kStatus};
  for (const char* t :
       {dds::topics::kPipelineCommand, dds::topics::kPipelineState, dds::topics::kGoals,
        dds::topics::kEvalJobs, dds::topics::kEvalResults, dds::topics::kArchiveStats,
        dds::topics::kModels, dds::topics::kLowCmd, dds::topics::kLowState}) {
    known.emplace_back(t);
  }
  for (auto& [name, topic] : topics) {
    if (std::find(known.begin(), known.end(), name) != known.end()) {
      topic.rate_hz = snap.window_s > 0 ? static_cast<double>(counts_[name]) / snap.window_s : 0;
    }
    snap.topics.push_back(topic);
  }
  counts_.clear();
  return snap;
}

nlohmann::json ToJson(const GraphSnapshot& snap) {
  nlohmann::json out;
  out["domain"] = snap.domain_id;
  out["window_s"] = snap.window_s;
  out["services"] = nlohmann::json::array();
  for (const auto& s : snap.services) {
    out["services"].push_back({{"id", s.id},
                               {"kind", s.kind},
                               {"host", s.host},
                               {"pid", s.pid},
                               {"state", s.state},
                               {"alive", s.alive},
                               {"free_slots", s.free_slots},
                               {"busy_slots", s.busy_slots},
                               {"heartbeat", s.heartbeat},
                               {"age_s", s.age_s},
                               {"message", s.message},
                               {"counters", s.counters}});
  }
  out["participants"] = nlohmann::json::array();
  for (const auto& p : snap.participants) {
    out["participants"].push_back(
        {{"name", p.name}, {"guid_prefix", p.guid_prefix}, {"host", p.host}, {"pid", p.process}});
  }
  out["topics"] = nlohmann::json::array();
  for (const auto& t : snap.topics) {
    nlohmann::json topic = {
        {"name", t.name}, {"type", t.type}, {"writers", t.writers}, {"readers", t.readers}};
    topic["rate_hz"] = t.rate_hz ? nlohmann::json(*t.rate_hz) : nlohmann::json(nullptr);
    out["topics"].push_back(topic);
  }
  return out;
}

std::string ToText(const GraphSnapshot& snap) {
  std::string out =
      fmt::format("domain {}: {} service(s), {} participant(s), {} topic(s)\n", snap.domain_id,
                  snap.services.size(), snap.participants.size(), snap.topics.size());
  out += fmt::format("\n{:<28} {:<12} {:<16} {:>7} {:<13} {:>5} {:>5} {:>7}\n", "SERVICE", "KIND",
                     "HOST", "PID", "STATE", "FREE", "BUSY", "AGE");
  for (const auto& s : snap.services) {
    out += fmt::format("{:<28} {:<12} {:<16} {:>7} {:<13} {:>5} {:>5} {:>6.1f}s\n", s.id, s.kind,
                       s.host, s.pid, s.alive ? s.state : s.state + " (lost)", s.free_slots,
                       s.busy_slots, s.age_s);
  }
  out += fmt::format("\n{:<28} {:<36} {}\n", "PARTICIPANT", "GUID PREFIX", "HOST");
  for (const auto& p : snap.participants) {
    out += fmt::format("{:<28} {:<36} {}\n", p.name, p.guid_prefix, p.host);
  }
  out += fmt::format("\n{:<24} {:<34} {:>7} {:>7} {:>9}\n", "TOPIC", "TYPE", "WRITERS", "READERS",
                     "RATE");
  for (const auto& t : snap.topics) {
    out += fmt::format("{:<24} {:<34} {:>7} {:>7} {:>9}\n", t.name, t.type, t.writers, t.readers,
                       t.rate_hz ? fmt::format("{:.1f}/s", *t.rate_hz) : "-");
  }
  return out;
}

}  // namespace dart::monitor

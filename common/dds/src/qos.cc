#include "dart/dds/qos.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "dart/dds/participant.h"

namespace dart::dds {
namespace {

namespace f = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::types::ReturnCode_t;

Duration_t ToDuration(std::chrono::milliseconds ms) {
  return Duration_t(static_cast<int32_t>(ms.count() / 1000),
                    static_cast<uint32_t>((ms.count() % 1000) * 1000000));
}

struct Common {
  f::ReliabilityQosPolicyKind reliability = f::RELIABLE_RELIABILITY_QOS;
  f::DurabilityQosPolicyKind durability = f::VOLATILE_DURABILITY_QOS;
  f::HistoryQosPolicyKind history = f::KEEP_LAST_HISTORY_QOS;
  int32_t depth = 1;
};

Common CommonFor(TopicClass c) {
  switch (c) {
    case TopicClass::kStatus:
    case TopicClass::kControl:
    case TopicClass::kModels:
      return {f::RELIABLE_RELIABILITY_QOS, f::TRANSIENT_LOCAL_DURABILITY_QOS,
              f::KEEP_LAST_HISTORY_QOS, 1};
    case TopicClass::kGoals:
      return {f::RELIABLE_RELIABILITY_QOS, f::VOLATILE_DURABILITY_QOS, f::KEEP_LAST_HISTORY_QOS, 8};
    case TopicClass::kWork:
      return {f::RELIABLE_RELIABILITY_QOS, f::VOLATILE_DURABILITY_QOS, f::KEEP_ALL_HISTORY_QOS, 1};
    case TopicClass::kRealtime:
      return {f::BEST_EFFORT_RELIABILITY_QOS, f::VOLATILE_DURABILITY_QOS, f::KEEP_LAST_HISTORY_QOS,
              1};
  }
  return {};
}

template <typename Qos>
void ApplyCommon(Qos& qos, const Common& common) {
  qos.reliability().kind = common.reliability;
  qos.durability().kind = common.durability;
  qos.history().kind = common.history;
  qos.history().depth = common.depth;
  // Keyed topics (a status per service, a job/result per job id) would hit Fast DDS's default
  // of 10 instances; values <= 0 mean unlimited (and Fast DDS requires all three unlimited
  // together). History stays bounded: keep-last depth, and volatile keep-all writers drop a
  // sample once every reader acknowledged it.
  qos.resource_limits().max_instances = 0;
  qos.resource_limits().max_samples_per_instance = 0;
  qos.resource_limits().max_samples = 0;
  // Keep-all with unlimited history cannot use data sharing's fixed shared pool: with Fast DDS's
  // AUTO, a writer of a bounded type (DeployTransition, 372 bytes) failed its first write with
  // OUT_OF_RESOURCES (Fast DDS 2.9.1). The unbounded types (jobs, results) never used it.
  if (common.history == f::KEEP_ALL_HISTORY_QOS) qos.data_sharing().off();
}

}  // namespace

std::string ClassName(TopicClass c) {
  switch (c) {
    case TopicClass::kStatus:
      return "status";
    case TopicClass::kControl:
      return "control";
    case TopicClass::kGoals:
      return "goals";
    case TopicClass::kWork:
      return "work";
    case TopicClass::kModels:
      return "models";
    case TopicClass::kRealtime:
      return "realtime";
  }
  return "unknown";
}

std::string WriterProfileName(TopicClass c) { return "dart_" + ClassName(c) + "_writer"; }
std::string ReaderProfileName(TopicClass c) { return "dart_" + ClassName(c) + "_reader"; }

f::DataWriterQos DefaultWriterQos(TopicClass c) {
  f::DataWriterQos qos = f::DATAWRITER_QOS_DEFAULT;
  ApplyCommon(qos, CommonFor(c));
  if (c == TopicClass::kStatus) {
    qos.liveliness().kind = f::MANUAL_BY_TOPIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = ToDuration(kStatusLease);
    qos.liveliness().announcement_period = ToDuration(kHeartbeatPeriod);
  }
  if (c == TopicClass::kModels) {
    qos.publish_mode().kind = f::ASYNCHRONOUS_PUBLISH_MODE;
  }
  return qos;
}

f::DataReaderQos DefaultReaderQos(TopicClass c) {
  f::DataReaderQos qos = f::DATAREADER_QOS_DEFAULT;
  ApplyCommon(qos, CommonFor(c));
  if (c == TopicClass::kStatus) {
    // Fast DDS tracks writer liveliness only for readers with a finite lease; AUTOMATIC with
    // the writers' lease matches their MANUAL_BY_TOPIC offer.
    qos.liveliness().kind = f::AUTOMATIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = ToDuration(kStatusLease);
  }
  return qos;
}

f::DataWriterQos WriterQos(const Participant& participant, TopicClass c) {
  f::DataWriterQos qos;
  if (LoadQosProfiles() && participant.publisher()->get_datawriter_qos_from_profile(
                               WriterProfileName(c), qos) == ReturnCode_t::RETCODE_OK) {
    return qos;
  }
  return DefaultWriterQos(c);
}

f::DataReaderQos ReaderQos(const Participant& participant, TopicClass c) {
  f::DataReaderQos qos;
  if (LoadQosProfiles() && participant.subscriber()->get_datareader_qos_from_profile(
                               ReaderProfileName(c), qos) == ReturnCode_t::RETCODE_OK) {
    return qos;
  }
  return DefaultReaderQos(c);
}

}  // namespace dart::dds

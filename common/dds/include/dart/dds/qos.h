// QoS per topic class (design.md's table, docs/topics.md). The values live in configs/dds/qos.xml
// as data_writer/data_reader profiles named "dart_<class>_writer" / "dart_<class>_reader"; the
// code defaults below are the same values, used when the XML is not found. A test checks that
// the two agree.
#pragma once

#include <chrono>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <string>

namespace dart::dds {

enum class TopicClass {
  kStatus,    // dart/status: reliable, transient-local, keep-last 1 per service, liveliness lease
  kControl,   // dart/pipeline/*, dart/archive/stats: reliable, transient-local, keep-last 1
  kGoals,     // dart/goals: reliable, volatile, keep-last 8
  kWork,      // dart/eval/jobs, dart/eval/results: reliable, keep-all
  kModels,    // dart/models: reliable, transient-local keep-last 1, asynchronous publish
  kRealtime,  // rt/lowcmd, rt/lowstate: best effort, keep-last 1 (as unitree_sdk2)
};

// Liveliness of a service's status writer: MANUAL_BY_TOPIC, so a service that stops
// heartbeating (hung or dead) loses liveliness after the lease even if its process lives.
inline constexpr std::chrono::milliseconds kStatusLease{2000};
inline constexpr std::chrono::milliseconds kHeartbeatPeriod{500};

std::string ClassName(TopicClass topic_class);  // "status", "control", ...
std::string WriterProfileName(TopicClass topic_class);
std::string ReaderProfileName(TopicClass topic_class);

eprosima::fastdds::dds::DataWriterQos DefaultWriterQos(TopicClass topic_class);
eprosima::fastdds::dds::DataReaderQos DefaultReaderQos(TopicClass topic_class);

class Participant;

// The XML profile when configs/dds/qos.xml is loaded (LoadQosProfiles), else the code default.
eprosima::fastdds::dds::DataWriterQos WriterQos(const Participant& participant,
                                                TopicClass topic_class);
eprosima::fastdds::dds::DataReaderQos ReaderQos(const Participant& participant,
                                                TopicClass topic_class);

}  // namespace dart::dds

// Fast DDS statistics (docs/multi-host.md, "Debugging the graph"): with them on, every dart
// participant publishes the `_fastdds_statistics_*` topics (latencies, throughput, RTPS
// counters, discovery, physical data) that eProsima's Fast DDS Monitor reads. On for this
// process through `--statistics` (every command that joins the bus), for the processes it starts
// through $FASTDDS_STATISTICS (which Fast DDS reads itself), or in a profile with the participant
// property `fastdds.statistics`.
#pragma once

namespace dart::dds {

// Every statistics topic of Fast DDS 2.9, in the syntax of `fastdds.statistics`.
inline constexpr const char* kAllStatisticsTopics =
    "HISTORY_LATENCY_TOPIC;NETWORK_LATENCY_TOPIC;PUBLICATION_THROUGHPUT_TOPIC;"
    "SUBSCRIPTION_THROUGHPUT_TOPIC;RTPS_SENT_TOPIC;RTPS_LOST_TOPIC;HEARTBEAT_COUNT_TOPIC;"
    "ACKNACK_COUNT_TOPIC;NACKFRAG_COUNT_TOPIC;GAP_COUNT_TOPIC;DATA_COUNT_TOPIC;"
    "RESENT_DATAS_TOPIC;SAMPLE_DATAS_TOPIC;PDP_PACKETS_TOPIC;EDP_PACKETS_TOPIC;DISCOVERY_TOPIC;"
    "PHYSICAL_DATA_TOPIC";

// Statistics for the participants this process creates from now on; also exports
// $FASTDDS_STATISTICS for its children. Call before any thread exists (the command line does).
void EnableStatistics();
bool StatisticsEnabled();

}  // namespace dart::dds

// The topic names of the pipeline (docs/topics.md has types, QoS and who talks to whom).
#pragma once

namespace dart::dds::topics {

inline constexpr const char* kStatus = "dart/status";
inline constexpr const char* kPipelineCommand = "dart/pipeline/command";
inline constexpr const char* kPipelineState = "dart/pipeline/state";
inline constexpr const char* kGoalRequests = "dart/goals/requests";
inline constexpr const char* kGoals = "dart/goals";
inline constexpr const char* kCandidates = "dart/eval/candidates";
inline constexpr const char* kEvalJobs = "dart/eval/jobs";
inline constexpr const char* kEvalResults = "dart/eval/results";
inline constexpr const char* kEvalAcks = "dart/eval/acks";
inline constexpr const char* kArchiveStats = "dart/archive/stats";
inline constexpr const char* kTrainRequests = "dart/train/requests";
inline constexpr const char* kModels = "dart/models";
// unitree_sdk2's topics for the G1 (deploy <-> robot or sim bridge).
inline constexpr const char* kLowCmd = "rt/lowcmd";
inline constexpr const char* kLowState = "rt/lowstate";

}  // namespace dart::dds::topics

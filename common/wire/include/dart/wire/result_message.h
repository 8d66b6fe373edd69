// The archive's records on the wire: archive::ResultRecord (+ its clips) <-> dart::msg::EvalResult
// (idl/dart/eval.idl), the curriculum's zones and the archive's sources <-> their IDL enums, and
// sampled goals <-> dart::msg::Goal. Every evaluator builds its EvalResult with ToMessage and
// the archive reads it with FromMessage, so the two sides cannot drift apart.
#pragma once

#include <optional>
#include <string>

#include "dart/archive/records.h"
#include "dart/curriculum/curriculum.h"
#include "eval.h"
#include "goal.h"

namespace dart::wire {

dart::msg::GoalZone ToMessage(std::optional<curriculum::Zone> zone);  // nullopt: ZONE_NONE
std::optional<curriculum::Zone> ZoneFromMessage(dart::msg::GoalZone zone);
dart::msg::ClipSource ToMessage(archive::EliteSource source);
archive::EliteSource SourceFromMessage(dart::msg::ClipSource source);

dart::msg::Goal ToMessage(const curriculum::SampledGoal& goal);
// Throws dart::Error when the goal has not `dims` values or one is not finite.
curriculum::SampledGoal GoalFromMessage(const dart::msg::Goal& goal, int dims,
                                        const std::string& source);

// A result with its clips (both or neither): what the archive inserts.
struct ResultWithClips {
  archive::ResultRecord record;
  archive::EliteSource source = archive::EliteSource::kGenerated;
  std::optional<motion::Clip> rollout, reference;
};

// The record's fields (not bin, out_of_grid, elite and created_ns, which the archive decides),
// with the clips when given (`reference` null: none sent).
dart::msg::EvalResult ToMessage(const archive::ResultRecord& record, archive::EliteSource source,
                                const motion::Clip* rollout, const motion::Clip* reference);
// Throws dart::Error for a result without a job id, with a non-finite number or with a clip that
// does not hold what it claims (wire::FromMessage of the clip).
ResultWithClips FromMessage(const dart::msg::EvalResult& message);

}  // namespace dart::wire

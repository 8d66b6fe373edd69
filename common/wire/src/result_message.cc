#include "dart/wire/result_message.h"

#include <cmath>

#include "dart/core/error.h"
#include "dart/wire/clip_message.h"

namespace dart::wire {
namespace {

void CheckFinite(const std::vector<double>& values, const char* what, const std::string& source) {
  for (double v : values) {
    if (!std::isfinite(v)) Fail("{}: {} has a non-finite value ({})", source, what, v);
  }
}

}  // namespace

dart::msg::GoalZone ToMessage(std::optional<curriculum::Zone> zone) {
  if (!zone) return dart::msg::GoalZone::ZONE_NONE;
  switch (*zone) {
    case curriculum::Zone::kRefine:
      return dart::msg::GoalZone::ZONE_REFINE;
    case curriculum::Zone::kExplore:
      return dart::msg::GoalZone::ZONE_EXPLORE;
    case curriculum::Zone::kFrontier:
      return dart::msg::GoalZone::ZONE_FRONTIER;
  }
  return dart::msg::GoalZone::ZONE_NONE;
}

std::optional<curriculum::Zone> ZoneFromMessage(dart::msg::GoalZone zone) {
  switch (zone) {
    case dart::msg::GoalZone::ZONE_REFINE:
      return curriculum::Zone::kRefine;
    case dart::msg::GoalZone::ZONE_EXPLORE:
      return curriculum::Zone::kExplore;
    case dart::msg::GoalZone::ZONE_FRONTIER:
      return curriculum::Zone::kFrontier;
    case dart::msg::GoalZone::ZONE_NONE:
      return std::nullopt;
  }
  return std::nullopt;
}

dart::msg::ClipSource ToMessage(archive::EliteSource source) {
  switch (source) {
    case archive::EliteSource::kSeed:
      return dart::msg::ClipSource::SOURCE_SEED;
    case archive::EliteSource::kGenerated:
      return dart::msg::ClipSource::SOURCE_GENERATED;
    case archive::EliteSource::kImported:
      return dart::msg::ClipSource::SOURCE_IMPORTED;
  }
  return dart::msg::ClipSource::SOURCE_GENERATED;
}

archive::EliteSource SourceFromMessage(dart::msg::ClipSource source) {
  switch (source) {
    case dart::msg::ClipSource::SOURCE_SEED:
      return archive::EliteSource::kSeed;
    case dart::msg::ClipSource::SOURCE_GENERATED:
      return archive::EliteSource::kGenerated;
    case dart::msg::ClipSource::SOURCE_IMPORTED:
      return archive::EliteSource::kImported;
  }
  return archive::EliteSource::kGenerated;
}

dart::msg::Goal ToMessage(const curriculum::SampledGoal& goal) {
  dart::msg::Goal m;
  m.goal(std::vector<double>(goal.goal.data(), goal.goal.data() + goal.goal.size()));
  m.bin_id(static_cast<int32_t>(goal.bin));
  m.zone(ToMessage(std::optional<curriculum::Zone>(goal.zone)));
  return m;
}

curriculum::SampledGoal GoalFromMessage(const dart::msg::Goal& goal, int dims,
                                        const std::string& source) {
  if (goal.goal().size() != static_cast<size_t>(dims)) {
    Fail("{}: a goal of {} values, the goal space has {} axes", source, goal.goal().size(), dims);
  }
  CheckFinite(goal.goal(), "goal", source);
  curriculum::SampledGoal out;
  out.goal = Eigen::Map<const Eigen::VectorXd>(goal.goal().data(), dims);
  out.bin = goal.bin_id();
  out.zone = ZoneFromMessage(goal.zone()).value_or(curriculum::Zone::kFrontier);
  return out;
}

dart::msg::EvalResult ToMessage(const archive::ResultRecord& r, archive::EliteSource source,
                                const motion::Clip* rollout, const motion::Clip* reference) {
  dart::msg::EvalResult m;
  m.job_id(r.job_id);
  m.worker_id(r.worker);
  m.attempt(static_cast<uint32_t>(r.attempt));
  m.task(r.task);
  m.tracker(r.tracker);
  m.generator_version(static_cast<uint32_t>(r.generator_version));
  m.tracker_version(static_cast<uint32_t>(r.tracker_version));
  m.generation(static_cast<uint32_t>(r.generation));
  m.iteration(static_cast<uint32_t>(r.iteration));
  m.goal(r.requested_goal);
  m.zone(ToMessage(r.zone));
  m.source(ToMessage(source));
  m.evaluated(r.evaluated);
  m.fitness(r.fitness);
  m.product(r.product);
  m.gate(r.gate);
  m.terms().pos(r.terms[0]);
  m.terms().vel(r.terms[1]);
  m.terms().contact(r.terms[2]);
  m.terms().root_pos(r.terms[3]);
  m.terms().root_ori(r.terms[4]);
  m.terms().leg(r.terms[5]);
  m.terms().obj(r.terms[6]);
  m.fell(r.fell);
  m.fall_reason(r.fall_reason);
  m.tracked_duration_s(r.tracked_s);
  m.clip_duration_s(r.clip_s);
  m.achieved_goal(r.achieved_goal);
  if (rollout != nullptr) m.rollout().push_back(wire::ToMessage(*rollout));
  if (reference != nullptr) m.reference().push_back(wire::ToMessage(*reference));
  m.wall_time_s(r.wall_s);
  m.error(r.error);
  return m;
}

ResultWithClips FromMessage(const dart::msg::EvalResult& m) {
  const std::string id = m.job_id().to_string();
  if (id.empty()) Fail("result without a job id");
  const std::string source = "result of job " + id;
  ResultWithClips out;
  archive::ResultRecord& r = out.record;
  r.job_id = id;
  r.attempt = static_cast<int>(m.attempt());
  r.worker = m.worker_id();
  r.task = m.task();
  r.tracker = m.tracker();
  r.generator_version = m.generator_version();
  r.tracker_version = m.tracker_version();
  r.generation = static_cast<int>(m.generation());
  r.iteration = static_cast<int>(m.iteration());
  CheckFinite(m.goal(), "goal", source);
  CheckFinite(m.achieved_goal(), "achieved_goal", source);
  r.requested_goal = m.goal();
  r.achieved_goal = m.achieved_goal();
  r.zone = ZoneFromMessage(m.zone());
  out.source = SourceFromMessage(m.source());
  r.evaluated = m.evaluated();
  const std::vector<double> numbers = {m.fitness(),
                                       m.product(),
                                       m.gate(),
                                       m.terms().pos(),
                                       m.terms().vel(),
                                       m.terms().contact(),
                                       m.terms().root_pos(),
                                       m.terms().root_ori(),
                                       m.terms().leg(),
                                       m.terms().obj(),
                                       m.tracked_duration_s(),
                                       m.clip_duration_s(),
                                       m.wall_time_s()};
  CheckFinite(numbers, "a fitness term or duration", source);
  r.fitness = m.fitness();
  r.product = m.product();
  r.gate = m.gate();
  r.terms = {m.terms().pos(),      m.terms().vel(), m.terms().contact(), m.terms().root_pos(),
             m.terms().root_ori(), m.terms().leg(), m.terms().obj()};
  r.fell = m.fell();
  r.fall_reason = m.fall_reason();
  r.tracked_s = m.tracked_duration_s();
  r.clip_s = m.clip_duration_s();
  r.wall_s = m.wall_time_s();
  r.error = m.error();
  if (!m.rollout().empty()) out.rollout = wire::FromMessage(m.rollout()[0], source + " rollout");
  if (!m.reference().empty()) {
    out.reference = wire::FromMessage(m.reference()[0], source + " reference");
  }
  return out;
}

}  // namespace dart::wire

#include "dart/tracking/tracker.h"

#include <fmt/ranges.h>

#include <algorithm>

#include "dart/core/error.h"
#include "dart/tracking/playback_tracker.h"
#include "dart/tracking/policy_tracker.h"
#include "dart/tracking/wbc_tracker.h"

namespace dart::tracking {
namespace {

struct Entry {
  const char* name;
  const char* summary;
  std::unique_ptr<Tracker> (*make)(const Config& config);
};

// The registry: every tracker the project has, in one list.
const std::vector<Entry>& Registry() {
  static const std::vector<Entry> entries = {
      {"wbc",
       "whole-body control: inverse dynamics with contact forces in friction pyramids, CoM "
       "and pelvis feedback, PD around the reference",
       [](const Config& c) -> std::unique_ptr<Tracker> {
         return std::make_unique<WbcTracker>(WbcTrackerOptions::FromConfig(c));
       }},
      {"playback", "PD to the reference joints with the joint table's gains (baseline)",
       [](const Config& c) -> std::unique_ptr<Tracker> {
         return std::make_unique<PlaybackTracker>(PlaybackOptions::FromConfig(c));
       }},
      {"policy",
       "the learned tracking policy (BeyondMimic's observation, an MLP actor) from its "
       "checkpoint (key checkpoint)",
       [](const Config& c) -> std::unique_ptr<Tracker> {
         return std::make_unique<PolicyTracker>(PolicyTrackerOptions::FromConfig(c));
       }},
  };
  return entries;
}

}  // namespace

std::vector<std::string> TrackerNames() {
  std::vector<std::string> names;
  for (const auto& e : Registry()) names.emplace_back(e.name);
  return names;
}

std::unique_ptr<Tracker> MakeTracker(const std::string& name, const Config& config) {
  for (const auto& e : Registry()) {
    if (name == e.name) return e.make(config);
  }
  const std::string near = NearestName(name, TrackerNames());
  std::string known;
  for (const auto& n : TrackerNames()) known += (known.empty() ? "" : ", ") + n;
  Fail("unknown tracker '{}' (registered: {}){}", name, known,
       near.empty() ? "" : fmt::format("; did you mean '{}'?", near));
}

std::unique_ptr<Tracker> MakeTracker(const std::string& name) {
  return MakeTracker(name, Config::Parse("{}", "<defaults of tracker " + name + ">"));
}

Config TaskTrackerConfig(const std::string& name, const tasks::Task& task,
                         const std::optional<Config>& overrides) {
  const auto& per_tracker = task.spec().tracker_options;
  const std::vector<std::string> names = TrackerNames();
  for (const auto& [tracker, text] : per_tracker) {
    if (std::find(names.begin(), names.end(), tracker) == names.end()) {
      const std::string near = NearestName(tracker, names);
      Fail("{}: key 'tracker_options.{}': not a registered tracker ({}){}", task.spec().file,
           tracker, fmt::join(names, ", "),
           near.empty() ? "" : fmt::format("; did you mean '{}'?", near));
    }
  }
  const auto it = per_tracker.find(name);
  Config base =
      it == per_tracker.end()
          ? Config::Parse("{}", "<defaults of tracker " + name + ">")
          : Config::Parse(
                it->second,
                fmt::format("{} (tracker_options.{})",
                            task.spec().file.empty() ? task.name() : task.spec().file, name));
  return overrides ? Config::Merge(base, *overrides) : base;
}

std::unique_ptr<Tracker> MakeTracker(const std::string& name, const tasks::Task& task,
                                     const std::optional<Config>& overrides) {
  return MakeTracker(name, TaskTrackerConfig(name, task, overrides));
}

}  // namespace dart::tracking

#include "dart/seeds/seed_scripts.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "dart/core/error.h"
#include "script.h"

namespace dart::seeds {

std::pair<const char*, const char*> GoalKeys(GoalForm form) {
  return form == GoalForm::kPolar ? std::pair{"distance", "angle_deg"}
                                  : std::pair{"height", "distance"};
}

const std::vector<SeedScript>& SeedScriptRegistry() {
  // The explicit list: a new script adds one file in scripts/ and one line here.
  static const std::vector<SeedScript> kScripts = {
      PushSeedScript(),
      KickSeedScript(),
      HandoffSeedScript(),
      PickPlaceSeedScript(),
  };
  return kScripts;
}

const std::vector<std::string>& SeedTaskNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const SeedScript& s : SeedScriptRegistry()) n.push_back(s.task);
    return n;
  }();
  return names;
}

const SeedScript& FindSeedScript(const std::string& task) {
  for (const SeedScript& s : SeedScriptRegistry()) {
    if (s.task == task) return s;
  }
  const std::vector<std::string>& names = SeedTaskNames();
  const std::string near = NearestName(task, names);
  Fail("dart seeds: task '{}' has no seed script{}; the tasks with seeds are {}", task,
       near.empty() ? std::string() : fmt::format(" (did you mean '{}'?)", near),
       fmt::join(names, ", "));
}

}  // namespace dart::seeds

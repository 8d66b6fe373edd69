#include "dart/curriculum/curriculum_options.h"

#include <algorithm>
#include <cmath>

#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/tasks/task_registry.h"

namespace dart::curriculum {
namespace {

std::string Where(const Config& cfg) { return cfg.prefix().empty() ? "" : cfg.prefix() + "."; }

}  // namespace

CurriculumOptions CurriculumOptions::FromConfig(const Config& cfg, const CurriculumOptions& base) {
  CurriculumOptions o = base;
  const Range unit = Range::Between(0.0, 10.0);  // normalised distances: 1 spans an axis
  o.delta_ref = cfg.GetDouble("delta_ref", o.delta_ref, unit);
  o.delta_exp = cfg.GetDouble("delta_exp", o.delta_exp, unit);
  if (!(o.delta_ref > 0) || !(o.delta_exp > o.delta_ref)) {
    Fail(
        "{}: keys '{}delta_ref' and '{}delta_exp': expected 0 < delta_ref < delta_exp, got {} "
        "and {}",
        cfg.file(), Where(cfg), Where(cfg), o.delta_ref, o.delta_exp);
  }
  const Config w = cfg.Section("weights", /*optional=*/true);
  const Range weight = Range::Between(0.0, 1e6);
  o.w_ref = w.GetDouble("refine", o.w_ref, weight);
  o.w_exp = w.GetDouble("explore", o.w_exp, weight);
  o.w_frontier = w.GetDouble("frontier", o.w_frontier, weight);
  if (!(o.w_ref + o.w_exp + o.w_frontier > 0)) {
    Fail("{}: key '{}weights': at least one weight must be > 0", cfg.file(), Where(cfg));
  }
  return o;
}

CurriculumOptions CurriculumOptions::Load(const std::string& path, const std::string& task) {
  const Config cfg = Config::Load(path);
  const CurriculumOptions shared = FromConfig(cfg, CurriculumOptions{});
  CurriculumOptions o = shared;
  const Config tasks = cfg.Section("tasks", /*optional=*/true);
  const std::vector<std::string> names = tasks::TaskNames();
  for (const std::string& key : tasks.Keys()) {
    if (std::find(names.begin(), names.end(), key) == names.end()) {
      const std::string near = NearestName(key, names);
      Fail("{}: key 'tasks.{}': not a task{}; the tasks are {}", cfg.file(), key,
           near.empty() ? std::string() : fmt::format(" (did you mean '{}'?)", near),
           fmt::join(names, ", "));
    }
    // Every task's section is validated, not only the one asked for.
    const CurriculumOptions own = FromConfig(tasks.Section(key), shared);
    if (key == task) o = own;
  }
  cfg.CheckNoUnknownKeys();
  return o;
}

CurriculumOptions CurriculumOptions::LoadDefault(const std::string& task) {
  return Load(ConfigPath("curriculum/default.yaml").string(), task);
}

}  // namespace dart::curriculum

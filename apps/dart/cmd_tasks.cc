// dart tasks list | show TASK [--json] [--set key=value]: the registered tasks (configs/tasks/)
// with their goal axes, ranges, bins, seed goals, box and expected contacts.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "dart/core/error.h"
#include "dart/tasks/task_registry.h"

namespace dart::cli {
namespace {

std::unique_ptr<tasks::Task> LoadNamedOrFile(const std::string& what,
                                             const std::vector<std::string>& overrides) {
  const bool is_file = what.size() > 5 && what.ends_with(".yaml");
  return is_file ? tasks::LoadTaskFile(what, overrides) : tasks::LoadTask(what, overrides);
}

nlohmann::json TaskJson(const tasks::Task& task) {
  const tasks::TaskSpec& s = task.spec();
  nlohmann::json j;
  j["name"] = s.name;
  j["file"] = s.file;
  j["summary"] = tasks::FindTask(s.name).summary;
  j["out_of_range"] = s.out_of_range == tasks::OutOfRange::kClamp ? "clamp" : "reject";
  j["num_bins"] = task.bins().NumBins();
  for (int i = 0; i < task.dims(); ++i) {
    const tasks::GoalAxis& a = s.axes[i];
    j["axes"].push_back({{"name", a.name},
                         {"unit", a.unit},
                         {"meaning", a.meaning},
                         {"min", a.min},
                         {"max", a.max},
                         {"resolution", a.resolution},
                         {"bins", task.bins().BinsOnAxis(i)},
                         {"seed_min", s.seed.min[i]},
                         {"seed_max", s.seed.max[i]},
                         {"target_min", s.target.min[i]},
                         {"target_max", s.target.max[i]}});
  }
  if (s.seed.origin) {
    j["seed_goal_distance"] = {{"min", s.seed.distance_min},
                               {"max", s.seed.distance_max},
                               {"origin", {s.seed.origin->x(), s.seed.origin->y()}}};
  }
  if (s.box) {
    j["box"] = {{"size", {s.box->size.x(), s.box->size.y(), s.box->size.z()}},
                {"mass", s.box->mass},
                {"friction", s.box->friction}};
  }
  j["contacts"] = nlohmann::json::array();
  for (const auto& p : s.contacts) {
    const tasks::ContactBody& body = tasks::FindContactBody(p.robot);
    j["contacts"].push_back(
        {{"label", p.Label()},
         {"robot", p.robot},
         {"body", body.body},
         {"geom", body.geom},
         {"object", p.object},
         {"phase", p.phase == tasks::ContactPhase::kAirborne ? "airborne" : "near"}});
  }
  j["contact_distance"] = s.contact_rule.distance;
  j["airborne_margin"] = s.contact_rule.airborne_margin;
  return j;
}

void PrintTask(const tasks::Task& task) {
  const tasks::TaskSpec& s = task.spec();
  fmt::print("{}: {}\n  file: {}\n", s.name, tasks::FindTask(s.name).summary, s.file);
  for (int i = 0; i < task.dims(); ++i) {
    const tasks::GoalAxis& a = s.axes[i];
    fmt::print(
        "  goal {:<9} [{:g}, {:g}] {}  bin {:g} {} ({} bins)  seed [{:g}, {:g}]  target [{:g}, "
        "{:g}]  {}\n",
        a.name, a.min, a.max, a.unit, a.resolution, a.unit, task.bins().BinsOnAxis(i),
        s.seed.min[i], s.seed.max[i], s.target.min[i], s.target.max[i], a.meaning);
  }
  fmt::print("  bins: {} in all; out-of-range goals are {}\n", task.bins().NumBins(),
             s.out_of_range == tasks::OutOfRange::kClamp ? "clamped" : "rejected");
  if (s.seed.origin) {
    fmt::print("  seed goals: {:g}-{:g} m from ({:g}, {:g})\n", s.seed.distance_min,
               s.seed.distance_max, s.seed.origin->x(), s.seed.origin->y());
  }
  if (s.box) {
    fmt::print("  box: {:g} x {:g} x {:g} m, {:g} kg, friction {:g}\n", s.box->size.x(),
               s.box->size.y(), s.box->size.z(), s.box->mass, s.box->friction);
  } else {
    fmt::print("  box: none\n");
  }
  for (const auto& p : s.contacts) {
    fmt::print("  contact {} (body {}): {}\n", p.Label(), tasks::FindContactBody(p.robot).body,
               p.phase == tasks::ContactPhase::kAirborne ? "near the box while it is lifted"
                                                         : "near the box");
  }
}

}  // namespace

void AddTaskCommands(CLI::App& app) {
  auto* group = app.add_subcommand("tasks", "The tasks: goal spaces, bins, box, contacts");
  group->require_subcommand(1);

  auto* list = group->add_subcommand("list", "List the registered tasks");
  auto list_json = std::make_shared<bool>(false);
  list->add_flag("--json", *list_json, "Print JSON");
  list->callback([list_json] {
    nlohmann::json all = nlohmann::json::array();
    for (const auto& entry : tasks::TaskRegistry()) {
      const auto task = tasks::LoadTask(entry.name);
      if (*list_json) {
        all.push_back(TaskJson(*task));
        continue;
      }
      std::string axes;
      for (const auto& a : task->spec().axes) {
        axes += fmt::format("{}{} [{:g}, {:g}]", axes.empty() ? "" : ", ", a.name, a.min, a.max);
      }
      fmt::print("{:<11} {:<48} {:>7} bins  {}\n", entry.name, axes, task->bins().NumBins(),
                 entry.summary);
    }
    if (*list_json) fmt::print("{}\n", all.dump(2));
  });

  auto* show = group->add_subcommand("show", "Show one task (a registered name or a YAML file)");
  auto name = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto sets = std::make_shared<std::vector<std::string>>();
  show->add_option("task", *name, "Task name (push, kick, ...) or a task YAML file")->required();
  show->add_flag("--json", *json, "Print JSON");
  show->add_option("--set", *sets, "Override a key, e.g. --set box.mass=3");
  show->callback([name, json, sets] {
    const auto task = LoadNamedOrFile(*name, *sets);
    if (*json) {
      fmt::print("{}\n", TaskJson(*task).dump(2));
    } else {
      PrintTask(*task);
    }
  });
}

}  // namespace dart::cli

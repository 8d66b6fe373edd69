#include "dart/archive/task_settings.h"

#include "dart/core/error.h"

namespace dart::archive {

TaskSettings TaskSettings::FromTask(const tasks::Task& task, const curriculum::CurriculumOptions& c,
                                    double tau_f) {
  TaskSettings s;
  s.task = task.name();
  s.axes = task.spec().axes;
  s.out_of_range = task.spec().out_of_range;
  s.target = task.spec().target;
  s.curriculum = c;
  s.tau_f = tau_f;
  return s;
}

nlohmann::json TaskSettings::ToJson() const {
  nlohmann::json axes_json = nlohmann::json::array();
  for (const auto& a : axes) {
    axes_json.push_back({{"name", a.name},
                         {"unit", a.unit},
                         {"meaning", a.meaning},
                         {"min", a.min},
                         {"max", a.max},
                         {"resolution", a.resolution}});
  }
  const auto vec = [](const Eigen::VectorXd& v) {
    return std::vector<double>(v.data(), v.data() + v.size());
  };
  return {{"task", task},
          {"axes", axes_json},
          {"out_of_range", out_of_range == tasks::OutOfRange::kClamp ? "clamp" : "reject"},
          {"target", {{"min", vec(target.min)}, {"max", vec(target.max)}}},
          {"curriculum",
           {{"delta_ref", curriculum.delta_ref},
            {"delta_exp", curriculum.delta_exp},
            {"w_ref", curriculum.w_ref},
            {"w_exp", curriculum.w_exp},
            {"w_frontier", curriculum.w_frontier}}},
          {"tau_f", tau_f}};
}

TaskSettings TaskSettings::FromJson(const nlohmann::json& j) {
  try {
    TaskSettings s;
    s.task = j.at("task").get<std::string>();
    for (const auto& a : j.at("axes")) {
      tasks::GoalAxis axis;
      axis.name = a.at("name").get<std::string>();
      axis.unit = a.at("unit").get<std::string>();
      axis.meaning = a.value("meaning", "");
      axis.min = a.at("min").get<double>();
      axis.max = a.at("max").get<double>();
      axis.resolution = a.at("resolution").get<double>();
      s.axes.push_back(axis);
    }
    s.out_of_range = j.at("out_of_range").get<std::string>() == "clamp"
                         ? tasks::OutOfRange::kClamp
                         : tasks::OutOfRange::kReject;
    const auto lo = j.at("target").at("min").get<std::vector<double>>();
    const auto hi = j.at("target").at("max").get<std::vector<double>>();
    s.target.min =
        Eigen::Map<const Eigen::VectorXd>(lo.data(), static_cast<Eigen::Index>(lo.size()));
    s.target.max =
        Eigen::Map<const Eigen::VectorXd>(hi.data(), static_cast<Eigen::Index>(hi.size()));
    const auto& c = j.at("curriculum");
    s.curriculum.delta_ref = c.at("delta_ref").get<double>();
    s.curriculum.delta_exp = c.at("delta_exp").get<double>();
    s.curriculum.w_ref = c.at("w_ref").get<double>();
    s.curriculum.w_exp = c.at("w_exp").get<double>();
    s.curriculum.w_frontier = c.at("w_frontier").get<double>();
    s.tau_f = j.at("tau_f").get<double>();
    return s;
  } catch (const nlohmann::json::exception& e) {
    Fail("archive task settings: {} (in {})", e.what(), j.dump());
  }
}

bool TaskSettings::SameGrid(const TaskSettings& o) const {
  if (axes.size() != o.axes.size() || out_of_range != o.out_of_range) return false;
  for (size_t i = 0; i < axes.size(); ++i) {
    const auto& a = axes[i];
    const auto& b = o.axes[i];
    if (a.name != b.name || a.min != b.min || a.max != b.max || a.resolution != b.resolution) {
      return false;
    }
  }
  return target.min == o.target.min && target.max == o.target.max;
}

std::optional<TaskSettings> LoadTaskSettings(const Archive& archive, const std::string& task) {
  const std::optional<std::string> text = archive.GetMeta("task:" + task);
  if (!text) return std::nullopt;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(*text);
  } catch (const nlohmann::json::exception& e) {
    Fail("archive {}: meta 'task:{}' is not JSON: {}", archive.path().string(), task, e.what());
  }
  return TaskSettings::FromJson(j);
}

void StoreTaskSettings(Archive& archive, const TaskSettings& settings) {
  const std::optional<TaskSettings> stored = LoadTaskSettings(archive, settings.task);
  if (!stored) {
    archive.SetMeta("task:" + settings.task, settings.ToJson().dump());
    return;
  }
  if (!stored->SameGrid(settings)) {
    Fail(
        "archive {}: task {} was archived with another goal grid or target ({}); the configs "
        "now give {}. A run's bins cannot change: use a new run folder",
        archive.path().string(), settings.task, stored->ToJson().dump(), settings.ToJson().dump());
  }
}

}  // namespace dart::archive

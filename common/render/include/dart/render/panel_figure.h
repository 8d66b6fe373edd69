// The seeds panel as a picture (`dart seeds panel -o DIR` writes panel.png): the grid in the
// task's goal axes, each goal a ring (green: tracked to the end, filled when elite; red: fell;
// grey: an error) joined to a dot at the goal the rollout reached, the seed origin a cross.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "dart/tasks/task.h"

namespace dart::render {

// `report` is dart::seeds::SeedPanel::report (its rows and summary). Throws dart::Error when
// the file cannot be written.
void WritePanelFigure(const nlohmann::json& report, const tasks::Task& task,
                      const std::filesystem::path& path);

}  // namespace dart::render

// Reading the <custom> elements of an MJCF model: per-joint data that MuJoCo 2.2 has no field for
// (velocity limits, motor classes) and declared deviations from the URDF.
#pragma once

#include <mujoco/mujoco.h>

#include <optional>
#include <string>
#include <vector>

namespace dart::robot {

// The values of <numeric name="..."/>, or nullopt if the model has none of that name.
std::optional<std::vector<double>> CustomNumeric(const mjModel* m, const std::string& name);

// The data of <text name="..."/>, or nullopt if the model has none of that name.
std::optional<std::string> CustomText(const mjModel* m, const std::string& name);

// Names of every <text> element, in model order.
std::vector<std::string> CustomTextNames(const mjModel* m);

// Whitespace-separated tokens of a string.
std::vector<std::string> SplitWords(const std::string& text);

}  // namespace dart::robot

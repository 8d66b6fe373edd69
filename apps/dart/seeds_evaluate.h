// `dart seeds evaluate` (cmd_seeds_evaluate.cc), added to the `dart seeds` group by cmd_seeds.cc.
#pragma once

#include <CLI/CLI.hpp>

namespace dart::cli {

void AddSeedsEvaluateCommand(CLI::App& seeds);

}  // namespace dart::cli

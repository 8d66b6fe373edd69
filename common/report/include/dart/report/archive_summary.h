// `dart archive show RUN_DIR`: what an archive holds, per task: results (evaluated, errors,
// falls, left the grid), elites per source, generation and zone, coverage of the target region
// with occupied bins beside it, the curriculum's zones now (bins and the share of the next draws)
// and the best and mean elite fitness; and the file's size per elite.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "dart/archive/archive.h"

namespace dart::report {

nlohmann::json SummariseArchive(const archive::Archive& archive);
std::string SummaryText(const nlohmann::json& summary);

}  // namespace dart::report

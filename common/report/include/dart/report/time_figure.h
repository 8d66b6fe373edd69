// report/coverage_over_time.png: target-region coverage (%) against wall-clock hours since the
// task's first result (left) and against the iteration (right; every (generation, iteration)
// with elites in order, the seeds first).
#pragma once

#include <opencv2/core.hpp>

#include "dart/report/coverage_history.h"

namespace dart::report {

cv::Mat DrawCoverageOverTime(const CoverageHistory& history);

}  // namespace dart::report

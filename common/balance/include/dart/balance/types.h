// Shared matrix types of dart::balance: one row per sample, columns x and y.
#pragma once

#include <Eigen/Core>

namespace dart::balance {

// T x 2 trajectory of horizontal quantities (x, y), one row per sample.
using Trajectory2 = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

inline constexpr double kGravity = 9.81;

}  // namespace dart::balance

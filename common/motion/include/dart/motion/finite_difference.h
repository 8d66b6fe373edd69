// Velocities of sampled trajectories by central differences (one-sided at the two ends).
#pragma once

#include "dart/motion/clip.h"

namespace dart::motion {

// d/dt of every column of `values` (T x N) sampled at `fps`.
RowMatrix Differentiate(const RowMatrix& values, double fps);

// World-frame angular velocities (T x 3K) of K quaternion tracks (T x 4K, w x y z): from
// q[t+1] * q[t-1]^-1 taken the short way, axis * angle / (2 dt).
RowMatrix AngularVelocities(const RowMatrix& quats, double fps);

// The shortest-path spherical interpolation of two unit quaternions.
Eigen::Quaterniond Slerp(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double s);

}  // namespace dart::motion

// The manipulated object's physical properties as a clip carries them in its metadata:
// object_size (full edge lengths "x y z", m), object_mass (kg) and object_friction (sliding
// coefficient). This is the one typed reader and writer of those keys: every library that needs
// the box asks here, and every value is range-checked (the same ranges as a task's `box:`).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "dart/motion/clip.h"

namespace dart::motion {

// Accepted ranges (inclusive), shared with configs/tasks/*.yaml `box:` and the --box-* flags.
inline constexpr double kMinObjectSize = 0.01, kMaxObjectSize = 2.0;    // m, each edge
inline constexpr double kMinObjectMass = 0.01, kMaxObjectMass = 100.0;  // kg
inline constexpr double kMinObjectFriction = 0.0, kMaxObjectFriction = 5.0;

// What a clip says of its object; a key it does not have is empty.
struct ObjectProperties {
  std::optional<Eigen::Vector3d> size;
  std::optional<double> mass;
  std::optional<double> friction;
};

// Reads object_size ("x y z"; "[x, y, z]" and commas are accepted too), object_mass and
// object_friction. Throws dart::Error naming `source`, the key, the text and the accepted range
// when a value is not a finite number inside its range.
ObjectProperties ReadObjectProperties(const Clip& clip, const std::string& source);

// Writes all three keys in the form ReadObjectProperties reads (checked first).
void WriteObjectProperties(const Eigen::Vector3d& size, double mass, double friction, Clip& clip);

// The range checks on their own, for flags and configs: `what` names the value in the error
// (e.g. "--box-mass").
void CheckObjectSize(const Eigen::Vector3d& size, const std::string& what);
void CheckObjectMass(double mass, const std::string& what);
void CheckObjectFriction(double friction, const std::string& what);

}  // namespace dart::motion

#include "dart/motion/object_metadata.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <string_view>
#include <vector>

#include "dart/core/error.h"

namespace dart::motion {
namespace {

constexpr const char* kSize = "object_size";
constexpr const char* kMass = "object_mass";
constexpr const char* kFriction = "object_friction";

// The numbers of `text`, separated by spaces, commas or brackets; nullopt if anything else is
// there or a number is not finite.
std::optional<std::vector<double>> Numbers(std::string_view text) {
  std::vector<double> out;
  size_t i = 0;
  const auto separator = [](char c) {
    return c == ' ' || c == '\t' || c == ',' || c == '[' || c == ']';
  };
  while (i < text.size()) {
    if (separator(text[i])) {
      ++i;
      continue;
    }
    size_t end = i;
    while (end < text.size() && !separator(text[end])) {
      ++end;
    }
    double v = 0;
    const auto [ptr, ec] = std::from_chars(text.data() + i, text.data() + end, v);
    if (ec != std::errc() || ptr != text.data() + end || !std::isfinite(v)) {
      return std::nullopt;
    }
    out.push_back(v);
    i = end;
  }
  return out;
}

void CheckRange(double v, double lo, double hi, const std::string& what, const char* unit) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    Fail("{}: {} is outside the accepted range [{}, {}]{}", what, v, lo, hi, unit);
  }
}

std::optional<double> Number(const Clip& clip, const char* key, const std::string& source) {
  const auto it = clip.metadata.find(key);
  if (it == clip.metadata.end()) {
    return std::nullopt;
  }
  const auto v = Numbers(it->second);
  if (!v || v->size() != 1) {
    Fail("{}: metadata {} '{}' is not one finite number", source, key, it->second);
  }
  return v->front();
}

}  // namespace

void CheckObjectSize(const Eigen::Vector3d& size, const std::string& what) {
  for (int i = 0; i < 3; ++i) {
    CheckRange(size[i], kMinObjectSize, kMaxObjectSize, fmt::format("{} ({} edge)", what, "xyz"[i]),
               " m");
  }
}

void CheckObjectMass(double mass, const std::string& what) {
  CheckRange(mass, kMinObjectMass, kMaxObjectMass, what, " kg");
}

void CheckObjectFriction(double friction, const std::string& what) {
  CheckRange(friction, kMinObjectFriction, kMaxObjectFriction, what, "");
}

ObjectProperties ReadObjectProperties(const Clip& clip, const std::string& source) {
  ObjectProperties out;
  if (const auto it = clip.metadata.find(kSize); it != clip.metadata.end()) {
    const auto v = Numbers(it->second);
    if (!v || v->size() != 3) {
      Fail("{}: metadata {} '{}' is not three finite lengths \"x y z\" (m)", source, kSize,
           it->second);
    }
    out.size = Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
    CheckObjectSize(*out.size, fmt::format("{}: metadata {}", source, kSize));
  }
  out.mass = Number(clip, kMass, source);
  if (out.mass) {
    CheckObjectMass(*out.mass, fmt::format("{}: metadata {}", source, kMass));
  }
  out.friction = Number(clip, kFriction, source);
  if (out.friction) {
    CheckObjectFriction(*out.friction, fmt::format("{}: metadata {}", source, kFriction));
  }
  return out;
}

void WriteObjectProperties(const Eigen::Vector3d& size, double mass, double friction, Clip& clip) {
  CheckObjectSize(size, "object size");
  CheckObjectMass(mass, "object mass");
  CheckObjectFriction(friction, "object friction");
  clip.metadata[kSize] = fmt::format("{} {} {}", size.x(), size.y(), size.z());
  clip.metadata[kMass] = fmt::format("{}", mass);
  clip.metadata[kFriction] = fmt::format("{}", friction);
}

}  // namespace dart::motion

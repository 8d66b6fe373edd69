#include "dart/motion/mirror.h"

#include <string>
#include <string_view>

#include "dart/motion/g1_joints.h"

namespace dart::motion {
namespace {

std::string SwapSide(const std::string& name) {
  for (const auto& [from, to] : {std::pair<std::string_view, std::string_view>{"left", "right"},
                                 std::pair<std::string_view, std::string_view>{"right", "left"}}) {
    const size_t at = name.find(from);
    if (at != std::string::npos) {
      return name.substr(0, at) + std::string(to) + name.substr(at + from.size());
    }
  }
  return name;
}

std::array<JointMirror, 29> BuildMirror() {
  std::array<JointMirror, 29> m{};
  for (int j = 0; j < kG1NumJoints; ++j) {
    const std::string name(kG1JointNames[static_cast<size_t>(j)]);
    const int other = G1JointIndex(SwapSide(name));
    const bool flips =
        name.find("_roll_") != std::string::npos || name.find("_yaw_") != std::string::npos;
    m[static_cast<size_t>(j)] = {other, flips ? -1.0 : 1.0};
  }
  return m;
}

void MirrorPositions(RowMatrix& pos) {
  if (pos.rows() > 0) pos.col(1) *= -1.0;
}
void MirrorQuats(RowMatrix& quat) {  // w x y z
  if (quat.rows() == 0) return;
  quat.col(1) *= -1.0;
  quat.col(3) *= -1.0;
}

}  // namespace

const std::array<JointMirror, 29>& G1JointMirror() {
  static const std::array<JointMirror, 29> mirror = BuildMirror();
  return mirror;
}

Clip MirrorClip(const Clip& clip) {
  Clip out;
  out.fps = clip.fps;
  out.root_pos = clip.root_pos;
  out.root_quat = clip.root_quat;
  MirrorPositions(out.root_pos);
  MirrorQuats(out.root_quat);
  out.joint_pos.resize(clip.joint_pos.rows(), clip.joint_pos.cols());
  const auto& mirror = G1JointMirror();
  for (int j = 0; j < static_cast<int>(clip.joint_pos.cols()); ++j) {
    const JointMirror& m = mirror[static_cast<size_t>(j)];
    out.joint_pos.col(m.index) = m.sign * clip.joint_pos.col(j);
  }
  out.object_pos = clip.object_pos;
  out.object_quat = clip.object_quat;
  MirrorPositions(out.object_pos);
  MirrorQuats(out.object_quat);
  out.contacts = clip.contacts;
  for (const std::string& name : clip.contact_names) out.contact_names.push_back(SwapSide(name));
  out.metadata = clip.metadata;
  out.metadata.erase("goal");
  if (out.metadata.count("mirrored") != 0) {
    out.metadata.erase("mirrored");
  } else {
    out.metadata.emplace("mirrored", std::string(1, '1'));
  }
  return out;
}

}  // namespace dart::motion

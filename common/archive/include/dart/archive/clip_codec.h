// The compact form of a clip in the archive: every per-frame array as float32, stored column by
// column (one quantity over time), each column's bit patterns delta-coded against the previous
// frame and byte-shuffled (all first bytes, then all second bytes, ...), then deflated (zlib).
// Lossless for float32 values; smooth columns compress well (docs/archive.md has the sizes).
//
// Kept: fps, root_pos, root_quat, joint_pos, object_pos/quat (when present), contacts with their
// names, metadata. Not kept: body states, which forward kinematics recomputes from the joints
// (motion::ComputeForwardKinematics, as `dart archive export` does).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "dart/motion/clip.h"

namespace dart::archive {

std::vector<uint8_t> EncodeClip(const motion::Clip& clip);
// Throws dart::Error naming `what` (e.g. "elite 12 rollout") for a blob that is not an encoded
// clip, is truncated or fails to inflate.
motion::Clip DecodeClip(std::span<const uint8_t> blob, const std::string& what);

}  // namespace dart::archive

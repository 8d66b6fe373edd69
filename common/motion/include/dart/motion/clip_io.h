// Clip files: .npz in the mjlab/BeyondMimic layout or the extended demo layout (read), the
// extended layout (written), and LAFAN1-style G1 CSVs (read). docs/formats.md has the layouts.
#pragma once

#include <filesystem>

#include "dart/motion/clip.h"

namespace dart::motion {

// Reads a motion .npz. joint_pos [T,36] (root xyz, root quat wxyz, 29 joints) or [T,29] with the
// root taken from body "pelvis" (or body 0) of body_pos_w/body_quat_w. joint_names, when present,
// map the columns into kG1JointNames order. Throws one dart::Error naming the file on bad input.
Clip ReadClipNpz(const std::filesystem::path& path);

// Writes the extended layout: fps, joint_pos [T,36], joint_vel [T,35], joint_names, body_* (when
// the clip has bodies; velocities by finite differences when missing), object_* (when it has an
// object), contacts/contact_names, metadata (JSON string). Validates the clip first.
void WriteClipNpz(const Clip& clip, const std::filesystem::path& path, bool compress = true);

// Reads a LAFAN1-retargeted G1 CSV: no header, 36 columns per line (root xyz, root quat x y z w,
// 29 joints), sampled at `fps`.
Clip ReadLafanCsv(const std::filesystem::path& path, double fps = 30.0);

// ReadClipNpz or ReadLafanCsv by extension (.npz / .csv); `csv_fps` applies to CSVs only.
Clip ReadClip(const std::filesystem::path& path, double csv_fps = 30.0);

}  // namespace dart::motion

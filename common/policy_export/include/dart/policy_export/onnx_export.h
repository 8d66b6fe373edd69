// The tracking policy as an ONNX model for the robot (issue 21, `dart tracker export`), in the
// form BeyondMimic's exporter writes (facts.md "ONNX export"), so deploy programs made for
// BeyondMimic-style G1 policies (HybridRobotics/motion_tracking_controller) can run it:
//
//   input  obs [1, N] (float; N = the policy's observation size, 160 for BeyondMimic's set)
//   actions = MLP((obs - mean) / (sqrt(var) + 0.01))      Sub, Div, then Gemm + Elu per layer
//   output actions [1, 29]
//
// With a reference clip (at the policy's 50 Hz) the graph also takes `time_step` [1, 1] (float,
// the control step since the start) and gives the reference at that step, clamped to its last
// frame: joint_pos [1, 29], joint_vel [1, 29], body_pos_w [1, 14, 3], body_quat_w [1, 14, 4] (w x
// y z), body_lin_vel_w [1, 14, 3], body_ang_vel_w [1, 14, 3] for BeyondMimic's 14 bodies
// (dart::robot::TrackedBodyNames()), the clip's constants gathered by time_step (Clip, Cast,
// Squeeze, Gather: opset 11).
//
// Metadata (ONNX metadata_props, lists as comma-separated values): joint_names, joint_stiffness,
// joint_damping, default_joint_pos, action_scale, command_names ("motion"), observation_names,
// observation_history_lengths, anchor_body_name, body_names, run_path, and ours: observation
// (the set's name), observation_size, policy_stage, policy_iterations, control_hz, reference_frames
// (0 without a clip).
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "dart/motion/clip.h"
#include "dart/policy/mlp_policy.h"

struct mjModel_;
typedef struct mjModel_ mjModel;

namespace dart::policy_export {

inline constexpr int kOnnxOpset = 11;
inline constexpr int kOnnxIrVersion = 6;  // the IR of opset 11 (ONNX 1.6), as torch writes it

struct OnnxExportOptions {
  // The reference to embed, or null for the policy alone. Its frame rate must be the policy's
  // 50 Hz; body states are computed by forward kinematics on `model` (the robot's MJCF) from the
  // root and joints, as the observation's anchor is.
  const motion::Clip* reference = nullptr;
  const mjModel* model = nullptr;
  std::string run_path;  // metadata run_path: where the weights came from (the checkpoint)
};

// Builds the model, checks it with ONNX's checker and shape inference, and writes it. Throws
// dart::Error for a reference at another frame rate, without a model, or a failed check (with
// the checker's message).
void ExportOnnx(const policy::MlpPolicy& policy, const std::filesystem::path& output,
                const OnnxExportOptions& options = {});

// What an ONNX file says of itself, for reports and tests.
struct OnnxInfo {
  int64_t ir_version = 0, opset = 0;
  std::vector<std::string> inputs, outputs, op_types;  // op types in node order
  std::map<std::string, std::string> metadata;
};
// Reads and checks (ONNX's checker) a file. Throws dart::Error naming the file.
OnnxInfo ReadOnnx(const std::filesystem::path& path);

}  // namespace dart::policy_export

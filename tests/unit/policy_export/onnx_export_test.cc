// The tracking policy as ONNX (dart::policy_export): the graph OpenCV's DNN module runs gives the
// Eigen actor's and libtorch's actions (within 1e-5); the reference graph, checked and evaluated
// by python3-onnx and numpy (run_onnx.py), gives the same actions and the clip's rows at every
// step (clamped past the end); the metadata is BeyondMimic's; bad input is refused.
#include "dart/policy_export/onnx_export.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/dnn.hpp>
#include <random>
#include <sstream>

#include "dart/motion/finite_difference.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/robot/joint_table.h"
#include "dart/robot/robot_model.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/temp_dir.h"
#include "test_clips.h"

namespace dart::policy_export {
namespace {

using policy::MlpPolicy;
using policy::ObservationSet;

// A policy with non-trivial normaliser statistics (random observations of scale 3 around 1).
MlpPolicy TestPolicy(ObservationSet set, uint64_t seed) {
  const sim::Scene scene;
  MlpPolicy p = MlpPolicy::Init(set, {64, 32}, scene.joints(), seed);
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> n(1.0f, 3.0f);
  std::vector<float> samples(static_cast<size_t>(200 * p.observation_size()));
  for (float& s : samples) s = n(rng);
  p.normalizer().Update(samples, 200);
  return p;
}

std::vector<float> RandomObservation(int size, std::mt19937_64& rng) {
  std::normal_distribution<float> n(0.5f, 2.0f);
  std::vector<float> obs(static_cast<size_t>(size));
  for (float& x : obs) x = n(rng);
  return obs;
}

// The same actor in libtorch: the normaliser, then linear + ELU layers.
torch::Tensor TorchActions(const MlpPolicy& p, const std::vector<float>& obs) {
  const int n = p.observation_size();
  torch::Tensor x = torch::from_blob(const_cast<float*>(obs.data()), {1, n}).clone();
  const torch::Tensor mean =
      torch::from_blob(const_cast<float*>(p.normalizer().mean.data()), {n}).clone();
  const torch::Tensor var =
      torch::from_blob(const_cast<float*>(p.normalizer().var.data()), {n}).clone();
  x = (x - mean) / (var.sqrt() + policy::kNormalizerEps);
  for (size_t l = 0; l < p.layers().size(); ++l) {
    const auto& layer = p.layers()[l];
    const torch::Tensor w = torch::from_blob(const_cast<float*>(layer.weight.data()),
                                             {layer.weight.rows(), layer.weight.cols()})
                                .clone();
    const torch::Tensor b =
        torch::from_blob(const_cast<float*>(layer.bias.data()), {layer.bias.size()}).clone();
    x = torch::nn::functional::linear(x, w, b);
    if (l + 1 < p.layers().size()) x = torch::elu(x);
  }
  return x;
}

std::vector<float> Row(const cv::Mat& m) {
  const cv::Mat flat = m.reshape(1, 1);
  return std::vector<float>(flat.begin<float>(), flat.end<float>());
}

std::vector<double> ParseCsv(const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(std::stod(item));
  return out;
}

// The graph evaluated by tests/unit/policy_export/run_onnx.py (numpy, after python3-onnx's
// checker with full_check): OpenCV 4.6 cannot import Clip with its bounds as inputs.
nlohmann::json RunOnnxPy(const std::filesystem::path& model, const nlohmann::json& inputs,
                         const std::filesystem::path& dir) {
  const auto in = dir / "inputs.json", out = dir / "outputs.json";
  std::ofstream(in) << inputs.dump();
  std::filesystem::remove(out);
  const std::string cmd = std::string("/usr/bin/python3 ") + DART_SOURCE_DIR +
                          "/tests/unit/policy_export/run_onnx.py " + model.string() + " " +
                          in.string() + " " + out.string();
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd;
  std::ifstream result(out);
  if (!result) return nlohmann::json::object();
  return nlohmann::json::parse(result);
}

TEST(OnnxExport, OpenCvRunsTheActorAsEigenAndTorchDo) {
  const std::filesystem::path dir = test_support::MakeTempDir("onnx_actor");
  for (ObservationSet set : {ObservationSet::kBeyondMimic, ObservationSet::kNoStateEstimation}) {
    const MlpPolicy p = TestPolicy(set, 11);
    const auto file = dir / (std::string(policy::ToString(set)) + ".onnx");
    ExportOnnx(p, file, {});
    cv::dnn::Net net = cv::dnn::readNetFromONNX(file.string());
    std::mt19937_64 rng(5);
    double worst_eigen = 0, worst_torch = 0, largest = 0;
    for (int k = 0; k < 8; ++k) {
      std::vector<float> obs = RandomObservation(p.observation_size(), rng);
      net.setInput(cv::Mat(1, p.observation_size(), CV_32F, obs.data()).clone(), "obs");
      const std::vector<float> onnx = Row(net.forward("actions"));
      ASSERT_EQ(onnx.size(), 29u);
      std::vector<float> eigen(29);
      p.Act(obs, eigen);
      const torch::Tensor torch_a = TorchActions(p, obs);
      for (int j = 0; j < 29; ++j) {
        worst_eigen = std::max(worst_eigen, double(std::abs(onnx[j] - eigen[j])));
        worst_torch =
            std::max(worst_torch, double(std::abs(onnx[j] - torch_a[0][j].item<float>())));
        largest = std::max(largest, double(std::abs(eigen[j])));
      }
    }
    EXPECT_LE(worst_eigen, 1e-5) << policy::ToString(set);
    EXPECT_LE(worst_torch, 1e-5) << policy::ToString(set);
    EXPECT_GT(largest, 0.05) << "actions too small to compare";  // the check is not vacuous
    std::printf("%s: OpenCV vs Eigen %.2e, vs libtorch %.2e (largest action %.3f)\n",
                policy::ToString(set), worst_eigen, worst_torch, largest);
  }
}

TEST(OnnxExport, MetadataIsBeyondMimics) {
  const std::filesystem::path dir = test_support::MakeTempDir("onnx_meta");
  const MlpPolicy p = TestPolicy(ObservationSet::kBeyondMimic, 3);
  const auto file = dir / "policy.onnx";
  ExportOnnx(p, file, {.reference = nullptr, .model = nullptr, .run_path = "ckpt.npz"});
  const OnnxInfo info = ReadOnnx(file);
  EXPECT_EQ(info.opset, kOnnxOpset);
  EXPECT_EQ(info.ir_version, kOnnxIrVersion);
  EXPECT_EQ(info.inputs, (std::vector<std::string>{"obs"}));
  EXPECT_EQ(info.outputs, (std::vector<std::string>{"actions"}));
  EXPECT_EQ(info.op_types,
            (std::vector<std::string>{"Sub", "Div", "Gemm", "Elu", "Gemm", "Elu", "Gemm"}));
  const auto& m = info.metadata;
  std::string joints;
  for (auto name : robot::kJointNames) {
    if (!joints.empty()) joints.push_back(',');
    joints.append(name);
  }
  EXPECT_EQ(m.at("joint_names"), joints);
  EXPECT_EQ(m.at("observation_names"),
            "command,motion_anchor_pos_b,motion_anchor_ori_b,base_lin_vel,base_ang_vel,"
            "joint_pos,joint_vel,actions");
  EXPECT_EQ(m.at("anchor_body_name"), "torso_link");
  EXPECT_EQ(m.at("command_names"), "motion");
  EXPECT_EQ(m.at("run_path"), "ckpt.npz");
  EXPECT_EQ(m.at("observation_size"), "160");
  EXPECT_EQ(m.at("body_names").substr(0, 7), "pelvis,");
  const std::vector<double> scale = ParseCsv(m.at("action_scale"));
  const std::vector<double> kp = ParseCsv(m.at("joint_stiffness"));
  const std::vector<double> q0 = ParseCsv(m.at("default_joint_pos"));
  ASSERT_EQ(scale.size(), 29u);
  ASSERT_EQ(kp.size(), 29u);
  ASSERT_EQ(q0.size(), 29u);
  for (int j = 0; j < 29; ++j) {
    EXPECT_NEAR(scale[j], p.action_scale()[j], 1e-8 * std::abs(p.action_scale()[j]) + 1e-12);
    EXPECT_NEAR(kp[j], p.kp()[j], 1e-6 * p.kp()[j]);
    EXPECT_NEAR(q0[j], p.default_q()[j], 1e-9);
  }
}

TEST(OnnxExport, TheReferenceGraphGivesTheClipsRows) {
  const std::filesystem::path dir = test_support::MakeTempDir("onnx_reference");
  const MlpPolicy p = TestPolicy(ObservationSet::kBeyondMimic, 4);
  motion::Clip clip = tracking::testing::DemoClip();
  clip = motion::SliceFrames(clip, 0, 40);
  const robot::RobotModel robot = robot::RobotModel::Load();
  const auto file = dir / "motion.onnx";
  ExportOnnx(p, file, {.reference = &clip, .model = robot.model(), .run_path = ""});
  const OnnxInfo info = ReadOnnx(file);
  EXPECT_EQ(info.inputs, (std::vector<std::string>{"obs", "time_step"}));
  EXPECT_EQ(info.outputs,
            (std::vector<std::string>{"actions", "joint_pos", "joint_vel", "body_pos_w",
                                      "body_quat_w", "body_lin_vel_w", "body_ang_vel_w"}));
  EXPECT_EQ(info.metadata.at("reference_frames"), "40");

  motion::Clip fk = clip;
  motion::ComputeForwardKinematics(robot.model(), fk);
  const motion::RowMatrix dq = motion::Differentiate(clip.joint_pos, clip.fps);
  const int torso = fk.BodyIndex("torso_link");
  std::mt19937_64 rng(2);
  const std::vector<float> obs = RandomObservation(p.observation_size(), rng);
  std::vector<float> eigen(29);
  p.Act(obs, eigen);
  for (int step : {0, 7, 39, 60}) {
    const int t = std::min(step, 39);  // past the end: the last frame
    const nlohmann::json out =
        RunOnnxPy(file, {{"obs", {obs}}, {"time_step", {{static_cast<float>(step)}}}}, dir);
    const std::vector<float> a = out.at("actions").at(0).get<std::vector<float>>();
    const std::vector<float> q = out.at("joint_pos").at(0).get<std::vector<float>>();
    const std::vector<float> v = out.at("joint_vel").at(0).get<std::vector<float>>();
    const auto pos = out.at("body_pos_w").at(0).get<std::vector<std::vector<float>>>();
    const auto quat = out.at("body_quat_w").at(0).get<std::vector<std::vector<float>>>();
    ASSERT_EQ(a.size(), 29u);
    ASSERT_EQ(q.size(), 29u);
    ASSERT_EQ(pos.size(), 14u);
    ASSERT_EQ(quat.size(), 14u);
    ASSERT_EQ(quat[7].size(), 4u);
    for (int j = 0; j < 29; ++j) {
      EXPECT_NEAR(a[j], eigen[j], 1e-5) << "step " << step << " joint " << j;
      EXPECT_NEAR(q[j], clip.joint_pos(t, j), 1e-6) << "step " << step << " joint " << j;
      EXPECT_NEAR(v[j], dq(t, j), 1e-4 * (1 + std::abs(dq(t, j)))) << "step " << step;
    }
    // Body 7 of BeyondMimic's 14 is the torso, the anchor.
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(pos[7][k], fk.BodyPos(t, torso)[k], 1e-6);
    const Eigen::Quaterniond qt = fk.BodyQuat(t, torso);
    EXPECT_NEAR(quat[7][0], qt.w(), 1e-6);
    EXPECT_NEAR(quat[7][3], qt.z(), 1e-6);
  }
}

TEST(OnnxExport, BadInputIsRefused) {
  const std::filesystem::path dir = test_support::MakeTempDir("onnx_errors");
  const MlpPolicy p = TestPolicy(ObservationSet::kBeyondMimic, 1);
  motion::Clip clip = tracking::testing::StandingClip(10);
  clip.fps = 30;
  const robot::RobotModel robot = robot::RobotModel::Load();
  test_support::ExpectError(
      [&] {
        ExportOnnx(p, dir / "a.onnx", {.reference = &clip, .model = robot.model(), .run_path = ""});
      },
      {"a.onnx", "30 fps", "dart import --fps 50"});
  clip.fps = 50;
  test_support::ExpectError(
      [&] {
        ExportOnnx(p, dir / "b.onnx", {.reference = &clip, .model = nullptr, .run_path = ""});
      },
      {"robot model"});
  const auto junk = dir / "junk.onnx";
  std::ofstream(junk) << "not a model";
  test_support::ExpectError([&] { ReadOnnx(junk); }, {"junk.onnx"});
  test_support::ExpectError([&] { ReadOnnx(dir / "absent.onnx"); }, {"absent.onnx", "cannot open"});
}

}  // namespace
}  // namespace dart::policy_export

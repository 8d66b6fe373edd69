#include "dart/policy_export/onnx_export.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <mujoco/mujoco.h>
#include <onnx/checker.h>
#include <onnx/onnx_pb.h>
#include <onnx/shape_inference/implementation.h>

#include <cmath>
#include <fstream>
#include <string_view>
#include <vector>

#include "dart/core/error.h"
#include "dart/motion/finite_difference.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/robot/joint_table.h"
#include "dart/robot/robot_model.h"

namespace dart::policy_export {
namespace {

constexpr int kJoints = sim::kNumJoints;
constexpr double kControlHz = 50.0;

// Comma-separated values as BeyondMimic's metadata has them (numbers round-trip as floats).
std::string Csv(const std::vector<std::string>& values) {
  return fmt::format("{}", fmt::join(values, ","));
}
std::string Csv(const sim::JointVector& v) {
  std::vector<std::string> out;
  out.reserve(kJoints);
  for (int j = 0; j < kJoints; ++j) out.push_back(fmt::format("{:.9g}", v[j]));
  return Csv(out);
}

class GraphBuilder {
 public:
  explicit GraphBuilder(onnx::GraphProto* g) : g_(g) {}

  void Input(const std::string& name, const std::vector<int64_t>& shape) {
    Describe(g_->add_input(), name, shape);
  }
  void Output(const std::string& name, const std::vector<int64_t>& shape) {
    Describe(g_->add_output(), name, shape);
  }
  // A float constant of `shape` (row-major values).
  const std::string& Constant(const std::string& name, const std::vector<int64_t>& shape,
                              const std::vector<float>& values) {
    onnx::TensorProto* t = g_->add_initializer();
    t->set_name(name);
    t->set_data_type(onnx::TensorProto::FLOAT);
    for (int64_t d : shape) t->add_dims(d);
    t->set_raw_data(
        std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float)));
    return t->name();
  }
  onnx::NodeProto* Node(const std::string& op, const std::vector<std::string>& inputs,
                        const std::string& output) {
    onnx::NodeProto* n = g_->add_node();
    n->set_op_type(op);
    n->set_name(fmt::format("{}_{}", op, g_->node_size() - 1));
    for (const auto& i : inputs) n->add_input(i);
    n->add_output(output);
    return n;
  }
  static void Int(onnx::NodeProto* n, const std::string& name, int64_t value) {
    onnx::AttributeProto* a = n->add_attribute();
    a->set_name(name);
    a->set_type(onnx::AttributeProto::INT);
    a->set_i(value);
  }
  static void Float(onnx::NodeProto* n, const std::string& name, float value) {
    onnx::AttributeProto* a = n->add_attribute();
    a->set_name(name);
    a->set_type(onnx::AttributeProto::FLOAT);
    a->set_f(value);
  }
  static void Ints(onnx::NodeProto* n, const std::string& name, const std::vector<int64_t>& v) {
    onnx::AttributeProto* a = n->add_attribute();
    a->set_name(name);
    a->set_type(onnx::AttributeProto::INTS);
    for (int64_t x : v) a->add_ints(x);
  }

 private:
  static void Describe(onnx::ValueInfoProto* v, const std::string& name,
                       const std::vector<int64_t>& shape) {
    v->set_name(name);
    onnx::TypeProto_Tensor* t = v->mutable_type()->mutable_tensor_type();
    t->set_elem_type(onnx::TensorProto::FLOAT);
    for (int64_t d : shape) t->mutable_shape()->add_dim()->set_dim_value(d);
  }
  onnx::GraphProto* g_;
};

// The normaliser and the MLP: obs -> actions.
void AddActor(const policy::MlpPolicy& p, GraphBuilder& b) {
  const int n = p.observation_size();
  std::vector<float> mean(static_cast<size_t>(n)), scale(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    mean[static_cast<size_t>(i)] = p.normalizer().mean[i];
    scale[static_cast<size_t>(i)] = std::sqrt(p.normalizer().var[i]) + policy::kNormalizerEps;
  }
  b.Node("Sub", {"obs", b.Constant("obs_mean", {1, n}, mean)}, "obs_centred");
  b.Node("Div", {"obs_centred", b.Constant("obs_scale", {1, n}, scale)}, "obs_normalised");
  std::string x = "obs_normalised";
  for (size_t l = 0; l < p.layers().size(); ++l) {
    const policy::DenseLayer& layer = p.layers()[l];
    const std::vector<float> w(layer.weight.data(), layer.weight.data() + layer.weight.size());
    const std::vector<float> bias(layer.bias.data(), layer.bias.data() + layer.bias.size());
    const bool last = l + 1 == p.layers().size();
    const std::string y = last ? "actions" : fmt::format("h{}", l);
    onnx::NodeProto* gemm =
        b.Node("Gemm",
               {x, b.Constant(fmt::format("W{}", l), {layer.weight.rows(), layer.weight.cols()}, w),
                b.Constant(fmt::format("b{}", l), {layer.bias.size()}, bias)},
               last ? y : y + "_linear");
    GraphBuilder::Int(gemm, "transB", 1);
    if (!last) GraphBuilder::Float(b.Node("Elu", {y + "_linear"}, y), "alpha", 1.0f);
    x = y;
  }
  b.Output("actions", {1, kJoints});
}

// The reference at time_step: per-frame constants gathered by the clamped step.
void AddReference(const motion::Clip& clip, const mjModel* model, GraphBuilder& b) {
  const motion::Clip kinematic = motion::ModelBodies(model, clip);
  const int frames = clip.frames();
  const auto& names = robot::TrackedBodyNames();
  const int bodies = static_cast<int>(names.size());
  std::vector<int> index;
  for (std::string_view name : names) {
    const int i = kinematic.BodyIndex(std::string(name));
    if (i < 0) Fail("onnx export: the robot model has no body '{}'", name);
    index.push_back(i);
  }
  const motion::RowMatrix dq = frames > 1 ? motion::Differentiate(clip.joint_pos, clip.fps)
                                          : motion::RowMatrix::Zero(1, kJoints);
  auto per_frame = [&](const motion::RowMatrix& m, int width_per_body, bool by_body) {
    std::vector<float> out;
    const Eigen::Index width =
        by_body ? static_cast<Eigen::Index>(bodies) * width_per_body : m.cols();
    out.reserve(static_cast<size_t>(frames) * static_cast<size_t>(width));
    for (int t = 0; t < frames; ++t) {
      if (!by_body) {
        for (Eigen::Index c = 0; c < m.cols(); ++c) out.push_back(static_cast<float>(m(t, c)));
        continue;
      }
      for (int bi : index) {
        for (int k = 0; k < width_per_body; ++k) {
          out.push_back(static_cast<float>(m(t, bi * width_per_body + k)));
        }
      }
    }
    return out;
  };

  b.Input("time_step", {1, 1});
  // The step clamped to [0, frames - 1] (Clip-11 with its bounds as inputs, as torch writes it).
  b.Node("Clip",
         {"time_step", b.Constant("time_step_min", {}, {0.0f}),
          b.Constant("time_step_max", {}, {static_cast<float>(frames - 1)})},
         "time_step_clamped");
  GraphBuilder::Int(b.Node("Cast", {"time_step_clamped"}, "time_step_index"), "to",
                    onnx::TensorProto::INT64);
  GraphBuilder::Ints(b.Node("Squeeze", {"time_step_index"}, "time_step_row"), "axes", {1});
  struct Table {
    const char* name;
    const motion::RowMatrix* data;
    int width;  // per body (by body) or per row
    bool by_body;
  };
  const Table tables[] = {
      {"joint_pos", &clip.joint_pos, kJoints, false},
      {"joint_vel", &dq, kJoints, false},
      {"body_pos_w", &kinematic.body_pos_w, 3, true},
      {"body_quat_w", &kinematic.body_quat_w, 4, true},
      {"body_lin_vel_w", &kinematic.body_lin_vel_w, 3, true},
      {"body_ang_vel_w", &kinematic.body_ang_vel_w, 3, true},
  };
  for (const Table& t : tables) {
    const std::vector<int64_t> shape = t.by_body ? std::vector<int64_t>{frames, bodies, t.width}
                                                 : std::vector<int64_t>{frames, t.width};
    const std::string data =
        b.Constant(std::string(t.name) + "_table", shape, per_frame(*t.data, t.width, t.by_body));
    GraphBuilder::Int(b.Node("Gather", {data, "time_step_row"}, t.name), "axis", 0);
    std::vector<int64_t> out_shape = shape;
    out_shape[0] = 1;
    b.Output(t.name, out_shape);
  }
}

void AddMetadata(onnx::ModelProto& m, const policy::MlpPolicy& p, const OnnxExportOptions& o) {
  auto put = [&](const std::string& key, const std::string& value) {
    onnx::StringStringEntryProto* e = m.add_metadata_props();
    e->set_key(key);
    e->set_value(value);
  };
  put("run_path", o.run_path);
  put("joint_names",
      Csv(std::vector<std::string>(robot::kJointNames.begin(), robot::kJointNames.end())));
  put("joint_stiffness", Csv(p.kp()));
  put("joint_damping", Csv(p.kd()));
  put("default_joint_pos", Csv(p.default_q()));
  put("action_scale", Csv(p.action_scale()));
  put("command_names", "motion");
  std::vector<std::string> names, lengths;
  for (const auto& t : policy::ObservationTerms(p.observation_set())) {
    names.push_back(t.name);
    lengths.emplace_back("1");
  }
  put("observation_names", Csv(names));
  put("observation_history_lengths", Csv(lengths));
  put("anchor_body_name", policy::kAnchorBody);
  put("body_names", Csv(std::vector<std::string>(robot::TrackedBodyNames().begin(),
                                                 robot::TrackedBodyNames().end())));
  put("observation", policy::ToString(p.observation_set()));
  put("observation_size", std::to_string(p.observation_size()));
  put("policy_stage", p.stage);
  put("policy_iterations", std::to_string(p.iterations));
  put("control_hz", fmt::format("{}", kControlHz));
  put("reference_frames", std::to_string(o.reference ? o.reference->frames() : 0));
}

void Check(onnx::ModelProto& m, const std::string& what) {
  try {
    onnx::checker::check_model(m);
    onnx::shape_inference::InferShapes(m, onnx::OpSchemaRegistry::Instance(),
                                       onnx::ShapeInferenceOptions(true, 1));
  } catch (const std::exception& e) {
    Fail("{}: the ONNX checker rejects the model: {}", what, e.what());
  }
}

}  // namespace

void ExportOnnx(const policy::MlpPolicy& policy, const std::filesystem::path& output,
                const OnnxExportOptions& options) {
  const std::string what = output.string();
  if (options.reference) {
    if (std::abs(options.reference->fps - kControlHz) > 1e-9) {
      Fail(
          "{}: the reference runs at {} fps; the policy's reference must be at {} Hz (dart "
          "import --fps {})",
          what, options.reference->fps, kControlHz, kControlHz);
    }
    if (options.reference->frames() < 1) Fail("{}: the reference has no frames", what);
    if (!options.model) Fail("{}: embedding a reference needs the robot model", what);
  }
  onnx::ModelProto m;
  m.set_ir_version(kOnnxIrVersion);
  m.set_producer_name("dart");
  m.set_producer_version("1");
  m.set_doc_string("dart tracking policy (BeyondMimic's observation layout; docs/policy.md)");
  onnx::OperatorSetIdProto* opset = m.add_opset_import();
  opset->set_domain("");
  opset->set_version(kOnnxOpset);
  onnx::GraphProto* g = m.mutable_graph();
  g->set_name("dart_tracking_policy");
  GraphBuilder b(g);
  b.Input("obs", {1, policy.observation_size()});
  AddActor(policy, b);
  if (options.reference) AddReference(*options.reference, options.model, b);
  AddMetadata(m, policy, options);
  Check(m, what);
  std::ofstream out(output, std::ios::binary | std::ios::trunc);
  if (!out || !m.SerializeToOstream(&out)) Fail("{}: cannot write the ONNX file", what);
}

OnnxInfo ReadOnnx(const std::filesystem::path& path) {
  const std::string what = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail("{}: cannot open the ONNX file", what);
  onnx::ModelProto m;
  if (!m.ParseFromIstream(&in)) Fail("{}: not an ONNX model (protobuf parse failed)", what);
  Check(m, what);
  OnnxInfo info;
  info.ir_version = m.ir_version();
  for (const auto& o : m.opset_import()) {
    if (o.domain().empty() || o.domain() == "ai.onnx") info.opset = o.version();
  }
  for (const auto& i : m.graph().input()) info.inputs.push_back(i.name());
  for (const auto& o : m.graph().output()) info.outputs.push_back(o.name());
  for (const auto& n : m.graph().node()) info.op_types.push_back(n.op_type());
  for (const auto& e : m.metadata_props()) info.metadata[e.key()] = e.value();
  return info;
}

}  // namespace dart::policy_export

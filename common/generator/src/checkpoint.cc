// The generator's checkpoint (Generator::Save, Generator::Load): options, statistics, start
// frames, model, EMA and optimiser in one libtorch archive.
#include <torch/torch.h>

#include <filesystem>

#include "dart/core/error.h"
#include "dart/generator/generator.h"
#include "generator_impl.h"

namespace dart::generator {

namespace {

constexpr int64_t kCheckpointVersion = 1;

torch::Tensor StackRows(const std::vector<motion::Clip>& clips,
                        motion::RowMatrix motion::Clip::*field, int cols) {
  motion::RowMatrix m(static_cast<int>(clips.size()), cols);
  for (size_t i = 0; i < clips.size(); ++i) {
    const motion::RowMatrix& f = clips[i].*field;
    if (f.rows() > 0) {
      m.row(static_cast<int>(i)) = f.row(0);
    } else {
      m.row(static_cast<int>(i)).setZero();
    }
  }
  return ToTensor(m);
}

}  // namespace

void Generator::Save(const std::filesystem::path& path) const {
  const Impl& m = *impl_;
  torch::serialize::OutputArchive ar;
  ar.write("version", torch::tensor(kCheckpointVersion));
  ar.write("options", c10::IValue(m.options.ToYaml()));
  ar.write("task", c10::IValue(m.task));
  ar.write("goal_dims", torch::tensor(static_cast<int64_t>(m.goal_dims)));
  ar.write("with_object", torch::tensor(static_cast<int64_t>(m.codec.layout().with_object())));
  ar.write("default_q", ToTensor(m.codec.default_q()));
  ar.write("steps", torch::tensor(static_cast<int64_t>(m.steps)));
  ar.write("longest_clip", torch::tensor(static_cast<int64_t>(m.longest_clip)));
  ar.write("has_stats", torch::tensor(static_cast<int64_t>(m.has_stats)));
  ar.write("mean", ToTensor(m.mean));
  ar.write("std", ToTensor(m.std));
  ar.write("cond_mean", ToTensor(m.cond_mean));
  ar.write("cond_std", ToTensor(m.cond_std));
  const int nj = static_cast<int>(m.codec.default_q().size());
  ar.write("start_count", torch::tensor(static_cast<int64_t>(m.starts.size())));
  if (!m.starts.empty()) {
    ar.write("start_root_pos", StackRows(m.starts, &motion::Clip::root_pos, 3));
    ar.write("start_root_quat", StackRows(m.starts, &motion::Clip::root_quat, 4));
    ar.write("start_joint_pos", StackRows(m.starts, &motion::Clip::joint_pos, nj));
    ar.write("start_object_pos", StackRows(m.starts, &motion::Clip::object_pos, 3));
    ar.write("start_object_quat", StackRows(m.starts, &motion::Clip::object_quat, 4));
    std::vector<double> fps;
    for (const auto& c : m.starts) fps.push_back(c.fps);
    ar.write("start_fps", torch::tensor(fps, torch::kFloat64));
  }
  torch::serialize::OutputArchive model, ema, optim;
  m.model->save(model);
  m.ema->save(ema);
  m.optimizer->save(optim);
  ar.write("model", model);
  ar.write("ema", ema);
  ar.write("optimizer", optim);
  try {
    ar.save_to(path.string());
  } catch (const std::exception& e) {
    Fail("generator: cannot write checkpoint {}: {}", path.string(), e.what());
  }
}

Generator Generator::Load(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path))
    Fail("generator: checkpoint {} does not exist", path.string());
  torch::serialize::InputArchive ar;
  try {
    ar.load_from(path.string());
  } catch (const std::exception& e) {
    Fail("generator: {} is not a generator checkpoint ({})", path.string(),
         std::string(e.what()).substr(0, 200));
  }
  auto read_tensor = [&](const std::string& key) {
    torch::Tensor t;
    if (!ar.try_read(key, t)) Fail("generator: checkpoint {} lacks '{}'", path.string(), key);
    return t;
  };
  auto read_string = [&](const std::string& key) {
    c10::IValue v;
    if (!ar.try_read(key, v) || !v.isString()) {
      Fail("generator: checkpoint {} lacks the string '{}'", path.string(), key);
    }
    return v.toStringRef();
  };
  const int64_t version = read_tensor("version").item<int64_t>();
  if (version != kCheckpointVersion) {
    Fail("generator: checkpoint {} has format version {}, expected {}", path.string(), version,
         kCheckpointVersion);
  }
  const GeneratorOptions options = GeneratorOptions::FromConfig(
      Config::Parse(read_string("options"), path.string() + " (options)"));
  const bool with_object = read_tensor("with_object").item<int64_t>() != 0;
  motion::FrameFeatures codec(motion::FeatureLayout(with_object),
                              ToVector(read_tensor("default_q")));
  auto impl = std::make_unique<Impl>(options, std::move(codec), read_string("task"),
                                     static_cast<int>(read_tensor("goal_dims").item<int64_t>()));
  Impl& m = *impl;
  m.steps = static_cast<int>(read_tensor("steps").item<int64_t>());
  // Written since sample.length_factor (2026-12-24); an older checkpoint has no length limit.
  if (torch::Tensor t; ar.try_read("longest_clip", t)) {
    m.longest_clip = static_cast<int>(t.item<int64_t>());
  }
  m.has_stats = read_tensor("has_stats").item<int64_t>() != 0;
  m.mean = ToVector(read_tensor("mean"));
  m.std = ToVector(read_tensor("std"));
  m.cond_mean = ToVector(read_tensor("cond_mean"));
  m.cond_std = ToVector(read_tensor("cond_std"));
  const int64_t starts = read_tensor("start_count").item<int64_t>();
  if (starts > 0) {
    const motion::RowMatrix rp = ToRowMatrix(read_tensor("start_root_pos"));
    const motion::RowMatrix rq = ToRowMatrix(read_tensor("start_root_quat"));
    const motion::RowMatrix jp = ToRowMatrix(read_tensor("start_joint_pos"));
    const motion::RowMatrix op = ToRowMatrix(read_tensor("start_object_pos"));
    const motion::RowMatrix oq = ToRowMatrix(read_tensor("start_object_quat"));
    const Eigen::VectorXd fps = ToVector(read_tensor("start_fps"));
    for (int i = 0; i < starts; ++i) {
      motion::Clip c;
      c.fps = fps(i);
      c.root_pos = rp.row(i);
      c.root_quat = rq.row(i);
      c.joint_pos = jp.row(i);
      if (with_object) {
        c.object_pos = op.row(i);
        c.object_quat = oq.row(i);
      }
      m.starts.push_back(std::move(c));
    }
  }
  torch::serialize::InputArchive model, ema, optim;
  try {
    if (!ar.try_read("model", model) || !ar.try_read("ema", ema) ||
        !ar.try_read("optimizer", optim)) {
      Fail("generator: checkpoint {} lacks model, ema or optimizer", path.string());
    }
    m.model->load(model);
    m.ema->load(ema);
    m.optimizer->load(optim);
  } catch (const c10::Error& e) {
    Fail("generator: checkpoint {} does not match its options: {}", path.string(),
         std::string(e.what()).substr(0, 300));
  }
  m.model->to(m.device);
  m.ema->to(m.device);
  m.model->eval();
  m.ema->eval();
  return Generator(std::move(impl));
}

}  // namespace dart::generator

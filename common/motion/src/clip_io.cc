#include "dart/motion/clip_io.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string_view>

#include "dart/core/error.h"
#include "dart/motion/finite_difference.h"
#include "dart/motion/g1_joints.h"
#include "dart/motion/npz.h"

namespace dart::motion {
namespace {

namespace fs = std::filesystem;

constexpr int kRootColumns = 7;  // root xyz + quat wxyz ahead of the joints

const NpyArray* Find(const NpzEntries& e, const std::string& name) {
  const auto it = e.find(name);
  return it == e.end() ? nullptr : &it->second;
}

std::string EntryList(const NpzEntries& e) {
  std::vector<std::string> names;
  for (const auto& [name, a] : e) names.push_back(name);
  return fmt::format("{}", fmt::join(names, ", "));
}

const NpyArray& Require(const NpzEntries& e, const std::string& name, const std::string& file) {
  const NpyArray* a = Find(e, name);
  if (!a) Fail("{}: missing required array '{}' (the file has: {})", file, name, EntryList(e));
  return *a;
}

void RequireNumeric(const NpyArray& a, const std::string& name, const std::string& file) {
  if (a.dtype == DType::kUnicode) {
    Fail("{}: array '{}' holds strings ({}), expected numbers", file, name, a.Descr());
  }
}

// The values of a numeric array, checked to be finite (naming the array and frame if not).
std::vector<double> FiniteValues(const NpyArray& a, const std::string& name,
                                 const std::string& file) {
  RequireNumeric(a, name, file);
  std::vector<double> v = a.ToDoubles();
  const int64_t per_frame = a.ndim() == 0 || a.shape[0] == 0 ? 1 : a.size() / a.shape[0];
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      Fail("{}: array '{}' has a non-finite value ({}) at frame {} (item {} of the frame)", file,
           name, v[i], static_cast<int64_t>(i) / per_frame, static_cast<int64_t>(i) % per_frame);
    }
  }
  return v;
}

// A [T, ...] array as a T x (product of the rest) matrix, after checking its trailing shape.
RowMatrix FrameMatrix(const NpyArray& a, const std::string& name, const std::string& file,
                      int64_t frames, std::vector<int64_t> trailing) {
  std::vector<int64_t> want = {frames};
  want.insert(want.end(), trailing.begin(), trailing.end());
  bool ok = a.shape.size() == want.size();
  for (size_t i = 0; ok && i < want.size(); ++i) ok = want[i] < 0 || a.shape[i] == want[i];
  if (!ok) {
    std::vector<std::string> parts;
    for (const int64_t w : want) parts.push_back(w < 0 ? "any" : std::to_string(w));
    Fail("{}: array '{}' has shape {}, expected ({})", file, name, a.ShapeString(),
         fmt::join(parts, ", "));
  }
  const std::vector<double> v = FiniteValues(a, name, file);
  const int64_t cols = a.shape[0] == 0 ? 0 : a.size() / a.shape[0];
  return Eigen::Map<const RowMatrix>(v.data(), a.shape[0], cols);
}

std::vector<std::string> Strings(const NpyArray& a, const std::string& name,
                                 const std::string& file) {
  if (a.dtype != DType::kUnicode || a.ndim() != 1) {
    Fail("{}: array '{}' must be a 1-d string array (<U), got {} {}", file, name, a.Descr(),
         a.ShapeString());
  }
  return a.ToStrings();
}

// For each of our 29 joints, the column of the file's joint block that holds it.
std::vector<int> JointColumns(const std::vector<std::string>& names, const std::string& file) {
  std::vector<std::string> known(kG1JointNames.begin(), kG1JointNames.end());
  std::vector<int> column(kG1NumJoints, -1);
  for (size_t i = 0; i < names.size(); ++i) {
    const int j = G1JointIndex(names[i]);
    if (j < 0) {
      const std::string near = NearestName(names[i], known);
      Fail("{}: joint_names[{}] '{}' is not a G1 29-DoF joint{}", file, i, names[i],
           near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near));
    }
    if (column[j] >= 0) Fail("{}: joint_names lists '{}' twice", file, names[i]);
    column[j] = static_cast<int>(i);
  }
  for (int j = 0; j < kG1NumJoints; ++j) {
    if (column[j] < 0) {
      Fail("{}: joint_names lacks the G1 joint '{}' ({} names, need all 29)", file,
           kG1JointNames[j], names.size());
    }
  }
  return column;
}

std::map<std::string, std::string> ParseMetadata(const NpyArray& a, const std::string& file) {
  if (a.dtype != DType::kUnicode || a.size() != 1) {
    Fail("{}: 'metadata' must be one JSON string (<U, shape ()), got {} {}", file, a.Descr(),
         a.ShapeString());
  }
  const std::string text = a.ToStrings().at(0);
  // Values nested deeper than this are refused while parsing: writing them back (dump) recurses.
  constexpr int kMaxDepth = 16;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text, [&](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
      if (depth > kMaxDepth) {
        Fail("{}: 'metadata' nests deeper than {} levels", file, kMaxDepth);
      }
      return true;
    });
  } catch (const nlohmann::json::exception& e) {
    Fail("{}: 'metadata' is not valid JSON: {}", file, e.what());
  }
  if (!j.is_object()) Fail("{}: 'metadata' must be a JSON object, got: {}", file, text);
  std::map<std::string, std::string> out;
  for (const auto& [key, value] : j.items()) {
    out[key] = value.is_string() ? value.get<std::string>() : value.dump();
  }
  return out;
}

NpyArray Matrix(const RowMatrix& m, std::vector<int64_t> shape) {
  return NpyArray::FromDoubles(std::move(shape), std::span<const double>(m.data(), m.size()));
}

double ParseNumber(std::string_view s, const std::string& where) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  double v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) {
    Fail("{}: '{}' is not a number", where, s);
  }
  if (!std::isfinite(v)) Fail("{}: non-finite value '{}'", where, s);
  return v;
}

}  // namespace

Clip ReadClipNpz(const fs::path& path) {
  const std::string file = path.string();
  const NpzEntries e = ReadNpz(path);
  Clip clip;

  const NpyArray& fps = Require(e, "fps", file);
  RequireNumeric(fps, "fps", file);
  if (fps.size() != 1)
    Fail("{}: 'fps' must hold one number, has shape {}", file, fps.ShapeString());
  clip.fps = fps.ToDoubles()[0];
  CheckFps(clip.fps, file + ": 'fps'");

  const NpyArray& jp = Require(e, "joint_pos", file);
  if (jp.ndim() != 2) {
    Fail("{}: array 'joint_pos' has shape {}, expected (T, 36) or (T, 29)", file, jp.ShapeString());
  }
  const int64_t frames = jp.shape[0];
  if (frames == 0) Fail("{}: empty clip (joint_pos has 0 frames)", file);
  if (frames > kMaxClipFrames) {
    Fail("{}: joint_pos has {} frames, more than the {} a clip may have", file, frames,
         kMaxClipFrames);
  }
  const int64_t cols = jp.shape[1];

  // Joint names, when present, fix the joint count; otherwise the column count does.
  std::vector<int> joint_column(kG1NumJoints);
  for (int j = 0; j < kG1NumJoints; ++j) joint_column[j] = j;
  int64_t num_joints = kG1NumJoints;
  if (const NpyArray* names = Find(e, "joint_names")) {
    const std::vector<std::string> list = Strings(*names, "joint_names", file);
    joint_column = JointColumns(list, file);
    num_joints = static_cast<int64_t>(list.size());
  }
  bool root_in_joints = false;
  if (cols == num_joints + kRootColumns) {
    root_in_joints = true;
  } else if (cols != num_joints) {
    Fail(
        "{}: array 'joint_pos' has shape {}: unknown joint count; expected {} columns (root xyz, "
        "root quat wxyz, {} joints) or {} (joints only)",
        file, jp.ShapeString(), num_joints + kRootColumns, num_joints, num_joints);
  }
  const RowMatrix joints = FrameMatrix(jp, "joint_pos", file, frames, {cols});
  const int offset = root_in_joints ? kRootColumns : 0;
  clip.joint_pos.resize(frames, kG1NumJoints);
  for (int j = 0; j < kG1NumJoints; ++j)
    clip.joint_pos.col(j) = joints.col(offset + joint_column[j]);

  if (const NpyArray* names = Find(e, "body_names"))
    clip.body_names = Strings(*names, "body_names", file);
  const NpyArray* body_pos = Find(e, "body_pos_w");
  const NpyArray* body_quat = Find(e, "body_quat_w");
  if (body_pos || body_quat) {
    if (!body_pos) Fail("{}: has 'body_quat_w' but is missing 'body_pos_w'", file);
    if (!body_quat) Fail("{}: has 'body_pos_w' but is missing 'body_quat_w'", file);
    if (body_pos->ndim() != 3) {
      Fail("{}: array 'body_pos_w' has shape {}, expected (T, B, 3)", file,
           body_pos->ShapeString());
    }
    const int64_t b = body_pos->shape[1];
    if (b > kMaxClipBodies) {
      Fail("{}: body_pos_w has {} bodies, more than the {} a clip may have", file, b,
           kMaxClipBodies);
    }
    clip.body_pos_w = FrameMatrix(*body_pos, "body_pos_w", file, frames, {b, 3});
    clip.body_quat_w = FrameMatrix(*body_quat, "body_quat_w", file, frames, {b, 4});
    if (const NpyArray* v = Find(e, "body_lin_vel_w")) {
      clip.body_lin_vel_w = FrameMatrix(*v, "body_lin_vel_w", file, frames, {b, 3});
    }
    if (const NpyArray* v = Find(e, "body_ang_vel_w")) {
      clip.body_ang_vel_w = FrameMatrix(*v, "body_ang_vel_w", file, frames, {b, 3});
    }
    if (!clip.body_names.empty() && static_cast<int64_t>(clip.body_names.size()) != b) {
      Fail("{}: body_names has {} names but body_pos_w has {} bodies", file, clip.body_names.size(),
           b);
    }
  }

  if (root_in_joints) {
    clip.root_pos = joints.leftCols(3);
    clip.root_quat = joints.middleCols(3, 4);
  } else {
    if (!body_pos) {
      Fail(
          "{}: missing required array 'body_pos_w': joint_pos has only the {} joints, so the "
          "root pose must come from the pelvis body",
          file, num_joints);
    }
    int root = clip.BodyIndex("pelvis");
    if (root < 0) root = 0;
    clip.root_pos = clip.body_pos_w.middleCols(3 * root, 3);
    clip.root_quat = clip.body_quat_w.middleCols(4 * root, 4);
  }

  const NpyArray* object_pos = Find(e, "object_pos_w");
  const NpyArray* object_quat = Find(e, "object_quat_w");
  if (object_pos || object_quat) {
    if (!object_pos) Fail("{}: has 'object_quat_w' but is missing 'object_pos_w'", file);
    if (!object_quat) Fail("{}: has 'object_pos_w' but is missing 'object_quat_w'", file);
    clip.object_pos = FrameMatrix(*object_pos, "object_pos_w", file, frames, {3});
    clip.object_quat = FrameMatrix(*object_quat, "object_quat_w", file, frames, {4});
  }

  if (const NpyArray* c = Find(e, "contacts")) {
    if (c->ndim() == 2 && c->shape[1] > kMaxClipContacts) {
      Fail("{}: contacts has {} columns, more than the {} a clip may have", file, c->shape[1],
           kMaxClipContacts);
    }
    clip.contacts = FrameMatrix(*c, "contacts", file, frames, {-1});
    if (const NpyArray* names = Find(e, "contact_names")) {
      clip.contact_names = Strings(*names, "contact_names", file);
    }
  }
  if (const NpyArray* m = Find(e, "metadata")) clip.metadata = ParseMetadata(*m, file);

  ValidateClip(clip, file);
  return clip;
}

void WriteClipNpz(const Clip& input, const fs::path& path, bool compress) {
  Clip clip = input;
  ValidateClip(clip, path.string());
  const int64_t t = clip.frames();
  NpzEntries e;
  const double rounded = std::round(clip.fps);
  if (std::abs(clip.fps - rounded) < 1e-9) {
    const int64_t fps = static_cast<int64_t>(rounded);
    e["fps"] = NpyArray::FromInt64s({1}, std::span<const int64_t>(&fps, 1));
  } else {
    e["fps"] = NpyArray::FromDoubles({1}, std::span<const double>(&clip.fps, 1));
  }

  RowMatrix jp(t, kRootColumns + kG1NumJoints);
  jp << clip.root_pos, clip.root_quat, clip.joint_pos;
  e["joint_pos"] = Matrix(jp, {t, jp.cols()});
  RowMatrix jv(t, 6 + kG1NumJoints);
  jv << Differentiate(clip.root_pos, clip.fps), AngularVelocities(clip.root_quat, clip.fps),
      Differentiate(clip.joint_pos, clip.fps);
  e["joint_vel"] = Matrix(jv, {t, jv.cols()});
  e["joint_names"] = NpyArray::FromStrings(
      {kG1NumJoints}, std::vector<std::string>(kG1JointNames.begin(), kG1JointNames.end()));

  if (clip.has_bodies()) {
    const int64_t b = clip.num_bodies();
    if (!clip.body_names.empty()) e["body_names"] = NpyArray::FromStrings({b}, clip.body_names);
    e["body_pos_w"] = Matrix(clip.body_pos_w, {t, b, 3});
    e["body_quat_w"] = Matrix(clip.body_quat_w, {t, b, 4});
    const RowMatrix lin = clip.body_lin_vel_w.size() > 0 ? clip.body_lin_vel_w
                                                         : Differentiate(clip.body_pos_w, clip.fps);
    const RowMatrix ang = clip.body_ang_vel_w.size() > 0
                              ? clip.body_ang_vel_w
                              : AngularVelocities(clip.body_quat_w, clip.fps);
    e["body_lin_vel_w"] = Matrix(lin, {t, b, 3});
    e["body_ang_vel_w"] = Matrix(ang, {t, b, 3});
  }
  if (clip.has_object()) {
    e["object_pos_w"] = Matrix(clip.object_pos, {t, 3});
    e["object_quat_w"] = Matrix(clip.object_quat, {t, 4});
    e["object_lin_vel_w"] = Matrix(Differentiate(clip.object_pos, clip.fps), {t, 3});
    e["object_ang_vel_w"] = Matrix(AngularVelocities(clip.object_quat, clip.fps), {t, 3});
  }
  if (clip.has_contacts()) {
    std::vector<bool> flags;
    for (Eigen::Index i = 0; i < clip.contacts.size(); ++i) {
      flags.push_back(clip.contacts.data()[i] > 0.5);
    }
    e["contacts"] = NpyArray::FromBools({t, clip.contacts.cols()}, flags);
    if (!clip.contact_names.empty()) {
      e["contact_names"] = NpyArray::FromStrings({static_cast<int64_t>(clip.contact_names.size())},
                                                 clip.contact_names);
    }
  }
  if (!clip.metadata.empty()) {
    const nlohmann::json j(clip.metadata);
    e["metadata"] = NpyArray::FromStrings({}, {j.dump()});
  }
  WriteNpz(path, e, compress);
}

Clip ReadLafanCsv(const fs::path& path, double fps) {
  const std::string file = path.string();
  if (!fs::exists(path)) Fail("{}: file not found", file);
  CheckFps(fps, file);
  std::ifstream in(path);
  if (!in) Fail("{}: cannot open file", file);
  constexpr int kColumns = kRootColumns + kG1NumJoints;
  std::vector<double> values;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::vector<std::string_view> fields;
    std::string_view rest(line);
    while (true) {
      const size_t comma = rest.find(',');
      fields.push_back(rest.substr(0, comma));
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
    if (values.size() / kColumns >= static_cast<size_t>(kMaxClipFrames)) {
      Fail("{}:{}: more than the {} frames a clip may have", file, line_no, kMaxClipFrames);
    }
    if (fields.size() != kColumns) {
      Fail("{}:{}: {} columns, expected {} (root x y z, root quat x y z w, 29 joints)", file,
           line_no, fields.size(), kColumns);
    }
    for (int c = 0; c < kColumns; ++c) {
      values.push_back(
          ParseNumber(fields[c], fmt::format("{}:{}: column {}", file, line_no, c + 1)));
    }
  }
  const Eigen::Index frames = static_cast<Eigen::Index>(values.size() / kColumns);
  if (frames == 0) Fail("{}: empty clip (no data lines)", file);
  const RowMatrix m = Eigen::Map<const RowMatrix>(values.data(), frames, kColumns);
  Clip clip;
  clip.fps = fps;
  clip.root_pos = m.leftCols(3);
  clip.root_quat.resize(frames, 4);
  clip.root_quat.col(0) = m.col(6);  // xyzw in the file, wxyz here
  clip.root_quat.middleCols(1, 3) = m.middleCols(3, 3);
  clip.joint_pos = m.rightCols(kG1NumJoints);
  clip.metadata["source"] = path.filename().string();
  clip.metadata["source_format"] = "lafan1_g1_csv";
  clip.metadata["source_fps"] = fmt::format("{}", fps);
  ValidateClip(clip, file);
  return clip;
}

Clip ReadClip(const fs::path& path, double csv_fps) {
  const std::string ext = path.extension().string();
  if (ext == ".npz") return ReadClipNpz(path);
  if (ext == ".csv") return ReadLafanCsv(path, csv_fps);
  Fail("{}: unknown motion file type '{}' (expected .npz or .csv)", path.string(), ext);
}

}  // namespace dart::motion

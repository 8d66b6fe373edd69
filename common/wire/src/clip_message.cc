#include "dart/wire/clip_message.h"

#include <nlohmann/json.hpp>

#include "dart/core/error.h"
#include "dart/motion/g1_joints.h"

namespace dart::wire {
namespace {

void Append(const motion::RowMatrix& m, std::vector<float>& out) {
  out.reserve(out.size() + static_cast<size_t>(m.size()));
  for (Eigen::Index t = 0; t < m.rows(); ++t) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) out.push_back(static_cast<float>(m(t, c)));
  }
}

// rows x cols from `values`, which must hold exactly that many (an empty array: 0 x cols when
// `optional`).
motion::RowMatrix Matrix(const std::vector<float>& values, size_t rows, size_t cols, bool optional,
                         const char* name, const std::string& source) {
  if (optional && values.empty()) return motion::RowMatrix(0, static_cast<Eigen::Index>(cols));
  if (values.size() != rows * cols) {
    Fail("{}: {} has {} values, expected {} frames x {} = {}", source, name, values.size(), rows,
         cols, rows * cols);
  }
  motion::RowMatrix m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (size_t i = 0; i < values.size(); ++i) m.data()[i] = values[i];
  return m;
}

}  // namespace

dart::msg::MotionClip ToMessage(const motion::Clip& clip) {
  dart::msg::MotionClip m;
  m.fps(static_cast<float>(clip.fps));
  m.num_frames(static_cast<uint32_t>(clip.frames()));
  m.num_joints(static_cast<uint32_t>(clip.joint_pos.cols()));
  Append(clip.root_pos, m.root_pos());
  Append(clip.root_quat, m.root_quat());
  Append(clip.joint_pos, m.joint_pos());
  if (clip.has_object()) {
    Append(clip.object_pos, m.object_pos());
    Append(clip.object_quat, m.object_quat());
  }
  if (clip.has_contacts()) {
    Append(clip.contacts, m.contacts());
    m.contact_names(clip.contact_names);
  }
  if (!clip.metadata.empty()) m.metadata_json(nlohmann::json(clip.metadata).dump());
  return m;
}

motion::Clip FromMessage(const dart::msg::MotionClip& message, const std::string& source) {
  const size_t frames = message.num_frames();
  if (frames == 0) Fail("{}: empty clip (0 frames)", source);
  if (frames > static_cast<size_t>(motion::kMaxClipFrames)) {
    Fail("{}: {} frames, more than the {} a clip may have", source, frames, motion::kMaxClipFrames);
  }
  if (message.num_joints() != static_cast<uint32_t>(motion::kG1NumJoints)) {
    Fail("{}: {} joints, expected the G1's {}", source, message.num_joints(), motion::kG1NumJoints);
  }
  motion::Clip clip;
  clip.fps = message.fps();
  motion::CheckFps(clip.fps, source);
  clip.root_pos = Matrix(message.root_pos(), frames, 3, false, "root_pos", source);
  clip.root_quat = Matrix(message.root_quat(), frames, 4, false, "root_quat", source);
  clip.joint_pos =
      Matrix(message.joint_pos(), frames, motion::kG1NumJoints, false, "joint_pos", source);
  if (!message.object_pos().empty() || !message.object_quat().empty()) {
    clip.object_pos = Matrix(message.object_pos(), frames, 3, false, "object_pos", source);
    clip.object_quat = Matrix(message.object_quat(), frames, 4, false, "object_quat", source);
  }
  const size_t contacts = message.contact_names().size();
  if (contacts > static_cast<size_t>(motion::kMaxClipContacts)) {
    Fail("{}: {} contact names, more than the {} a clip may have", source, contacts,
         motion::kMaxClipContacts);
  }
  if (contacts == 0 && !message.contacts().empty()) {
    Fail("{}: {} contact values without contact names", source, message.contacts().size());
  }
  if (contacts > 0) {
    clip.contacts = Matrix(message.contacts(), frames, contacts, false, "contacts", source);
    clip.contact_names = message.contact_names();
  }
  if (!message.metadata_json().empty()) {
    nlohmann::json meta;
    try {
      meta = nlohmann::json::parse(message.metadata_json());
    } catch (const nlohmann::json::exception& e) {
      Fail("{}: metadata_json is not JSON ({})", source, e.what());
    }
    if (!meta.is_object()) Fail("{}: metadata_json is not a JSON object", source);
    for (const auto& [key, value] : meta.items()) {
      if (!value.is_string()) Fail("{}: metadata '{}' is not a string", source, key);
      clip.metadata[key] = value.get<std::string>();
    }
  }
  motion::ValidateClip(clip, source);
  return clip;
}

}  // namespace dart::wire

#include "dart/archive/clip_codec.h"

#include <zlib.h>

#include <bit>
#include <cstring>
#include <nlohmann/json.hpp>

#include "dart/core/error.h"

namespace dart::archive {
namespace {

static_assert(std::endian::native == std::endian::little, "the clip codec writes little-endian");

constexpr char kMagic[3] = {'D', 'C', 'L'};
constexpr uint8_t kVersion = 1;
constexpr size_t kHeader = 8;  // magic, version, raw payload size (u32)

class Writer {
 public:
  template <typename T>
  void Put(T v) {
    const size_t at = out.size();
    out.resize(at + sizeof(T));
    std::memcpy(out.data() + at, &v, sizeof(T));
  }
  void PutString(const std::string& s) {
    Put(static_cast<uint32_t>(s.size()));
    out.insert(out.end(), s.begin(), s.end());
  }
  std::vector<uint8_t> out;
};

class Reader {
 public:
  Reader(std::span<const uint8_t> data, const std::string& what) : data_(data), what_(what) {}
  template <typename T>
  T Get() {
    Need(sizeof(T));
    T v;
    std::memcpy(&v, data_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::string GetString() {
    const auto n = Get<uint32_t>();
    Need(n);
    std::string s(reinterpret_cast<const char*>(data_.data() + at_), n);
    at_ += n;
    return s;
  }
  std::span<const uint8_t> Rest() const { return data_.subspan(at_); }
  void Need(size_t n) const {
    if (at_ + n > data_.size()) Fail("{}: the encoded clip is truncated", what_);
  }

 private:
  std::span<const uint8_t> data_;
  const std::string& what_;
  size_t at_ = 0;
};

// The matrices of a clip in their stored order.
std::vector<const motion::RowMatrix*> Columns(const motion::Clip& c) {
  std::vector<const motion::RowMatrix*> m = {&c.root_pos, &c.root_quat, &c.joint_pos};
  if (c.has_object()) {
    m.push_back(&c.object_pos);
    m.push_back(&c.object_quat);
  }
  if (c.has_contacts()) m.push_back(&c.contacts);
  return m;
}

}  // namespace

std::vector<uint8_t> EncodeClip(const motion::Clip& clip) {
  const int frames = clip.frames();
  Writer w;
  w.Put(clip.fps);
  w.Put(static_cast<uint32_t>(frames));
  w.Put(static_cast<uint32_t>(clip.joint_pos.cols()));
  w.Put(static_cast<uint32_t>(clip.contacts.cols()));
  w.Put(static_cast<uint8_t>(clip.has_object() ? 1 : 0));
  w.PutString(nlohmann::json(clip.metadata).dump());
  w.Put(static_cast<uint32_t>(clip.contact_names.size()));
  for (const std::string& n : clip.contact_names) w.PutString(n);

  // Columns over time as float32 bit patterns, delta-coded, then byte-shuffled.
  std::vector<uint32_t> words;
  for (const motion::RowMatrix* m : Columns(clip)) {
    if (m->rows() != frames) {
      Fail("encoding a clip: an array has {} rows, the clip {} frames", m->rows(), frames);
    }
    for (Eigen::Index col = 0; col < m->cols(); ++col) {
      uint32_t previous = 0;
      for (int t = 0; t < frames; ++t) {
        const auto bits = std::bit_cast<uint32_t>(static_cast<float>((*m)(t, col)));
        words.push_back(bits - previous);
        previous = bits;
      }
    }
  }
  const size_t n = words.size();
  const size_t at = w.out.size();
  w.out.resize(at + 4 * n);
  for (size_t i = 0; i < n; ++i) {
    for (size_t k = 0; k < 4; ++k) {
      w.out[at + k * n + i] = static_cast<uint8_t>(words[i] >> (8 * k));
    }
  }

  uLongf packed = compressBound(static_cast<uLong>(w.out.size()));
  std::vector<uint8_t> blob(kHeader + packed);
  std::memcpy(blob.data(), kMagic, 3);
  blob[3] = kVersion;
  const auto raw = static_cast<uint32_t>(w.out.size());
  std::memcpy(blob.data() + 4, &raw, 4);
  if (compress2(blob.data() + kHeader, &packed, w.out.data(), static_cast<uLong>(w.out.size()),
                6) != Z_OK) {
    Fail("encoding a clip: zlib failed");
  }
  blob.resize(kHeader + packed);
  return blob;
}

motion::Clip DecodeClip(std::span<const uint8_t> blob, const std::string& what) {
  if (blob.size() < kHeader || std::memcmp(blob.data(), kMagic, 3) != 0) {
    Fail("{}: not an encoded clip", what);
  }
  if (blob[3] != kVersion) {
    Fail("{}: encoded clip version {}, this dart reads version {}", what, blob[3], kVersion);
  }
  uint32_t raw_size = 0;
  std::memcpy(&raw_size, blob.data() + 4, 4);
  std::vector<uint8_t> raw(raw_size);
  uLongf got = raw_size;
  if (uncompress(raw.data(), &got, blob.data() + kHeader,
                 static_cast<uLong>(blob.size() - kHeader)) != Z_OK ||
      got != raw_size) {
    Fail("{}: the encoded clip does not inflate (damaged)", what);
  }
  Reader r(raw, what);
  motion::Clip clip;
  clip.fps = r.Get<double>();
  const auto frames = r.Get<uint32_t>();
  const auto joints = r.Get<uint32_t>();
  const auto contacts = r.Get<uint32_t>();
  const bool object = r.Get<uint8_t>() != 0;
  try {
    const auto meta = nlohmann::json::parse(r.GetString());
    clip.metadata = meta.get<std::map<std::string, std::string>>();
  } catch (const nlohmann::json::exception& e) {
    Fail("{}: the encoded clip's metadata is not a JSON object of strings: {}", what, e.what());
  }
  const auto names = r.Get<uint32_t>();
  for (uint32_t i = 0; i < names; ++i) clip.contact_names.push_back(r.GetString());

  clip.root_pos.resize(frames, 3);
  clip.root_quat.resize(frames, 4);
  clip.joint_pos.resize(frames, joints);
  std::vector<motion::RowMatrix*> mats = {&clip.root_pos, &clip.root_quat, &clip.joint_pos};
  if (object) {
    clip.object_pos.resize(frames, 3);
    clip.object_quat.resize(frames, 4);
    mats.push_back(&clip.object_pos);
    mats.push_back(&clip.object_quat);
  }
  if (contacts > 0) {
    clip.contacts.resize(frames, contacts);
    mats.push_back(&clip.contacts);
  }
  size_t n = 0;
  for (const motion::RowMatrix* m : mats) n += static_cast<size_t>(m->size());
  const std::span<const uint8_t> planes = r.Rest();
  if (planes.size() != 4 * n) {
    Fail("{}: the encoded clip holds {} bytes of values, expected {}", what, planes.size(), 4 * n);
  }
  size_t i = 0;
  for (motion::RowMatrix* m : mats) {
    for (Eigen::Index col = 0; col < m->cols(); ++col) {
      uint32_t previous = 0;
      for (uint32_t t = 0; t < frames; ++t, ++i) {
        uint32_t delta = 0;
        for (size_t k = 0; k < 4; ++k) delta |= static_cast<uint32_t>(planes[k * n + i]) << (8 * k);
        previous += delta;
        (*m)(t, col) = static_cast<double>(std::bit_cast<float>(previous));
      }
    }
  }
  return clip;
}

}  // namespace dart::archive

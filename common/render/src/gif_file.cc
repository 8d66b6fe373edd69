#include "dart/render/gif_file.h"

#include <array>
#include <cmath>
#include <iterator>
#include <string>

#include "dart/core/error.h"

namespace dart::render {
namespace {

constexpr int kRedLevels = 6;
constexpr int kGreenLevels = 7;  // the eye is most sensitive to green
constexpr int kBlueLevels = 6;
constexpr int kMinCodeSize = 8;  // 256-entry table
constexpr int kMaxCodes = 4096;  // 12-bit codes

int Level(uint8_t v, int levels) { return static_cast<int>(std::lround(v * (levels - 1) / 255.0)); }

uint8_t LevelValue(int level, int levels) {
  return static_cast<uint8_t>(std::lround(level * 255.0 / (levels - 1)));
}

// Packs variable-width codes LSB first into 255-byte data sub-blocks.
class CodeStream {
 public:
  explicit CodeStream(std::ofstream& out) : out_(out) {}
  void Write(int code, int bits) {
    accumulator_ |= static_cast<uint32_t>(code) << bit_count_;
    bit_count_ += bits;
    while (bit_count_ >= 8) {
      Push(static_cast<uint8_t>(accumulator_ & 0xFF));
      accumulator_ >>= 8;
      bit_count_ -= 8;
    }
  }
  void Finish() {
    if (bit_count_ > 0) Push(static_cast<uint8_t>(accumulator_ & 0xFF));
    accumulator_ = 0;
    bit_count_ = 0;
    FlushBlock();
    out_.put(0);  // block terminator
  }

 private:
  void Push(uint8_t byte) {
    block_[block_size_++] = byte;
    if (block_size_ == 255) FlushBlock();
  }
  void FlushBlock() {
    if (block_size_ == 0) return;
    out_.put(static_cast<char>(block_size_));
    out_.write(reinterpret_cast<const char*>(block_.data()), block_size_);
    block_size_ = 0;
  }
  std::ofstream& out_;
  uint32_t accumulator_ = 0;
  int bit_count_ = 0;
  std::array<uint8_t, 255> block_{};
  int block_size_ = 0;
};

void PutU16(std::ofstream& out, int v) {
  out.put(static_cast<char>(v & 0xFF));
  out.put(static_cast<char>((v >> 8) & 0xFF));
}

// GIF LZW: codes grow from 9 bits when the table crosses a power of two; a clear code resets
// the table when it reaches 4096 entries.
void EncodeLzw(const std::vector<uint8_t>& indices, std::ofstream& out) {
  const int clear_code = 1 << kMinCodeSize;
  const int eoi_code = clear_code + 1;
  // child[code * 256 + byte]: the code of string(code) + byte, 0 when absent.
  std::vector<uint16_t> child(static_cast<size_t>(kMaxCodes) * 256, 0);
  CodeStream stream(out);
  int code_size = kMinCodeSize + 1;
  int max_code = eoi_code;
  stream.Write(clear_code, code_size);
  if (indices.empty()) {
    stream.Write(eoi_code, code_size);
    stream.Finish();
    return;
  }
  int current = indices[0];
  for (size_t i = 1; i < indices.size(); ++i) {
    const int next = indices[i];
    uint16_t& slot = child[static_cast<size_t>(current) * 256 + static_cast<size_t>(next)];
    if (slot != 0) {
      current = slot;
      continue;
    }
    stream.Write(current, code_size);
    slot = static_cast<uint16_t>(++max_code);
    if (max_code >= (1 << code_size)) ++code_size;
    if (max_code == kMaxCodes - 1) {
      stream.Write(clear_code, code_size);
      std::fill(child.begin(), child.end(), 0);
      code_size = kMinCodeSize + 1;
      max_code = eoi_code;
    }
    current = next;
  }
  stream.Write(current, code_size);
  stream.Write(eoi_code, code_size);
  stream.Finish();
}

}  // namespace

uint8_t GifPaletteIndex(uint8_t b, uint8_t g, uint8_t r) {
  return static_cast<uint8_t>(Level(r, kRedLevels) * kGreenLevels * kBlueLevels +
                              Level(g, kGreenLevels) * kBlueLevels + Level(b, kBlueLevels));
}

GifWriter::GifWriter(const std::filesystem::path& path, int width, int height, int delay_cs)
    : path_(path), width_(width), height_(height), delay_cs_(delay_cs) {
  if (width <= 0 || height <= 0 || width > 65535 || height > 65535) {
    Fail("{}: GIF size {}x{} is out of range", path.string(), width, height);
  }
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) Fail("{}: cannot create the GIF file", path.string());
  out_.write("GIF89a", 6);
  PutU16(out_, width);
  PutU16(out_, height);
  out_.put(static_cast<char>(0xF7));  // global table of 2^(7+1) entries, 8-bit colour resolution
  out_.put(0);                        // background colour index
  out_.put(0);                        // pixel aspect ratio: unspecified
  for (int i = 0; i < 256; ++i) {
    uint8_t rgb[3] = {0, 0, 0};
    if (i < kRedLevels * kGreenLevels * kBlueLevels) {
      rgb[0] = LevelValue(i / (kGreenLevels * kBlueLevels), kRedLevels);
      rgb[1] = LevelValue((i / kBlueLevels) % kGreenLevels, kGreenLevels);
      rgb[2] = LevelValue(i % kBlueLevels, kBlueLevels);
    }
    out_.write(reinterpret_cast<const char*>(rgb), 3);
  }
  // NETSCAPE2.0 application extension: loop forever.
  out_.write(
      "\x21\xFF\x0B"
      "NETSCAPE2.0"
      "\x03\x01\x00\x00\x00",
      19);
}

GifWriter::~GifWriter() {
  try {
    Close();
  } catch (...) {  // a destructor must not throw; Close() reports errors when called directly
  }
}

void GifWriter::AddFrame(const cv::Mat& bgr) {
  if (closed_) Fail("{}: GIF already closed", path_.string());
  if (bgr.type() != CV_8UC3 || bgr.cols != width_ || bgr.rows != height_) {
    Fail("{}: GIF frame must be {}x{} BGR, got {}x{} type {}", path_.string(), width_, height_,
         bgr.cols, bgr.rows, bgr.type());
  }
  std::array<uint8_t, 256> r_part{}, g_part{}, b_part{};
  for (int v = 0; v < 256; ++v) {
    const auto u = static_cast<uint8_t>(v);
    r_part[u] = static_cast<uint8_t>(Level(u, kRedLevels) * kGreenLevels * kBlueLevels);
    g_part[u] = static_cast<uint8_t>(Level(u, kGreenLevels) * kBlueLevels);
    b_part[u] = static_cast<uint8_t>(Level(u, kBlueLevels));
  }
  std::vector<uint8_t> indices(static_cast<size_t>(width_) * static_cast<size_t>(height_));
  size_t k = 0;
  for (int y = 0; y < height_; ++y) {
    const auto* row = bgr.ptr<uint8_t>(y);
    for (int x = 0; x < width_; ++x, row += 3) {
      indices[k++] = static_cast<uint8_t>(b_part[row[0]] + g_part[row[1]] + r_part[row[2]]);
    }
  }
  // Graphic control extension: no disposal, the frame delay, no transparency.
  out_.put('\x21');
  out_.put('\xF9');
  out_.put(4);
  out_.put(static_cast<char>(0x04));
  PutU16(out_, delay_cs_);
  out_.put(0);
  out_.put(0);
  // Image descriptor: the whole canvas, global table, not interlaced.
  out_.put('\x2C');
  PutU16(out_, 0);
  PutU16(out_, 0);
  PutU16(out_, width_);
  PutU16(out_, height_);
  out_.put(0);
  out_.put(static_cast<char>(kMinCodeSize));
  EncodeLzw(indices, out_);
  ++frames_;
  if (!out_) Fail("{}: write failed", path_.string());
}

void GifWriter::Close() {
  if (closed_) return;
  closed_ = true;
  out_.put('\x3B');
  out_.close();
  if (!out_) Fail("{}: write failed", path_.string());
}

namespace {

class ByteReader {
 public:
  ByteReader(std::vector<uint8_t> data, std::string source)
      : data_(std::move(data)), source_(std::move(source)) {}
  uint8_t U8() {
    if (pos_ >= data_.size()) Fail("{}: truncated GIF (at byte {})", source_, pos_);
    return data_[pos_++];
  }
  int U16() {
    const int lo = U8();
    return lo | (U8() << 8);
  }
  void Skip(size_t n) {
    if (pos_ + n > data_.size()) Fail("{}: truncated GIF (at byte {})", source_, pos_);
    pos_ += n;
  }
  // Concatenates data sub-blocks up to the terminator.
  std::vector<uint8_t> SubBlocks() {
    std::vector<uint8_t> bytes;
    for (uint8_t n = U8(); n != 0; n = U8()) {
      for (int i = 0; i < n; ++i) bytes.push_back(U8());
    }
    return bytes;
  }
  const std::string& source() const { return source_; }

 private:
  std::vector<uint8_t> data_;
  std::string source_;
  size_t pos_ = 0;
};

std::vector<uint8_t> DecodeLzw(const std::vector<uint8_t>& data, int min_code_size,
                               size_t pixel_count, const std::string& source) {
  if (min_code_size < 2 || min_code_size > 11) {
    Fail("{}: bad LZW minimum code size {}", source, min_code_size);
  }
  const int clear_code = 1 << min_code_size;
  const int eoi_code = clear_code + 1;
  std::vector<int> prefix(kMaxCodes, -1);
  std::vector<uint8_t> suffix(kMaxCodes, 0), first(kMaxCodes, 0);
  std::vector<int> length(kMaxCodes, 0);
  for (int c = 0; c < clear_code; ++c) {
    suffix[c] = first[c] = static_cast<uint8_t>(c);
    length[c] = 1;
  }
  std::vector<uint8_t> out;
  out.reserve(pixel_count);
  int code_size = min_code_size + 1;
  int next_code = eoi_code + 1;
  int previous = -1;
  size_t bit_pos = 0;
  const size_t total_bits = data.size() * 8;
  auto emit = [&](int code) {
    const size_t start = out.size();
    out.resize(start + static_cast<size_t>(length[code]));
    for (int c = code, i = length[code] - 1; i >= 0; c = prefix[c], --i) {
      out[start + static_cast<size_t>(i)] = suffix[c];
    }
  };
  while (bit_pos + static_cast<size_t>(code_size) <= total_bits) {
    int code = 0;
    for (int b = 0; b < code_size; ++b, ++bit_pos) {
      code |= ((data[bit_pos / 8] >> (bit_pos % 8)) & 1) << b;
    }
    if (code == clear_code) {
      code_size = min_code_size + 1;
      next_code = eoi_code + 1;
      previous = -1;
      continue;
    }
    if (code == eoi_code) break;
    if (previous < 0) {
      if (code >= clear_code) Fail("{}: bad first LZW code {}", source, code);
      emit(code);
      previous = code;
      continue;
    }
    uint8_t head = 0;
    if (code < next_code) {
      head = first[code];
    } else if (code == next_code) {
      head = first[previous];
    } else {
      Fail("{}: LZW code {} out of sequence (next {})", source, code, next_code);
    }
    if (next_code < kMaxCodes) {
      prefix[next_code] = previous;
      suffix[next_code] = head;
      first[next_code] = first[previous];
      length[next_code] = length[previous] + 1;
      ++next_code;
      if (next_code == (1 << code_size) && code_size < 12) ++code_size;
    }
    emit(code);
    previous = code;
  }
  if (out.size() < pixel_count) {
    Fail("{}: image data has {} pixels, expected {}", source, out.size(), pixel_count);
  }
  out.resize(pixel_count);
  return out;
}

}  // namespace

GifAnimation ReadGif(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail("{}: cannot open the GIF file", path.string());
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
  ByteReader r(std::move(bytes), path.string());
  char magic[6];
  for (char& c : magic) c = static_cast<char>(r.U8());
  const std::string signature(magic, 6);
  if (signature != "GIF89a" && signature != "GIF87a") {
    Fail("{}: not a GIF file (signature '{}')", path.string(), signature);
  }
  GifAnimation gif;
  gif.width = r.U16();
  gif.height = r.U16();
  const uint8_t packed = r.U8();
  r.U8();  // background
  r.U8();  // aspect
  std::vector<cv::Vec3b> global_table;
  if (packed & 0x80) {
    const int n = 2 << (packed & 7);
    for (int i = 0; i < n; ++i) {
      const uint8_t red = r.U8(), green = r.U8(), blue = r.U8();
      global_table.emplace_back(blue, green, red);
    }
  }
  cv::Mat canvas(gif.height, gif.width, CV_8UC3, cv::Scalar(0, 0, 0));
  int delay = 0;
  for (;;) {
    const uint8_t block = r.U8();
    if (block == 0x3B) break;
    if (block == 0x21) {
      const uint8_t label = r.U8();
      std::vector<uint8_t> body = r.SubBlocks();
      if (label == 0xF9 && body.size() >= 3) delay = body[1] | (body[2] << 8);
      continue;
    }
    if (block != 0x2C) Fail("{}: unknown GIF block 0x{:02x}", path.string(), block);
    const int left = r.U16(), top = r.U16(), w = r.U16(), h = r.U16();
    const uint8_t flags = r.U8();
    std::vector<cv::Vec3b> table = global_table;
    if (flags & 0x80) {
      table.clear();
      const int n = 2 << (flags & 7);
      for (int i = 0; i < n; ++i) {
        const uint8_t red = r.U8(), green = r.U8(), blue = r.U8();
        table.emplace_back(blue, green, red);
      }
    }
    if (table.empty()) Fail("{}: image without colour table", path.string());
    if (left + w > gif.width || top + h > gif.height) {
      Fail("{}: image {}x{}+{}+{} exceeds the canvas", path.string(), w, h, left, top);
    }
    const int min_code_size = r.U8();
    const std::vector<uint8_t> indices =
        DecodeLzw(r.SubBlocks(), min_code_size, static_cast<size_t>(w) * static_cast<size_t>(h),
                  path.string());
    // Interlaced images store rows in four passes.
    std::vector<int> rows;
    if (flags & 0x40) {
      for (int start : {0, 4, 2, 1}) {
        const int step = start == 0 ? 8 : (start == 4 ? 8 : (start == 2 ? 4 : 2));
        for (int y = start; y < h; y += step) rows.push_back(y);
      }
    } else {
      for (int y = 0; y < h; ++y) rows.push_back(y);
    }
    for (int i = 0; i < h; ++i) {
      auto* row = canvas.ptr<cv::Vec3b>(top + rows[static_cast<size_t>(i)]);
      for (int x = 0; x < w; ++x) {
        const uint8_t idx =
            indices[static_cast<size_t>(i) * static_cast<size_t>(w) + static_cast<size_t>(x)];
        if (idx >= table.size()) Fail("{}: colour index {} out of table", path.string(), idx);
        row[left + x] = table[idx];
      }
    }
    gif.frames.push_back(canvas.clone());
    gif.delays_cs.push_back(delay);
  }
  return gif;
}

}  // namespace dart::render

// NumPy .npy arrays and .npz archives (np.savez / np.savez_compressed), read and written without
// Python. Supported dtypes: <f4 <f8 <i4 <i8 |u1 |b1 <U<n> (UTF-32 strings), any rank, C order.
// Fortran-order and big-endian arrays are rejected with a dart::Error naming the file and entry.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace dart::motion {

// What a file may declare before anything is allocated: bytes of one array (an .npy, or one
// entry of an .npz), of all entries of one .npz, and dimensions of one array. Readers check
// declared sizes against these and against the bytes the file really holds.
inline constexpr int64_t kMaxNpyBytes = int64_t{1} << 30;  // 1 GiB
inline constexpr int64_t kMaxNpzBytes = int64_t{1} << 32;  // 4 GiB
inline constexpr int kMaxNpyDims = 32;

enum class DType { kFloat32, kFloat64, kInt32, kInt64, kUInt8, kBool, kUnicode };

// A typed n-d array in C order: `bytes` holds shape-product items of `item_size` bytes each
// (little-endian; for kUnicode item_size = 4 * max characters, zero-padded UTF-32).
struct NpyArray {
  DType dtype = DType::kFloat64;
  int64_t item_size = 8;
  std::vector<int64_t> shape;
  std::vector<uint8_t> bytes;

  // Number of items (1 for a 0-d array).
  int64_t size() const;
  int ndim() const { return static_cast<int>(shape.size()); }
  // The numpy descr string, e.g. "<f8", "|b1", "<U26".
  std::string Descr() const;
  // Shape as numpy prints it, e.g. "(325, 36)".
  std::string ShapeString() const;

  // Converting accessors: any numeric or bool dtype converts to the requested type; strings only
  // from kUnicode. They throw dart::Error on a dtype that does not convert.
  std::vector<double> ToDoubles() const;
  std::vector<float> ToFloats() const;
  std::vector<int64_t> ToInt64s() const;
  std::vector<std::string> ToStrings() const;  // UTF-8, trailing NULs stripped

  static NpyArray FromDoubles(std::vector<int64_t> shape, std::span<const double> values);
  static NpyArray FromFloats(std::vector<int64_t> shape, std::span<const float> values);
  static NpyArray FromInt32s(std::vector<int64_t> shape, std::span<const int32_t> values);
  static NpyArray FromInt64s(std::vector<int64_t> shape, std::span<const int64_t> values);
  static NpyArray FromUInt8s(std::vector<int64_t> shape, std::span<const uint8_t> values);
  static NpyArray FromBools(std::vector<int64_t> shape, const std::vector<bool>& values);
  // <U<n> with n the longest string (at least 1); `strings` are UTF-8.
  static NpyArray FromStrings(std::vector<int64_t> shape, const std::vector<std::string>& strings);
};

// The .npy byte stream of an array (format 1.0, or 2.0 when the header needs it).
std::vector<uint8_t> EncodeNpy(const NpyArray& array);
// Parses a .npy byte stream; `what` names it in errors (e.g. "clip.npz: joint_pos.npy").
NpyArray DecodeNpy(std::span<const uint8_t> data, const std::string& what);

void WriteNpy(const std::filesystem::path& path, const NpyArray& array);
NpyArray ReadNpy(const std::filesystem::path& path);

// Entries of an .npz by name without the ".npy" suffix.
using NpzEntries = std::map<std::string, NpyArray>;

// Reads every entry, stored or deflated. Throws dart::Error naming the file (and the entry) if it
// is missing, not a zip (or truncated), declares sizes it cannot hold, or holds a bad .npy.
NpzEntries ReadNpz(const std::filesystem::path& path);
// Writes an archive that np.load reads; `compress` deflates like np.savez_compressed.
void WriteNpz(const std::filesystem::path& path, const NpzEntries& entries, bool compress = true);

}  // namespace dart::motion

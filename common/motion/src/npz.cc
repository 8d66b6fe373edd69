#include "dart/motion/npz.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <zip.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <numeric>
#include <string_view>

#include "dart/core/error.h"

namespace dart::motion {
namespace {

static_assert(std::endian::native == std::endian::little, "npy IO assumes a little-endian host");

constexpr char kMagic[] = "\x93NUMPY";
constexpr int64_t kReadChunk = int64_t{1} << 20;  // bytes read from a zip entry at a time
constexpr int64_t kMaxDeflateRatio = 1032;        // deflate's largest expansion
constexpr size_t kMagicSize = 6;

const char* DTypeName(DType d) {
  switch (d) {
    case DType::kFloat32:
      return "float32";
    case DType::kFloat64:
      return "float64";
    case DType::kInt32:
      return "int32";
    case DType::kInt64:
      return "int64";
    case DType::kUInt8:
      return "uint8";
    case DType::kBool:
      return "bool";
    case DType::kUnicode:
      return "unicode";
  }
  return "?";
}

template <typename T>
T Load(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

// Converts every item to T through the item's own type.
template <typename T>
std::vector<T> Convert(const NpyArray& a) {
  const int64_t n = a.size();
  if (static_cast<int64_t>(a.bytes.size()) < n * a.item_size) {
    Fail("npy array {} holds {} bytes, expected {}", a.ShapeString(), a.bytes.size(),
         n * a.item_size);
  }
  std::vector<T> out(static_cast<size_t>(n));
  const uint8_t* p = a.bytes.data();
  for (int64_t i = 0; i < n; ++i, p += a.item_size) {
    switch (a.dtype) {
      case DType::kFloat32:
        out[i] = static_cast<T>(Load<float>(p));
        break;
      case DType::kFloat64:
        out[i] = static_cast<T>(Load<double>(p));
        break;
      case DType::kInt32:
        out[i] = static_cast<T>(Load<int32_t>(p));
        break;
      case DType::kInt64:
        out[i] = static_cast<T>(Load<int64_t>(p));
        break;
      case DType::kUInt8:
        out[i] = static_cast<T>(*p);
        break;
      case DType::kBool:
        out[i] = static_cast<T>(*p != 0 ? 1 : 0);
        break;
      case DType::kUnicode:
        Fail("cannot convert a string array ({}) to numbers", a.Descr());
    }
  }
  return out;
}

template <typename T>
NpyArray FromValues(DType dtype, std::vector<int64_t> shape, std::span<const T> values) {
  NpyArray a;
  a.dtype = dtype;
  a.item_size = sizeof(T);
  a.shape = std::move(shape);
  if (a.size() != static_cast<int64_t>(values.size())) {
    Fail("npy: shape {} needs {} values, got {}", a.ShapeString(), a.size(), values.size());
  }
  a.bytes.resize(values.size() * sizeof(T));
  if (!values.empty()) std::memcpy(a.bytes.data(), values.data(), a.bytes.size());
  return a;
}

void AppendUtf8(char32_t c, std::string& out) {
  if (c < 0x80) {
    out += static_cast<char>(c);
  } else if (c < 0x800) {
    out += static_cast<char>(0xC0 | (c >> 6));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else if (c < 0x10000) {
    out += static_cast<char>(0xE0 | (c >> 12));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (c >> 18));
    out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  }
}

// Decodes UTF-8; invalid bytes become U+FFFD rather than failing.
std::u32string Utf8ToUtf32(std::string_view s) {
  std::u32string out;
  size_t i = 0;
  while (i < s.size()) {
    const auto b = static_cast<unsigned char>(s[i]);
    int extra = 0;
    char32_t c = 0;
    if (b < 0x80) {
      c = b;
    } else if ((b & 0xE0) == 0xC0) {
      c = b & 0x1F, extra = 1;
    } else if ((b & 0xF0) == 0xE0) {
      c = b & 0x0F, extra = 2;
    } else if ((b & 0xF8) == 0xF0) {
      c = b & 0x07, extra = 3;
    } else {
      out += U'\uFFFD';
      ++i;
      continue;
    }
    bool ok = true;
    for (int k = 1; k <= extra; ++k) {
      if (i + k >= s.size() || (static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) {
        ok = false;
        break;
      }
      c = (c << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
    }
    if (!ok) {
      out += U'\uFFFD';
      ++i;
      continue;
    }
    out += c;
    i += 1 + extra;
  }
  return out;
}

// The value text after `'key':` in a numpy header dict, or npos.
size_t FindKey(std::string_view header, std::string_view key) {
  for (const char q : {'\'', '"'}) {
    const std::string quoted = fmt::format("{}{}{}", q, key, q);
    size_t pos = header.find(quoted);
    if (pos == std::string_view::npos) continue;
    pos = header.find(':', pos + quoted.size());
    if (pos == std::string_view::npos) return pos;
    ++pos;
    while (pos < header.size() && header[pos] == ' ') ++pos;
    return pos;
  }
  return std::string_view::npos;
}

struct ParsedHeader {
  std::string descr;
  bool fortran_order = false;
  std::vector<int64_t> shape;
};

ParsedHeader ParseHeader(std::string_view h, const std::string& what) {
  ParsedHeader out;
  size_t pos = FindKey(h, "descr");
  if (pos == std::string_view::npos || pos >= h.size() || (h[pos] != '\'' && h[pos] != '"')) {
    Fail("{}: npy header has no 'descr' string (structured dtypes are not supported): {}", what, h);
  }
  const size_t end = h.find(h[pos], pos + 1);
  if (end == std::string_view::npos) Fail("{}: npy header: unterminated descr: {}", what, h);
  out.descr = std::string(h.substr(pos + 1, end - pos - 1));

  pos = FindKey(h, "fortran_order");
  if (pos == std::string_view::npos) Fail("{}: npy header has no 'fortran_order': {}", what, h);
  if (h.substr(pos, 4) == "True") {
    out.fortran_order = true;
  } else if (h.substr(pos, 5) != "False") {
    Fail("{}: npy header: fortran_order is neither True nor False: {}", what, h);
  }

  pos = FindKey(h, "shape");
  if (pos == std::string_view::npos || h[pos] != '(') {
    Fail("{}: npy header has no 'shape' tuple: {}", what, h);
  }
  const size_t close = h.find(')', pos);
  if (close == std::string_view::npos) Fail("{}: npy header: unterminated shape: {}", what, h);
  std::string_view inside = h.substr(pos + 1, close - pos - 1);
  size_t i = 0;
  while (i < inside.size()) {
    while (i < inside.size() && (inside[i] == ' ' || inside[i] == ',')) ++i;
    if (i >= inside.size()) break;
    int64_t v = 0;
    size_t digits = 0;
    while (i < inside.size() && inside[i] >= '0' && inside[i] <= '9') {
      v = v * 10 + (inside[i] - '0');
      ++i;
      ++digits;
      if (v > (int64_t{1} << 40)) Fail("{}: npy header: dimension too large: {}", what, h);
    }
    if (digits == 0) Fail("{}: npy header: bad shape: {}", what, h);
    out.shape.push_back(v);
  }
  return out;
}

void SetDType(NpyArray& a, const std::string& descr, const std::string& what) {
  if (descr.size() < 2) Fail("{}: unsupported npy dtype '{}'", what, descr);
  const char order = descr[0];
  const std::string type = descr.substr(1);
  if (order == '>') {
    Fail("{}: big-endian npy dtype '{}' is not supported (save with '<' byte order)", what, descr);
  }
  if (order != '<' && order != '|' && order != '=') {
    Fail("{}: unsupported npy dtype '{}'", what, descr);
  }
  if (type == "f4") {
    a.dtype = DType::kFloat32, a.item_size = 4;
  } else if (type == "f8") {
    a.dtype = DType::kFloat64, a.item_size = 8;
  } else if (type == "i4") {
    a.dtype = DType::kInt32, a.item_size = 4;
  } else if (type == "i8") {
    a.dtype = DType::kInt64, a.item_size = 8;
  } else if (type == "u1") {
    a.dtype = DType::kUInt8, a.item_size = 1;
  } else if (type == "b1") {
    a.dtype = DType::kBool, a.item_size = 1;
  } else if (type[0] == 'U' && type.size() > 1 &&
             type.find_first_not_of("0123456789", 1) == std::string::npos && type.size() < 10) {
    a.dtype = DType::kUnicode;
    a.item_size = 4 * std::stoll(type.substr(1));
    if (a.item_size == 0) Fail("{}: unsupported npy dtype '{}' (zero-length strings)", what, descr);
  } else {
    Fail("{}: unsupported npy dtype '{}' (supported: <f4 <f8 <i4 <i8 |u1 |b1 <U<n>)", what, descr);
  }
}

std::vector<uint8_t> ReadFileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail("{}: cannot open file", path.string());
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

struct ZipCloser {
  void operator()(zip_t* z) const { zip_discard(z); }
};
using ZipPtr = std::unique_ptr<zip_t, ZipCloser>;

std::string ZipErrorText(int code) {
  zip_error_t err;
  zip_error_init_with_code(&err, code);
  std::string text = zip_error_strerror(&err);
  zip_error_fini(&err);
  return text;
}

// The uncompressed size a zip entry declares, checked against what the archive can hold before
// anything is allocated: stored entries are their compressed bytes, deflate expands at most
// ~1032:1, and no entry may exceed kMaxNpyBytes (npz.h).
int64_t CheckedEntrySize(const zip_stat_t& st, int64_t file_size, const std::string& what) {
  constexpr zip_uint64_t kNeeded = ZIP_STAT_SIZE | ZIP_STAT_COMP_SIZE | ZIP_STAT_COMP_METHOD;
  if ((st.valid & kNeeded) != kNeeded) Fail("{}: zip entry without sizes", what);
  if (st.size > static_cast<zip_uint64_t>(kMaxNpyBytes)) {
    Fail("{}: zip entry declares {} bytes, more than the {} an array may hold", what, st.size,
         kMaxNpyBytes);
  }
  if (st.comp_size > static_cast<zip_uint64_t>(file_size)) {
    Fail("{}: zip entry declares {} compressed bytes but the file has {}", what, st.comp_size,
         file_size);
  }
  const auto size = static_cast<int64_t>(st.size);
  const auto packed = static_cast<int64_t>(st.comp_size);
  if (st.comp_method == ZIP_CM_STORE) {
    if (size != packed) {
      Fail("{}: stored zip entry declares {} bytes but holds {}", what, size, packed);
    }
  } else if (st.comp_method == ZIP_CM_DEFLATE) {
    if (size > packed * kMaxDeflateRatio + 64) {
      Fail(
          "{}: zip entry declares {} bytes from {} compressed ones, more than deflate can expand "
          "to",
          what, size, packed);
    }
  } else {
    Fail(
        "{}: zip compression method {} is not supported (np.savez stores, np.savez_compressed "
        "deflates)",
        what, st.comp_method);
  }
  return size;
}

}  // namespace

int64_t NpyArray::size() const {
  return std::accumulate(shape.begin(), shape.end(), int64_t{1}, std::multiplies<>());
}

std::string NpyArray::Descr() const {
  switch (dtype) {
    case DType::kFloat32:
      return "<f4";
    case DType::kFloat64:
      return "<f8";
    case DType::kInt32:
      return "<i4";
    case DType::kInt64:
      return "<i8";
    case DType::kUInt8:
      return "|u1";
    case DType::kBool:
      return "|b1";
    case DType::kUnicode:
      return fmt::format("<U{}", item_size / 4);
  }
  return "?";
}

std::string NpyArray::ShapeString() const {
  if (shape.size() == 1) return fmt::format("({},)", shape[0]);
  return fmt::format("({})", fmt::join(shape, ", "));
}

std::vector<double> NpyArray::ToDoubles() const { return Convert<double>(*this); }
std::vector<float> NpyArray::ToFloats() const { return Convert<float>(*this); }
std::vector<int64_t> NpyArray::ToInt64s() const { return Convert<int64_t>(*this); }

std::vector<std::string> NpyArray::ToStrings() const {
  if (dtype != DType::kUnicode) {
    Fail("cannot read a {} array ({}) as strings", DTypeName(dtype), Descr());
  }
  const int64_t n = size();
  const int64_t chars = item_size / 4;
  std::vector<std::string> out;
  out.reserve(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    std::string s;
    for (int64_t k = 0; k < chars; ++k) {
      const auto c = Load<char32_t>(bytes.data() + i * item_size + k * 4);
      if (c == 0) break;
      AppendUtf8(c, s);
    }
    out.push_back(std::move(s));
  }
  return out;
}

NpyArray NpyArray::FromDoubles(std::vector<int64_t> shape, std::span<const double> values) {
  return FromValues(DType::kFloat64, std::move(shape), values);
}
NpyArray NpyArray::FromFloats(std::vector<int64_t> shape, std::span<const float> values) {
  return FromValues(DType::kFloat32, std::move(shape), values);
}
NpyArray NpyArray::FromInt32s(std::vector<int64_t> shape, std::span<const int32_t> values) {
  return FromValues(DType::kInt32, std::move(shape), values);
}
NpyArray NpyArray::FromInt64s(std::vector<int64_t> shape, std::span<const int64_t> values) {
  return FromValues(DType::kInt64, std::move(shape), values);
}
NpyArray NpyArray::FromUInt8s(std::vector<int64_t> shape, std::span<const uint8_t> values) {
  return FromValues(DType::kUInt8, std::move(shape), values);
}
NpyArray NpyArray::FromBools(std::vector<int64_t> shape, const std::vector<bool>& values) {
  std::vector<uint8_t> raw(values.begin(), values.end());
  NpyArray a = FromValues(DType::kBool, std::move(shape), std::span<const uint8_t>(raw));
  return a;
}

NpyArray NpyArray::FromStrings(std::vector<int64_t> shape,
                               const std::vector<std::string>& strings) {
  NpyArray a;
  a.dtype = DType::kUnicode;
  a.shape = std::move(shape);
  if (a.size() != static_cast<int64_t>(strings.size())) {
    Fail("npy: shape {} needs {} strings, got {}", a.ShapeString(), a.size(), strings.size());
  }
  std::vector<std::u32string> wide;
  size_t longest = 1;
  for (const auto& s : strings) {
    wide.push_back(Utf8ToUtf32(s));
    longest = std::max(longest, wide.back().size());
  }
  a.item_size = static_cast<int64_t>(4 * longest);
  a.bytes.assign(wide.size() * a.item_size, 0);
  for (size_t i = 0; i < wide.size(); ++i) {
    if (!wide[i].empty()) {
      std::memcpy(a.bytes.data() + i * a.item_size, wide[i].data(), wide[i].size() * 4);
    }
  }
  return a;
}

std::vector<uint8_t> EncodeNpy(const NpyArray& array) {
  std::string shape = array.ShapeString();
  if (array.shape.empty()) shape = "()";
  std::string header =
      fmt::format("{{'descr': '{}', 'fortran_order': False, 'shape': {}, }}", array.Descr(), shape);
  // Pad with spaces so that the data starts at a multiple of 64 bytes, ending in '\n'.
  size_t prefix = kMagicSize + 2 + 2;
  uint8_t major = 1;
  if (header.size() + 1 + prefix > 65535) {
    major = 2;
    prefix = kMagicSize + 2 + 4;
  }
  const size_t total = (prefix + header.size() + 1 + 63) / 64 * 64;
  header.append(total - prefix - header.size() - 1, ' ');
  header += '\n';

  // Preamble: magic, version, little-endian header length (2 bytes in 1.0, 4 in 2.0).
  std::array<uint8_t, 12> preamble{};
  std::memcpy(preamble.data(), kMagic, kMagicSize);
  preamble[6] = major;
  const auto len = static_cast<uint32_t>(header.size());
  for (size_t k = 0; k + 8 < prefix; ++k) {
    preamble[8 + k] = static_cast<uint8_t>((len >> (8 * k)) & 0xFF);
  }
  std::vector<uint8_t> out(total + array.bytes.size(), 0);
  std::memcpy(out.data(), preamble.data(), prefix);
  std::memcpy(out.data() + prefix, header.data(), header.size());
  if (!array.bytes.empty()) {
    std::memcpy(out.data() + total, array.bytes.data(), array.bytes.size());
  }
  return out;
}

NpyArray DecodeNpy(std::span<const uint8_t> data, const std::string& what) {
  if (data.size() < kMagicSize + 4 || std::memcmp(data.data(), kMagic, kMagicSize) != 0) {
    Fail("{}: not a .npy array (bad magic)", what);
  }
  const uint8_t major = data[6];
  size_t header_len = 0;
  size_t offset = 0;
  if (major == 1) {
    header_len = data[8] | (size_t{data[9]} << 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (data.size() < 12) Fail("{}: truncated .npy header", what);
    header_len =
        data[8] | (size_t{data[9]} << 8) | (size_t{data[10]} << 16) | (size_t{data[11]} << 24);
    offset = 12;
  } else {
    Fail("{}: unsupported .npy format version {}", what, major);
  }
  if (offset + header_len > data.size()) Fail("{}: truncated .npy header", what);
  const std::string_view header(reinterpret_cast<const char*>(data.data() + offset), header_len);
  const ParsedHeader parsed = ParseHeader(header, what);
  if (parsed.fortran_order) {
    Fail("{}: array is in Fortran order; only C order is supported (np.ascontiguousarray)", what);
  }
  NpyArray a;
  SetDType(a, parsed.descr, what);
  a.shape = parsed.shape;
  if (a.ndim() > kMaxNpyDims) {
    Fail("{}: npy array has {} dimensions, at most {} are supported", what, a.ndim(), kMaxNpyDims);
  }
  // The byte count, computed without overflow and bounded before anything is allocated.
  const size_t have = data.size() - offset - header_len;
  int64_t need = a.item_size;
  bool too_large = need > kMaxNpyBytes;
  for (const int64_t dim : a.shape) {
    too_large = too_large || __builtin_mul_overflow(need, dim, &need) || need > kMaxNpyBytes;
  }
  if (too_large) {
    Fail("{}: npy shape {} {} declares more than {} bytes (the entry holds {})", what,
         a.ShapeString(), a.Descr(), kMaxNpyBytes, have);
  }
  if (have < static_cast<size_t>(need)) {
    Fail("{}: truncated .npy data: shape {} {} needs {} bytes, file has {}", what, a.ShapeString(),
         a.Descr(), need, have);
  }
  const uint8_t* begin = data.data() + offset + header_len;
  a.bytes.assign(begin, begin + need);
  return a;
}

void WriteNpy(const std::filesystem::path& path, const NpyArray& array) {
  const std::vector<uint8_t> bytes = EncodeNpy(array);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) Fail("{}: cannot open for writing", path.string());
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  if (!out) Fail("{}: write failed", path.string());
}

NpyArray ReadNpy(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) Fail("{}: file not found", path.string());
  const std::vector<uint8_t> bytes = ReadFileBytes(path);
  return DecodeNpy(bytes, path.string());
}

NpzEntries ReadNpz(const std::filesystem::path& path) {
  const std::string file = path.string();
  if (!std::filesystem::exists(path)) Fail("{}: file not found", file);
  if (std::filesystem::is_directory(path)) Fail("{}: is a directory, not an .npz file", file);
  std::error_code size_error;
  const auto file_size = static_cast<int64_t>(std::filesystem::file_size(path, size_error));
  if (size_error) Fail("{}: cannot read its size: {}", file, size_error.message());
  int code = 0;
  ZipPtr zip(zip_open(file.c_str(), ZIP_RDONLY | ZIP_CHECKCONS, &code));
  if (!zip) {
    Fail("{}: not a valid .npz (zip) archive, or truncated: {}", file, ZipErrorText(code));
  }
  NpzEntries entries;
  int64_t total = 0;
  const zip_int64_t count = zip_get_num_entries(zip.get(), 0);
  for (zip_int64_t i = 0; i < count; ++i) {
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat_index(zip.get(), static_cast<zip_uint64_t>(i), 0, &st) != 0) {
      Fail("{}: cannot read zip entry {}: {}", file, i, zip_strerror(zip.get()));
    }
    std::string name = st.name ? st.name : "";
    if (name.empty() || name.back() == '/') continue;
    const std::string what = fmt::format("{}: {}", file, name);
    const int64_t size = CheckedEntrySize(st, file_size, what);
    total += size;
    if (total > kMaxNpzBytes) {
      Fail("{}: the archive's entries declare more than {} bytes in all", what, kMaxNpzBytes);
    }
    zip_file_t* zf = zip_fopen_index(zip.get(), static_cast<zip_uint64_t>(i), 0);
    if (!zf) Fail("{}: cannot open zip entry: {}", what, zip_strerror(zip.get()));
    // Grown as the data arrives: a declared size is a claim, not an allocation.
    std::vector<uint8_t> data;
    data.reserve(static_cast<size_t>(std::min<int64_t>(size, kReadChunk)));
    int64_t got = 0;
    bool failed = false;
    while (got < size) {
      const int64_t want = std::min<int64_t>(size - got, kReadChunk);
      data.resize(static_cast<size_t>(got + want));
      const zip_int64_t n = zip_fread(zf, data.data() + got, static_cast<zip_uint64_t>(want));
      if (n < 0) failed = true;
      if (n <= 0) break;
      got += n;
    }
    data.resize(static_cast<size_t>(got));
    const std::string read_error = failed ? zip_file_strerror(zf) : "";
    zip_fclose(zf);
    if (got != size) {
      Fail("{}: corrupt or truncated zip entry: it declares {} bytes but holds {}{}", what, size,
           got, read_error.empty() ? "" : ": " + read_error);
    }
    if (name.size() > 4 && name.ends_with(".npy")) name.resize(name.size() - 4);
    entries[name] = DecodeNpy(data, what);
  }
  return entries;
}

void WriteNpz(const std::filesystem::path& path, const NpzEntries& entries, bool compress) {
  const std::string file = path.string();
  int code = 0;
  ZipPtr zip(zip_open(file.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code));
  if (!zip) Fail("{}: cannot create .npz: {}", file, ZipErrorText(code));
  // libzip reads the buffers at zip_close, so they must outlive it.
  std::vector<std::vector<uint8_t>> buffers;
  buffers.reserve(entries.size());
  for (const auto& [name, array] : entries) {
    buffers.push_back(EncodeNpy(array));
    auto& buf = buffers.back();
    zip_source_t* src = zip_source_buffer(zip.get(), buf.data(), buf.size(), 0);
    if (!src) Fail("{}: cannot add {}: {}", file, name, zip_strerror(zip.get()));
    const std::string entry = name + ".npy";
    const zip_int64_t index =
        zip_file_add(zip.get(), entry.c_str(), src, ZIP_FL_OVERWRITE | ZIP_FL_ENC_UTF_8);
    if (index < 0) {
      zip_source_free(src);
      Fail("{}: cannot add {}: {}", file, entry, zip_strerror(zip.get()));
    }
    if (zip_set_file_compression(zip.get(), static_cast<zip_uint64_t>(index),
                                 compress ? ZIP_CM_DEFLATE : ZIP_CM_STORE, 0) != 0) {
      Fail("{}: cannot set compression of {}: {}", file, entry, zip_strerror(zip.get()));
    }
  }
  if (zip_close(zip.get()) != 0) {
    Fail("{}: cannot write .npz: {}", file, zip_strerror(zip.get()));
  }
  (void)zip.release();  // zip_close freed it
}

}  // namespace dart::motion

// Hostile files against every reader of user data: the shared demo npz (its zip bytes and its
// .npy entries), a LAFAN1-style CSV and task YAML files, mutated by a seeded generator
// (truncation, bit flips, huge declared sizes, NaN/Inf, wrong dtypes, Fortran order, bad
// metadata, deep nesting). Every read must end in a clear dart::Error or a valid clip, never in
// another exception, a crash or a sanitizer report (CI runs this under ASan + UBSan), and the
// process's peak resident memory must stay under a stated bound.
//
// Deterministic for its seed; bounded in time: each family stops at its count or its deadline.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <zip.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "dart/core/config.h"
#include "dart/core/error.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/g1_joints.h"
#include "dart/motion/npz.h"
#include "dart/motion/resample.h"
#include "dart/tasks/task_registry.h"
#include "dart/test_support/shared_data.h"
#include "dart/test_support/temp_dir.h"

namespace dart {
namespace {

namespace fs = std::filesystem;
using Bytes = std::string;
using Clock = std::chrono::steady_clock;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

// Per family: at most this many mutations, and no more once its deadline has passed (a
// sanitizer build is several times slower; it runs fewer mutations in the same time).
constexpr int kNpzBytesCount = 120;
constexpr int kNpzEntriesCount = 240;
constexpr int kCsvCount = 200;
constexpr int kYamlCount = 400;
constexpr double kFamilySeconds = kSanitized ? 45.0 : 20.0;

// Peak resident memory of each family's test process (ctest runs every test in its own), in
// MB: measured 2026-12-17 release 108 / 27 / 11 / 12 (the npz bytes family reads the whole 2 MB
// demo, 18 MB of arrays, each time), ASan + UBSan 418 / 375 / 113 / 326 (its quarantine keeps up
// to 256 MB of freed memory); bounds about 1.4x those, far below what one zero-filled 4 GB claim
// takes (the reader before the fix: 3855 MB in the npz bytes family).
struct MemoryBound {
  long release_mb, sanitized_mb;
  long mb() const { return kSanitized ? sanitized_mb : release_mb; }
};
constexpr MemoryBound kNpzBytesRss{150, 600}, kNpyEntriesRss{40, 550}, kCsvRss{20, 170},
    kYamlRss{20, 460};

Bytes ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  Bytes bytes(static_cast<size_t>(fs::file_size(path)), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return bytes;
}

void WriteFile(const fs::path& path, const Bytes& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

long PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024;  // kB on Linux
}

class Fuzzer {
 public:
  explicit Fuzzer(uint64_t seed) : rng_(seed) {}

  size_t Index(size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng_); }
  int Int(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool Coin() { return Int(0, 1) == 1; }
  template <typename T>
  const T& Pick(const std::vector<T>& v) {
    return v[Index(v.size())];
  }

  void FlipBits(Bytes& b, int flips) {
    for (int i = 0; i < flips && !b.empty(); ++i) {
      b[Index(b.size())] ^= static_cast<char>(1 << Int(0, 7));
    }
  }
  void Truncate(Bytes& b) { b.resize(Index(b.size())); }

 private:
  std::mt19937_64 rng_;
};

// Outcome counts of one family, and the check on every read.
struct Tally {
  std::string family;
  MemoryBound memory;
  int valid = 0, errors = 0, runs = 0;

  // Runs `read`; a dart::Error or a normal return is fine. `mutation` says what was done.
  void Read(const std::string& mutation, const fs::path& file, const std::function<void()>& read) {
    ++runs;
    try {
      read();
      ++valid;
    } catch (const Error& e) {
      ++errors;
      if (std::string(e.what()).empty()) ADD_FAILURE() << family << " " << mutation << ": empty";
    } catch (const std::exception& e) {
      ADD_FAILURE() << family << ": " << mutation << " (" << file.string()
                    << "): not a dart::Error: " << e.what();
    }
  }

  // Prints the counts and checks the peak memory of this test's process (ctest runs each test
  // in its own).
  void Finish() const {
    const long peak = PeakRssMb();
    std::printf(
        "%s: %d mutations, %d read as valid, %d clear errors; peak RSS %ld MB (bound %ld)\n",
        family.c_str(), runs, valid, errors, peak, memory.mb());
    EXPECT_LT(peak, memory.mb()) << family;
  }
};

// Every reader of a clip file: the clip itself, and the import pipeline (window + resample).
void ReadClipEveryWay(const fs::path& path, Fuzzer& fuzz) {
  const motion::Clip clip = motion::ReadClip(path);
  // A clip that reads is valid: within the limits and finite (ValidateClip ran).
  if (clip.frames() < 1 || clip.frames() > motion::kMaxClipFrames ||
      !(clip.fps >= motion::kMinFps && clip.fps <= motion::kMaxFps) ||
      !clip.joint_pos.allFinite()) {
    throw std::logic_error("a clip read without error is not valid");
  }
  motion::ImportOptions options;
  options.fps_out = fuzz.Pick(std::vector<double>{50, 30, 1, 1000});
  motion::ImportClip(path, options, nullptr);
}

// A zip archive of raw entries (names with .npy), stored or deflated, written by libzip.
void WriteZip(const fs::path& path, const std::map<std::string, Bytes>& entries, bool deflate) {
  int code = 0;
  zip_t* zip = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code);
  ASSERT_NE(zip, nullptr);
  for (const auto& [name, bytes] : entries) {
    zip_source_t* src = zip_source_buffer(zip, bytes.data(), bytes.size(), 0);
    const zip_int64_t index = zip_file_add(zip, (name + ".npy").c_str(), src, ZIP_FL_OVERWRITE);
    ASSERT_GE(index, 0);
    zip_set_file_compression(zip, static_cast<zip_uint64_t>(index),
                             deflate ? ZIP_CM_DEFLATE : ZIP_CM_STORE, 0);
  }
  ASSERT_EQ(zip_close(zip), 0);
}

Bytes Npy(const motion::NpyArray& a) {
  const std::vector<uint8_t> v = motion::EncodeNpy(a);
  return Bytes(v.begin(), v.end());
}

// The header text of an encoded .npy edited in place (same length, so the data stays aligned).
Bytes EditHeader(Bytes npy, const std::string& from, const std::string& to) {
  const size_t at = npy.find(from);
  if (at == Bytes::npos || at > 200) return npy;
  std::string text = to;
  text.resize(from.size(), ' ');
  npy.replace(at, from.size(), text);
  return npy;
}

// One entry's declared uncompressed size set to `value` in its central record (offset 24) and,
// consistently, in its local header (offset 22; the central record holds the local header's
// offset at 42), so that the archive still opens and the claim reaches the reader.
void SetDeclaredSize(Bytes& zip, uint32_t value, Fuzzer& fuzz) {
  const Bytes central("PK\x01\x02", 4);
  std::vector<size_t> records;
  for (size_t at = zip.find(central); at != Bytes::npos; at = zip.find(central, at + 4)) {
    if (at + 46 <= zip.size()) records.push_back(at);
  }
  if (records.empty()) return;
  const size_t record = fuzz.Pick(records);
  uint32_t local = 0;
  std::memcpy(&local, zip.data() + record + 42, 4);
  std::memcpy(zip.data() + record + 24, &value, 4);
  if (static_cast<size_t>(local) + 30 <= zip.size())
    std::memcpy(zip.data() + local + 22, &value, 4);
}

TEST(ReadersFuzz, ZipBytesOfTheSharedDemo) {
  const fs::path dir = test_support::MakeTempDir("fuzz_zip");
  const Bytes demo = ReadFile(test_support::DemoNpz());
  ASSERT_GT(demo.size(), 1000u);
  Fuzzer fuzz(20261217);
  Tally tally{"npz bytes", kNpzBytesRss};
  const auto deadline = Clock::now() + std::chrono::duration<double>(kFamilySeconds);
  for (int i = 0; i < kNpzBytesCount && Clock::now() < deadline; ++i) {
    Bytes b = demo;
    std::string mutation;
    switch (i % 4) {
      case 0:
        fuzz.Truncate(b);
        mutation = "truncated to " + std::to_string(b.size());
        break;
      case 1: {
        const int flips = fuzz.Int(1, 64);
        fuzz.FlipBits(b, flips);
        mutation = std::to_string(flips) + " bits flipped";
        break;
      }
      case 2: {
        const uint32_t size =
            fuzz.Pick(std::vector<uint32_t>{0xFFFFFFFFu, 0xF0000000u, 0x7FFFFFFFu, 1u << 26, 0u});
        SetDeclaredSize(b, size, fuzz);
        mutation = "an entry declaring " + std::to_string(size) + " bytes";
        break;
      }
      default: {
        const size_t at = fuzz.Index(b.size());
        b.replace(at, std::min<size_t>(16, b.size() - at), 16, '\xFF');
        mutation = "16 bytes of 0xFF at " + std::to_string(at);
      }
    }
    const fs::path file = dir / "demo.npz";
    WriteFile(file, b);
    tally.Read(mutation, file, [&] { ReadClipEveryWay(file, fuzz); });
  }
  tally.Finish();
  EXPECT_GT(tally.errors, tally.runs / 2);  // most mutations of the bytes break the file
}

TEST(ReadersFuzz, NpyEntriesOfTheSharedDemo) {
  const fs::path dir = test_support::MakeTempDir("fuzz_npy");
  // The demo's arrays cut to their first 50 frames (its 18 MB would make each write slow).
  motion::NpzEntries demo = motion::ReadNpz(test_support::DemoNpz());
  constexpr int64_t kFrames = 50;
  for (auto& [name, a] : demo) {
    if (a.ndim() >= 1 && a.shape[0] == 325) {
      a.bytes.resize(static_cast<size_t>(a.size() / a.shape[0] * kFrames * a.item_size));
      a.shape[0] = kFrames;
    }
  }
  std::vector<std::string> names;
  for (const auto& [name, array] : demo) names.push_back(name);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Fuzzer fuzz(42);
  Tally tally{"npy entries", kNpyEntriesRss};
  const auto deadline = Clock::now() + std::chrono::duration<double>(kFamilySeconds);
  for (int i = 0; i < kNpzEntriesCount && Clock::now() < deadline; ++i) {
    std::map<std::string, Bytes> raw;
    for (const auto& [name, array] : demo) raw[name] = Npy(array);
    const std::string name = fuzz.Pick(names);
    const motion::NpyArray& a = demo.at(name);
    std::string mutation;
    const int kind = i % 12;
    if (kind == 0 && a.dtype != motion::DType::kUnicode && a.size() > 0) {
      // NaN or Inf in one value.
      std::vector<double> v = a.ToDoubles();
      v[fuzz.Index(v.size())] = fuzz.Pick(std::vector<double>{nan, inf, -inf, 1e308});
      raw[name] = Npy(motion::NpyArray::FromDoubles(a.shape, v));
      mutation = name + ": a non-finite value";
    } else if (kind == 1 && a.dtype != motion::DType::kUnicode) {
      // Another numeric dtype, or strings where numbers belong.
      const std::vector<double> v = a.ToDoubles();
      if (fuzz.Coin()) {
        raw[name] =
            Npy(motion::NpyArray::FromFloats(a.shape, std::vector<float>(v.begin(), v.end())));
      } else {
        raw[name] = Npy(motion::NpyArray::FromStrings(
            a.shape, std::vector<std::string>(static_cast<size_t>(a.size()), "x")));
      }
      mutation = name + ": another dtype";
    } else if (kind == 2) {
      raw[name] = EditHeader(raw[name], "'fortran_order': False", "'fortran_order': True");
      mutation = name + ": Fortran order";
    } else if (kind == 3) {
      const std::string descr = a.Descr();
      raw[name] = EditHeader(
          raw[name], "'descr': '" + descr + "'",
          fuzz.Pick(std::vector<std::string>{"'descr': '>f8'", "'descr': '<c16'", "'descr': '|O'",
                                             "'descr': '<U0'", "'descr': '<f2'"}));
      mutation = name + ": another descr";
    } else if (kind == 4) {
      // A shape that claims more than the data, or overflows when multiplied out.
      raw[name] = EditHeader(raw[name], "'shape': (",
                             fuzz.Pick(std::vector<std::string>{
                                 "'shape': (4294967296, 4294967296, ", "'shape': (99999999999, ",
                                 "'shape': (0, ", "'shape': (-1, ", "'shape': ("}));
      mutation = name + ": a huge shape";
    } else if (kind == 5) {
      motion::NpyArray extra;
      extra.dtype = motion::DType::kFloat64;
      extra.item_size = 8;
      extra.shape = {int64_t{1} << 32, int64_t{1} << 32};
      raw["extra"] = Npy(extra);  // a header without data
      mutation = "an extra (2^32, 2^32) entry";
    } else if (kind == 6) {
      raw.erase(name);
      mutation = "without " + name;
    } else if (kind == 7) {
      const double fps = fuzz.Pick(std::vector<double>{0, -50, 1e-7, 0.5, 1e300, nan, inf, 1000});
      raw["fps"] = Npy(motion::NpyArray::FromDoubles({1}, std::vector<double>{fps}));
      mutation = "fps " + std::to_string(fps);
    } else if (kind == 8) {
      const std::string meta = fuzz.Pick(std::vector<std::string>{
          R"({"object_mass": "nan"})", R"({"object_mass": -3})", R"({"object_mass": 1e999})",
          R"({"object_size": "nan 0.3 0.3"})", R"({"object_size": [0.3, 0.3]})",
          R"({"object_friction": "inf"})", R"({"object_size": {"x": 1}})", "not json",
          R"({"a": )" + std::string(3000, '[') + "1" + std::string(3000, ']') + "}", "[1, 2]",
          R"({"object_size": "0.3 0.3 0.3", "object_mass": "2", "object_friction": "0.8"})"});
      raw["metadata"] = Npy(motion::NpyArray::FromStrings({}, {meta}));
      mutation = "metadata " + meta.substr(0, 60);
    } else if (kind == 9 && a.ndim() >= 1) {
      // The same values under a wrong shape (a frame missing, axes swapped).
      std::vector<int64_t> shape = a.shape;
      if (fuzz.Coin() || shape.size() < 2) {
        shape[0] = std::max<int64_t>(0, shape[0] - 1);
      } else {
        std::swap(shape[0], shape[1]);
      }
      motion::NpyArray b = a;
      b.shape = shape;
      int64_t bytes = b.item_size;
      for (const int64_t d : shape) bytes *= d;
      b.bytes.resize(static_cast<size_t>(bytes));
      raw[name] = Npy(b);
      mutation = name + ": shape " + b.ShapeString();
    } else if (kind == 10) {
      std::vector<std::string> joints(motion::kG1JointNames.begin(), motion::kG1JointNames.end());
      joints[fuzz.Index(joints.size())] = fuzz.Pick(std::vector<std::string>{
          "left_hip_pitch_joint", "bogus_joint", "", std::string(500, 'j')});
      raw["joint_names"] = Npy(motion::NpyArray::FromStrings({29}, joints));
      mutation = "joint_names with a bad name";
    } else {
      // Bits flipped inside one encoded array (header or data).
      const int flips = fuzz.Int(1, 8);
      fuzz.FlipBits(raw[name], flips);
      mutation = name + ": " + std::to_string(flips) + " bits flipped";
    }
    const fs::path file = dir / "entries.npz";
    WriteZip(file, raw, fuzz.Coin());
    tally.Read(mutation, file, [&] { ReadClipEveryWay(file, fuzz); });
  }
  tally.Finish();
  EXPECT_GT(tally.errors, tally.runs / 3);
  EXPECT_GT(tally.valid, 0);  // some mutations leave a readable clip (a float32 array, ...)
}

// A LAFAN1-style CSV (no header; root xyz, root quat x y z w, 29 joints), built from the
// shared demo's frames so that no LAFAN1 data is modified.
Bytes DemoAsCsv() {
  const motion::Clip demo = motion::ReadClipNpz(test_support::DemoNpz());
  Bytes csv;
  for (int t = 0; t < demo.frames(); t += 3) {
    std::vector<double> row = {demo.root_pos(t, 0),  demo.root_pos(t, 1),  demo.root_pos(t, 2),
                               demo.root_quat(t, 1), demo.root_quat(t, 2), demo.root_quat(t, 3),
                               demo.root_quat(t, 0)};
    for (int j = 0; j < motion::kG1NumJoints; ++j) row.push_back(demo.joint_pos(t, j));
    for (size_t c = 0; c < row.size(); ++c) csv += fmt::format("{}{}", c ? "," : "", row[c]);
    csv += "\n";
  }
  return csv;
}

TEST(ReadersFuzz, LafanCsv) {
  const fs::path dir = test_support::MakeTempDir("fuzz_csv");
  const Bytes csv = DemoAsCsv();
  Fuzzer fuzz(7);
  Tally tally{"csv", kCsvRss};
  const auto deadline = Clock::now() + std::chrono::duration<double>(kFamilySeconds);
  for (int i = 0; i < kCsvCount && Clock::now() < deadline; ++i) {
    Bytes b = csv;
    std::string mutation;
    switch (i % 5) {
      case 0:
        fuzz.Truncate(b);
        mutation = "truncated";
        break;
      case 1:
        fuzz.FlipBits(b, fuzz.Int(1, 16));
        mutation = "bits flipped";
        break;
      case 2: {
        // One field replaced by something that is not a plain finite number.
        const std::string token = fuzz.Pick(std::vector<std::string>{
            "nan", "inf", "-inf", "1e999", "", "0x1p3", "1,5", " 1 ", std::string(1000, '9')});
        size_t at = fuzz.Index(b.size());
        at = b.find(',', at);
        if (at != Bytes::npos) b.insert(at + 1, token + "x");
        mutation = "field '" + token + "x'";
        break;
      }
      case 3:
        b.insert(fuzz.Index(b.size()),
                 fuzz.Pick(std::vector<std::string>{"\n", "\r", ",", "\0", "\n\n\n", "1,2,3\n"}));
        mutation = "a separator inserted";
        break;
      default:
        mutation = "unchanged";
    }
    const fs::path file = dir / "walk.csv";
    WriteFile(file, b);
    const double fps = fuzz.Pick(
        std::vector<double>{30, 1e-7, 1e300, -1, 1000, std::numeric_limits<double>::quiet_NaN()});
    tally.Read(mutation + " at " + std::to_string(fps) + " fps", file, [&] {
      motion::ReadLafanCsv(file, fps);
      motion::ImportOptions options;
      options.fps_in = fps;
      motion::ImportClip(file, options, nullptr);
    });
  }
  tally.Finish();
  EXPECT_GT(tally.valid, 0);
  EXPECT_GT(tally.errors, 0);
}

TEST(ReadersFuzz, TaskYaml) {
  const fs::path dir = test_support::MakeTempDir("fuzz_yaml");
  std::vector<Bytes> sources;
  for (const char* name : {"pick_place", "handoff", "push"}) {
    sources.push_back(
        ReadFile(fs::path(DART_SOURCE_DIR) / "configs/tasks" / (std::string(name) + ".yaml")));
  }
  Fuzzer fuzz(99);
  Tally tally{"yaml", kYamlRss};
  const auto deadline = Clock::now() + std::chrono::duration<double>(kFamilySeconds);
  for (int i = 0; i < kYamlCount && Clock::now() < deadline; ++i) {
    Bytes b = fuzz.Pick(sources);
    std::string mutation;
    switch (i % 6) {
      case 0:
        fuzz.Truncate(b);
        mutation = "truncated";
        break;
      case 1:
        fuzz.FlipBits(b, fuzz.Int(1, 8));
        mutation = "bits flipped";
        break;
      case 2: {
        // A number replaced by something that is not a finite number in range.
        const std::string token = fuzz.Pick(std::vector<std::string>{
            ".nan", ".inf", "-.inf", "1e999", "-1", "0", "1e-320", "[1, 2]", "{a: 1}", "~", "yes"});
        size_t at = b.find_first_of("0123456789", fuzz.Index(b.size()));
        if (at != Bytes::npos) {
          const size_t end = b.find_first_not_of("0123456789.-e", at);
          b.replace(at, end == Bytes::npos ? Bytes::npos : end - at, token);
        }
        mutation = "a number replaced by " + token;
        break;
      }
      case 3:
        b += "\nnested: " + std::string(static_cast<size_t>(fuzz.Int(100, 20000)), '[') + "\n";
        mutation = "deep nesting";
        break;
      case 4:
        // An alias bomb: nine levels of ten references (10^9 nodes if expanded).
        b += "\nlol0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
        for (int k = 1; k < 9; ++k) {
          b += fmt::format(
              "lol{0}: &a{0} [*a{1}, *a{1}, *a{1}, *a{1}, *a{1}, *a{1}, *a{1}, *a{1}, "
              "*a{1}, *a{1}]\n",
              k, k - 1);
        }
        mutation = "alias bomb";
        break;
      default:
        b.insert(fuzz.Index(b.size()),
                 fuzz.Pick(std::vector<std::string>{"\t", ": :", "\"", "&x ", "*y ", "%YAML 9\n",
                                                    "goal: {x: {min: 1, max: 0}}\n", "!!binary "}));
        mutation = "a token inserted";
    }
    const fs::path file = dir / "task.yaml";
    WriteFile(file, b);
    tally.Read(mutation, file, [&] { tasks::LoadTaskFile(file); });
  }
  tally.Finish();
  EXPECT_GT(tally.errors, tally.runs / 3);
}

}  // namespace
}  // namespace dart

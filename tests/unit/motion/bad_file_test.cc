// Every kind of bad input gives one dart::Error that names the file and what was wrong.
#include <gtest/gtest.h>
#include <zip.h>

#include <cstring>
#include <fstream>
#include <limits>

#include "dart/motion/clip_io.h"
#include "dart/motion/npz.h"
#include "dart/motion/resample.h"
#include "test_util.h"

namespace dart::motion {
namespace {

namespace fs = std::filesystem;
using testing::ExpectError;
using testing::TempDir;

Clip SmallClip(int frames = 10) {
  Clip c;
  c.fps = 50;
  c.root_pos = RowMatrix::Zero(frames, 3);
  c.root_pos.col(2).setConstant(0.79);
  c.root_quat = RowMatrix::Zero(frames, 4);
  c.root_quat.col(0).setOnes();
  c.joint_pos = RowMatrix::Random(frames, 29);
  c.object_pos = RowMatrix::Random(frames, 3);
  c.object_quat = RowMatrix::Zero(frames, 4);
  c.object_quat.col(0).setOnes();
  return c;
}

NpzEntries ValidEntries(const fs::path& dir) {
  WriteClipNpz(SmallClip(), dir / "valid.npz", false);
  return ReadNpz(dir / "valid.npz");
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes(static_cast<size_t>(fs::file_size(path)), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return bytes;
}

TEST(BadFile, MissingFile) {
  ExpectError([] { ReadClipNpz("/nonexistent/clip.npz"); }, {"/nonexistent/clip.npz", "not found"});
  ExpectError([] { ReadLafanCsv("/nonexistent/walk.csv"); },
              {"/nonexistent/walk.csv", "not found"});
  ExpectError([] { ReadClip("/tmp/clip.bvh"); }, {"clip.bvh", "unknown motion file type"});
}

TEST(BadFile, NotAZip) {
  const auto dir = TempDir();
  WriteText(dir / "text.npz", "this is not a zip archive\n");
  ExpectError([&] { ReadClipNpz(dir / "text.npz"); }, {"text.npz", "not a valid .npz"});
  WriteText(dir / "empty.npz", "");
  ExpectError([&] { ReadClipNpz(dir / "empty.npz"); }, {"empty.npz"});
}

TEST(BadFile, TruncatedZip) {
  const auto dir = TempDir();
  WriteClipNpz(SmallClip(), dir / "valid.npz");
  const std::string bytes = ReadBytes(dir / "valid.npz");
  for (const size_t keep : {bytes.size() / 2, bytes.size() - 10, size_t{100}}) {
    const fs::path cut = dir / ("cut" + std::to_string(keep) + ".npz");
    WriteText(cut, bytes.substr(0, keep));
    ExpectError([&] { ReadClipNpz(cut); }, {cut.string(), "truncated"});
  }
}

TEST(BadFile, CorruptDeflatedData) {
  const auto dir = TempDir();
  WriteClipNpz(SmallClip(200), dir / "valid.npz", true);
  std::string bytes = ReadBytes(dir / "valid.npz");
  // Overwrite a stretch inside the first entries' compressed data (well before the directory).
  for (size_t i = 200; i < 260; ++i) bytes[i] = static_cast<char>(bytes[i] ^ 0x5A);
  WriteText(dir / "corrupt.npz", bytes);
  ExpectError([&] { ReadClipNpz(dir / "corrupt.npz"); }, {"corrupt.npz"});
}

TEST(BadFile, MissingRequiredArray) {
  const auto dir = TempDir();
  NpzEntries e = ValidEntries(dir);
  e.erase("joint_pos");
  WriteNpz(dir / "nojoints.npz", e);
  ExpectError([&] { ReadClipNpz(dir / "nojoints.npz"); },
              {"nojoints.npz", "missing required array 'joint_pos'"});
  e = ValidEntries(dir);
  e.erase("fps");
  WriteNpz(dir / "nofps.npz", e);
  ExpectError([&] { ReadClipNpz(dir / "nofps.npz"); }, {"nofps.npz", "'fps'"});
  // [T,29] joints need the root from body_pos_w.
  e = ValidEntries(dir);
  const std::vector<double> jp(10 * 29, 0.0);
  e["joint_pos"] = NpyArray::FromDoubles({10, 29}, jp);
  e.erase("joint_names");
  WriteNpz(dir / "noroot.npz", e);
  ExpectError([&] { ReadClipNpz(dir / "noroot.npz"); },
              {"noroot.npz", "missing required array 'body_pos_w'"});
  e = ValidEntries(dir);
  e.erase("object_quat_w");
  WriteNpz(dir / "halfobject.npz", e);
  ExpectError([&] { ReadClipNpz(dir / "halfobject.npz"); },
              {"halfobject.npz", "missing 'object_quat_w'"});
}

TEST(BadFile, WrongShapes) {
  const auto dir = TempDir();
  NpzEntries e = ValidEntries(dir);
  e["joint_pos"] = NpyArray::FromDoubles({10, 30}, std::vector<double>(300, 0.0));
  e.erase("joint_names");
  WriteNpz(dir / "j30.npz", e);
  ExpectError([&] { ReadClipNpz(dir / "j30.npz"); },
              {"j30.npz", "'joint_pos' has shape (10, 30)", "unknown joint count"});
  // 30 columns with 29 joint names.
  e = ValidEntries(dir);
  e["joint_pos"] = NpyArray::FromDoubles({10, 30}, std::vector<double>(300, 0.0));
  WriteNpz(dir / "j30names.npz", e);
  ExpectError([&] { ReadClipNpz(dir / "j30names.npz"); }, {"j30names.npz", "unknown joint count"});
  e = ValidEntries(dir);
  e["joint_pos"] = NpyArray::FromDoubles({360}, std::vector<double>(360, 0.0));
  WriteNpz(dir / "flat.npz", e);
  ExpectError([&] { ReadClipNpz(dir / "flat.npz"); }, {"flat.npz", "(360,)"});
  e = ValidEntries(dir);
  e["object_pos_w"] = NpyArray::FromDoubles({9, 3}, std::vector<double>(27, 0.0));
  WriteNpz(dir / "object.npz", e);
  ExpectError([&] { ReadClipNpz(dir / "object.npz"); },
              {"object.npz", "'object_pos_w' has shape (9, 3), expected (10, 3)"});
  e = ValidEntries(dir);
  e["joint_names"] = NpyArray::FromStrings({2}, {"left_hip_pitch_joint", "left_hip_roll_joint"});
  WriteNpz(dir / "names.npz", e);
  ExpectError([&] { ReadClipNpz(dir / "names.npz"); }, {"names.npz", "lacks the G1 joint"});
  e = ValidEntries(dir);
  e["joint_pos"] = NpyArray::FromStrings({2}, {"a", "b"});
  WriteNpz(dir / "strings.npz", e);
  ExpectError([&] { ReadClipNpz(dir / "strings.npz"); }, {"strings.npz", "joint_pos"});
}

TEST(BadFile, NonFiniteValues) {
  const auto dir = TempDir();
  NpzEntries e = ValidEntries(dir);
  std::vector<double> jp = e.at("joint_pos").ToDoubles();
  jp[7 * 36 + 12] = std::numeric_limits<double>::quiet_NaN();
  e["joint_pos"] = NpyArray::FromDoubles({10, 36}, jp);
  WriteNpz(dir / "nan.npz", e);
  ExpectError([&] { ReadClipNpz(dir / "nan.npz"); },
              {"nan.npz", "'joint_pos'", "non-finite", "frame 7"});
  e = ValidEntries(dir);
  std::vector<double> op = e.at("object_pos_w").ToDoubles();
  op[3 * 3 + 1] = std::numeric_limits<double>::infinity();
  e["object_pos_w"] = NpyArray::FromDoubles({10, 3}, op);
  WriteNpz(dir / "inf.npz", e);
  ExpectError([&] { ReadClipNpz(dir / "inf.npz"); },
              {"inf.npz", "'object_pos_w'", "inf", "frame 3"});
  e = ValidEntries(dir);
  std::vector<double> zero_quat = e.at("joint_pos").ToDoubles();
  for (int k = 3; k < 7; ++k) zero_quat[2 * 36 + k] = 0;
  e["joint_pos"] = NpyArray::FromDoubles({10, 36}, zero_quat);
  WriteNpz(dir / "zeroquat.npz", e);
  ExpectError([&] { ReadClipNpz(dir / "zeroquat.npz"); },
              {"zeroquat.npz", "zero quaternion", "frame 2"});
}

TEST(BadFile, BadFps) {
  const auto dir = TempDir();
  for (const double fps :
       {0.0, -50.0, 1e-7, 0.5, 1001.0, 1e300, std::numeric_limits<double>::quiet_NaN(),
        std::numeric_limits<double>::infinity()}) {
    NpzEntries e = ValidEntries(dir);
    e["fps"] = NpyArray::FromDoubles({1}, std::vector<double>{fps});
    WriteNpz(dir / "fps.npz", e);
    ExpectError([&] { ReadClipNpz(dir / "fps.npz"); },
                {"fps.npz", "'fps'", "outside the accepted range [1, 1000] fps"});
  }
  for (const double fps : {1.0, 1000.0}) {
    NpzEntries e = ValidEntries(dir);
    e["fps"] = NpyArray::FromDoubles({1}, std::vector<double>{fps});
    WriteNpz(dir / "fps.npz", e);
    EXPECT_EQ(ReadClipNpz(dir / "fps.npz").fps, fps);
  }
  NpzEntries e = ValidEntries(dir);
  e["fps"] = NpyArray::FromDoubles({2}, std::vector<double>{50, 30});
  WriteNpz(dir / "fps2.npz", e);
  ExpectError([&] { ReadClipNpz(dir / "fps2.npz"); }, {"fps2.npz", "one number"});
  Clip c = SmallClip();
  c.fps = 0;
  ExpectError([&] { WriteClipNpz(c, dir / "out.npz"); }, {"out.npz", "fps"});
  ExpectError([&] { ReadLafanCsv(testing::LafanCsv(), -1); }, {"outside the accepted range"});
  ExpectError([&] { ReadLafanCsv(testing::LafanCsv(), 1e300); }, {"outside the accepted range"});
}

// The resampler allocates (T - 1) * fps_out / fps_in + 1 frames: rates are checked first, and
// so is the frame count they would make.
TEST(BadFile, ImportFrameRates) {
  const auto dir = TempDir();
  WriteClipNpz(SmallClip(10), dir / "c.npz");
  ImportOptions o;
  for (const double fps : {1e-7, -3.0, 1e300, std::numeric_limits<double>::quiet_NaN()}) {
    o.fps_in = fps;
    ExpectError([&] { ImportClip(dir / "c.npz", o); }, {"c.npz", "--fps-in", "[1, 1000]"});
  }
  o = {};
  o.fps_out = 5000;
  ExpectError([&] { ImportClip(dir / "c.npz", o); }, {"c.npz", "--fps", "[1, 1000]"});
  Clip slow = SmallClip(kMaxClipFrames / 500 + 2);
  slow.fps = 1;
  ExpectError([&] { Resample(slow, 1000); }, {"more than the 360000 a clip may have"});
}

// Shapes are range-checked and their byte counts computed without overflow.
TEST(BadFile, HugeShapes) {
  const auto dir = TempDir();
  NpzEntries e = ValidEntries(dir);
  // (2^32, 2^32) float64: the product overflows int64 (to 0 bytes) unless checked.
  NpyArray extra;
  extra.dtype = DType::kFloat64;
  extra.item_size = 8;
  extra.shape = {int64_t{1} << 32, int64_t{1} << 32};
  std::vector<uint8_t> header = EncodeNpy(extra);  // header only: bytes is empty
  ExpectError([&] { DecodeNpy(header, "extra.npy"); },
              {"extra.npy", "(4294967296, 4294967296)", "declares more than"});
  extra.shape = {int64_t{1} << 20, int64_t{1} << 20};
  header = EncodeNpy(extra);
  ExpectError([&] { DecodeNpy(header, "big.npy"); }, {"big.npy", "declares more than"});
  extra.shape = {3, 4};
  header = EncodeNpy(extra);
  ExpectError([&] { DecodeNpy(header, "short.npy"); }, {"short.npy", "truncated"});
  extra.shape.assign(33, 1);
  header = EncodeNpy(extra);
  ExpectError([&] { DecodeNpy(header, "deep.npy"); }, {"deep.npy", "33 dimensions"});

  e["contacts"] = NpyArray::FromDoubles({10, 65}, std::vector<double>(650, 0.0));
  WriteNpz(dir / "contacts.npz", e);
  ExpectError([&] { ReadClipNpz(dir / "contacts.npz"); }, {"contacts.npz", "65 columns"});
}

// A zip entry's declared size is a claim: it is checked against the bytes the archive holds
// before anything is allocated (a 135-byte file once made the reader zero-fill gigabytes).
TEST(BadFile, ZipEntryDeclaringAHugeSize) {
  const auto dir = TempDir();
  NpzEntries e;
  e["fps"] = NpyArray::FromDoubles({1}, std::vector<double>{50});
  for (const bool compress : {false, true}) {
    const fs::path path = dir / (compress ? "deflated.npz" : "stored.npz");
    WriteNpz(path, e, compress);
    std::string bytes = ReadBytes(path);
    // The uncompressed size sits at offset 22 of the local header and 24 of the central one.
    const uint32_t huge = 0xF0000000u;
    for (const std::string& sig : {std::string("PK\x03\x04", 4), std::string("PK\x01\x02", 4)}) {
      const size_t at = bytes.find(sig);
      ASSERT_NE(at, std::string::npos);
      const size_t field = at + (sig[2] == '\x03' ? 22 : 24);
      std::memcpy(bytes.data() + field, &huge, 4);
    }
    WriteText(path, bytes);
    ExpectError([&] { ReadClipNpz(path); },
                {path.filename().string(), "fps.npy", "declares 4026531840 bytes"});
  }
  // A smaller lie names the entry and the bytes it really holds (once: "...: No error").
  WriteNpz(dir / "small.npz", e, /*compress=*/true);
  std::string bytes = ReadBytes(dir / "small.npz");
  for (const std::string& sig : {std::string("PK\x03\x04", 4), std::string("PK\x01\x02", 4)}) {
    const size_t at = bytes.find(sig);
    const size_t field = at + (sig[2] == '\x03' ? 22 : 24);
    uint32_t size = 0;
    std::memcpy(&size, bytes.data() + field, 4);
    size += 100;
    std::memcpy(bytes.data() + field, &size, 4);
  }
  WriteText(dir / "small.npz", bytes);
  try {
    ReadNpz(dir / "small.npz");
    ADD_FAILURE() << "no error";
  } catch (const Error& err) {
    const std::string what = err.what();
    EXPECT_NE(what.find("fps.npy"), std::string::npos) << what;
    EXPECT_EQ(what.find("No error"), std::string::npos) << what;
  }
}

// Metadata nested thousands deep once overflowed the stack when written back (found by the fuzz
// test under ASan): refused while parsing.
TEST(BadFile, DeeplyNestedMetadata) {
  const auto dir = TempDir();
  NpzEntries e = ValidEntries(dir);
  const std::string deep = R"({"a": )" + std::string(100000, '[') + std::string(100000, ']') + "}";
  e["metadata"] = NpyArray::FromStrings({}, {deep});
  WriteNpz(dir / "deep.npz", e);
  ExpectError([&] { ReadClipNpz(dir / "deep.npz"); }, {"deep.npz", "nests deeper than 16"});
  e["metadata"] = NpyArray::FromStrings({}, {R"({"a": [[1, 2], {"b": [3]}]})"});
  WriteNpz(dir / "nested.npz", e);
  EXPECT_EQ(ReadClipNpz(dir / "nested.npz").metadata.at("a"), R"([[1,2],{"b":[3]}])");
}

TEST(BadFile, EmptyClip) {
  const auto dir = TempDir();
  NpzEntries e = ValidEntries(dir);
  e["joint_pos"] = NpyArray::FromDoubles({0, 36}, std::vector<double>{});
  WriteNpz(dir / "empty.npz", e);
  ExpectError([&] { ReadClipNpz(dir / "empty.npz"); }, {"empty.npz", "empty clip"});
  WriteText(dir / "empty.csv", "\n\n");
  ExpectError([&] { ReadLafanCsv(dir / "empty.csv"); }, {"empty.csv", "empty clip"});
  ExpectError([&] { WriteClipNpz(Clip{}, dir / "out.npz"); }, {"out.npz", "empty clip"});
}

TEST(BadFile, FortranOrderInsideNpz) {
  const auto dir = TempDir();
  NpzEntries e = ValidEntries(dir);
  // Re-encode joint_pos with a Fortran-order header (same length) and zip it with libzip itself.
  std::vector<uint8_t> npy = EncodeNpy(e.at("joint_pos"));
  std::string s(npy.begin(), npy.end());
  const size_t at = s.find("'fortran_order': False");
  ASSERT_NE(at, std::string::npos);
  s.replace(at, 22, "'fortran_order': True ");
  int code = 0;
  const fs::path path = dir / "fortran.npz";
  zip_t* zip = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code);
  ASSERT_NE(zip, nullptr);
  std::vector<std::string> buffers;
  e.erase("joint_pos");
  for (const auto& [name, array] : e) {
    const std::vector<uint8_t> b = EncodeNpy(array);
    buffers.emplace_back(b.begin(), b.end());
    zip_source_t* src = zip_source_buffer(zip, buffers.back().data(), buffers.back().size(), 0);
    ASSERT_GE(zip_file_add(zip, (name + ".npy").c_str(), src, 0), 0);
  }
  zip_source_t* src = zip_source_buffer(zip, s.data(), s.size(), 0);
  ASSERT_GE(zip_file_add(zip, "joint_pos.npy", src, 0), 0);
  ASSERT_EQ(zip_close(zip), 0);
  ExpectError([&] { ReadClipNpz(path); }, {"fortran.npz", "joint_pos.npy", "Fortran order"});
}

TEST(BadFile, CsvWrongColumnCount) {
  const auto dir = TempDir();
  std::string good;
  for (int c = 0; c < 36; ++c) {
    if (c > 0) good += ',';
    good += c == 6 ? '1' : '0';
  }
  WriteText(dir / "short.csv", good + "\n" + good + "\n0,1,2\n");
  ExpectError([&] { ReadLafanCsv(dir / "short.csv"); }, {"short.csv:3:", "3 columns, expected 36"});
  std::string text = good;
  text += "\n";
  text.append(good, 0, good.size() - 1);
  text += "0abc\n";
  WriteText(dir / "text.csv", text);
  ExpectError([&] { ReadLafanCsv(dir / "text.csv"); },
              {"text.csv:2: column 36", "'0abc' is not a number"});
  WriteText(dir / "header.csv", "x,y,z\n" + good + "\n");
  ExpectError([&] { ReadLafanCsv(dir / "header.csv"); }, {"header.csv:1:", "3 columns"});
  WriteText(dir / "ok.csv", good + "\r\n" + good + "\r\n");
  EXPECT_EQ(ReadLafanCsv(dir / "ok.csv").frames(), 2);
}

TEST(BadFile, ImportWindows) {
  const auto dir = TempDir();
  WriteClipNpz(SmallClip(10), dir / "c.npz");
  ImportOptions o;
  o.first_frame = 5;
  o.last_frame = 20;
  ExpectError([&] { ImportClip(dir / "c.npz", o); }, {"c.npz", "[5, 20)", "10 frames"});
  o = {};
  o.start_s = 1.0;
  o.end_s = 0.5;
  ExpectError([&] { ImportClip(dir / "c.npz", o); }, {"c.npz", "bad time window"});
  o = {};
  o.start_s = 0.0;
  o.first_frame = 1;
  ExpectError([&] { ImportClip(dir / "c.npz", o); }, {"c.npz", "not both"});
}

}  // namespace
}  // namespace dart::motion

#include "dart/motion/npz.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "test_util.h"

namespace dart::motion {
namespace {

using testing::ExpectError;
using testing::TempDir;

NpyArray RoundTrip(const NpyArray& a) {
  const std::vector<uint8_t> bytes = EncodeNpy(a);
  EXPECT_EQ(bytes.size() % 64, a.bytes.size() % 64) << "data must start 64-byte aligned";
  return DecodeNpy(bytes, "memory");
}

TEST(Npy, HeaderIsNumpyFormat10) {
  const std::vector<double> v = {1, 2, 3, 4, 5, 6};
  const std::vector<uint8_t> bytes = EncodeNpy(NpyArray::FromDoubles({2, 3}, v));
  ASSERT_GT(bytes.size(), 10u);
  EXPECT_EQ(std::memcmp(bytes.data(), "\x93NUMPY\x01\x00", 8), 0);
  const size_t header_len = bytes[8] | (bytes[9] << 8);
  EXPECT_EQ((10 + header_len) % 64, 0u);
  const std::string header(reinterpret_cast<const char*>(bytes.data()) + 10, header_len);
  EXPECT_EQ(header.rfind("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }", 0), 0u)
      << header;
  EXPECT_EQ(header.back(), '\n');
  EXPECT_EQ(bytes.size(), 10 + header_len + 6 * 8);
}

TEST(Npy, RoundTripFloat64AnyRank) {
  std::vector<double> v(2 * 3 * 4);
  for (size_t i = 0; i < v.size(); ++i) v[i] = 0.1 * static_cast<double>(i) - 1.0;
  for (const auto& shape :
       std::vector<std::vector<int64_t>>{{24}, {2, 12}, {2, 3, 4}, {1, 2, 3, 4}}) {
    const NpyArray b = RoundTrip(NpyArray::FromDoubles(shape, v));
    EXPECT_EQ(b.dtype, DType::kFloat64);
    EXPECT_EQ(b.shape, shape);
    EXPECT_EQ(b.ToDoubles(), v);
  }
  const double scalar = 2.5;
  const NpyArray s = RoundTrip(NpyArray::FromDoubles({}, std::span<const double>(&scalar, 1)));
  EXPECT_EQ(s.ndim(), 0);
  EXPECT_EQ(s.ShapeString(), "()");
  EXPECT_EQ(s.ToDoubles(), std::vector<double>{2.5});
}

TEST(Npy, RoundTripFloat32) {
  const std::vector<float> v = {1.5f, -2.25f, 3.0e-8f, std::numeric_limits<float>::max()};
  const NpyArray b = RoundTrip(NpyArray::FromFloats({2, 2}, v));
  EXPECT_EQ(b.Descr(), "<f4");
  EXPECT_EQ(b.ToFloats(), v);
  EXPECT_DOUBLE_EQ(b.ToDoubles()[1], -2.25);
}

TEST(Npy, RoundTripInt32AndInt64) {
  const std::vector<int32_t> a = {-7, 0, 2147483647, -2147483647 - 1};
  const NpyArray ba = RoundTrip(NpyArray::FromInt32s({4}, a));
  EXPECT_EQ(ba.Descr(), "<i4");
  EXPECT_EQ(ba.ToInt64s(), (std::vector<int64_t>{-7, 0, 2147483647, -2147483648LL}));
  const std::vector<int64_t> b = {50, -1, int64_t{1} << 40};
  const NpyArray bb = RoundTrip(NpyArray::FromInt64s({3, 1}, b));
  EXPECT_EQ(bb.Descr(), "<i8");
  EXPECT_EQ(bb.shape, (std::vector<int64_t>{3, 1}));
  EXPECT_EQ(bb.ToInt64s(), b);
}

TEST(Npy, RoundTripUInt8AndBool) {
  const std::vector<uint8_t> u = {0, 1, 127, 255, 3, 4};
  const NpyArray bu = RoundTrip(NpyArray::FromUInt8s({2, 3}, u));
  EXPECT_EQ(bu.Descr(), "|u1");
  EXPECT_EQ(bu.ToInt64s(), (std::vector<int64_t>{0, 1, 127, 255, 3, 4}));
  const std::vector<bool> f = {true, false, false, true};
  const NpyArray bb = RoundTrip(NpyArray::FromBools({4}, f));
  EXPECT_EQ(bb.Descr(), "|b1");
  EXPECT_EQ(bb.ToDoubles(), (std::vector<double>{1, 0, 0, 1}));
}

TEST(Npy, RoundTripUnicodeStrings) {
  const std::vector<std::string> names = {"left_hip_pitch_joint", "x", "",
                                          "caf\xC3\xA9 \xE2\x82\xAC"};
  const NpyArray a = NpyArray::FromStrings({4}, names);
  EXPECT_EQ(a.Descr(), "<U20");
  const NpyArray b = RoundTrip(a);
  EXPECT_EQ(b.dtype, DType::kUnicode);
  EXPECT_EQ(b.ToStrings(), names);
  ExpectError([&] { (void)b.ToDoubles(); }, {"string"});
  const NpyArray s = RoundTrip(NpyArray::FromStrings({}, {"{\"a\": \"b\"}"}));
  EXPECT_EQ(s.ndim(), 0);
  EXPECT_EQ(s.ToStrings().at(0), "{\"a\": \"b\"}");
}

TEST(Npy, RejectsFortranOrderAndBigEndian) {
  auto with_header = [](const std::string& dict, size_t data_bytes) {
    std::string h = dict;
    while ((10 + h.size() + 1) % 64 != 0) h += ' ';
    h += '\n';
    std::string raw = "\x93NUMPY";
    raw += '\x01';
    raw += '\x00';
    raw += static_cast<char>(h.size() & 0xFF);
    raw += static_cast<char>(h.size() >> 8);
    raw += h;
    raw.append(data_bytes, '\0');
    return std::vector<uint8_t>(raw.begin(), raw.end());
  };
  ExpectError(
      [&] {
        DecodeNpy(with_header("{'descr': '<f8', 'fortran_order': True, 'shape': (2, 3), }", 48),
                  "f.npy");
      },
      {"f.npy", "Fortran order"});
  ExpectError(
      [&] {
        DecodeNpy(with_header("{'descr': '>f8', 'fortran_order': False, 'shape': (2,), }", 16),
                  "b.npy");
      },
      {"b.npy", "big-endian"});
  ExpectError(
      [&] {
        DecodeNpy(with_header("{'descr': '<c16', 'fortran_order': False, 'shape': (2,), }", 32),
                  "c.npy");
      },
      {"c.npy", "unsupported npy dtype '<c16'"});
  ExpectError(
      [&] {
        DecodeNpy(with_header("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }", 40),
                  "t.npy");
      },
      {"t.npy", "truncated"});
  const std::vector<uint8_t> junk = {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'};
  ExpectError([&] { DecodeNpy(junk, "j.npy"); }, {"j.npy", "not a .npy"});
}

TEST(Npy, FileRoundTrip) {
  const auto dir = TempDir();
  const std::vector<double> v = {1, 2, 3};
  WriteNpy(dir / "a.npy", NpyArray::FromDoubles({3}, v));
  EXPECT_EQ(ReadNpy(dir / "a.npy").ToDoubles(), v);
  ExpectError([&] { ReadNpy(dir / "missing.npy"); }, {"missing.npy", "not found"});
}

NpzEntries SampleEntries() {
  NpzEntries e;
  std::vector<double> d(5 * 7 * 3);
  for (size_t i = 0; i < d.size(); ++i) d[i] = std::sin(static_cast<double>(i));
  e["body_pos_w"] = NpyArray::FromDoubles({5, 7, 3}, d);
  const int64_t fps = 50;
  e["fps"] = NpyArray::FromInt64s({1}, std::span<const int64_t>(&fps, 1));
  e["joint_names"] = NpyArray::FromStrings({2}, {"a_joint", "bb_joint"});
  e["flags"] = NpyArray::FromBools({2, 2}, {true, false, true, true});
  const std::vector<float> f = {0.5f, 1.5f};
  e["f32"] = NpyArray::FromFloats({2}, f);
  return e;
}

void ExpectSameEntries(const NpzEntries& a, const NpzEntries& b) {
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, array] : a) {
    ASSERT_TRUE(b.contains(name)) << name;
    const NpyArray& other = b.at(name);
    EXPECT_EQ(other.dtype, array.dtype) << name;
    EXPECT_EQ(other.shape, array.shape) << name;
    EXPECT_EQ(other.bytes, array.bytes) << name;
  }
}

TEST(Npz, StoredAndDeflatedRoundTrip) {
  const auto dir = TempDir();
  const NpzEntries e = SampleEntries();
  WriteNpz(dir / "stored.npz", e, /*compress=*/false);
  WriteNpz(dir / "deflated.npz", e, /*compress=*/true);
  ExpectSameEntries(e, ReadNpz(dir / "stored.npz"));
  ExpectSameEntries(e, ReadNpz(dir / "deflated.npz"));
  // Deflate must actually have been used: zeros compress well.
  NpzEntries zeros;
  const std::vector<double> z(10000, 0.0);
  zeros["z"] = NpyArray::FromDoubles({10000}, z);
  WriteNpz(dir / "zeros.npz", zeros, true);
  EXPECT_LT(std::filesystem::file_size(dir / "zeros.npz"), 2000u);
  EXPECT_EQ(ReadNpz(dir / "zeros.npz").at("z").ToDoubles(), z);
}

TEST(Npz, ReadsTheSharedDemo) {
  const NpzEntries e = ReadNpz(testing::DemoNpz());
  ASSERT_TRUE(e.contains("joint_pos"));
  EXPECT_EQ(e.at("joint_pos").shape, (std::vector<int64_t>{325, 36}));
  EXPECT_EQ(e.at("fps").Descr(), "<i8");
  EXPECT_EQ(e.at("fps").ToInt64s(), std::vector<int64_t>{50});
  EXPECT_EQ(e.at("joint_names").Descr(), "<U26");
  EXPECT_EQ(e.at("joint_names").ToStrings().at(0), "left_hip_pitch_joint");
  EXPECT_EQ(e.at("body_names").ToStrings().size(), 52u);
  EXPECT_EQ(e.at("body_quat_w").shape, (std::vector<int64_t>{325, 52, 4}));
}

}  // namespace
}  // namespace dart::motion

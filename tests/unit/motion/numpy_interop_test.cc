// Cross-checks with NumPy itself (python3-numpy, scripts/setup.sh): np.load reads our clips and
// we read what np.savez / np.savez_compressed write. Skipped where Debian's python3 lacks numpy.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "dart/motion/clip_io.h"
#include "dart/motion/npz.h"
#include "dart/test_support/skip.h"
#include "test_util.h"

namespace dart::motion {
namespace {

constexpr const char* kPython = "/usr/bin/python3";

bool HaveNumpy() {
  const std::string cmd = std::string(kPython) + " -c 'import numpy' >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

int RunPython(const std::filesystem::path& dir, const std::string& script) {
  std::ofstream(dir / "check.py") << script;
  const std::string cmd =
      std::string(kPython) + " " + (dir / "check.py").string() + " " + dir.string() + " 2>&1";
  return std::system(cmd.c_str());
}

TEST(NumpyInterop, NpLoadReadsOurClip) {
  if (!HaveNumpy()) DART_SKIP(kPython << " has no numpy");
  const auto dir = testing::TempDir();
  Clip clip = ReadClipNpz(testing::DemoNpz());
  clip.metadata["task"] = "pick_and_place";
  clip.contacts = RowMatrix::Zero(clip.frames(), 2);
  clip.contacts(5, 1) = 1;
  clip.contact_names = {"left_foot", "right_foot"};
  WriteClipNpz(clip, dir / "clip.npz", true);
  WriteClipNpz(clip, dir / "stored.npz", false);
  const int rc = RunPython(dir, R"(
import json, sys
import numpy as np
d = sys.argv[1]
for name in ("clip.npz", "stored.npz"):
    z = np.load(f"{d}/{name}")
    demo = np.load(")" + testing::DemoNpz().string() +
                                    R"(")
    assert int(z["fps"][0]) == 50, z["fps"]
    assert z["joint_pos"].shape == (325, 36), z["joint_pos"].shape
    assert np.abs(z["joint_pos"] - demo["joint_pos"]).max() < 1e-6
    assert np.abs(z["object_pos_w"] - demo["object_pos_w"]).max() < 1e-6
    assert list(z["joint_names"]) == list(demo["joint_names"])
    assert list(z["body_names"]) == list(demo["body_names"])
    assert z["body_pos_w"].shape == (325, 52, 3)
    assert z["contacts"].dtype == np.bool_ and z["contacts"][5, 1] and z["contacts"].sum() == 1
    meta = json.loads(str(z["metadata"]))
    assert meta["task"] == "pick_and_place", meta
print("numpy read ok")
)");
  EXPECT_EQ(rc, 0);
}

TEST(NumpyInterop, WeReadNpSavezAndSavezCompressed) {
  if (!HaveNumpy()) DART_SKIP(kPython << " has no numpy");
  const auto dir = testing::TempDir();
  ASSERT_EQ(RunPython(dir, R"(
import sys
import numpy as np
d = sys.argv[1]
arrays = dict(
    f4=np.arange(24, dtype="<f4").reshape(2, 3, 4) / 7,
    f8=np.linspace(-1, 1, 10).reshape(5, 2),
    i4=np.array([-3, 0, 2**31 - 1], dtype="<i4"),
    i8=np.array([[2**40, -5]], dtype="<i8"),
    u1=np.array([0, 200, 255], dtype="|u1"),
    b1=np.array([True, False, True]),
    names=np.array(["left_hip_pitch_joint", "x", "caf\u00e9"]),
    scalar=np.float64(3.25),
    fortran=np.asfortranarray(np.ones((3, 2))),
)
np.savez(f"{d}/stored.npz", **arrays)
np.savez_compressed(f"{d}/deflated.npz", **arrays)
)"),
            0);
  for (const char* name : {"stored.npz", "deflated.npz"}) {
    SCOPED_TRACE(name);
    // The Fortran-order entry makes the whole file fail, naming it.
    testing::ExpectError([&] { ReadNpz(dir / name); }, {name, "fortran.npy", "Fortran order"});
  }
  ASSERT_EQ(RunPython(dir, R"(
import sys
import numpy as np
d = sys.argv[1]
arrays = dict(
    f4=np.arange(24, dtype="<f4").reshape(2, 3, 4) / 7,
    f8=np.linspace(-1, 1, 10).reshape(5, 2),
    i4=np.array([-3, 0, 2**31 - 1], dtype="<i4"),
    i8=np.array([[2**40, -5]], dtype="<i8"),
    u1=np.array([0, 200, 255], dtype="|u1"),
    b1=np.array([True, False, True]),
    names=np.array(["left_hip_pitch_joint", "x", "caf\u00e9"]),
    scalar=np.float64(3.25),
)
np.savez(f"{d}/stored.npz", **arrays)
np.savez_compressed(f"{d}/deflated.npz", **arrays)
)"),
            0);
  for (const char* name : {"stored.npz", "deflated.npz"}) {
    SCOPED_TRACE(name);
    const NpzEntries e = ReadNpz(dir / name);
    ASSERT_EQ(e.size(), 8u);
    EXPECT_EQ(e.at("f4").Descr(), "<f4");
    EXPECT_EQ(e.at("f4").shape, (std::vector<int64_t>{2, 3, 4}));
    EXPECT_FLOAT_EQ(e.at("f4").ToFloats()[23], 23.0f / 7.0f);
    EXPECT_EQ(e.at("f8").shape, (std::vector<int64_t>{5, 2}));
    EXPECT_DOUBLE_EQ(e.at("f8").ToDoubles()[9], 1.0);
    EXPECT_EQ(e.at("i4").ToInt64s(), (std::vector<int64_t>{-3, 0, 2147483647}));
    EXPECT_EQ(e.at("i8").ToInt64s(), (std::vector<int64_t>{int64_t{1} << 40, -5}));
    EXPECT_EQ(e.at("u1").ToInt64s(), (std::vector<int64_t>{0, 200, 255}));
    EXPECT_EQ(e.at("b1").Descr(), "|b1");
    EXPECT_EQ(e.at("b1").ToInt64s(), (std::vector<int64_t>{1, 0, 1}));
    EXPECT_EQ(e.at("names").Descr(), "<U20");
    EXPECT_EQ(e.at("names").ToStrings(),
              (std::vector<std::string>{"left_hip_pitch_joint", "x", "caf\xC3\xA9"}));
    EXPECT_EQ(e.at("scalar").ndim(), 0);
    EXPECT_DOUBLE_EQ(e.at("scalar").ToDoubles().at(0), 3.25);
  }
}

}  // namespace
}  // namespace dart::motion

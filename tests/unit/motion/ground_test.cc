// The contact clean-up of generated clips: the lower sole on the floor in every frame, the box
// taking the shift only while lifted and never below the floor.
#include "dart/motion/ground.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dart/motion/clip_io.h"
#include "dart/motion/forward_kinematics.h"
#include "test_util.h"

namespace dart::motion {
namespace {

using testing::DemoNpz;
using testing::G1Xml;

TEST(GroundClip, PutsTheLowerSoleOnTheFloor) {
  const MjModelPtr model = LoadMjModel(G1Xml());
  const Clip demo = ReadClip(DemoNpz());
  ASSERT_TRUE(demo.has_object());
  const GroundResult d = GroundClip(model.get(), demo);
  std::printf("measured demo: mean |shift| %.4f m, raise %.4f m, lower %.4f m\n",
              d.report.mean_abs_shift, d.report.max_raise, d.report.max_lower);
  // The demo already stands on the floor: shifts of millimetres (measured 2.4 mm mean, 4.6 mm
  // raise, 3.7 mm lower).
  EXPECT_LT(d.report.mean_abs_shift, 0.0032);
  EXPECT_LT(d.report.max_raise, 0.006);
  EXPECT_LT(d.report.max_lower, 0.005);
  EXPECT_EQ(d.clip.frames(), demo.frames());
  EXPECT_EQ(d.clip.joint_pos, demo.joint_pos);
  EXPECT_EQ(d.clip.root_quat, demo.root_quat);
  EXPECT_TRUE(d.clip.body_pos_w.size() == 0);

  // Hovering 0.1 m (root and a lifted box) gives the same clip back: the shift is absolute.
  Clip hover = demo;
  const double rest = demo.object_pos(0, 2);
  for (int t = 0; t < hover.frames(); ++t) {
    hover.root_pos(t, 2) += 0.1;
    if (demo.object_pos(t, 2) > rest + 0.03) hover.object_pos(t, 2) += 0.1;
  }
  const GroundResult h = GroundClip(model.get(), hover);
  EXPECT_NEAR(h.report.max_lower, 0.1 + d.report.max_lower, 0.005);
  double root = 0.0, box_lifted = 0.0, box_rest = 0.0;
  for (int t = 0; t < demo.frames(); ++t) {
    root = std::max(root, std::abs(h.clip.root_pos(t, 2) - d.clip.root_pos(t, 2)));
    const double e = std::abs(h.clip.object_pos(t, 2) - d.clip.object_pos(t, 2));
    if (demo.object_pos(t, 2) > rest + 0.03) {
      box_lifted = std::max(box_lifted, e);
    } else if (demo.object_pos(t, 2) <= rest) {
      box_rest = std::max(box_rest, std::abs(h.clip.object_pos(t, 2) - demo.object_pos(t, 2)));
    }
  }
  EXPECT_LT(root, 1e-9);
  EXPECT_LT(box_lifted, 1e-9);  // the held box goes down with the robot
  EXPECT_LT(box_rest, 1e-9);    // the box on the floor stays where it is

  // Every frame: the lower sole at the floor.
  Clip fk = h.clip;
  ComputeForwardKinematics(model.get(), fk);
  const GroundResult again = GroundClip(model.get(), fk);
  EXPECT_LT(again.report.max_lower, 1e-9);
  EXPECT_LT(again.report.max_raise, 1e-9);

  // A box sunk into the floor comes out of it (object_size 0.30 m high: centre at >= 0.15 m).
  Clip sunk = demo;
  sunk.metadata["object_size"] = "0.32 0.30 0.30";
  sunk.object_pos(0, 2) = 0.05;
  const GroundResult s = GroundClip(model.get(), sunk);
  EXPECT_NEAR(s.clip.object_pos(0, 2), 0.15, 1e-12);
  EXPECT_NEAR(s.report.max_box_raise, 0.10, 1e-12);
}

}  // namespace
}  // namespace dart::motion

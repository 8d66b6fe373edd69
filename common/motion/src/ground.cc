#include "dart/motion/ground.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "dart/core/error.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/motion/object_metadata.h"

namespace dart::motion {
namespace {

struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

int Site(const mjModel* model, const char* name) {
  const int id = mj_name2id(model, mjOBJ_SITE, name);
  if (id < 0) Fail("ground clip: the robot model has no site '{}' (a sole)", name);
  return id;
}

}  // namespace

GroundResult GroundClip(const mjModel* model, const Clip& clip, const GroundOptions& options,
                        double default_box_height) {
  const FramePoser poser(model);
  const int sole[2] = {Site(model, "left_foot"), Site(model, "right_foot")};
  std::unique_ptr<mjData, DataDeleter> data(mj_makeData(model));
  if (!data) Fail("MuJoCo: cannot allocate mjData");

  GroundResult r;
  Clip& out = r.clip;
  out.fps = clip.fps;
  out.root_pos = clip.root_pos;
  out.root_quat = clip.root_quat;
  out.joint_pos = clip.joint_pos;
  out.object_pos = clip.object_pos;
  out.object_quat = clip.object_quat;
  out.contacts = clip.contacts;
  out.contact_names = clip.contact_names;
  out.metadata = clip.metadata;
  const int frames = clip.frames();
  if (frames == 0) return r;

  const bool box = clip.has_object() && clip.object_pos.rows() == frames;
  double half = 0.5 * default_box_height;
  if (box) {
    if (const auto size = ReadObjectProperties(clip, "clip").size) half = 0.5 * size->z();
  }
  const double rest = box ? clip.object_pos(0, 2) : 0.0;
  double sum = 0.0;
  for (int t = 0; t < frames; ++t) {
    poser.Pose(clip, t, data.get());
    mj_kinematics(model, data.get());
    const double low = std::min(data->site_xpos[3 * sole[0] + 2], data->site_xpos[3 * sole[1] + 2]);
    const double shift = options.floor - low;
    out.root_pos(t, 2) += shift;
    r.report.max_raise = std::max(r.report.max_raise, shift);
    r.report.max_lower = std::max(r.report.max_lower, -shift);
    sum += std::abs(shift);
    if (box) {
      const double z = clip.object_pos(t, 2);
      const double w = options.lift_margin > 0.0
                           ? std::clamp((z - rest) / options.lift_margin, 0.0, 1.0)
                           : (z > rest ? 1.0 : 0.0);
      double nz = z + w * shift;
      const double lowest = options.floor + half;  // an upright box's bottom on the floor
      if (nz < lowest) {
        r.report.max_box_raise = std::max(r.report.max_box_raise, lowest - nz);
        nz = lowest;
      }
      out.object_pos(t, 2) = nz;
    }
  }
  r.report.mean_abs_shift = sum / frames;
  return r;
}

}  // namespace dart::motion

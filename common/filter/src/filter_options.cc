#include "dart/filter/filter_options.h"

#include "dart/core/error.h"

namespace dart::filter {

FilterOptions FilterOptions::FromConfig(const Config& section) {
  FilterOptions o;
  o.clean_feet = section.GetBool("clean_feet", o.clean_feet);
  o.correct_zmp = section.GetBool("correct_zmp", o.correct_zmp);
  o.hands_on_box = section.GetBool("hands_on_box", o.hands_on_box);

  const Config st = section.Section("stance", true);
  StanceOptions& s = o.stance;
  s.enter_height = st.GetDouble("enter_height", s.enter_height, Range::Between(0, 0.5));
  s.exit_height = st.GetDouble("exit_height", s.exit_height, Range::Between(0, 0.5));
  s.enter_speed = st.GetDouble("enter_speed", s.enter_speed, Range::Between(0, 10));
  s.exit_speed = st.GetDouble("exit_speed", s.exit_speed, Range::Between(0, 10));
  s.fastest_corner =
      st.GetEnum("speed_of", {"lowest_corner", "fastest_corner"},
                 s.fastest_corner ? "fastest_corner" : "lowest_corner") == "fastest_corner";
  s.min_stance_frames = static_cast<int>(
      st.GetInt("min_stance_frames", s.min_stance_frames, Range::Between(1, 1000)));
  s.min_swing_frames =
      static_cast<int>(st.GetInt("min_swing_frames", s.min_swing_frames, Range::Between(0, 1000)));
  s.anchor_mean =
      st.GetEnum("anchor", {"mean", "first"}, s.anchor_mean ? "mean" : "first") == "mean";
  s.blend_frames =
      static_cast<int>(st.GetInt("blend_frames", s.blend_frames, Range::Between(1, 1000)));
  s.swing_clearance = st.GetDouble("swing_clearance", s.swing_clearance, Range::Between(0, 0.2));
  s.max_tilt = st.GetDouble("max_tilt", s.max_tilt, Range::Between(0, 3.2));
  s.ankle_limited = st.GetBool("ankle_limited", s.ankle_limited);
  s.ankle_margin = st.GetDouble("ankle_margin", s.ankle_margin, Range::Between(0, 0.5));
  if (s.exit_height < s.enter_height) {
    Fail(
        "{}: stance.exit_height {} is below stance.enter_height {} (hysteresis needs exit >= "
        "enter)",
        section.file(), s.exit_height, s.enter_height);
  }
  if (s.exit_speed < s.enter_speed) {
    Fail(
        "{}: stance.exit_speed {} is below stance.enter_speed {} (hysteresis needs exit >= "
        "enter)",
        section.file(), s.exit_speed, s.enter_speed);
  }

  const Config zs = section.Section("zmp", true);
  o.zmp.support_margin =
      zs.GetDouble("support_margin", o.zmp.support_margin, Range::Between(0, 0.1));
  o.zmp.smooth_frames =
      static_cast<int>(zs.GetInt("smooth_frames", o.zmp.smooth_frames, Range::Between(1, 101)));
  o.zmp.max_correction =
      zs.GetDouble("max_correction", o.zmp.max_correction, Range::Between(0.001, 10));

  const Config ps = section.Section("preview", true);
  PreviewOptions& p = o.preview;
  p.preview_time = ps.GetDouble("preview_time", p.preview_time, Range::Between(0.05, 10));
  p.qe = ps.GetDouble("qe", p.qe, Range::Between(1e-9, 1e9));
  p.r = ps.GetDouble("r", p.r, Range::Between(1e-14, 1e3));
  p.com_height = ps.GetDouble("com_height", p.com_height, Range::Between(0, 3));
  p.iterations = static_cast<int>(ps.GetInt("iterations", p.iterations, Range::Between(1, 20)));
  p.gain = ps.GetDouble("gain", p.gain, Range::Between(0, 2));
  p.max_com_shift = ps.GetDouble("max_com_shift", p.max_com_shift, Range::Between(0, 1));

  const Config is = section.Section("ik", true);
  IkWeights& w = o.ik;
  w.pelvis_shift = is.GetEnum("mode", {"pelvis_shift", "whole_body"},
                              w.pelvis_shift ? "pelvis_shift" : "whole_body") == "pelvis_shift";
  w.lock_waist = is.GetBool("lock_waist", w.lock_waist);
  w.max_iterations =
      static_cast<int>(is.GetInt("max_iterations", w.max_iterations, Range::Between(1, 10000)));
  const Range positive = Range::Between(0, 1e6);
  w.foot_weight = is.GetDouble("foot_weight", w.foot_weight, positive);
  w.foot_position_tolerance =
      is.GetDouble("foot_position_tolerance", w.foot_position_tolerance, Range::Between(1e-6, 1));
  w.foot_orientation_tolerance = is.GetDouble(
      "foot_orientation_tolerance", w.foot_orientation_tolerance, Range::Between(1e-6, 1));
  w.com_weight = is.GetDouble("com_weight", w.com_weight, positive);
  w.com_tolerance = is.GetDouble("com_tolerance", w.com_tolerance, Range::Between(1e-6, 1));
  w.hand_weight = is.GetDouble("hand_weight", w.hand_weight, positive);
  w.hand_tolerance = is.GetDouble("hand_tolerance", w.hand_tolerance, Range::Between(1e-6, 1));
  w.hold_weight = is.GetDouble("hold_weight", w.hold_weight, positive);
  w.hold_tolerance = is.GetDouble("hold_tolerance", w.hold_tolerance, Range::Between(1e-6, 1));
  w.hand_orientation_weight =
      is.GetDouble("hand_orientation_weight", w.hand_orientation_weight, positive);
  w.orientation_weight = is.GetDouble("orientation_weight", w.orientation_weight, positive);
  w.orientation_tolerance =
      is.GetDouble("orientation_tolerance", w.orientation_tolerance, Range::Between(1e-6, 3.2));
  w.posture_weight = is.GetDouble("posture_weight", w.posture_weight, Range::Between(0, 1));
  w.posture_memory = is.GetDouble("posture_memory", w.posture_memory, Range::Between(0, 1));

  const Config hs = section.Section("hands", true);
  HandOptions& h = o.hands;
  h.hold_distance = hs.GetDouble("hold_distance", h.hold_distance, Range::Between(0, 0.5));
  h.squeeze = hs.GetDouble("squeeze", h.squeeze, Range::Between(0, 0.05));
  h.face_margin = hs.GetDouble("face_margin", h.face_margin, Range::Between(0, 0.2));
  h.min_hold_frames =
      static_cast<int>(hs.GetInt("min_hold_frames", h.min_hold_frames, Range::Between(1, 1000)));
  h.blend_frames =
      static_cast<int>(hs.GetInt("blend_frames", h.blend_frames, Range::Between(1, 1000)));

  const Config ms = section.Section("smoothing", true);
  SmoothingOptions& m = o.smoothing;
  m.window = static_cast<int>(ms.GetInt("window", m.window, Range::Between(1, 51)));
  m.repeat = static_cast<int>(ms.GetInt("repeat", m.repeat, Range::Between(0, 10)));
  m.posture_weight = ms.GetDouble("posture_weight", m.posture_weight, Range::Between(0, 100));

  const Config ss = section.Section("scoring", true);
  feasibility::FeasibilityOptions& f = o.scoring;
  f.stance_height = ss.GetDouble("stance_height", f.stance_height, Range::Between(0, 0.5));
  f.stance_speed = ss.GetDouble("stance_speed", f.stance_speed, Range::Between(0, 10));
  f.pyramid.mu = ss.GetDouble("mu", f.pyramid.mu, Range::Between(0.01, 5));
  f.acceleration_window =
      ss.GetDouble("acceleration_window", f.acceleration_window, Range::Between(0, 1));
  f.hand_distance = ss.GetDouble("hand_distance", f.hand_distance, Range::Between(0, 0.5));
  f.max_zmp_outside = ss.GetDouble("max_zmp_outside", f.max_zmp_outside, Range::Between(0, 1));

  section.CheckNoUnknownKeys();
  return o;
}

}  // namespace dart::filter

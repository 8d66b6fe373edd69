// FeasibilityReport as JSON (for scripts) and as a table (for people).
#include <fmt/format.h>

#include <cmath>

#include "dart/feasibility/clip_feasibility.h"

namespace dart::feasibility {
namespace {

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
// JSON has no infinity: a distance without support is null.
nlohmann::json Finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

nlohmann::json FeasibilityReport::ToJson(bool per_frame) const {
  const FeasibilitySummary& s = summary;
  const FeasibilityOptions& o = options;
  nlohmann::json j;
  j["source"] = source;
  j["options"] = {{"stance_height", o.stance_height},
                  {"stance_speed", o.stance_speed},
                  {"mu", o.pyramid.mu},
                  {"pyramid_edges", o.pyramid.edges},
                  {"acceleration_window", o.acceleration_window},
                  {"regularisation", o.regularisation},
                  {"hand_distance", o.hand_distance},
                  {"airborne_margin", o.airborne_margin},
                  {"box_size", Vec(o.box_size)},
                  {"box_mass", o.box_mass},
                  {"max_residual_force", o.max_residual_force},
                  {"max_residual_moment", o.max_residual_moment},
                  {"max_zmp_outside", o.max_zmp_outside}};
  j["summary"] = {{"frames", s.frames},
                  {"fps", s.fps},
                  {"robot_weight", s.robot_weight},
                  {"infeasible_frames", s.infeasible_frames},
                  {"infeasible_fraction", s.InfeasibleFraction()},
                  {"flight_frames", s.flight_frames},
                  {"single_support_frames", s.single_support_frames},
                  {"double_support_frames", s.double_support_frames},
                  {"box_held_frames", s.box_held_frames},
                  {"mean_residual_force", s.mean_residual_force},
                  {"max_residual_force", s.max_residual_force},
                  {"mean_residual_moment", s.mean_residual_moment},
                  {"max_residual_moment", s.max_residual_moment},
                  {"zmp_outside_frames", s.zmp_outside_frames},
                  {"zmp_outside_fraction", s.ZmpOutsideFraction()},
                  {"zmp_outside_single_support_frames", s.zmp_outside_single_support_frames},
                  {"zmp_outside_margin_frames", s.zmp_outside_margin_frames},
                  {"mean_zmp_outside", s.mean_zmp_outside},
                  {"max_zmp_outside", s.max_zmp_outside},
                  {"mean_required_force", s.mean_required_force},
                  {"max_required_force", s.max_required_force},
                  {"mean_required_moment", s.mean_required_moment},
                  {"max_required_moment", s.max_required_moment},
                  {"mean_pelvis_moment", s.mean_pelvis_moment},
                  {"max_pelvis_moment", s.max_pelvis_moment},
                  {"max_torque_excess", s.max_torque_excess},
                  {"max_torque_excess_joint", s.max_torque_excess_joint},
                  {"max_sliding", s.max_sliding},
                  {"total_sliding", s.total_sliding},
                  {"max_penetration", s.max_penetration},
                  {"unconverged_frames", s.unconverged_frames}};
  if (per_frame) {
    nlohmann::json f;
    for (const char* key :
         {"time", "left_stance", "right_stance", "left_hand", "right_hand", "box_held",
          "contact_points", "required_force", "required_moment", "pelvis_moment", "residual_force",
          "residual_moment", "zmp", "zmp_outside", "torque_excess", "torque_excess_joint",
          "sliding", "penetration", "infeasible"}) {
      f[key] = nlohmann::json::array();
    }
    for (const FrameFeasibility& fr : frames) {
      f["time"].push_back(fr.time);
      f["left_stance"].push_back(fr.left_stance);
      f["right_stance"].push_back(fr.right_stance);
      f["left_hand"].push_back(fr.left_hand);
      f["right_hand"].push_back(fr.right_hand);
      f["box_held"].push_back(fr.box_held);
      f["contact_points"].push_back(fr.contact_points);
      f["required_force"].push_back(Vec(fr.required_force));
      f["required_moment"].push_back(Vec(fr.required_moment));
      f["pelvis_moment"].push_back(fr.pelvis_moment);
      f["residual_force"].push_back(Vec(fr.residual_force));
      f["residual_moment"].push_back(Vec(fr.residual_moment));
      f["zmp"].push_back(fr.has_zmp ? nlohmann::json{fr.zmp.x(), fr.zmp.y()} : nlohmann::json());
      f["zmp_outside"].push_back(Finite(fr.zmp_outside));
      f["torque_excess"].push_back(fr.torque_excess);
      f["torque_excess_joint"].push_back(fr.torque_excess_joint);
      f["sliding"].push_back(fr.sliding);
      f["penetration"].push_back(fr.penetration);
      f["infeasible"].push_back(fr.infeasible);
    }
    j["frames"] = std::move(f);
  }
  return j;
}

std::string FeasibilityReport::ToTable(bool per_frame) const {
  const FeasibilitySummary& s = summary;
  const FeasibilityOptions& o = options;
  auto pct = [&](int n) { return s.frames ? 100.0 * n / s.frames : 0.0; };
  std::string out = fmt::format("{}\n  frames {} at {} fps, robot weight {:.1f} N\n", source,
                                s.frames, s.fps, s.robot_weight);
  out += fmt::format(
      "  stance      double {} ({:.1f} %), single {} ({:.1f} %), flight {} ({:.1f} %); box held "
      "{} frames\n",
      s.double_support_frames, pct(s.double_support_frames), s.single_support_frames,
      pct(s.single_support_frames), s.flight_frames, pct(s.flight_frames), s.box_held_frames);
  out += fmt::format(
      "  required    force {:.1f} N mean, {:.1f} N max; moment about CoM {:.1f} N m "
      "mean, {:.1f} N m max\n",
      s.mean_required_force, s.max_required_force, s.mean_required_moment, s.max_required_moment);
  out += fmt::format(
      "              robot's moment about the pelvis origin {:.1f} N m mean, {:.1f} "
      "N m max\n",
      s.mean_pelvis_moment, s.max_pelvis_moment);
  out += fmt::format(
      "  residual    force {:.2f} N mean, {:.2f} N max; moment {:.2f} N m mean, "
      "{:.2f} N m max\n",
      s.mean_residual_force, s.max_residual_force, s.mean_residual_moment, s.max_residual_moment);
  out += fmt::format(
      "  ZMP outside {} frames ({:.1f} %; {} of {} single-support; {} ({:.1f} %) by more than {} "
      "cm), {:.1f} cm mean, {:.1f} cm max\n",
      s.zmp_outside_frames, pct(s.zmp_outside_frames), s.zmp_outside_single_support_frames,
      s.single_support_frames, s.zmp_outside_margin_frames, pct(s.zmp_outside_margin_frames),
      100 * o.max_zmp_outside, 100 * s.mean_zmp_outside, 100 * s.max_zmp_outside);
  out +=
      fmt::format("  torque      max excess over effort {:.1f} N m{}\n", s.max_torque_excess,
                  s.max_torque_excess_joint.empty() ? "" : " (" + s.max_torque_excess_joint + ")");
  out += fmt::format(
      "  feet        sliding {:.1f} mm max per frame, {:.1f} cm total; "
      "penetration {:.1f} mm max\n",
      1000 * s.max_sliding, 100 * s.total_sliding, 1000 * s.max_penetration);
  out += fmt::format(
      "  infeasible  {} frames ({:.1f} %): residual force > {} N, moment > {} N m or ZMP > {} "
      "cm outside\n",
      s.infeasible_frames, pct(s.infeasible_frames), o.max_residual_force, o.max_residual_moment,
      100 * o.max_zmp_outside);
  if (per_frame) {
    out += "\n  frame   time  L R  hands held  Fz req  |res F|  |res M|  ZMP out  tau exc\n";
    for (size_t t = 0; t < frames.size(); ++t) {
      const FrameFeasibility& fr = frames[t];
      out += fmt::format(
          "  {:5d} {:6.2f}  {} {}  {} {}   {}   {:7.1f}  {:7.2f}  {:7.2f}  {:>7}  {:7.1f}{}\n", t,
          fr.time, fr.left_stance ? 'L' : '.', fr.right_stance ? 'R' : '.',
          fr.left_hand ? 'l' : '.', fr.right_hand ? 'r' : '.', fr.box_held ? "  y " : "  . ",
          fr.required_force.z(), fr.residual_force.norm(), fr.residual_moment.norm(),
          std::isfinite(fr.zmp_outside) ? fmt::format("{:.1f}cm", 100 * fr.zmp_outside)
                                        : std::string("-"),
          fr.torque_excess, fr.infeasible ? "  x" : "");
    }
  }
  return out;
}

}  // namespace dart::feasibility

// ablation.md, the protocol's JSON and the training curve PNG.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dart/core/error.h"
#include "dart/generator_eval/protocol.h"

namespace dart::generator_eval {
namespace {

std::string Num(double v, int digits) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : std::string("-");
}

std::string GoalText(const Eigen::VectorXd& g) {
  std::string s;
  for (int i = 0; i < g.size(); ++i) s += fmt::format("{}{:.3f}", i ? ", " : "", g(i));
  return "(" + s + ")";
}

std::string KinematicRow(const std::string& label, const EvalSummary& s, const std::string& tail) {
  return fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |{}\n", label,
                     Num(s.kinematic.goal_error, 3), Num(s.kinematic.success, 2),
                     Num(s.kinematic.straightness, 2), Num(s.kinematic.path_length, 2),
                     Num(s.kinematic.hand_object, 2), Num(s.kinematic.contact_frames, 1),
                     Num(s.kinematic.untouched_frames, 1), Num(s.mean_duration_s, 1), tail);
}

std::string PhysicsRow(const std::string& label, const EvalSummary& s) {
  return fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", label, Num(s.tracked_share, 2),
                     Num(s.kinematic.goal_error, 3), Num(s.physics_goal_error, 3),
                     Num(s.physics_success, 2), Num(s.elite_share, 2), Num(s.mean_fitness, 4),
                     Num(s.mean_tracked_s, 1));
}

std::string QualityRow(const std::string& label, const ClipQuality& q) {
  return fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", label,
                     Num(q.duration_s, 1), Num(q.foot_drift, 3), Num(q.sliding_total, 2),
                     Num(q.penetration, 3), Num(q.flight_frames, 1),
                     Num(q.joint_limit_violations, 1), Num(q.hand_box_distance, 3),
                     Num(q.box_airborne_unsupported, 1), Num(q.zmp_outside, 3),
                     Num(q.residual_force, 1), Num(q.torque_excess, 1));
}

nlohmann::json SetJson(const EvalSet& set) {
  nlohmann::json j;
  j["seed"] = set.seed;
  j["summary"] = set.summary.ToJson();
  j["clips"] = nlohmann::json::array();
  for (const GoalResult& r : set.results) j["clips"].push_back(r.ToJson());
  return j;
}

}  // namespace

std::string ProtocolMarkdown(const ProtocolResult& r) {
  const generator::GeneratorOptions& b = r.base;
  const ProtocolOptions& o = r.options;
  std::string md = "# Generator protocol (the paper's Table II, kinematic and in physics)\n\n";
  md += fmt::format(
      "Task {}, {} training clip(s); {} novel goals from {} (goal set {}, goal seed {}{}); "
      "clip i sampled with seed {} + i from the training clips' start frames in turn. Training: "
      "{} steps per variant, batch {}, lr {}, width {}, {} + {} layers (flat {}), window h {} + "
      "H {}. Success within {} m. Physics: tracker {}{}, tau_f {}.\n\n",
      r.task, r.training_clips, o.goals, r.region.Describe(), GoalSetName(r.region.set), o.seed,
      o.tune_seed ? fmt::format("; tuning set: goal seed {}", *o.tune_seed) : "", o.seed,
      b.train.steps, b.train.batch, b.train.lr, b.model.width, b.model.global_layers,
      b.model.local_layers, b.model.flat_layers, b.history, b.horizon, o.eval.success_radius,
      o.eval.tracker, o.eval.tracker_config.empty() ? "" : " (" + o.eval.tracker_config + ")",
      o.eval.fitness.TauF(r.task));

  md += "## Kinematic clips (Table II)\n\n";
  md +=
      "| Variant | G.Err (m) | Succ. | Strt. | Path (m) | H-o (m) | contact frames | untouched "
      "frames | clip (s) | final loss | train (min) "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  if (r.seeds) md += KinematicRow("seeds (their own goals)", r.seeds->summary, " | |");
  for (const VariantResult& v : r.variants) {
    // A checkpoint trained elsewhere (EvaluateTrained) has no training numbers here.
    const bool trained = v.train_s > 0.0;
    md += KinematicRow(v.name, v.report.summary,
                       trained
                           ? fmt::format(" {:.4g} | {:.1f} |", v.train.last_loss, v.train_s / 60.0)
                           : std::string(" - | - |"));
  }
  for (const PaperRow& p : PaperTableII()) {
    md += fmt::format("| {} | {:.3f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | | | | | |\n", p.label,
                      p.goal_error, p.success, p.straightness, p.path_length, p.hand_object);
  }

  const bool physics = !r.variants.empty() && r.variants.front().report.summary.has_physics;
  if (physics) {
    md += fmt::format("\n## In physics ({} tracker)\n\n", o.eval.tracker);
    md +=
        "| Variant | tracked to the end | G.Err kinematic (m) | G.Err in physics (m) | Succ. in "
        "physics | elite | mean fitness | tracked (s) |\n|---|---|---|---|---|---|---|---|\n";
    if (r.seeds && r.seeds->summary.has_physics) {
      md += PhysicsRow("seeds (their own goals)", r.seeds->summary);
    }
    for (const VariantResult& v : r.variants) md += PhysicsRow(v.name, v.report.summary);
  }

  const bool quality = !r.variants.empty() && r.variants.front().report.summary.quality;
  if (quality) {
    md += "\n## Kinematic quality (mean per clip; the dart seeds check measures)\n\n";
    md +=
        "| clips | length (s) | stance drift (m) | sliding total (m) | penetration (m) | flight "
        "frames | joint-limit entries | hand outside box, airborne (m) | box airborne without "
        "hand (frames) | ZMP outside (m) | residual force (N) | torque excess (N m) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    if (r.seeds && r.seeds->summary.quality) md += QualityRow("seeds", *r.seeds->summary.quality);
    for (const VariantResult& v : r.variants) {
      if (v.report.summary.quality) md += QualityRow(v.name, *v.report.summary.quality);
    }
  }

  if (o.tune_seed) {
    md += fmt::format("\n## Tuning goal set (goal seed {})\n\n", *o.tune_seed);
    md +=
        "| Variant | G.Err (m) | Succ. | tracked to the end | G.Err in physics (m) | Succ. in "
        "physics |\n|---|---|---|---|---|---|\n";
    for (const VariantResult& v : r.variants) {
      if (!v.tune) continue;
      const EvalSummary& s = v.tune->summary;
      md += fmt::format("| {} | {} | {} | {} | {} | {} |\n", v.name, Num(s.kinematic.goal_error, 3),
                        Num(s.kinematic.success, 2), Num(s.tracked_share, 2),
                        Num(s.physics_goal_error, 3), Num(s.physics_success, 2));
    }
  }

  for (const VariantResult& v : r.variants) {
    if (v.curve.empty()) continue;
    md += fmt::format("\n## Along the training ({})\n\n", v.name);
    md +=
        "| step | training (min) | G.Err (m) | Succ. | tracked to the end | G.Err in physics (m) "
        "|\n|---|---|---|---|---|---|\n";
    for (const CurvePoint& p : v.curve) {
      md += fmt::format("| {} | {:.1f} | {} | {} | {} | {} |\n", p.step, p.train_s / 60.0,
                        Num(p.summary.kinematic.goal_error, 3), Num(p.summary.kinematic.success, 2),
                        Num(p.summary.tracked_share, 2), Num(p.summary.physics_goal_error, 3));
    }
  }

  md += "\n## Per goal (reported set)\n\n| goal |";
  std::string rule = "|---|";
  for (const VariantResult& v : r.variants) {
    md += fmt::format(" {} |", v.name);
    rule += "---|";
  }
  md += "\n" + rule + "\n";
  for (size_t i = 0; i < r.goals.size(); ++i) {
    md += fmt::format("| {} |", GoalText(r.goals[i]));
    for (const VariantResult& v : r.variants) {
      const GoalResult& g = v.report.results[i];
      std::string cell = fmt::format(" {:.2f} m, {:.1f} s", g.kinematic.goal_error, g.duration_s);
      if (g.physics) {
        const PhysicsOutcome& p = *g.physics;
        cell += !p.error.empty() ? "; error"
                : p.completed    ? fmt::format("; tracked, {} m", Num(p.goal_error, 2))
                                 : fmt::format("; fell at {:.1f} s", p.tracked_s);
      }
      md += cell + " |";
    }
    md += "\n";
  }

  md +=
      "\n## Time (s)\n\n| Variant | training | sampling | physics | quality "
      "|\n|---|---|---|---|---|\n";
  for (const VariantResult& v : r.variants) {
    md += fmt::format("| {} | {} | {:.0f} | {:.0f} | {:.0f} |\n", v.name,
                      v.train_s > 0.0 ? fmt::format("{:.0f}", v.train_s) : std::string("-"),
                      v.report.summary.sample_s, v.report.summary.physics_s,
                      v.report.summary.quality_s);
  }
  return md;
}

nlohmann::json ProtocolJson(const ProtocolResult& r) {
  nlohmann::json j;
  j["task"] = r.task;
  j["training_clips"] = r.training_clips;
  j["options_yaml"] = r.base.ToYaml();
  j["goals"] = r.options.goals;
  j["seed"] = r.options.seed;
  j["goal_region"] = r.region.ToJson();
  if (r.options.tune_seed) j["tune_seed"] = *r.options.tune_seed;
  j["eval_every"] = r.options.eval_every;
  j["tracker"] = r.options.eval.tracker;
  j["tracker_config"] = r.options.eval.tracker_config;
  j["success_radius"] = r.options.eval.success_radius;
  if (r.seeds) j["seeds"] = SetJson(*r.seeds);
  j["variants"] = nlohmann::json::array();
  for (const VariantResult& v : r.variants) {
    nlohmann::json vj;
    vj["name"] = v.name;
    vj["steps"] = v.steps;
    vj["parameters"] = v.parameters;
    vj["train_s"] = v.train_s;
    vj["first_loss"] = v.train.first_loss;
    vj["last_loss"] = v.train.last_loss;
    vj["loss_steps"] = v.train.loss_steps;
    vj["losses"] = v.train.losses;
    vj["report"] = SetJson(v.report);
    if (v.tune) vj["tune"] = SetJson(*v.tune);
    vj["curve"] = nlohmann::json::array();
    for (const CurvePoint& p : v.curve) {
      vj["curve"].push_back(
          {{"step", p.step}, {"train_s", p.train_s}, {"summary", p.summary.ToJson()}});
    }
    j["variants"].push_back(std::move(vj));
  }
  return j;
}

void WriteCurvePng(const VariantResult& variant, const std::filesystem::path& path,
                   const std::string& title) {
  if (variant.curve.empty())
    Fail("curve PNG: variant {} has no checkpoint evaluations", variant.name);
  constexpr int kW = 900, kH = 520, kLeft = 80, kRight = 80, kTop = 50, kBottom = 60;
  cv::Mat img(kH, kW, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar black(0, 0, 0), grey(210, 210, 210);
  const cv::Scalar red(40, 40, 210), blue(190, 100, 20), green(40, 150, 40), violet(160, 60, 150);
  cv::rectangle(img, {kLeft, kTop}, {kW - kRight, kH - kBottom}, black, 1);
  cv::putText(img, title, {kLeft, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.6, black, 1, cv::LINE_AA);
  double tmax = 0.0, emax = 0.0;
  for (const CurvePoint& p : variant.curve) {
    tmax = std::max(tmax, p.train_s / 60.0);
    emax = std::max(emax, p.summary.kinematic.goal_error);
    if (std::isfinite(p.summary.physics_goal_error)) {
      emax = std::max(emax, p.summary.physics_goal_error);
    }
  }
  tmax = std::max(tmax, 1e-3);
  emax = std::max(0.5, std::ceil(emax * 2.0) / 2.0);
  auto px = [&](double minutes, double frac) {
    return cv::Point(kLeft + static_cast<int>(minutes / tmax * (kW - kLeft - kRight)),
                     kH - kBottom - static_cast<int>(frac * (kH - kTop - kBottom)));
  };
  for (int i = 0; i <= 4; ++i) {
    const double f = i / 4.0;
    cv::line(img, px(0, f), px(tmax, f), grey, 1);
    cv::putText(img, fmt::format("{:.2f}", f), px(tmax, f) + cv::Point(8, 5),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
    cv::putText(img, fmt::format("{:.2f} m", f * emax), px(0, f) + cv::Point(-72, 5),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, red, 1, cv::LINE_AA);
    cv::putText(img, fmt::format("{:.0f}", f * tmax), px(f * tmax, 0) + cv::Point(-10, 22),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  }
  cv::putText(img, "training time (min)", {kW / 2 - 80, kH - 14}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              black, 1, cv::LINE_AA);
  struct Series {
    const char* name;
    cv::Scalar colour;
    std::function<double(const EvalSummary&)> value;  // as a fraction of the axis
  };
  const std::vector<Series> series = {
      {"G.Err kinematic (left axis)", red,
       [&](const EvalSummary& s) { return s.kinematic.goal_error / emax; }},
      {"G.Err in physics (left axis)", violet,
       [&](const EvalSummary& s) { return s.physics_goal_error / emax; }},
      {"success (kinematic)", blue, [](const EvalSummary& s) { return s.kinematic.success; }},
      {"tracked to the end", green, [](const EvalSummary& s) { return s.tracked_share; }},
  };
  int legend = 0;
  for (const Series& s : series) {
    std::vector<cv::Point> pts;
    for (const CurvePoint& p : variant.curve) {
      const double v = s.value(p.summary);
      if (!std::isfinite(v)) continue;
      pts.push_back(px(p.train_s / 60.0, std::clamp(v, 0.0, 1.0)));
    }
    if (pts.empty()) continue;
    cv::polylines(img, pts, false, s.colour, 2, cv::LINE_AA);
    for (const cv::Point& q : pts) cv::circle(img, q, 4, s.colour, cv::FILLED, cv::LINE_AA);
    const cv::Point at(kLeft + 12 + 200 * (legend % 4), kTop + 18);
    cv::line(img, at, at + cv::Point(20, 0), s.colour, 2);
    cv::putText(img, s.name, at + cv::Point(25, 5), cv::FONT_HERSHEY_SIMPLEX, 0.38, black, 1,
                cv::LINE_AA);
    ++legend;
  }
  if (!cv::imwrite(path.string(), img)) Fail("cannot write curve PNG {}", path.string());
}

}  // namespace dart::generator_eval

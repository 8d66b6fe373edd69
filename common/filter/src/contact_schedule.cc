#include "dart/filter/contact_schedule.h"

#include <algorithm>

#include "dart/core/error.h"

namespace dart::filter {

std::vector<bool> HysteresisFlags(const Eigen::VectorXd& value, const Eigen::VectorXd& rate,
                                  double enter_value, double exit_value, double enter_rate,
                                  double exit_rate) {
  if (value.size() != rate.size()) {
    Fail("contact schedule: {} values but {} rates", value.size(), rate.size());
  }
  std::vector<bool> on(static_cast<size_t>(value.size()), false);
  bool state = false;
  for (Eigen::Index t = 0; t < value.size(); ++t) {
    if (state) {
      state = value[t] <= exit_value && rate[t] <= exit_rate;
    } else {
      state = value[t] <= enter_value && rate[t] <= enter_rate;
    }
    on[static_cast<size_t>(t)] = state;
  }
  return on;
}

std::vector<Segment> Segments(const std::vector<bool>& flags) {
  std::vector<Segment> out;
  const int n = static_cast<int>(flags.size());
  for (int t = 0; t < n;) {
    if (!flags[static_cast<size_t>(t)]) {
      ++t;
      continue;
    }
    Segment s{t, t};
    while (s.end < n && flags[static_cast<size_t>(s.end)]) ++s.end;
    out.push_back(s);
    t = s.end;
  }
  return out;
}

std::vector<bool> CleanFlags(std::vector<bool> flags, int min_on, int min_off) {
  std::vector<Segment> segments = Segments(flags);
  for (size_t i = 0; i + 1 < segments.size(); ++i) {
    const int gap = segments[i + 1].begin - segments[i].end;
    if (gap < min_off) {
      for (int t = segments[i].end; t < segments[i + 1].begin; ++t) {
        flags[static_cast<size_t>(t)] = true;
      }
    }
  }
  for (const Segment& s : Segments(flags)) {
    if (s.size() >= min_on) continue;
    for (int t = s.begin; t < s.end; ++t) flags[static_cast<size_t>(t)] = false;
  }
  return flags;
}

double SmoothStep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

Eigen::MatrixXd BlendCorrections(const std::vector<Segment>& segments,
                                 const Eigen::MatrixXd& on_segments, int blend) {
  const int frames = static_cast<int>(on_segments.rows());
  const Eigen::Index dims = on_segments.cols();
  blend = std::max(blend, 1);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(frames, dims);
  for (const Segment& s : segments) {
    if (s.begin < 0 || s.end > frames || s.begin >= s.end) {
      Fail("contact schedule: segment [{}, {}) outside {} frames", s.begin, s.end, frames);
    }
    out.middleRows(s.begin, s.size()) = on_segments.middleRows(s.begin, s.size());
  }
  // Gaps: before the first segment, between segments, after the last.
  for (size_t i = 0; i <= segments.size(); ++i) {
    const int begin = i == 0 ? 0 : segments[i - 1].end;
    const int end = i == segments.size() ? frames : segments[i].begin;
    if (begin >= end) continue;
    const bool has_prev = i > 0, has_next = i < segments.size();
    const Eigen::VectorXd prev = has_prev ? Eigen::VectorXd(on_segments.row(begin - 1).transpose())
                                          : Eigen::VectorXd::Zero(dims);
    const Eigen::VectorXd next =
        has_next ? Eigen::VectorXd(on_segments.row(end).transpose()) : Eigen::VectorXd::Zero(dims);
    const int gap = end - begin;
    for (int t = begin; t < end; ++t) {
      const int k = t - begin;  // 0 .. gap-1
      double w_prev = 0.0, w_next = 0.0;
      if (has_prev && has_next && gap < 2 * blend) {
        const double s = SmoothStep((k + 1.0) / (gap + 1.0));
        w_prev = 1.0 - s;
        w_next = s;
      } else {
        if (has_prev) w_prev = 1.0 - SmoothStep((k + 1.0) / (blend + 1.0));
        if (has_next) w_next = SmoothStep((blend - (gap - 1 - k)) / (blend + 1.0));
      }
      out.row(t) = (w_prev * prev + w_next * next).transpose();
    }
  }
  return out;
}

FadeWeights SegmentFades(const std::vector<Segment>& segments, int frames, int blend) {
  FadeWeights out;
  const size_t n = static_cast<size_t>(std::max(frames, 0));
  out.prev.assign(n, -1);
  out.next.assign(n, -1);
  out.w_prev.assign(n, 0.0);
  out.w_next.assign(n, 0.0);
  for (size_t i = 0; i <= segments.size(); ++i) {
    if (i < segments.size()) {
      const Segment& s = segments[i];
      if (s.begin < 0 || s.end > frames || s.begin >= s.end) {
        Fail("contact schedule: segment [{}, {}) outside {} frames", s.begin, s.end, frames);
      }
      for (int t = s.begin; t < s.end; ++t) {
        out.prev[static_cast<size_t>(t)] = static_cast<int>(i);
        out.w_prev[static_cast<size_t>(t)] = 1.0;
      }
    }
    const int begin = i == 0 ? 0 : segments[i - 1].end;
    const int end = i == segments.size() ? frames : segments[i].begin;
    if (begin >= end) continue;
    const bool has_prev = i > 0, has_next = i < segments.size();
    const int gap = end - begin;
    const int b = std::max(1, std::min(blend, (has_prev && has_next) ? gap / 2 : gap));
    for (int t = begin; t < end; ++t) {
      const size_t u = static_cast<size_t>(t);
      const int k = t - begin;  // 0 .. gap-1
      if (has_prev) {
        out.prev[u] = static_cast<int>(i) - 1;
        out.w_prev[u] = 1.0 - SmoothStep((k + 1.0) / (b + 1.0));
      }
      if (has_next) {
        out.next[u] = static_cast<int>(i);
        out.w_next[u] = SmoothStep((b - (gap - 1 - k)) / (b + 1.0));
      }
    }
  }
  return out;
}

}  // namespace dart::filter

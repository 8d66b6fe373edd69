// Contact schedules of the dynamics filter: per-frame on/off flags with hysteresis and minimum
// durations, their segments, and corrections that hold inside a segment and fade smoothly to
// the neighbouring segments' corrections outside (so a cleaned foot or hand never jumps).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace dart::filter {

// A half-open frame range [begin, end).
struct Segment {
  int begin = 0;
  int end = 0;
  int size() const { return end - begin; }
};

// Hysteresis on two signals: a frame switches on when value <= enter_value and rate <=
// enter_rate, and stays on while value <= exit_value and rate <= exit_rate.
std::vector<bool> HysteresisFlags(const Eigen::VectorXd& value, const Eigen::VectorXd& rate,
                                  double enter_value, double exit_value, double enter_rate,
                                  double exit_rate);

// Removes flicker: off-gaps shorter than min_off frames between two on-segments are filled
// (min_off = 0: none), then on-segments shorter than min_on frames are cleared.
std::vector<bool> CleanFlags(std::vector<bool> flags, int min_on, int min_off);

// The on-segments, in order.
std::vector<Segment> Segments(const std::vector<bool>& flags);

// Smoothstep 3 s^2 - 2 s^3 of s clamped to [0, 1].
double SmoothStep(double s);

// Per-frame corrections (T x D) from corrections given on the segment frames (other rows of
// `on_segments` are ignored): inside a segment the row as given; in a gap after segment A and
// before segment B, A's last row fades out over the first `blend` gap frames and B's first row
// fades in over the last `blend` gap frames (a gap shorter than 2 blend goes from A to B in one
// smooth step). Before the first and after the last segment the missing side counts as zero.
Eigen::MatrixXd BlendCorrections(const std::vector<Segment>& segments,
                                 const Eigen::MatrixXd& on_segments, int blend);

// Per-frame fade weights of the neighbouring segments (pose blending): frame t lies in segment
// prev[t] (weight 1, next[t] = -1) or in a gap after segment prev[t] (-1: none) and before
// segment next[t] (-1: none). In a gap, w_prev fades from 1 to 0 over its first b frames and
// w_next from 0 to 1 over its last b frames, b = min(blend, gap / 2) (at least 1): they never
// overlap, so a gap's middle frames have both weights 0, and both have zero slope at the
// segment ends (smoothstep).
struct FadeWeights {
  std::vector<int> prev, next;
  std::vector<double> w_prev, w_next;
};
FadeWeights SegmentFades(const std::vector<Segment>& segments, int frames, int blend);

}  // namespace dart::filter

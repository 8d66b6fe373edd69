// Where training episodes start (dart::policy_train::StartSampler): uniform over clips and start
// frames, and BeyondMimic's adaptive draw, which sends the starts to the bins where episodes
// failed (in proportion to the failures' EMA plus a uniform share) and forgets at the EMA's rate.
#include "dart/policy_train/start_sampler.h"

#include <gtest/gtest.h>

#include <numeric>

#include "dart/test_support/expect_error.h"

namespace dart::policy_train {
namespace {

StartSamplingOptions Adaptive(double alpha) {
  StartSamplingOptions o;
  o.adaptive = true;
  o.alpha = alpha;
  return o;
}

// Fractions of `n` draws per clip, and of the draws in clip 1's bins [lo, hi].
std::array<double, 3> Draw(const StartSampler& s, int n, int lo, int hi) {
  std::mt19937_64 rng(5);
  std::array<double, 3> f{};
  for (int i = 0; i < n; ++i) {
    const EpisodeStart e = s.Sample(rng);
    EXPECT_GE(e.frame, 0);
    EXPECT_LE(e.frame, e.clip == 0 ? 98 : 298);
    f[static_cast<size_t>(e.clip)] += 1.0 / n;
    if (e.clip == 1 && s.Bin(1, e.frame) >= lo && s.Bin(1, e.frame) <= hi) f[2] += 1.0 / n;
  }
  return f;
}

TEST(StartSampler, AShareOfTheStartsAtTheFirstFrame) {
  // share 1: every start at frame 0, the clips uniform; 0.5: about half at frame 0 (the rest
  // uniform over 99 and 299 start frames, so frame 0 from them is rare), with either draw.
  for (const bool adaptive : {false, true}) {
    StartSamplingOptions o = Adaptive(1.0);
    o.adaptive = adaptive;
    o.first_frame_share = 1.0;
    const StartSampler all({100, 300}, o);
    std::mt19937_64 rng(3);
    int clip1 = 0;
    for (int i = 0; i < 2000; ++i) {
      const EpisodeStart e = all.Sample(rng);
      EXPECT_EQ(e.frame, 0);
      clip1 += e.clip;
    }
    EXPECT_NEAR(clip1 / 2000.0, 0.5, 0.05);
    o.first_frame_share = 0.5;
    const StartSampler half({100, 300}, o);
    int first = 0;
    for (int i = 0; i < 4000; ++i) first += half.Sample(rng).frame == 0 ? 1 : 0;
    EXPECT_NEAR(first / 4000.0, 0.5 + 0.5 * (0.5 / 99 + 0.5 / 299), 0.03);  // binomial sd 0.008
  }
}

TEST(StartSampler, UniformOverClipsAndFramesUntilEpisodesFail) {
  for (const bool adaptive : {false, true}) {
    StartSamplingOptions o = Adaptive(1.0);
    o.adaptive = adaptive;
    const StartSampler s({100, 300}, o);
    EXPECT_EQ(s.bins(0), 3);  // 100 / 50 + 1
    EXPECT_EQ(s.bins(1), 7);
    const std::array<double, 3> f = Draw(s, 20000, 0, 2);
    // 1 / 2 per clip, 3 of clip 1's 7 bins (binomial sd 0.0035).
    EXPECT_NEAR(f[0], 0.5, 0.015) << adaptive;
    EXPECT_NEAR(f[2], 0.5 * 3 / 7, 0.015) << adaptive;
    EXPECT_NEAR(s.Concentration(), 1.0, 1e-12);
  }
}

TEST(StartSampler, FailuresDrawTheStartsIntoTheirBinAndTheEmaForgetsThem) {
  StartSampler s({100, 300}, Adaptive(0.5));
  EXPECT_EQ(s.Bin(1, 120), 2);  // 120 * 7 / 299
  EXPECT_EQ(s.Bin(1, 299), 6);  // the last frame (a failure there) in the last bin
  s.RecordFailure(1, 120);
  s.RecordFailure(1, 127);
  s.Step();  // f = 0.5 * 2 = 1 in clip 1's bin 2; each bin's uniform share 0.1 / (2 * bins)
  const double uniform = 0.1;  // 0.1 / (2 x 3) in each of clip 0's bins, 0.1 / (2 x 7) in clip 1's
  const double want = (1 + 0.1 / 14) / (1 + uniform);
  EXPECT_NEAR(s.Probabilities(1)[2], want, 1e-12);
  const std::vector<double> p0 = s.Probabilities(0), p1 = s.Probabilities(1);
  EXPECT_NEAR(
      std::accumulate(p0.begin(), p0.end(), 0.0) + std::accumulate(p1.begin(), p1.end(), 0.0), 1.0,
      1e-12);
  const std::array<double, 3> f = Draw(s, 20000, 2, 2);
  std::printf("after 2 failures: %.4f of the starts in their bin (p %.4f), x%.1f of uniform\n",
              f[2], want, s.Concentration());
  EXPECT_NEAR(f[2], want, 0.01);
  EXPECT_NEAR(s.Concentration(), want * 14, 1e-9);  // over the uniform 1 / (2 clips x 7 bins)
  // Steps without failures: the EMA halves each time.
  s.Step();
  s.Step();
  EXPECT_NEAR(s.Probabilities(1)[2], (0.25 + 0.1 / 14) / (0.25 + uniform), 1e-12);
}

TEST(StartSampler, OptionsAndBadClipsAreErrors) {
  const StartSamplingOptions o = StartSamplingOptions::FromConfig(
      Config::Parse("start_sampling: adaptive\nadaptive_alpha: 0.3\nadaptive_bin_frames: 25\n",
                    "t.yaml"),
      0.001);
  EXPECT_TRUE(o.adaptive);
  EXPECT_EQ(o.alpha, 0.3);
  EXPECT_EQ(o.bin_frames, 25);
  EXPECT_EQ(StartSamplingOptions::FromConfig(Config::Parse("", "t.yaml"), 0.2).alpha, 0.2);
  test_support::ExpectError(
      [] {
        StartSamplingOptions::FromConfig(Config::Parse("start_sampling: hard\n", "t.yaml"), 0);
      },
      {"start_sampling", "hard"});
  test_support::ExpectError([] { StartSampler({}, {}); }, {"no clips"});
  test_support::ExpectError([] { StartSampler({100, 1}, {}); }, {"1 frames"});
}

}  // namespace
}  // namespace dart::policy_train

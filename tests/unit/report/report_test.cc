// The report rebuilt from an archive alone: metrics against a hand-made archive whose answers are
// known, and the pixels of the coverage figure (a seed's star, a covered bin's colour, the
// dashed target, the hand-off's axes).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "dart/archive/archive.h"
#include "dart/archive/task_settings.h"
#include "dart/curriculum/curriculum.h"
#include "dart/report/archive_summary.h"
#include "dart/report/coverage_figure.h"
#include "dart/report/run_report.h"
#include "dart/report/time_figure.h"
#include "dart/tasks/task_registry.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/temp_dir.h"

namespace dart::report {
namespace {

using test_support::ExpectError;
constexpr int64_t kT0 = 1'700'000'000'000'000'000;  // ns
constexpr int64_t kHour = 3'600'000'000'000;

motion::Clip TinyClip() {
  motion::Clip c;
  c.fps = 50;
  c.root_pos = motion::RowMatrix::Zero(5, 3);
  c.root_quat = motion::RowMatrix::Zero(5, 4);
  c.root_quat.col(0).setOnes();
  c.joint_pos = motion::RowMatrix::Zero(5, 29);
  c.object_pos = motion::RowMatrix::Zero(5, 3);
  c.object_quat = c.root_quat;
  return c;
}

// A result (and elite when `elite`) of `task` at achieved goal g.
archive::Entry Record(const std::string& job, const std::string& task, std::vector<double> g,
                      const tasks::BinGrid& grid, int generation, int iteration, int64_t t,
                      const motion::Clip& clip, archive::EliteSource source, double fitness,
                      double obj) {
  archive::Entry e;
  archive::ResultRecord& r = e.result;
  r.job_id = job;
  r.task = task;
  r.tracker = "wbc";
  r.requested_goal = g;
  r.achieved_goal = g;
  r.generation = generation;
  r.iteration = iteration;
  r.created_ns = t;
  r.evaluated = source != archive::EliteSource::kImported;
  r.fitness = fitness;
  r.product = fitness;
  r.gate = 1;
  r.terms = {1, 1, 1, 1, 1, 1, obj};
  r.zone = generation == 0 ? std::nullopt : std::optional(curriculum::Zone::kExplore);
  e.source = source;
  e.rollout = &clip;
  const Eigen::Map<const Eigen::VectorXd> goal(g.data(), static_cast<Eigen::Index>(g.size()));
  if (grid.Contains(goal)) {
    r.bin = grid.BinIndex(goal);
    r.elite = true;
  } else {
    r.out_of_grid = true;
  }
  return e;
}

// Target bins with their centre within delta_ref (normalised) of one of the goals.
int64_t BruteCovered(const archive::TaskSettings& s, const std::vector<Eigen::VectorXd>& goals) {
  const tasks::BinGrid grid = s.Grid();
  int64_t n = 0;
  for (int64_t b = 0; b < grid.NumBins(); ++b) {
    const Eigen::VectorXd c = grid.Centre(b);
    if (!s.target.Contains(c)) continue;
    for (const auto& g : goals) {
      if ((grid.Normalise(c) - grid.Normalise(g)).norm() < s.curriculum.delta_ref) {
        ++n;
        break;
      }
    }
  }
  return n;
}

class PushRun : public ::testing::Test {
 protected:
  void SetUp() override {
    run_ = test_support::MakeTempDir("report_push");
    archive::Archive a = archive::Archive::Open(ArchivePath(run_));
    const auto task = tasks::LoadTask("push");
    settings_ = archive::TaskSettings::FromTask(
        *task, curriculum::CurriculumOptions::LoadDefault("push"), 0.002);
    settings_.target.min = Eigen::Vector2d(0.5, -1.0);  // a target smaller than the grid
    settings_.target.max = Eigen::Vector2d(2.0, 1.0);
    archive::StoreTaskSettings(a, settings_);
    const tasks::BinGrid grid = settings_.Grid();
    using archive::EliteSource;
    a.InsertBatch({
        Record("seed", "push", {1.0, 0.0}, grid, 0, 0, kT0, clip_, EliteSource::kImported, 0, 0),
        Record("g1", "push", {1.9, 0.5}, grid, 1, 0, kT0 + kHour / 2, clip_,
               EliteSource::kGenerated, 0.004, 0.8),
        Record("away", "push", {3.0, 0.0}, grid, 1, 0, kT0 + kHour / 2, clip_,
               EliteSource::kGenerated, 0.004, 0.8),
        Record("g2", "push", {0.0, -1.0}, grid, 2, 3, kT0 + kHour, clip_, EliteSource::kGenerated,
               0.006, 0.5),
    });
    goals_ = {Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(1.9, 0.5), Eigen::Vector2d(0.0, -1.0)};
  }

  std::filesystem::path run_;
  archive::TaskSettings settings_;
  motion::Clip clip_ = TinyClip();
  std::vector<Eigen::VectorXd> goals_;
};

TEST_F(PushRun, MetricsHoldTheKnownValues) {
  const ReportResult r = WriteRunReport(run_);
  for (const char* f : {"coverage.png", "coverage_over_time.png", "metrics.json", "summary.md"}) {
    EXPECT_TRUE(std::filesystem::exists(run_ / "report" / f)) << f;
  }
  const nlohmann::json m = r.metrics["tasks"]["push"];
  EXPECT_EQ(m["results"], 4);
  EXPECT_EQ(m["elites"], 3);
  EXPECT_EQ(m["results_out_of_grid"], 1);
  EXPECT_EQ(m["target_bins"], 75 * 100);  // x 0.5..2.0, y -1..1 at 0.02 m
  EXPECT_EQ(m["covered_bins"], BruteCovered(settings_, goals_));
  EXPECT_NEAR(m["coverage_pct"].get<double>(),
              100.0 * static_cast<double>(BruteCovered(settings_, goals_)) / 7500.0, 1e-12);
  EXPECT_EQ(m["occupied_bins"], 3);
  EXPECT_EQ(m["occupied_target_bins"], 2);  // (0, -1) lies outside the target
  // Fitness and stability over the two evaluated elites, x 1e-3 beside the paper's.
  EXPECT_NEAR(m["average_elite_fitness_e3"].get<double>(), 5.0, 1e-9);
  EXPECT_NEAR(m["object_stability"].get<double>(), 0.65, 1e-12);
  EXPECT_DOUBLE_EQ(m["paper_table1"]["average_elite_fitness_e3"].get<double>(), 3.28);
  EXPECT_TRUE(m["t20_h"].is_null());
  EXPECT_NEAR(m["hours"].get<double>(), 1.0, 1e-9);
  EXPECT_EQ(m["elites_per_source"]["imported"], 1);
  EXPECT_EQ(m["elites_per_source"]["generated"], 2);
  EXPECT_EQ(m["elites_per_zone"]["none"], 1);
  EXPECT_EQ(m["elites_per_zone"]["explore"], 2);
  EXPECT_EQ(m["settings_from"], "archive");
  EXPECT_EQ(m["iterations"], 3);
  // The same numbers in metrics.json and in dart archive show's summary.
  std::ifstream in(run_ / "report" / "metrics.json");
  EXPECT_EQ(nlohmann::json::parse(in), r.metrics);
  const nlohmann::json s = SummariseArchive(archive::Archive::Open(ArchivePath(run_)));
  EXPECT_EQ(s["tasks"]["push"]["covered_bins"], m["covered_bins"]);
  EXPECT_EQ(s["tasks"]["push"]["out_of_grid"], 1);
  const auto& z = s["tasks"]["push"]["zones"];
  EXPECT_EQ(z["refine"]["bins"].get<int64_t>() + z["explore"]["bins"].get<int64_t>() +
                z["frontier"]["bins"].get<int64_t>(),
            150 * 150);
  EXPECT_NEAR(z["refine"]["draws"].get<double>() + z["explore"]["draws"].get<double>() +
                  z["frontier"]["draws"].get<double>(),
              1.0, 1e-12);
  const std::string md = SummaryText(s);
  EXPECT_NE(md.find("push: 4 results"), std::string::npos) << md;
}

TEST_F(PushRun, CoverageFigurePixels) {
  const archive::Archive a = archive::Archive::Open(ArchivePath(run_));
  const CoverageHistory h = ReplayCoverage(a, "push");
  const CoverageFigure fig(h);
  ASSERT_EQ(fig.panels(), 3);  // generations 0, 1, 2
  const cv::Mat& img = fig.image();
  auto at = [&](cv::Point p) { return img.at<cv::Vec3b>(p.y, p.x); };
  const PanelLayout& last = fig.layout(2);
  const PanelLayout& first = fig.layout(0);
  // Equal metres per pixel: the 3 m x 3 m grid is square.
  EXPECT_EQ(last.plot.width, last.plot.height);
  // The seed's star, green, in every panel.
  for (int k = 0; k < 3; ++k) {
    const cv::Vec3b c = at(fig.layout(k).Pixel(goals_[0]));
    EXPECT_EQ(cv::Scalar(c[0], c[1], c[2]), CoverageFigure::SeedColour()) << "panel " << k;
  }
  // The bin of the generation-1 elite: rank 2 of 3 (viridis, mid), in panels 1 and 2 only.
  const cv::Vec3b mid = CoverageFigure::Colour(2, 3);
  EXPECT_EQ(at(last.Pixel(goals_[1])), mid);
  EXPECT_EQ(at(fig.layout(1).Pixel(goals_[1])), mid);
  EXPECT_EQ(at(first.Pixel(goals_[1])), cv::Vec3b(242, 242, 242));  // not yet covered
  // The generation-2 elite lies outside the target (x = 0 < 0.5): drawn (rank 3, yellow) but not
  // counted as coverage.
  EXPECT_EQ(at(last.Pixel(goals_[2])), CoverageFigure::Colour(3, 3));
  EXPECT_EQ(at(fig.layout(1).Pixel(goals_[2])), cv::Vec3b(242, 242, 242));
  // Viridis ends: purple first, yellow last.
  const cv::Vec3b purple = CoverageFigure::Colour(1, 3), yellow = CoverageFigure::Colour(3, 3);
  EXPECT_GT(purple[0], purple[1]);  // B > G
  EXPECT_GT(yellow[2], 200);        // R high
  EXPECT_GT(yellow[1], 200);        // G high
  EXPECT_LT(yellow[0], 60);         // B low
  // The dashed target edge at x = 0.5: dark dashes with gaps along it.
  int dark = 0, light = 0;
  for (double y = -0.9; y < 0.9; y += 0.01) {
    const cv::Vec3b c = at(last.Pixel(Eigen::Vector2d(0.5, y)));
    (c[0] < 100 ? dark : light) += 1;
  }
  EXPECT_GT(dark, 40);
  EXPECT_GT(light, 20);
  // The written PNG is the same picture.
  const cv::Mat png = cv::imread((run_ / "report" / "coverage.png").string());
  if (!png.empty()) {
    EXPECT_EQ(cv::norm(png, img, cv::NORM_INF), 0.0);
  }
  WriteRunReport(run_);
  const cv::Mat again = cv::imread((run_ / "report" / "coverage.png").string());
  ASSERT_FALSE(again.empty());
  EXPECT_EQ(cv::norm(again, img, cv::NORM_INF), 0.0);
}

TEST(Report, HandOffIsDrawnDistanceAcrossHeightUp) {
  const auto run = test_support::MakeTempDir("report_handoff");
  archive::Archive a = archive::Archive::Open(ArchivePath(run));
  const auto task = tasks::LoadTask("handoff");
  const archive::TaskSettings s = archive::TaskSettings::FromTask(
      *task, curriculum::CurriculumOptions::LoadDefault("handoff"), 0.3);
  archive::StoreTaskSettings(a, s);
  const motion::Clip clip = TinyClip();
  a.InsertBatch({Record("high_near", "handoff", {1.2, 0.3}, s.Grid(), 0, 0, kT0, clip,
                        archive::EliteSource::kSeed, 0.5, 0.9),
                 Record("low_far", "handoff", {0.8, 0.5}, s.Grid(), 0, 0, kT0 + 1, clip,
                        archive::EliteSource::kGenerated, 0.4, 0.8)});
  const CoverageFigure fig(ReplayCoverage(a, "handoff"));
  const PanelLayout& L = fig.layout(0);
  EXPECT_EQ(L.horizontal_axis, 1);  // distance across
  EXPECT_EQ(L.vertical_axis, 0);    // height up
  EXPECT_NEAR(static_cast<double>(L.plot.height) / L.plot.width, 0.6 / 0.3, 0.01);
  const cv::Point high = L.Pixel(Eigen::Vector2d(1.2, 0.3)),
                  low = L.Pixel(Eigen::Vector2d(0.8, 0.5));
  EXPECT_LT(high.y, low.y);  // higher is up
  EXPECT_LT(high.x, low.x);  // nearer is left
  // 0.3 m of distance above the grid's 0.25 m edge; 1.2 m of height 0.1 m under the top.
  EXPECT_NEAR(high.x - L.plot.x, 0.05 * L.px_per_unit, 1.5);
  EXPECT_NEAR(high.y - L.plot.y, 0.1 * L.px_per_unit, 1.5);
  // The seed's star at the first, a covered bin of rank 2 of 2 (yellow) at the second.
  const cv::Vec3b star = fig.image().at<cv::Vec3b>(high.y, high.x);
  EXPECT_EQ(cv::Scalar(star[0], star[1], star[2]), CoverageFigure::SeedColour());
  EXPECT_EQ(fig.image().at<cv::Vec3b>(low.y, low.x), CoverageFigure::Colour(2, 2));
}

TEST(Report, TimesToCoverageLevels) {
  // A small target that a few elites cover: t20 / t50 / t80 at the elites that cross them.
  const auto run = test_support::MakeTempDir("report_times");
  archive::Archive a = archive::Archive::Open(ArchivePath(run));
  const auto task = tasks::LoadTask("push");
  archive::TaskSettings s = archive::TaskSettings::FromTask(
      *task, curriculum::CurriculumOptions::LoadDefault("push"), 0.002);
  s.target.min = Eigen::Vector2d(1.0, 0.0);
  s.target.max = Eigen::Vector2d(1.1, 0.1);  // 5 x 5 bins
  archive::StoreTaskSettings(a, s);
  const motion::Clip clip = TinyClip();
  std::vector<archive::Entry> batch;
  std::vector<Eigen::VectorXd> goals;
  std::vector<double> coverage;
  int i = 0;
  for (double x : {1.01, 1.05, 1.09}) {
    for (double y : {0.01, 0.05, 0.09}) {
      batch.push_back(Record(fmt::format("e{}", i), "push", {x, y}, s.Grid(), 1, i, kT0 + i * kHour,
                             clip, archive::EliteSource::kGenerated, 0.01, 1));
      goals.emplace_back(Eigen::Vector2d(x, y));
      coverage.push_back(static_cast<double>(BruteCovered(s, goals)) / 25.0);
      ++i;
    }
  }
  a.InsertBatch(batch);
  const CoverageHistory h = ReplayCoverage(a, "push");
  for (double level : {0.2, 0.5, 0.8}) {
    std::optional<double> want;
    for (size_t k = 0; k < coverage.size() && !want; ++k) {
      if (coverage[k] >= level) want = static_cast<double>(k);
    }
    ASSERT_EQ(h.HoursTo(level).has_value(), want.has_value()) << level;
    if (want) {
      EXPECT_NEAR(*h.HoursTo(level), *want, 1e-9) << level;
    }
  }
  EXPECT_NEAR(h.counts.Coverage(), coverage.back(), 1e-12);
  EXPECT_EQ(h.PerIteration().size(), 9u);
  const cv::Mat img = DrawCoverageOverTime(h);
  EXPECT_GT(img.cols, 800);
}

// The loop without physics: goals drawn by the curriculum, "achieved" with noise and kept with a
// probability that falls with the zone (refine 0.8, explore 0.5, frontier 0.05), over three
// generations of two iterations. Coverage grows every generation, every generation gets its
// panel, and the seeds' bins keep the earliest ranks. DART_REPORT_DEMO=DIR keeps the pictures
// there.
TEST(Report, SimulatedLoopGrowsCoverageGenerationByGeneration) {
  const auto run = test_support::MakeTempDir("report_loop");
  archive::Archive a = archive::Archive::Open(ArchivePath(run));
  const auto task = tasks::LoadTask("pick_place");
  const curriculum::CurriculumOptions opts =
      curriculum::CurriculumOptions::LoadDefault("pick_place");
  const archive::TaskSettings s = archive::TaskSettings::FromTask(*task, opts, 0.001);
  archive::StoreTaskSettings(a, s);
  const tasks::BinGrid grid = s.Grid();
  curriculum::Curriculum cur(*task, opts);
  const motion::Clip clip = TinyClip();
  std::vector<archive::Entry> seeds;
  int job = 0;
  for (auto g :
       std::vector<std::vector<double>>{{0.94, 0.34}, {1.15, -0.67}, {1.64, 0.29}, {1.93, -0.52}}) {
    seeds.push_back(Record(fmt::format("j{}", job++), "pick_place", g, grid, 0, 0, kT0, clip,
                           archive::EliteSource::kSeed, 0.2, 0.9));
    cur.AddElite(Eigen::Vector2d(g[0], g[1]));
  }
  a.InsertBatch(seeds);
  std::mt19937_64 rng(21);
  std::normal_distribution<double> noise(0.0, 0.15);
  std::uniform_real_distribution<double> unit(0, 1);
  int64_t t = kT0;
  for (int gen = 1; gen <= 3; ++gen) {
    for (int it = 0; it < 2; ++it) {
      std::vector<archive::Entry> batch;
      for (const curriculum::SampledGoal& g : cur.Sample(400, rng)) {
        const double keep = g.zone == curriculum::Zone::kRefine    ? 0.8
                            : g.zone == curriculum::Zone::kExplore ? 0.5
                                                                   : 0.05;
        t += kHour / 400;
        std::vector<double> achieved = {g.goal[0] + noise(rng), g.goal[1] + noise(rng)};
        archive::Entry e = Record(fmt::format("j{}", job++), "pick_place", achieved, grid, gen, it,
                                  t, clip, archive::EliteSource::kGenerated, 0.005, 0.7);
        e.result.zone = g.zone;
        if (unit(rng) > keep) e.result.elite = false;  // a rejected rollout: recorded, no elite
        if (e.result.elite) cur.AddElite(Eigen::Vector2d(achieved[0], achieved[1]));
        batch.push_back(e);
      }
      a.InsertBatch(batch);
    }
  }
  const CoverageHistory h = ReplayCoverage(a, "pick_place");
  EXPECT_EQ(h.counts.covered_bins, cur.counts().covered_bins);  // the replay is the live field
  EXPECT_EQ(h.generations, (std::vector<int>{0, 1, 2, 3}));
  double last = 0;
  for (int g : h.generations) {
    EXPECT_GT(h.CoverageAfterGeneration(g), last) << g;
    last = h.CoverageAfterGeneration(g);
  }
  const CoverageFigure fig(h);
  EXPECT_EQ(fig.panels(), 4);
  // The seeds' bins keep the earliest ranks (1-4: purple end of the scale; drawn under their
  // stars).
  for (const Eigen::VectorXd& seed : h.seeds) {
    const int64_t rank = h.first_rank[static_cast<size_t>(grid.BinIndex(seed))];
    EXPECT_GE(rank, 1);
    EXPECT_LE(rank, 4);
  }
  EXPECT_EQ(h.seeds.size(), 4u);
  const ReportResult r = WriteRunReport(run);
  const nlohmann::json m = r.metrics["tasks"]["pick_place"];
  EXPECT_EQ(m["elites"], h.elites);
  EXPECT_GT(m["elites_per_zone"]["explore"].get<int>(),
            m["elites_per_zone"]["frontier"].get<int>());
  if (const char* keep = std::getenv("DART_REPORT_DEMO")) {
    for (const auto& f : r.files) {
      std::filesystem::copy_file(f, std::filesystem::path(keep) / f.filename(),
                                 std::filesystem::copy_options::overwrite_existing);
    }
  }
}

TEST(Report, Errors) {
  const auto run = test_support::MakeTempDir("report_errors");
  ExpectError([&] { WriteRunReport(run); }, {"no archive", "archive.sqlite"});
  archive::Archive::Open(ArchivePath(run));
  ExpectError([&] { WriteRunReport(run); }, {"no results yet"});
}

TEST(Report, FourPickAndPlaceSeedsCoverAboutOnePerMille) {
  const auto run = test_support::MakeTempDir("report_pp");
  archive::Archive a = archive::Archive::Open(ArchivePath(run));
  const auto task = tasks::LoadTask("pick_place");
  const archive::TaskSettings s = archive::TaskSettings::FromTask(
      *task, curriculum::CurriculumOptions::LoadDefault("pick_place"), 0.002);
  archive::StoreTaskSettings(a, s);
  const motion::Clip clip = TinyClip();
  std::vector<archive::Entry> seeds;
  int i = 0;
  for (auto g :
       std::vector<std::vector<double>>{{0.94, 0.34}, {1.15, -0.67}, {1.64, 0.29}, {1.93, -0.52}}) {
    seeds.push_back(Record(fmt::format("s{}", i++), "pick_place", g, s.Grid(), 0, 0, kT0, clip,
                           archive::EliteSource::kSeed, 0.2, 0.9));
  }
  a.InsertBatch(seeds);
  const nlohmann::json m = WriteRunReport(run).metrics["tasks"]["pick_place"];
  EXPECT_NEAR(m["coverage_pct"].get<double>(), 0.126, 0.015);  // the paper: 0.1 %
  EXPECT_EQ(m["occupied_bins"], 4);
  EXPECT_EQ(m["bins"], 120000);
  const CoverageFigure fig(ReplayCoverage(a, "pick_place"));
  EXPECT_EQ(fig.layout(0).plot.width, 460);   // 8 m across
  EXPECT_EQ(fig.layout(0).plot.height, 345);  // 6 m up
}

}  // namespace
}  // namespace dart::report

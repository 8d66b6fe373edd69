// The archive service's keeper on a real SQLite file: results in through the wire format, the
// elite rule with relabelling, idempotent by job id (a duplicate names the stored result's
// worker), error rows for what cannot be kept as sent, goal draws that are a function of the
// seed and the elites, the orchestrator's state, and all of it again after reopening the file.
#include <gtest/gtest.h>

#include <cmath>

#include "dart/archive_service/archive_keeper.h"
#include "dart/test_support/synthetic_clip.h"
#include "dart/test_support/temp_dir.h"
#include "dart/wire/result_message.h"

namespace dart::archive_service {
namespace {

motion::Clip Carry(double dx, double dy) { return test_support::CarryClip(dx, dy, 60); }

wire::ResultWithClips Result(const std::string& job, double fitness, double dx, double dy,
                             bool with_clips = true, const std::string& worker = "w0") {
  archive::ResultRecord r;
  r.job_id = job;
  r.worker = worker;
  r.task = "pick_place";
  r.tracker = "wbc";
  r.requested_goal = {dx + 0.1, dy};
  r.achieved_goal = {dx, dy};
  r.zone = curriculum::Zone::kExplore;
  r.fitness = r.product = fitness;
  r.gate = 1;
  r.terms.fill(0.9);
  r.tracked_s = r.clip_s = 1.18;
  r.generation = 0;
  r.iteration = 1;
  // Through the wire format, as the service receives it.
  const motion::Clip clip = Carry(dx, dy);
  return wire::FromMessage(wire::ToMessage(r, archive::EliteSource::kGenerated,
                                           with_clips ? &clip : nullptr,
                                           with_clips ? &clip : nullptr));
}

KeeperOptions Options(const std::filesystem::path& dir) {
  KeeperOptions o;
  o.archive = dir / "archive.sqlite";
  return o;
}

TEST(ArchiveKeeper, IngestsWithTheEliteRuleOncePerJob) {
  const auto dir = test_support::MakeTempDir("keeper_ingest");
  ArchiveKeeper keeper(Options(dir));
  const auto out = keeper.Ingest({Result("j1", 0.2, 1.0, -0.5), Result("j2", 1e-4, 2.0, 0.0),
                                  Result("j3", 0.3, 1.5, 0.5, /*with_clips=*/false),
                                  Result("j4", 0.3, 9.0, 0.0)});
  ASSERT_EQ(out.size(), 4u);
  EXPECT_TRUE(out[0].inserted && out[0].elite);
  EXPECT_GE(out[0].elite_id, 0);
  EXPECT_TRUE(out[1].inserted);
  EXPECT_FALSE(out[1].elite);  // fitness 1e-4 < tau_f 1e-3
  EXPECT_FALSE(out[2].elite);  // no rollout came with it: a result, not an elite
  EXPECT_FALSE(out[3].elite);  // x = 9 m left the grid
  for (const auto& o : out) EXPECT_EQ(o.stored_worker, "w0");
  // The same job again, from another worker: nothing changes; the ack names the stored one.
  const auto again = keeper.Ingest({Result("j1", 0.9, 3.0, 1.0, true, "w7")});
  EXPECT_FALSE(again[0].inserted);
  EXPECT_TRUE(again[0].elite);
  EXPECT_EQ(again[0].stored_worker, "w0");
  EXPECT_EQ(again[0].result_id, out[0].result_id);
  const TaskStats s = keeper.Stats("pick_place");
  EXPECT_EQ(s.results, 4);
  EXPECT_EQ(s.elites, 1);
  EXPECT_EQ(s.out_of_grid, 1);
  EXPECT_EQ(s.counts.elites, 1);
  EXPECT_GT(s.counts.covered_bins, 0);
}

TEST(ArchiveKeeper, WhatCannotBeKeptAsSentIsAnErrorRow) {
  const auto dir = test_support::MakeTempDir("keeper_errors");
  ArchiveKeeper keeper(Options(dir));
  wire::ResultWithClips unknown = Result("u1", 0.2, 1.0, 0.0);
  unknown.record.task = "juggle";
  wire::ResultWithClips wrong_dims = Result("u2", 0.2, 1.0, 0.0);
  wrong_dims.record.achieved_goal = {1.0, 0.0, 3.0};
  const auto out = keeper.Ingest({unknown, wrong_dims, Result("u3", 0.2, 1.0, 0.0)});
  EXPECT_TRUE(out[0].inserted);
  EXPECT_NE(out[0].error.find("juggle"), std::string::npos) << out[0].error;
  EXPECT_NE(out[1].error.find("3 values"), std::string::npos) << out[1].error;
  EXPECT_TRUE(out[2].elite);  // the good one in the same batch is kept
  const auto stored = keeper.archive().Result("u2");
  ASSERT_TRUE(stored.has_value());
  EXPECT_NE(stored->error.find("archive:"), std::string::npos);
  EXPECT_FALSE(stored->elite);
}

TEST(ArchiveKeeper, DrawsAreAFunctionOfTheSeedAndTheElites) {
  const auto dir = test_support::MakeTempDir("keeper_draws");
  ArchiveKeeper keeper(Options(dir));
  keeper.Ingest({Result("a", 0.2, 1.0, -0.5), Result("b", 0.2, 0.5, 0.5)});
  const auto g1 = keeper.Sample("pick_place", 50, 7);
  const auto g2 = keeper.Sample("pick_place", 50, 7);
  const auto g3 = keeper.Sample("pick_place", 50, 8);
  ASSERT_EQ(g1.size(), 50u);
  int explore = 0;
  for (size_t i = 0; i < g1.size(); ++i) {
    EXPECT_EQ(g1[i].goal, g2[i].goal);
    EXPECT_EQ(g1[i].bin, g2[i].bin);
    explore += g1[i].zone == curriculum::Zone::kExplore;
  }
  EXPECT_GT(explore, 25);  // the explore zone has the highest weight
  EXPECT_NE(g1[0].goal, g3[0].goal);
  // The same archive reopened (a restarted service) draws the same goals.
  keeper.SetPipelineState("run", R"({"epoch":2})");
  ArchiveKeeper reopened(Options(dir));
  const auto g4 = reopened.Sample("pick_place", 50, 7);
  for (size_t i = 0; i < g1.size(); ++i) EXPECT_EQ(g1[i].goal, g4[i].goal);
  EXPECT_EQ(reopened.PipelineState("run"), R"({"epoch":2})");
  EXPECT_EQ(reopened.PipelineState("other"), "");
  EXPECT_EQ(reopened.Stats("pick_place").elites, 2);
}

TEST(ArchiveKeeper, DeterministicModeDrawsTheSameWhateverTheArrivalOrder) {
  KeeperOptions a = Options(test_support::MakeTempDir("keeper_det_a"));
  KeeperOptions b = Options(test_support::MakeTempDir("keeper_det_b"));
  a.deterministic = b.deterministic = true;
  ArchiveKeeper ka(a), kb(b);
  const std::vector<std::tuple<std::string, double, double>> elites = {
      {"e1", 1.0, -0.5}, {"e2", 0.5, 0.5}, {"e3", -1.0, 0.2}, {"e4", 2.0, -1.0}};
  for (const auto& [id, x, y] : elites) ka.Ingest({Result(id, 0.2, x, y)});
  for (auto it = elites.rbegin(); it != elites.rend(); ++it) {
    kb.Ingest({Result(std::get<0>(*it), 0.2, std::get<1>(*it), std::get<2>(*it))});
  }
  const auto ga = ka.Sample("pick_place", 40, 3), gb = kb.Sample("pick_place", 40, 3);
  for (size_t i = 0; i < ga.size(); ++i) EXPECT_EQ(ga[i].goal, gb[i].goal) << i;
}

}  // namespace
}  // namespace dart::archive_service

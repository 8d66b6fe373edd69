// A network that fails: the loop on three "hosts" (multihost_fixture.h). While the generator
// makes iteration 0's candidates, eval-b's link is taken down (`ip link set ... down`) for 12 s,
// longer than the participants' 10 s lease and the dispatcher's worker lease (8 s here). The
// dispatcher still counts eval-b as alive when the candidates come, so one job is assigned to a
// worker that cannot hear it; when eval-b's lease runs out the job is reassigned and finishes on
// eval-a; nothing is lost or counted twice; when the link is back, eval-b rejoins the pool (the
// dispatcher hears it again) and takes jobs of a later iteration (five iterations here).
//
// Why not cut while eval-b runs a job: a job may last well under a second on a fast machine and
// the pipeline state comes once a second, so the cut missed the job or came after its result
// (CI failed so, 2026-12-24); the generation phase lasts seconds and its start is published.
#include "multihost_fixture.h"

namespace dart::multihost_test {
namespace {

TEST_F(MultiHost, LinkCutJobsReassignedAndHostRejoins) {
  ChildProcess& main = Launch("main", {"head", "eval-a", "eval-b"},
                              {"loop.iterations=5", "dispatcher.worker_lease_s=8"});
  const bool generating = WaitForView(
      [](const PipelineView& v) {
        const auto* w = Worker(v, "ci/evaluator-1");
        return v.state && v.state->phase() == PipelinePhase::PHASE_GENERATING &&
               v.state->iteration() == 0 && w != nullptr && w->alive() && w->in_flight() == 0;
      },
      seconds(600));
  ASSERT_TRUE(generating) << Logs();

  const auto cut = Clock::now();
  ASSERT_TRUE(cluster_->SetLink("eval-b", false));
  const bool lost = WaitForView(
      [](const PipelineView& v) {
        const auto* w = Worker(v, "ci/evaluator-1");
        return w != nullptr && !w->alive();
      },
      seconds(20));
  const double lost_after = Since(cut);
  EXPECT_TRUE(lost) << Logs();
  while (Since(cut) < 12.0) std::this_thread::sleep_for(milliseconds(100));
  ASSERT_TRUE(cluster_->SetLink("eval-b", true));
  const auto restored = Clock::now();
  uint32_t iteration_at_rejoin = 0;
  const bool rejoined = WaitForView(
      [&](const PipelineView& v) {
        const auto* w = Worker(v, "ci/evaluator-1");
        if (w == nullptr || !w->alive()) return false;
        iteration_at_rejoin = v.state->iteration();
        return true;
      },
      seconds(90));
  const double rejoin_after = Since(restored);
  EXPECT_TRUE(rejoined) << Logs();
  std::printf(
      "link cut: eval-b lost after %.1f s, link down %.1f s, rejoined %.1f s after the "
      "link came back (iteration %u)\n",
      lost_after, std::chrono::duration<double>(restored - cut).count(), rejoin_after,
      iteration_at_rejoin);

  EXPECT_EQ(main.Wait(seconds(800)), 0) << Logs();
  const auto per_job = ResultsPerJob();
  ExpectEveryJobOnce(per_job, 5);
  int reassigned = 0, b_later = 0;
  for (const auto& [id, results] : per_job) {
    if (results.empty()) continue;
    if (results[0].attempt > 0) {
      ++reassigned;
      EXPECT_EQ(results[0].worker, "ci/evaluator-0") << id;
    }
    // eval-b's results in the iterations dispatched after it rejoined.
    for (uint32_t i = iteration_at_rejoin + 1; i < 5; ++i) {
      b_later +=
          results[0].worker == "ci/evaluator-1" && id.rfind(fmt::format("ci/g0/i{}/", i), 0) == 0;
    }
  }
  std::printf("jobs %zu, reassigned %d, eval-b's results after its rejoin: %d\n", per_job.size(),
              reassigned, b_later);
  EXPECT_GE(reassigned, 1);
  ASSERT_LT(iteration_at_rejoin, 4u) << "rejoined too late to take part in a later iteration";
  EXPECT_GE(b_later, 1);
  const std::string log = Logs();
  for (int i = 0; i < 5; ++i) {
    const std::string line =
        fmt::format("generation 0 iteration {}: 4 jobs, 4 retired, 0 failed, ", i);
    EXPECT_NE(log.find(line), std::string::npos) << line << "\n" << log;
  }
}

}  // namespace
}  // namespace dart::multihost_test

// The archive on a real SQLite file: pragmas, idempotent inserts, the queries of the loop, the
// schema's migration path, the elite rule, and what an elite costs on disk.
#include "dart/archive/archive.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>

#include "archive_test_util.h"
#include "dart/archive/elite_rule.h"
#include "dart/tasks/task_registry.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/temp_dir.h"

namespace dart::archive {
namespace {

using test_support::ExpectError;
using testing::Result;
using testing::SmoothClip;

std::filesystem::path NewFile(const std::string& tag) {
  return test_support::MakeTempDir("archive_" + tag) / "archive.sqlite";
}

// A pragma as another connection sees it (the file's own settings).
std::string Pragma(const std::filesystem::path& file, const std::string& pragma) {
  sqlite3* db = nullptr;
  sqlite3_open(file.c_str(), &db);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, ("PRAGMA " + pragma).c_str(), -1, &s, nullptr);
  std::string out;
  if (sqlite3_step(s) == SQLITE_ROW) out = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
  sqlite3_finalize(s);
  sqlite3_close(db);
  return out;
}

Entry Elite(const std::string& job, const motion::Clip& rollout, const motion::Clip* reference,
            int64_t bin, int generation = 1, int iteration = 0) {
  Entry e;
  e.result = Result(job);
  e.result.elite = true;
  e.result.bin = bin;
  e.result.generation = generation;
  e.result.iteration = iteration;
  e.result.zone = curriculum::Zone::kExplore;
  e.rollout = &rollout;
  e.reference = reference;
  return e;
}

TEST(Archive, CreatesAWalFileWithItsSchema) {
  const auto file = NewFile("create");
  {
    Archive a = Archive::Open(file);
    EXPECT_EQ(a.schema_version(), kSchemaVersion);
    EXPECT_EQ(a.IntegrityCheck(), "ok");
  }
  EXPECT_EQ(Pragma(file, "journal_mode"), "wal");
  EXPECT_EQ(Pragma(file, "user_version"), std::to_string(kSchemaVersion));
  // Reopening migrates nothing and keeps the data.
  Archive a = Archive::Open(file);
  a.SetMeta("task:push", "{}");
  EXPECT_EQ(Archive::Open(file).GetMeta("task:push"), "{}");
  EXPECT_FALSE(a.GetMeta("nothing").has_value());
}

TEST(Archive, SameJobTwiceChangesNothing) {
  Archive a = Archive::Open(NewFile("idempotent"));
  const motion::Clip roll = SmoothClip(120), ref = SmoothClip(120, 0.1);
  const InsertOutcome first = a.Insert(Elite("job-1", roll, &ref, 450));
  EXPECT_TRUE(first.inserted);
  EXPECT_GE(first.elite_id, 1);
  // The same id again, even with other content (a reassigned job's late twin): ignored.
  Entry twin = Elite("job-1", roll, &ref, 451);
  twin.result.fitness = 0.9;
  const InsertOutcome second = a.Insert(twin);
  EXPECT_FALSE(second.inserted);
  EXPECT_EQ(second.result_id, first.result_id);
  EXPECT_EQ(second.elite_id, -1);
  ASSERT_EQ(a.Results().size(), 1u);
  EXPECT_DOUBLE_EQ(a.Results()[0].fitness, 0.01);
  ASSERT_EQ(a.Elites().size(), 1u);
  EXPECT_EQ(a.Elites()[0].bin, 450);
  // Within one batch as well.
  const auto outs = a.InsertBatch({Elite("job-2", roll, &ref, 3), Elite("job-2", roll, &ref, 3)});
  EXPECT_TRUE(outs[0].inserted);
  EXPECT_FALSE(outs[1].inserted);
  EXPECT_EQ(a.Elites().size(), 2u);
}

TEST(Archive, ResultsKeepEveryField) {
  Archive a = Archive::Open(NewFile("fields"));
  ResultRecord r = Result("j");
  r.attempt = 2;
  r.zone = curriculum::Zone::kFrontier;
  r.bin = 77;
  r.fell = true;
  r.fall_reason = "anchor_z_error";
  r.error = "";
  r.generation = 3;
  r.iteration = 7;
  r.generator_version = 12;
  r.tracker_version = 4;
  r.created_ns = 1234567890123;
  a.Insert({r});
  const ResultRecord back = a.Results()[0];
  EXPECT_EQ(back.job_id, "j");
  EXPECT_EQ(back.attempt, 2);
  EXPECT_EQ(back.worker, "eval-1");
  EXPECT_EQ(back.requested_goal, r.requested_goal);
  EXPECT_EQ(back.achieved_goal, r.achieved_goal);
  EXPECT_EQ(back.zone, curriculum::Zone::kFrontier);
  EXPECT_EQ(back.bin, 77);
  EXPECT_EQ(back.terms, r.terms);
  EXPECT_TRUE(back.fell);
  EXPECT_EQ(back.fall_reason, "anchor_z_error");
  EXPECT_EQ(back.generation, 3);
  EXPECT_EQ(back.iteration, 7);
  EXPECT_EQ(back.generator_version, 12);
  EXPECT_EQ(back.tracker_version, 4);
  EXPECT_EQ(back.created_ns, 1234567890123);
  EXPECT_TRUE(a.HasResult("j"));
  EXPECT_FALSE(a.HasResult("k"));
}

TEST(Archive, ElitesKeepTheirClips) {
  Archive a = Archive::Open(NewFile("clips"));
  const motion::Clip roll = SmoothClip(200, 0.2), ref = SmoothClip(210, 0.5);
  const InsertOutcome o = a.Insert(Elite("e", roll, &ref, 5));
  const EliteClips c = a.LoadClips(o.elite_id);
  EXPECT_TRUE(c.has_reference);
  EXPECT_EQ(c.rollout.frames(), 200);
  EXPECT_EQ(c.reference.frames(), 210);
  EXPECT_NEAR(c.rollout.joint_pos(100, 3), roll.joint_pos(100, 3), 1e-6);
  // An imported clip is its own reference.
  Entry imported = Elite("i", roll, nullptr, 6);
  imported.source = EliteSource::kImported;
  imported.result.evaluated = false;
  const InsertOutcome oi = a.Insert(imported);
  const EliteClips ci = a.LoadClips(oi.elite_id);
  EXPECT_FALSE(ci.has_reference);
  EXPECT_EQ(ci.reference.frames(), 200);
  EliteFilter imports = EliteFilter::Task("pick_place");
  imports.source = EliteSource::kImported;
  const auto rows = a.Elites(imports);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_FALSE(rows[0].evaluated);
  EXPECT_EQ(rows[0].reference_bytes, 0);
  ExpectError([&] { a.LoadClips(99); }, {"no elite 99"});
}

TEST(Archive, BadElitesAreRefusedBeforeAnyWrite) {
  Archive a = Archive::Open(NewFile("bad"));
  const motion::Clip roll = SmoothClip(20);
  Entry no_bin = Elite("a", roll, nullptr, -1);
  ExpectError([&] { a.Insert(no_bin); }, {"result a", "no bin"});
  Entry no_clip = Elite("b", roll, nullptr, 3);
  no_clip.rollout = nullptr;
  ExpectError([&] { a.Insert(no_clip); }, {"elite b", "rollout"});
  Entry fell = Elite("c", roll, nullptr, 3);
  fell.result.fell = true;
  // A batch with one bad entry writes nothing.
  ExpectError([&] { a.InsertBatch({Elite("ok", roll, nullptr, 1), fell}); }, {"result c", "fell"});
  EXPECT_TRUE(a.Results().empty());
}

TEST(Archive, QueriesOfTheLoop) {
  Archive a = Archive::Open(NewFile("queries"));
  const motion::Clip roll = SmoothClip(30);
  std::vector<Entry> batch;
  // Seeds (generation 0), then generations 1 and 2 with two iterations each.
  Entry seed = Elite("seed-0", roll, nullptr, 10, 0, 0);
  seed.source = EliteSource::kSeed;
  seed.result.zone.reset();
  batch.push_back(seed);
  batch.push_back(Elite("g1-i0-a", roll, nullptr, 10, 1, 0));
  batch.push_back(Elite("g1-i0-b", roll, nullptr, 11, 1, 0));
  batch.back().result.fitness = 0.5;
  Entry miss;
  miss.result = Result("g1-i1-miss");
  miss.result.generation = 1;
  miss.result.iteration = 1;
  miss.result.fitness = 0.0001;
  batch.push_back(miss);
  batch.push_back(Elite("g2-i0-a", roll, nullptr, 12, 2, 0));
  batch.push_back(Elite("g2-i1-a", roll, nullptr, 10, 2, 1));
  batch.back().result.fitness = 0.7;
  Entry other = Elite("kick-1", roll, nullptr, 10, 1, 0);
  other.result.task = "kick";
  batch.push_back(other);
  a.InsertBatch(batch);

  EXPECT_EQ(a.Tasks(), (std::vector<std::string>{"kick", "pick_place"}));
  EliteFilter f = EliteFilter::Task("pick_place");
  EXPECT_EQ(a.Elites(f).size(), 5u);
  f.generation = 1;
  EXPECT_EQ(a.Elites(f).size(), 2u);
  f.generation.reset();
  f.source = EliteSource::kSeed;
  EXPECT_EQ(a.Elites(f).size(), 1u);

  const auto bins = a.Bins("pick_place");
  ASSERT_EQ(bins.size(), 3u);
  EXPECT_EQ(bins[0].bin, 10);
  EXPECT_EQ(bins[0].elites, 3);
  EXPECT_DOUBLE_EQ(bins[0].best_fitness, 0.7);

  const auto order = a.DiscoveryOrder("pick_place");
  ASSERT_EQ(order.size(), 3u);
  EXPECT_EQ(order[0].bin, 10);
  EXPECT_EQ(order[0].generation, 0);
  EXPECT_EQ(order[1].bin, 11);
  EXPECT_EQ(order[2].bin, 12);
  EXPECT_EQ(order[2].generation, 2);

  const auto it = a.Results(ResultFilter::Iteration("pick_place", 1, 1));
  ASSERT_EQ(it.size(), 1u);
  EXPECT_EQ(it[0].job_id, "g1-i1-miss");

  const ResumeState st = a.Resume();
  EXPECT_TRUE(st.any);
  EXPECT_EQ(st.results, 7);
  EXPECT_EQ(st.elites, 6);
  EXPECT_EQ(st.generation, 2);
  EXPECT_EQ(st.iteration, 1);
  EXPECT_EQ(st.job_ids_in_iteration, (std::vector<std::string>{"g2-i1-a"}));

  const TaskCounts c = a.Counts("pick_place");
  EXPECT_EQ(c.results, 6);
  EXPECT_EQ(c.elites, 5);
  EXPECT_EQ(c.elites_per_source.at("seed"), 1);
  EXPECT_EQ(c.elites_per_source.at("generated"), 4);
  EXPECT_EQ(c.elites_per_zone.at("none"), 1);
  EXPECT_EQ(c.elites_per_zone.at("explore"), 4);
  EXPECT_EQ(c.elites_per_generation.at(1), 2);
  EXPECT_DOUBLE_EQ(*c.best_fitness, 0.7);
  EXPECT_NEAR(*c.mean_elite_fitness, (0.01 + 0.01 + 0.5 + 0.01 + 0.7) / 5, 1e-12);
  EXPECT_NEAR(*c.mean_elite_obj, 0.7, 1e-12);
  EXPECT_FALSE(Archive::Open(NewFile("empty")).Resume().any);
}

TEST(Archive, MigrationPath) {
  const auto file = NewFile("migrate");
  const motion::Clip roll = SmoothClip(30);
  Archive::Open(file).Insert(Elite("old", roll, nullptr, 4));
  // A later version adds a step; the file is carried forward and keeps its rows.
  ArchiveOptions v2;
  v2.migrations = BuiltInMigrations();
  v2.migrations.push_back({2, "ALTER TABLE results ADD COLUMN note TEXT NOT NULL DEFAULT ''"});
  {
    Archive a = Archive::Open(file, v2);
    EXPECT_EQ(a.schema_version(), 2);
    EXPECT_EQ(a.Elites().size(), 1u);
    EXPECT_EQ(a.IntegrityCheck(), "ok");
  }
  // This dart (version 1) refuses the newer file instead of misreading it.
  ExpectError([&] { Archive::Open(file); },
              {file.string(), "schema version 2 is newer than this dart reads (1)"});
  // A failing step leaves the file at its old version.
  const auto other = NewFile("migrate_fail");
  Archive::Open(other);
  ArchiveOptions broken;
  broken.migrations = BuiltInMigrations();
  broken.migrations.push_back({2, "CREATE TABLE x (a); SELECT no_such_function()"});
  ExpectError([&] { Archive::Open(other, broken); }, {other.string()});
  EXPECT_EQ(Archive::Open(other).schema_version(), 1);
}

TEST(Archive, FilesThatAreNotArchives) {
  const auto dir = test_support::MakeTempDir("archive_not");
  std::ofstream(dir / "text.sqlite") << "hello, this is not a database at all, just some text\n";
  ExpectError([&] { Archive::Open(dir / "text.sqlite"); }, {"text.sqlite"});
  sqlite3* db = nullptr;
  sqlite3_open((dir / "other.sqlite").c_str(), &db);
  sqlite3_exec(db, "CREATE TABLE t (a)", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  ExpectError([&] { Archive::Open(dir / "other.sqlite"); }, {"not a dart archive"});
  ExpectError([&] { Archive::Open(dir / "missing" / "a.sqlite"); }, {"does not exist"});
}

TEST(Archive, ForeignKeysTieElitesToResults) {
  const auto file = NewFile("fk");
  const motion::Clip roll = SmoothClip(30);
  Archive::Open(file).Insert(Elite("x", roll, nullptr, 4));
  sqlite3* db = nullptr;
  sqlite3_open(file.c_str(), &db);
  sqlite3_exec(db, "PRAGMA foreign_keys = ON", nullptr, nullptr, nullptr);
  EXPECT_NE(sqlite3_exec(db,
                         "INSERT INTO elites (result_id, task, bin, source, generation, "
                         "iteration, created_ns, rollout) VALUES (99, 'x', 1, 'seed', 0, 0, "
                         "0, x'00')",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_exec(db, "DELETE FROM results", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  EXPECT_TRUE(Archive::Open(file).Elites().empty());  // cascaded
}

TEST(EliteRule, RelabelsUnderTheAchievedGoal) {
  const auto task = tasks::LoadTask("pick_place");
  ResultRecord r = Result("a");
  r.requested_goal = {2.0, 0.0};
  r.achieved_goal = {1.2, -0.3};
  r.fitness = 0.004;
  EXPECT_EQ(ApplyEliteRule(task->bins(), 0.003, r), "");
  EXPECT_TRUE(r.elite);
  EXPECT_EQ(r.bin, task->bins().BinIndex(Eigen::Vector2d(1.2, -0.3)));
  EXPECT_EQ(r.requested_goal, (std::vector<double>{2.0, 0.0}));  // kept beside it
  EXPECT_NE(ApplyEliteRule(task->bins(), 0.005, r).find("fitness 0.004 < tau_f 0.005"),
            std::string::npos);
  EXPECT_FALSE(r.elite);
  EXPECT_GE(r.bin, 0);  // binned all the same
  r.fell = true;
  EXPECT_EQ(ApplyEliteRule(task->bins(), 0.003, r).substr(0, 4), "fell");
  r.fell = false;
  r.gate = 0;
  EXPECT_FALSE(ApplyEliteRule(task->bins(), 0.003, r).empty());
  r.gate = 1;
  r.achieved_goal = {5.5, 0.0};  // beyond x max 5.0: rejected by the grid
  EXPECT_EQ(ApplyEliteRule(task->bins(), 0.003, r), "the achieved goal left the grid");
  EXPECT_TRUE(r.out_of_grid);
  EXPECT_EQ(r.bin, -1);
  r.achieved_goal.clear();
  EXPECT_EQ(ApplyEliteRule(task->bins(), 0.003, r), "no achieved goal");
  r.achieved_goal = {1.0, 0.0};
  r.error = "sim: NaN";
  EXPECT_EQ(ApplyEliteRule(task->bins(), 0.003, r), "error: sim: NaN");
  // An imported (dynamically feasible) clip needs only a goal in the grid.
  ResultRecord imp = Result("i");
  imp.evaluated = false;
  imp.fitness = 0;
  EXPECT_EQ(ApplyEliteRule(task->bins(), 0.5, imp), "");
  // The none task clamps.
  ResultRecord walk = Result("w", "none");
  walk.achieved_goal = {7.0, 0.0};
  EXPECT_EQ(ApplyEliteRule(tasks::LoadTask("none")->bins(), 0.003, walk), "");
  EXPECT_FALSE(walk.out_of_grid);
  ExpectError([&] { ApplyEliteRule(task->bins(), 0.0, r); }, {"tau_f must be in (0, 1]"});
}

TEST(Archive, BytesPerElite) {
  // A pick-and-place-sized elite: a 6.5 s rollout and its reference at 50 fps (325 frames each).
  const auto file = NewFile("size");
  Archive a = Archive::Open(file);
  std::vector<motion::Clip> clips;
  for (int i = 0; i < 40; ++i) clips.push_back(SmoothClip(325, 0.1 * i, 1.0 + 0.01 * i));
  std::vector<Entry> batch;
  for (int i = 0; i < 20; ++i) {
    batch.push_back(Elite(testing::JobId(0, i), clips[2 * i], &clips[2 * i + 1], i));
  }
  a.InsertBatch(batch);
  a.Checkpoint();
  const SizeInfo s = a.Size();
  const double per_elite = static_cast<double>(s.file_bytes) / static_cast<double>(s.elites);
  const double raw = 2 * 325 * (3 + 4 + 29 + 3 + 4 + 7) * 4.0;  // two clips as float32
  std::printf("bytes per elite: %.0f (clips %.0f + %.0f; raw float32 %.0f)\n", per_elite,
              static_cast<double>(s.rollout_bytes) / 20,
              static_cast<double>(s.reference_bytes) / 20, raw);
  // Smooth synthetic clips compress far below raw float32; the real ones are in docs/archive.md.
  EXPECT_LT(per_elite, 0.8 * raw);
  EXPECT_GT(per_elite, 0.05 * raw);
}

}  // namespace
}  // namespace dart::archive

#include "dart/archive/archive.h"

#include <chrono>
#include <nlohmann/json.hpp>
#include <system_error>

#include "dart/archive/clip_codec.h"
#include "dart/core/error.h"
#include "schema.h"
#include "sqlite.h"

namespace dart::archive {
namespace {

namespace fs = std::filesystem;

int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string GoalJson(const std::vector<double>& goal) { return nlohmann::json(goal).dump(); }

std::vector<double> GoalFromJson(const std::string& text, const std::string& what) {
  try {
    return nlohmann::json::parse(text).get<std::vector<double>>();
  } catch (const nlohmann::json::exception& e) {
    Fail("archive: {}: '{}' is not a JSON array of numbers: {}", what, text, e.what());
  }
}

// The columns of `results`, in the order Insert binds and ReadResult reads them.
constexpr const char* kResultColumns =
    "job_id, attempt, worker, task, tracker, requested_goal, achieved_goal, zone, bin, "
    "out_of_grid, evaluated, fitness, product, gate, r_pos, r_vel, r_contact, r_root_pos, "
    "r_root_ori, r_leg, r_obj, fell, fall_reason, tracked_s, clip_s, error, elite, generation, "
    "iteration, generator_version, tracker_version, wall_s, created_ns";

ResultRecord ReadResult(const sql::Stmt& s, int c) {
  ResultRecord r;
  r.job_id = s.Text(c + 0);
  r.attempt = static_cast<int>(s.Int(c + 1));
  r.worker = s.Text(c + 2);
  r.task = s.Text(c + 3);
  r.tracker = s.Text(c + 4);
  r.requested_goal = GoalFromJson(s.Text(c + 5), "result " + r.job_id + " requested_goal");
  if (!s.IsNull(c + 6)) {
    r.achieved_goal = GoalFromJson(s.Text(c + 6), "result " + r.job_id + " achieved_goal");
  }
  if (!s.IsNull(c + 7)) r.zone = curriculum::ZoneFromString(s.Text(c + 7));
  r.bin = s.IsNull(c + 8) ? -1 : s.Int(c + 8);
  r.out_of_grid = s.Int(c + 9) != 0;
  r.evaluated = s.Int(c + 10) != 0;
  r.fitness = s.Double(c + 11);
  r.product = s.Double(c + 12);
  r.gate = s.Double(c + 13);
  for (int k = 0; k < 7; ++k) r.terms[static_cast<size_t>(k)] = s.Double(c + 14 + k);
  r.fell = s.Int(c + 21) != 0;
  r.fall_reason = s.Text(c + 22);
  r.tracked_s = s.Double(c + 23);
  r.clip_s = s.Double(c + 24);
  r.error = s.Text(c + 25);
  r.elite = s.Int(c + 26) != 0;
  r.generation = static_cast<int>(s.Int(c + 27));
  r.iteration = static_cast<int>(s.Int(c + 28));
  r.generator_version = s.Int(c + 29);
  r.tracker_version = s.Int(c + 30);
  r.wall_s = s.Double(c + 31);
  r.created_ns = s.Int(c + 32);
  return r;
}

void CheckEntry(const Entry& e) {
  const ResultRecord& r = e.result;
  if (r.job_id.empty()) Fail("archive: a result needs a job id");
  if (r.task.empty()) Fail("archive: result {} has no task", r.job_id);
  if (!r.elite) return;
  if (r.bin < 0 || r.out_of_grid) {
    Fail("archive: result {} is marked elite but its achieved goal has no bin", r.job_id);
  }
  if (r.achieved_goal.empty()) {
    Fail("archive: result {} is marked elite but has no achieved goal", r.job_id);
  }
  if (!e.rollout) Fail("archive: elite {} comes without its rollout clip", r.job_id);
  if (!r.error.empty() || r.fell) {
    Fail("archive: result {} is marked elite but {}", r.job_id,
         r.fell ? "fell" : "has an error: " + r.error);
  }
}

constexpr const char* kEliteSelect =
    "SELECT e.id, e.result_id, r.job_id, e.task, e.bin, r.achieved_goal, r.requested_goal, "
    "e.source, r.evaluated, r.fitness, r.r_obj, r.zone, e.generation, e.iteration, "
    "e.created_ns, length(e.rollout), coalesce(length(e.reference), 0) "
    "FROM elites e JOIN results r ON r.id = e.result_id";

EliteRow ReadElite(const sql::Stmt& s) {
  EliteRow e;
  e.id = s.Int(0);
  e.result_id = s.Int(1);
  e.job_id = s.Text(2);
  e.task = s.Text(3);
  e.bin = s.Int(4);
  e.goal = GoalFromJson(s.Text(5), "elite achieved_goal");
  e.requested_goal = GoalFromJson(s.Text(6), "elite requested_goal");
  e.source = EliteSourceFromString(s.Text(7));
  e.evaluated = s.Int(8) != 0;
  e.fitness = s.Double(9);
  e.obj = s.Double(10);
  if (!s.IsNull(11)) e.zone = curriculum::ZoneFromString(s.Text(11));
  e.generation = static_cast<int>(s.Int(12));
  e.iteration = static_cast<int>(s.Int(13));
  e.created_ns = s.Int(14);
  e.rollout_bytes = s.Int(15);
  e.reference_bytes = s.Int(16);
  return e;
}

// WHERE clause and binds of an elite filter.
struct Where {
  std::string sql;
  std::vector<std::string> text;
};

}  // namespace

const char* ToString(EliteSource source) {
  switch (source) {
    case EliteSource::kSeed:
      return "seed";
    case EliteSource::kGenerated:
      return "generated";
    case EliteSource::kImported:
      return "imported";
  }
  return "?";
}

EliteSource EliteSourceFromString(const std::string& name) {
  for (EliteSource s : {EliteSource::kSeed, EliteSource::kGenerated, EliteSource::kImported}) {
    if (name == ToString(s)) return s;
  }
  Fail("unknown elite source '{}'; the sources are seed, generated, imported", name);
}

Archive::Archive(fs::path path, std::unique_ptr<sql::Db> db)
    : path_(std::move(path)), db_(std::move(db)) {}
Archive::~Archive() = default;
Archive::Archive(Archive&&) noexcept = default;
Archive& Archive::operator=(Archive&&) noexcept = default;

Archive Archive::Open(const fs::path& path, const ArchiveOptions& options) {
  if (path.has_parent_path() && !fs::exists(path.parent_path())) {
    Fail("archive {}: the folder {} does not exist", path.string(), path.parent_path().string());
  }
  auto db = std::make_unique<sql::Db>(path.string());
  sqlite3_busy_timeout(db->handle(), options.busy_timeout_ms);
  // WAL persists in the file; synchronous and foreign keys are per connection.
  const std::string mode = db->QueryText("PRAGMA journal_mode = WAL");
  if (mode != "wal") Fail("archive {}: cannot switch to WAL mode (got '{}')", path.string(), mode);
  db->Exec(options.synchronous_full ? "PRAGMA synchronous = FULL" : "PRAGMA synchronous = NORMAL");
  db->Exec("PRAGMA foreign_keys = ON");
  Migrate(*db, options.migrations.empty() ? BuiltInMigrations() : options.migrations);
  return Archive(path, std::move(db));
}

int Archive::schema_version() const {
  return static_cast<int>(db_->QueryInt("PRAGMA user_version"));
}

InsertOutcome Archive::InsertOne(const Entry& entry) {
  CheckEntry(entry);
  const ResultRecord& r = entry.result;
  InsertOutcome out;
  {
    sql::Stmt s(*db_, std::string("INSERT INTO results (") + kResultColumns +
                          ") VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, "
                          "?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22, ?23, ?24, ?25, ?26, ?27, "
                          "?28, ?29, ?30, ?31, ?32, ?33) ON CONFLICT (job_id) DO NOTHING");
    s.Bind(1, r.job_id).Bind(2, static_cast<int64_t>(r.attempt)).Bind(3, r.worker);
    s.Bind(4, r.task).Bind(5, r.tracker).Bind(6, GoalJson(r.requested_goal));
    if (r.achieved_goal.empty()) {
      s.BindNull(7);
    } else {
      s.Bind(7, GoalJson(r.achieved_goal));
    }
    if (r.zone) {
      s.Bind(8, std::string(curriculum::ToString(*r.zone)));
    } else {
      s.BindNull(8);
    }
    if (r.bin >= 0) {
      s.Bind(9, r.bin);
    } else {
      s.BindNull(9);
    }
    s.Bind(10, static_cast<int64_t>(r.out_of_grid)).Bind(11, static_cast<int64_t>(r.evaluated));
    const auto scored = [&](double v) {
      return r.evaluated ? std::optional<double>(v) : std::nullopt;
    };
    s.Bind(12, scored(r.fitness)).Bind(13, scored(r.product)).Bind(14, scored(r.gate));
    for (int k = 0; k < 7; ++k) s.Bind(15 + k, scored(r.terms[static_cast<size_t>(k)]));
    s.Bind(22, static_cast<int64_t>(r.fell)).Bind(23, r.fall_reason);
    s.Bind(24, r.tracked_s).Bind(25, r.clip_s).Bind(26, r.error);
    s.Bind(27, static_cast<int64_t>(r.elite)).Bind(28, static_cast<int64_t>(r.generation));
    s.Bind(29, static_cast<int64_t>(r.iteration)).Bind(30, r.generator_version);
    s.Bind(31, r.tracker_version).Bind(32, r.wall_s);
    s.Bind(33, r.created_ns != 0 ? r.created_ns : NowNs());
    s.Run();
  }
  if (db_->Changes() == 0) {  // the job id is already there: nothing changes
    sql::Stmt q(*db_, "SELECT id FROM results WHERE job_id = ?1");
    q.Bind(1, r.job_id);
    if (q.Step()) out.result_id = q.Int(0);
    return out;
  }
  out.inserted = true;
  out.result_id = db_->LastInsertId();
  if (!r.elite) return out;
  const std::vector<uint8_t> rollout = EncodeClip(*entry.rollout);
  sql::Stmt e(*db_,
              "INSERT INTO elites (result_id, task, bin, source, generation, iteration, "
              "created_ns, rollout, reference) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
  e.Bind(1, out.result_id).Bind(2, r.task).Bind(3, r.bin);
  e.Bind(4, std::string(ToString(entry.source))).Bind(5, static_cast<int64_t>(r.generation));
  e.Bind(6, static_cast<int64_t>(r.iteration)).Bind(7, r.created_ns != 0 ? r.created_ns : NowNs());
  e.Bind(8, rollout);
  if (entry.reference) {
    e.Bind(9, EncodeClip(*entry.reference));
  } else {
    e.BindNull(9);
  }
  e.Run();
  out.elite_id = db_->LastInsertId();
  return out;
}

InsertOutcome Archive::Insert(const Entry& entry) { return InsertBatch({entry}).front(); }

std::vector<InsertOutcome> Archive::InsertBatch(const std::vector<Entry>& entries) {
  for (const Entry& e : entries) CheckEntry(e);  // every bad entry before any write
  std::vector<InsertOutcome> out;
  out.reserve(entries.size());
  sql::Transaction tx(*db_);
  for (const Entry& e : entries) out.push_back(InsertOne(e));
  tx.Commit();
  return out;
}

void Archive::SetMeta(const std::string& key, const std::string& value) {
  sql::Stmt s(*db_,
              "INSERT INTO meta (key, value) VALUES (?1, ?2) ON CONFLICT (key) DO UPDATE SET "
              "value = excluded.value");
  s.Bind(1, key).Bind(2, value).Run();
}

std::optional<std::string> Archive::GetMeta(const std::string& key) const {
  sql::Stmt s(*db_, "SELECT value FROM meta WHERE key = ?1");
  s.Bind(1, key);
  if (!s.Step()) return std::nullopt;
  return s.Text(0);
}

std::vector<std::string> Archive::Tasks() const {
  sql::Stmt s(*db_, "SELECT DISTINCT task FROM results ORDER BY task");
  std::vector<std::string> out;
  while (s.Step()) out.push_back(s.Text(0));
  return out;
}

namespace {

Where EliteWhere(const EliteFilter& f) {
  Where w;
  std::vector<std::string> parts;
  if (!f.task.empty()) {
    w.text.push_back(f.task);
    parts.push_back("e.task = ?" + std::to_string(w.text.size()));
  }
  if (f.source) {
    w.text.emplace_back(ToString(*f.source));
    parts.push_back("e.source = ?" + std::to_string(w.text.size()));
  }
  if (f.generation) parts.push_back("e.generation = " + std::to_string(*f.generation));
  for (size_t i = 0; i < parts.size(); ++i) w.sql += (i == 0 ? " WHERE " : " AND ") + parts[i];
  return w;
}

}  // namespace

std::vector<EliteRow> Archive::Elites(const EliteFilter& filter) const {
  const Where w = EliteWhere(filter);
  sql::Stmt s(*db_, std::string(kEliteSelect) + w.sql + " ORDER BY e.id");
  for (size_t i = 0; i < w.text.size(); ++i) s.Bind(static_cast<int>(i) + 1, w.text[i]);
  std::vector<EliteRow> out;
  while (s.Step()) out.push_back(ReadElite(s));
  return out;
}

EliteClips Archive::LoadClips(int64_t elite_id) const {
  sql::Stmt s(*db_, "SELECT rollout, reference FROM elites WHERE id = ?1");
  s.Bind(1, elite_id);
  if (!s.Step()) Fail("archive {}: no elite {}", path_.string(), elite_id);
  EliteClips c;
  const std::string what = fmt::format("archive {}: elite {}", path_.string(), elite_id);
  c.rollout = DecodeClip(s.Blob(0), what + " rollout");
  c.has_reference = !s.IsNull(1);
  c.reference = c.has_reference ? DecodeClip(s.Blob(1), what + " reference") : c.rollout;
  return c;
}

void Archive::ForEachElite(
    const EliteFilter& filter,
    const std::function<void(const EliteRow&, const EliteClips&)>& fn) const {
  for (const EliteRow& row : Elites(filter)) fn(row, LoadClips(row.id));
}

std::vector<BinStat> Archive::Bins(const std::string& task) const {
  // The best elite per bin: highest fitness (an unscored import counts as 0), earliest on ties.
  sql::Stmt s(*db_,
              "SELECT e.bin, count(*) OVER (PARTITION BY e.bin), e.id, coalesce(r.fitness, 0), "
              "row_number() OVER (PARTITION BY e.bin ORDER BY coalesce(r.fitness, 0) DESC, e.id) "
              "FROM elites e JOIN results r ON r.id = e.result_id WHERE e.task = ?1 "
              "ORDER BY e.bin");
  s.Bind(1, task);
  std::vector<BinStat> out;
  while (s.Step()) {
    if (s.Int(4) != 1) continue;
    out.push_back({s.Int(0), s.Int(1), s.Int(2), s.Double(3)});
  }
  return out;
}

std::vector<BinDiscovery> Archive::DiscoveryOrder(const std::string& task) const {
  sql::Stmt s(*db_,
              "SELECT bin, min(id), generation, iteration, created_ns FROM elites WHERE task = ?1 "
              "GROUP BY bin ORDER BY min(id)");
  s.Bind(1, task);
  std::vector<BinDiscovery> out;
  while (s.Step()) {
    out.push_back(
        {s.Int(0), s.Int(1), static_cast<int>(s.Int(2)), static_cast<int>(s.Int(3)), s.Int(4)});
  }
  return out;
}

std::vector<ResultRecord> Archive::Results(const ResultFilter& f) const {
  std::string sql = std::string("SELECT ") + kResultColumns + " FROM results";
  std::vector<std::string> parts;
  if (!f.task.empty()) parts.emplace_back("task = ?1");
  if (f.generation) parts.push_back("generation = " + std::to_string(*f.generation));
  if (f.iteration) parts.push_back("iteration = " + std::to_string(*f.iteration));
  for (size_t i = 0; i < parts.size(); ++i) sql += (i == 0 ? " WHERE " : " AND ") + parts[i];
  sql::Stmt s(*db_, sql + " ORDER BY id");
  if (!f.task.empty()) s.Bind(1, f.task);
  std::vector<ResultRecord> out;
  while (s.Step()) out.push_back(ReadResult(s, 0));
  return out;
}

std::optional<ResultRecord> Archive::Result(const std::string& job_id) const {
  sql::Stmt s(*db_, std::string("SELECT ") + kResultColumns + " FROM results WHERE job_id = ?1");
  s.Bind(1, job_id);
  if (!s.Step()) return std::nullopt;
  return ReadResult(s, 0);
}

bool Archive::HasResult(const std::string& job_id) const {
  sql::Stmt s(*db_, "SELECT 1 FROM results WHERE job_id = ?1");
  s.Bind(1, job_id);
  return s.Step();
}

ResumeState Archive::Resume() const {
  ResumeState st;
  st.results = db_->QueryInt("SELECT count(*) FROM results");
  st.elites = db_->QueryInt("SELECT count(*) FROM elites");
  st.generator_version = db_->QueryInt("SELECT max(generator_version) FROM results");
  st.tracker_version = db_->QueryInt("SELECT max(tracker_version) FROM results");
  sql::Stmt last(*db_,
                 "SELECT generation, iteration FROM results ORDER BY generation DESC, "
                 "iteration DESC LIMIT 1");
  if (!last.Step()) return st;
  st.any = true;
  st.generation = static_cast<int>(last.Int(0));
  st.iteration = static_cast<int>(last.Int(1));
  sql::Stmt jobs(*db_,
                 "SELECT job_id FROM results WHERE generation = ?1 AND iteration = ?2 ORDER BY id");
  jobs.Bind(1, static_cast<int64_t>(st.generation)).Bind(2, static_cast<int64_t>(st.iteration));
  while (jobs.Step()) st.job_ids_in_iteration.push_back(jobs.Text(0));
  return st;
}

TaskCounts Archive::Counts(const std::string& task) const {
  TaskCounts c;
  c.task = task;
  {
    sql::Stmt s(*db_,
                "SELECT count(*), sum(evaluated), sum(error != ''), sum(fell), sum(out_of_grid), "
                "min(created_ns), max(created_ns) FROM results WHERE task = ?1");
    s.Bind(1, task);
    s.Step();
    c.results = s.Int(0);
    c.evaluated = s.Int(1);
    c.errors = s.Int(2);
    c.fell = s.Int(3);
    c.out_of_grid = s.Int(4);
    c.first_ns = s.Int(5);
    c.last_ns = s.Int(6);
  }
  {
    sql::Stmt s(*db_,
                "SELECT count(*), max(r.fitness), avg(r.fitness), avg(r.r_obj) FROM elites e JOIN "
                "results r ON r.id = e.result_id WHERE e.task = ?1");
    s.Bind(1, task);
    s.Step();
    c.elites = s.Int(0);
    if (!s.IsNull(1)) c.best_fitness = s.Double(1);
    if (!s.IsNull(2)) c.mean_elite_fitness = s.Double(2);
    if (!s.IsNull(3)) c.mean_elite_obj = s.Double(3);
  }
  {
    sql::Stmt s(*db_, "SELECT source, count(*) FROM elites WHERE task = ?1 GROUP BY source");
    s.Bind(1, task);
    while (s.Step()) c.elites_per_source[s.Text(0)] = s.Int(1);
  }
  {
    sql::Stmt s(*db_,
                "SELECT coalesce(r.zone, 'none'), count(*) FROM elites e JOIN results r ON r.id = "
                "e.result_id WHERE e.task = ?1 GROUP BY 1");
    s.Bind(1, task);
    while (s.Step()) c.elites_per_zone[s.Text(0)] = s.Int(1);
  }
  {
    sql::Stmt s(*db_,
                "SELECT generation, count(*), sum(elite) FROM results WHERE task = ?1 GROUP BY "
                "generation");
    s.Bind(1, task);
    while (s.Step()) {
      c.results_per_generation[static_cast<int>(s.Int(0))] = s.Int(1);
    }
  }
  {
    sql::Stmt s(*db_,
                "SELECT generation, count(*) FROM elites WHERE task = ?1 GROUP BY generation");
    s.Bind(1, task);
    while (s.Step()) c.elites_per_generation[static_cast<int>(s.Int(0))] = s.Int(1);
  }
  return c;
}

SizeInfo Archive::Size() const {
  SizeInfo z;
  std::error_code ec;
  for (const std::string suffix : {"", "-wal"}) {
    const auto bytes = fs::file_size(path_.string() + suffix, ec);
    if (!ec) z.file_bytes += static_cast<int64_t>(bytes);
  }
  sql::Stmt s(*db_,
              "SELECT count(*), coalesce(sum(length(rollout)), 0), "
              "coalesce(sum(length(reference)), 0) FROM elites");
  s.Step();
  z.elites = s.Int(0);
  z.rollout_bytes = s.Int(1);
  z.reference_bytes = s.Int(2);
  return z;
}

std::string Archive::IntegrityCheck() const {
  sql::Stmt s(*db_, "PRAGMA integrity_check");
  std::string out;
  while (s.Step()) out += (out.empty() ? "" : "; ") + s.Text(0);
  return out;
}

void Archive::Checkpoint() { db_->Exec("PRAGMA wal_checkpoint(TRUNCATE)"); }

}  // namespace dart::archive

// The elite archive E of a run (paper, Algorithm 1): one SQLite file, runs/<name>/archive.sqlite,
// in WAL mode with synchronous=NORMAL (FULL on request) and foreign keys on. Two tables:
// `results`, one row per evaluated job (unique job id), and `elites`, one row per archived
// rollout with its clips (clip_codec.h), linked to its result. docs/archive.md has the schema.
//
//   auto archive = dart::archive::Archive::Open("runs/default/archive.sqlite");
//   archive.InsertBatch(entries);                   // one transaction: all or nothing
//   for (const auto& e : archive.Elites({.task = "pick_place"})) ...
//
// Writes are transactional: once Insert/InsertBatch has returned, the rows survive a kill of
// the process at any later point, and a kill at any point leaves a file that opens and passes
// `PRAGMA integrity_check`. One writer at a time per file (SQLite's lock; others wait up to
// busy_timeout_ms).
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dart/archive/records.h"

namespace dart::archive {

namespace sql {
class Db;
}

// One schema step: from version `to - 1` to `to`, in one transaction.
struct Migration {
  int to = 0;
  std::string sql;
};
// The steps from an empty file to the current schema.
const std::vector<Migration>& BuiltInMigrations();
inline constexpr int kSchemaVersion = 1;

struct ArchiveOptions {
  bool synchronous_full = false;  // FULL: durable across power loss too; NORMAL: across crashes
  int busy_timeout_ms = 10000;
  // The schema steps to apply (empty: BuiltInMigrations()); tests add steps here.
  std::vector<Migration> migrations;
};

class Archive {
 public:
  // Opens the file, creating it when absent, and migrates an older schema to the newest step.
  // Throws dart::Error for a file that is not an archive or has a newer schema than this dart.
  static Archive Open(const std::filesystem::path& path, const ArchiveOptions& options = {});
  ~Archive();
  Archive(Archive&&) noexcept;
  Archive& operator=(Archive&&) noexcept;

  const std::filesystem::path& path() const { return path_; }
  int schema_version() const;

  // Inserts a result and, when it is an elite, the elite. Throws dart::Error for an elite
  // without a bin, an achieved goal or a rollout clip.
  InsertOutcome Insert(const Entry& entry);
  // Every entry in one transaction; a duplicate job id is skipped (inserted = false).
  std::vector<InsertOutcome> InsertBatch(const std::vector<Entry>& entries);

  // Free-form settings of the run (e.g. "task:pick_place" holds the grid and curriculum used).
  void SetMeta(const std::string& key, const std::string& value);
  std::optional<std::string> GetMeta(const std::string& key) const;

  // Queries of the loop.
  std::vector<std::string> Tasks() const;                              // tasks with results, sorted
  std::vector<EliteRow> Elites(const EliteFilter& filter = {}) const;  // by id
  EliteClips LoadClips(int64_t elite_id) const;
  // Every elite of the filter with its clips, one at a time (training without holding them all).
  void ForEachElite(const EliteFilter& filter,
                    const std::function<void(const EliteRow&, const EliteClips&)>& fn) const;
  std::vector<BinStat> Bins(const std::string& task) const;  // by bin
  std::vector<BinDiscovery> DiscoveryOrder(const std::string& task) const;
  std::vector<ResultRecord> Results(const ResultFilter& filter = {}) const;  // by id
  bool HasResult(const std::string& job_id) const;
  // The stored result of a job id (the first one inserted), if any.
  std::optional<ResultRecord> Result(const std::string& job_id) const;
  ResumeState Resume() const;
  TaskCounts Counts(const std::string& task) const;
  SizeInfo Size() const;

  // "ok", or SQLite's list of problems.
  std::string IntegrityCheck() const;
  // Moves the write-ahead log into the database file.
  void Checkpoint();

 private:
  Archive(std::filesystem::path path, std::unique_ptr<sql::Db> db);
  InsertOutcome InsertOne(const Entry& entry);

  std::filesystem::path path_;
  std::unique_ptr<sql::Db> db_;
};

}  // namespace dart::archive

// The archive's schema, one migration step per version (PRAGMA user_version holds the version).
// A new version appends a step here; files of every older version are carried forward on open.
#include "schema.h"

#include "dart/core/error.h"

namespace dart::archive {

const std::vector<Migration>& BuiltInMigrations() {
  static const std::vector<Migration> kSteps = {
      {1, R"sql(
CREATE TABLE meta (
  key TEXT PRIMARY KEY,
  value TEXT NOT NULL
);
CREATE TABLE results (
  id INTEGER PRIMARY KEY,
  job_id TEXT NOT NULL UNIQUE,
  attempt INTEGER NOT NULL,
  worker TEXT NOT NULL,
  task TEXT NOT NULL,
  tracker TEXT NOT NULL,
  requested_goal TEXT NOT NULL,  -- JSON array, the task's goal axes
  achieved_goal TEXT,            -- JSON array; NULL when the rollout could not say
  zone TEXT CHECK (zone IN ('refine', 'explore', 'frontier')),  -- NULL: not sampled (seeds)
  bin INTEGER,                   -- the achieved goal's bin; NULL when none
  out_of_grid INTEGER NOT NULL,  -- 1: the achieved goal left the grid
  evaluated INTEGER NOT NULL,    -- 0: imported as dynamically feasible, no fitness
  fitness REAL, product REAL, gate REAL,
  r_pos REAL, r_vel REAL, r_contact REAL, r_root_pos REAL, r_root_ori REAL, r_leg REAL,
  r_obj REAL,
  fell INTEGER NOT NULL,
  fall_reason TEXT NOT NULL,
  tracked_s REAL NOT NULL,
  clip_s REAL NOT NULL,
  error TEXT NOT NULL,
  elite INTEGER NOT NULL,
  generation INTEGER NOT NULL,
  iteration INTEGER NOT NULL,
  generator_version INTEGER NOT NULL,
  tracker_version INTEGER NOT NULL,
  wall_s REAL NOT NULL,
  created_ns INTEGER NOT NULL
);
CREATE INDEX results_by_iteration ON results (task, generation, iteration);
CREATE TABLE elites (
  id INTEGER PRIMARY KEY AUTOINCREMENT,  -- never reused: the discovery order
  result_id INTEGER NOT NULL UNIQUE REFERENCES results (id) ON DELETE CASCADE,
  task TEXT NOT NULL,
  bin INTEGER NOT NULL CHECK (bin >= 0),
  source TEXT NOT NULL CHECK (source IN ('seed', 'generated', 'imported')),
  generation INTEGER NOT NULL,
  iteration INTEGER NOT NULL,
  created_ns INTEGER NOT NULL,
  rollout BLOB NOT NULL,                 -- clip_codec.h
  reference BLOB                         -- NULL: the rollout is its own reference
);
CREATE INDEX elites_by_bin ON elites (task, bin);
CREATE INDEX elites_by_generation ON elites (task, generation);
)sql"},
  };
  return kSteps;
}

void Migrate(const sql::Db& db, const std::vector<Migration>& steps) {
  const int64_t version = db.QueryInt("PRAGMA user_version");
  const int newest = steps.empty() ? 0 : steps.back().to;
  if (version > newest) {
    Fail("archive {}: schema version {} is newer than this dart reads ({}); use a newer dart",
         db.path(), version, newest);
  }
  if (version == 0 && db.QueryInt("SELECT count(*) FROM sqlite_master") > 0) {
    Fail("archive {}: an SQLite database, but not a dart archive (no schema version)", db.path());
  }
  for (const Migration& step : steps) {
    if (step.to <= version) continue;
    sql::Transaction tx(db);
    // Re-read inside the write lock: another process may have migrated meanwhile.
    if (db.QueryInt("PRAGMA user_version") >= step.to) continue;
    db.Exec(step.sql);
    db.Exec("PRAGMA user_version = " + std::to_string(step.to));
    tx.Commit();
  }
}

}  // namespace dart::archive

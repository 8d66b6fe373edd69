// A thin RAII layer over the SQLite C API (private to the library): a connection and prepared
// statements whose failures throw dart::Error naming the database file and SQLite's message.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace dart::archive::sql {

class Db;

class Stmt {
 public:
  Stmt(const Db& db, const std::string& text);
  ~Stmt();
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  // Binds by 1-based position; returns *this so binds chain.
  Stmt& Bind(int i, int64_t v);
  Stmt& Bind(int i, double v);
  Stmt& Bind(int i, const std::string& v);
  Stmt& Bind(int i, std::span<const uint8_t> blob);
  Stmt& BindNull(int i);
  Stmt& Bind(int i, const std::optional<double>& v) { return v ? Bind(i, *v) : BindNull(i); }

  // Steps once: true while a row is available, false when done.
  bool Step();
  // Steps to the end, expecting no rows.
  void Run();
  void Reset();

  bool IsNull(int col) const;
  int64_t Int(int col) const;
  double Double(int col) const;
  std::string Text(int col) const;
  std::vector<uint8_t> Blob(int col) const;
  int64_t Bytes(int col) const;

 private:
  const Db& db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string text_;
};

class Db {
 public:
  // Opens or creates the file (read-write), with extended error codes.
  explicit Db(const std::string& path);
  ~Db();
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  const std::string& path() const { return path_; }
  sqlite3* handle() const { return db_; }
  // Runs one or more statements without results.
  void Exec(const std::string& sql) const;
  // The first column of the first row of a query, as text ("" when none).
  std::string QueryText(const std::string& sql) const;
  int64_t QueryInt(const std::string& sql) const;
  int64_t LastInsertId() const;
  int Changes() const;
  [[noreturn]] void Throw(const std::string& what) const;

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

// BEGIN IMMEDIATE ... COMMIT; rolled back when destroyed without Commit().
class Transaction {
 public:
  explicit Transaction(const Db& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void Commit();

 private:
  const Db& db_;
  bool done_ = false;
};

}  // namespace dart::archive::sql

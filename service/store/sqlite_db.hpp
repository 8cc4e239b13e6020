#pragma once
// A thin RAII layer over the SQLite C API for the store: one connection, prepared statements with
// typed binds and reads, and errors that carry SQLite's message. Only service/store includes it.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace plumbline::service {

/// The one exception type of the store: what failed, with SQLite's message when it comes from SQLite.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SqliteDb;

/// A prepared statement; binds are 1-based, columns 0-based (as in SQLite).
class SqliteStatement {
 public:
  SqliteStatement(SqliteDb& db, std::string_view sql);
  ~SqliteStatement();
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;

  SqliteStatement& bind(int index, std::int64_t value);
  SqliteStatement& bind(int index, double value);
  SqliteStatement& bind(int index, std::string_view text);
  SqliteStatement& bind_blob(int index, std::string_view bytes);
  SqliteStatement& bind_null(int index);
  SqliteStatement& bind(int index, const std::optional<std::int64_t>& value);

  /// Advances to the next row: true while there is one. Throws StoreError on failure.
  bool step();
  /// Runs a statement that returns no rows.
  void run();
  void reset();

  std::int64_t int64(int column) const;
  double real(int column) const;
  std::string text(int column) const;
  std::string blob(int column) const;
  bool is_null(int column) const;

 private:
  SqliteDb& db_;
  sqlite3_stmt* stmt_ = nullptr;
};

class SqliteDb {
 public:
  /// Opens (creating when absent) the database file. Throws StoreError.
  explicit SqliteDb(const std::string& path);
  ~SqliteDb();
  SqliteDb(const SqliteDb&) = delete;
  SqliteDb& operator=(const SqliteDb&) = delete;

  /// Runs one or more statements without results (schema, pragmas, BEGIN/COMMIT).
  void exec(std::string_view sql);
  std::int64_t last_insert_rowid() const;
  /// Throws StoreError with `what` and SQLite's message of the last failure.
  [[noreturn]] void fail(const std::string& what) const;

  sqlite3* handle() { return db_; }

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

}  // namespace plumbline::service

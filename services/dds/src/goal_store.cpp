#include "goal_store.hpp"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <stdexcept>

namespace tactex::dds::detail {
namespace {

double NowS() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// one prepared statement, finalized on scope exit
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("goal store: ") + sqlite3_errmsg(db));
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt& Blob(int i, const void* p, int n) {
    sqlite3_bind_blob(s_, i, p, n, SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& Text(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& Int(int i, long long v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  Stmt& Real(int i, double v) {
    sqlite3_bind_double(s_, i, v);
    return *this;
  }
  /// true while a row is there
  bool Step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw std::runtime_error(std::string("goal store: ") + sqlite3_errmsg(db_));
  }
  sqlite3_stmt* get() { return s_; }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

}  // namespace

GoalStore::GoalStore(const std::string& dir, const std::string& service) {
  if (dir.empty()) {
    path_ = ":memory:";
  } else {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    // one file per live instance: the first <service>[.N].sqlite whose lock
    // no running process holds (the kernel drops a lock at the holder's
    // death, kill -9 included, so a restart takes the file it left)
    for (int slot = 1; slot <= kMaxSlots && lock_fd_ < 0; ++slot) {
      const std::string base = service + (slot == 1 ? "" : "." + std::to_string(slot)) + ".sqlite";
      const std::string file = (std::filesystem::path(dir) / base).string();
      const int fd = ::open((file + ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
      if (fd < 0)
        throw std::runtime_error("service config 'state_dir': cannot create '" + file + ".lock' in '" + dir + "'");
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
        lock_fd_ = fd;
        path_ = file;
      } else {
        ::close(fd);
      }
    }
    if (lock_fd_ < 0)
      throw std::runtime_error("service config 'state_dir': '" + dir + "' is in use by " + std::to_string(kMaxSlots) +
                               " running instances of service '" + service + "'");
  }
  if (sqlite3_open(path_.c_str(), &db_) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("service config 'state_dir': cannot open '" + path_ + "': " + why);
  }
  sqlite3_busy_timeout(db_, 2000);
  try {
    // WAL + NORMAL: a committed row survives a kill -9 of the process
    Exec("PRAGMA journal_mode=WAL");
    Exec("PRAGMA synchronous=NORMAL");
    Exec("CREATE TABLE IF NOT EXISTS goals (goal_id BLOB PRIMARY KEY, client_id TEXT NOT NULL, "
         "state INTEGER NOT NULL, code INTEGER NOT NULL, message TEXT NOT NULL, accepted_at REAL NOT NULL, "
         "ended_at REAL, result BLOB)");
  } catch (const std::exception& e) {
    sqlite3_close(db_);
    db_ = nullptr;
    if (lock_fd_ >= 0) ::close(lock_fd_);
    throw std::runtime_error("service config 'state_dir': '" + path_ + "': " + e.what());
  }
}

GoalStore::~GoalStore() {
  if (db_) sqlite3_close(db_);
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

void GoalStore::Exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string why = err ? err : "unknown error";
    sqlite3_free(err);
    throw std::runtime_error(why);
  }
}

int GoalStore::AbortUnfinished(const std::string& why) {
  Stmt s(db_, "UPDATE goals SET state = ?, code = ?, message = ?, ended_at = ? WHERE ended_at IS NULL");
  s.Int(1, static_cast<int>(GoalState::kAborted)).Int(2, static_cast<int>(ReasonCode::kServiceRestart)).Text(3, why);
  s.Real(4, NowS()).Step();
  return sqlite3_changes(db_);
}

namespace {
// columns: client_id, state, code, message, result
GoalStore::Row ReadRow(sqlite3_stmt* st, const GoalId& id) {
  GoalStore::Row r;
  r.status.id = id;
  r.status.client_id = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
  r.status.state = static_cast<GoalState>(sqlite3_column_int(st, 1));
  r.status.code = static_cast<ReasonCode>(sqlite3_column_int(st, 2));
  r.status.message = reinterpret_cast<const char*>(sqlite3_column_text(st, 3));
  if (const void* b = sqlite3_column_blob(st, 4))
    r.result_cdr.assign(static_cast<const char*>(b), static_cast<std::size_t>(sqlite3_column_bytes(st, 4)));
  return r;
}
}  // namespace

std::optional<GoalStore::Row> GoalStore::Find(const GoalId& id) {
  Stmt s(db_, "SELECT client_id, state, code, message, result FROM goals WHERE goal_id = ?");
  s.Blob(1, id.data(), static_cast<int>(id.size()));
  if (!s.Step()) return std::nullopt;
  return ReadRow(s.get(), id);
}

void GoalStore::Checkpoint(const GoalId& id, const std::string& result_cdr) {
  Stmt s(db_, "UPDATE goals SET result = ? WHERE goal_id = ? AND ended_at IS NULL");
  s.Blob(1, result_cdr.data(), static_cast<int>(result_cdr.size()));
  s.Blob(2, id.data(), static_cast<int>(id.size())).Step();
}

void GoalStore::Accepted(const GoalId& id, const std::string& client_id) {
  Stmt s(db_, "INSERT OR REPLACE INTO goals (goal_id, client_id, state, code, message, accepted_at) "
              "VALUES (?, ?, ?, 0, '', ?)");
  s.Blob(1, id.data(), static_cast<int>(id.size())).Text(2, client_id).Int(3, static_cast<int>(GoalState::kAccepted));
  s.Real(4, NowS()).Step();
}

void GoalStore::Ended(const GoalId& id, GoalState state, ReasonCode code, const std::string& message,
                      const std::string& result_cdr) {
  Stmt s(db_, "UPDATE goals SET state = ?, code = ?, message = ?, ended_at = ?, result = ? WHERE goal_id = ?");
  s.Int(1, static_cast<int>(state)).Int(2, static_cast<int>(code)).Text(3, message).Real(4, NowS());
  if (result_cdr.empty()) sqlite3_bind_null(s.get(), 5);
  else s.Blob(5, result_cdr.data(), static_cast<int>(result_cdr.size()));
  s.Blob(6, id.data(), static_cast<int>(id.size())).Step();
}

void GoalStore::Prune(int max_rows, double max_age_s) {
  Stmt old(db_, "DELETE FROM goals WHERE ended_at IS NOT NULL AND ended_at < ?");
  old.Real(1, NowS() - max_age_s).Step();
  Stmt many(db_, "DELETE FROM goals WHERE ended_at IS NOT NULL AND goal_id NOT IN "
                 "(SELECT goal_id FROM goals ORDER BY accepted_at DESC LIMIT ?)");
  many.Int(1, max_rows).Step();
}

}  // namespace tactex::dds::detail

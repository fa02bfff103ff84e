#pragma once
// Private: the service's durable memory of goals (ServiceConfig::state_dir),
// an SQLite database <state_dir>/<service>.sqlite. Every accepted goal id is
// written before its ACCEPTED goes out and its final state and result (the
// result sample's CDR) when it ends, so a restarted service never runs a goal
// it accepted before, and answers a re-delivered one from here. Bounded by
// count and age like the in-memory retention. Not thread-safe: the service
// calls it under its own mutex.
#include <optional>
#include <string>
#include <vector>

#include "tactex/dds/protocol.hpp"

struct sqlite3;

namespace tactex::dds::detail {

class GoalStore {
 public:
  struct Row {
    GoalStatusInfo status;   ///< id, client id, state, code, message (no revision)
    std::string result_cdr;  ///< msg::Result CDR, empty when none was kept
  };

  /// Opens or creates dir/<service>.sqlite (dir is created). Throws
  /// std::runtime_error naming the file and SQLite's reason.
  GoalStore(const std::string& dir, const std::string& service);
  ~GoalStore();
  GoalStore(const GoalStore&) = delete;
  GoalStore& operator=(const GoalStore&) = delete;

  const std::string& path() const { return path_; }
  /// Goals that were queued or running when the service stopped (crash,
  /// kill -9) end ABORTED service_restart; returns how many.
  int AbortUnfinished(const std::string& why);
  std::optional<Row> Find(const GoalId& id);
  /// Every ended goal, oldest end first (what a restarted service serves again).
  std::vector<Row> Ended();
  void Accepted(const GoalId& id, const std::string& client_id);
  void Ended(const GoalId& id, GoalState state, ReasonCode code, const std::string& message,
             const std::string& result_cdr);
  /// Keeps the newest max_rows goals and those that ended within max_age_s.
  void Prune(int max_rows, double max_age_s);

 private:
  void Exec(const std::string& sql);
  sqlite3* db_ = nullptr;
  std::string path_;
};

}  // namespace tactex::dds::detail

#pragma once
// Private: the service's memory of goals, an SQLite database: durable in
// <state_dir>/<service>[.N].sqlite (ServiceConfig::state_dir; N: the
// instance's slot when several instances share the directory), else in
// memory (the retained results `tactex fetch` reads, for this incarnation). Every accepted goal id is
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

  /// Opens or creates the first dir/<service>[.N].sqlite no live process
  /// holds (dir is created; a lock file beside it is held while this object
  /// lives), N in 2..16 after the unnumbered one; dir empty: in memory.
  /// Throws std::runtime_error naming the file and the reason.
  GoalStore(const std::string& dir, const std::string& service);
  ~GoalStore();
  GoalStore(const GoalStore&) = delete;
  GoalStore& operator=(const GoalStore&) = delete;

  const std::string& path() const { return path_; }
  /// Goals that were queued or running when the service stopped (crash,
  /// kill -9) end ABORTED service_restart; returns how many.
  int AbortUnfinished(const std::string& why);
  std::optional<Row> Find(const GoalId& id);
  /// The partial result (CDR) of a goal still running, replaced at every
  /// call: what survives when the service dies before the goal ends.
  void Checkpoint(const GoalId& id, const std::string& result_cdr);
  bool durable() const { return lock_fd_ >= 0; }
  void Accepted(const GoalId& id, const std::string& client_id);
  void Ended(const GoalId& id, GoalState state, ReasonCode code, const std::string& message,
             const std::string& result_cdr);
  /// Keeps the newest max_rows goals and those that ended within max_age_s.
  void Prune(int max_rows, double max_age_s);

 private:
  void Exec(const std::string& sql);
  static constexpr int kMaxSlots = 16;
  sqlite3* db_ = nullptr;
  int lock_fd_ = -1;
  std::string path_;
};

}  // namespace tactex::dds::detail

#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "tactex/dds/service_config.hpp"

namespace tactex::dds {

/// Counters a service keeps (all monotonic).
struct ServiceStats {
  std::uint64_t goals_received = 0, goals_accepted = 0, goals_rejected = 0;
  std::uint64_t goals_succeeded = 0, goals_canceled = 0, goals_aborted = 0;
  std::uint64_t malformed_samples = 0;  ///< dropped by the wrapped deserializers
  std::uint64_t ignored_samples = 0;    ///< addressed to another service, duplicates
  std::uint64_t failed_writes = 0;      ///< status / result writes the DataWriter refused
};

/// The DDS exploration service: takes goals, runs each in its own backend
/// instance (in a worker process or a thread, ServiceConfig::goal_isolation), publishes status, progress, cloud chunks, events and
/// results. Fast DDS stays behind the pimpl.
/// How much a service log line matters: kInfo what it does (goals accepted,
/// ended), kWarn what a user or a peer should act on (dropped samples, refused
/// requests, a face switched off), kError what it could not do (its store).
enum class LogLevel : std::uint8_t { kDebug = 0, kInfo, kWarn, kError };
const char* LogLevelName(LogLevel l);

class ExplorationService {
 public:
  using LogFn = std::function<void(const std::string&)>;
  using LeveledLogFn = std::function<void(LogLevel, const std::string&)>;
  /// Validates the config (throws std::invalid_argument) and loads the hand
  /// model; nothing is published until Start(). `log` gets every line
  /// (LogFn: without its level).
  explicit ExplorationService(ServiceConfig config, LogFn log = {});
  ExplorationService(ServiceConfig config, LeveledLogFn log);
  ~ExplorationService();  ///< Stop()s
  ExplorationService(const ExplorationService&) = delete;
  ExplorationService& operator=(const ExplorationService&) = delete;

  /// Creates the participant and endpoints; throws std::runtime_error.
  void Start();
  /// Ends running goals ABORTED (reason kShutdown), queued ones REJECTED,
  /// flushes results and deletes the entities. Idempotent.
  void Stop();
  bool running() const;
  const ServiceConfig& config() const;
  ServiceStats stats() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tactex::dds

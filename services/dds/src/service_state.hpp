#pragma once
// Private: per-goal bookkeeping of the service.
#include <array>
#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "goal_validation.hpp"
#include "goal_worker.hpp"

namespace tactex::dds::detail {

struct GoalRecord {
  using Clock = std::chrono::steady_clock;
  GoalId id{};
  std::string client_id;
  std::array<std::uint8_t, 12> client_participant{};  ///< who wrote the goal (DDS GUID prefix)
  std::string scene_name;
  std::array<std::uint8_t, 32> owner_digest{};  ///< SHA-256 of the goal's cancel token (ownership.hpp)
  GoalStatusInfo status;            ///< last published (guarded by the status mutex)
  std::optional<ValidGoal> goal;    ///< while queued
  std::optional<msg::GoalRequest> request;  ///< while queued: the sample, for a worker process
  std::shared_ptr<GoalOutbox> box;  ///< once started
  std::unique_ptr<GoalRunner> worker;
  std::thread thread;
  bool worker_joined = false;
  // publisher-thread state
  bool executing_published = false;
  std::uint32_t cloud_seq = 0, cloud_index = 0, event_seq = 0;
  std::atomic<bool> result_published{false};  ///< set by the publisher, read by the dispatcher
  std::vector<exploration::ContactPoint> contacts;  ///< so far, for the store's checkpoint (durable stores)
  std::vector<exploration::ReconfigurationEvent> events;
  Clock::time_point checkpointed_at{};
  std::size_t checkpointed_contacts = 0;
  // end bookkeeping (GoalDispatcher)
  std::atomic<bool> ended{false};
  Clock::time_point ended_at;
};

}  // namespace tactex::dds::detail

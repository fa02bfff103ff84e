// The service's book of goals without any DDS participant: admission against
// slots, queue and per-client quotas, the queue's order under a running
// quota, cancels that come before their goal, retention of ended goals.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>

#include "goal_dispatcher.hpp"

namespace tactex::dds::detail {
namespace {

using Kind = GoalDispatcher::Admission::Kind;
using Clock = GoalDispatcher::Clock;

RecordPtr Goal(int n, const std::string& client, const Secret& token = {}) {
  auto r = std::make_shared<GoalRecord>();
  r->id[0] = static_cast<std::uint8_t>(n);
  r->id[1] = static_cast<std::uint8_t>(n >> 8);
  r->client_id = client;
  r->owner_digest = TokenDigest(token);
  return r;
}

DispatchLimits Limits(int slots, int queue) {
  DispatchLimits l;
  l.max_concurrent_goals = slots;
  l.max_queued_goals = queue;
  return l;
}

// what the service does with an admitted goal: a runner takes the slot
void Start(GoalDispatcher& d, const RecordPtr& r) { d.Started(r); }

// and when the runner is done: the slot is free, the end goes out
void End(GoalDispatcher& d, const RecordPtr& r, Clock::time_point t) {
  d.FreeSlot();
  r->result_published = true;
  d.MarkEnded(r, t);
}

TEST(GoalDispatcher, StartsWhileSlotsAreFreeThenQueuesInOrderThenRefusesNamingTheLimits) {
  GoalDispatcher d(Limits(2, 2));
  const auto t = Clock::now();
  for (int i = 0; i < 2; ++i) {
    auto g = Goal(i, "alice");
    ASSERT_EQ(d.Admit(g, t).kind, Kind::kStart);
    Start(d, g);
  }
  auto q0 = Goal(2, "bob"), q1 = Goal(3, "carol");
  const auto a0 = d.Admit(q0, t), a1 = d.Admit(q1, t);
  EXPECT_EQ(a0.kind, Kind::kQueue);
  EXPECT_EQ(a0.queue_position, 0);
  EXPECT_EQ(a1.queue_position, 1);
  const auto full = d.Admit(Goal(4, "dave"), t);
  EXPECT_EQ(full.kind, Kind::kQueueFull);
  EXPECT_EQ(full.why, "queue full: 2 running, 2 queued");
  EXPECT_EQ(d.Find(Goal(4, "dave")->id), nullptr) << "a refused goal is not recorded";
  EXPECT_EQ(d.load().running, 2);
  EXPECT_EQ(d.load().queued, 2);
  EXPECT_EQ(d.NextToStart(), nullptr) << "no slot free";
  // a freed slot is room at once, before the next goal is started
  End(d, d.Active().front(), t);
  EXPECT_EQ(d.NextToStart(), q0);
  Start(d, q0);
  EXPECT_EQ(d.NextToStart(), nullptr);
}

TEST(GoalDispatcher, ARunningQuotaLetsOtherClientsOvertakeAndAQueueQuotaRefuses) {
  DispatchLimits l = Limits(2, 8);
  l.max_running_goals_per_client = 1;
  l.max_queued_goals_per_client = 2;
  GoalDispatcher d(l);
  const auto t = Clock::now();
  auto a0 = Goal(0, "alice");
  ASSERT_EQ(d.Admit(a0, t).kind, Kind::kStart);
  Start(d, a0);
  // alice is at her running quota: her next goals wait although a slot is free
  EXPECT_EQ(d.Admit(Goal(1, "alice"), t).kind, Kind::kQueue);
  EXPECT_EQ(d.Admit(Goal(2, "alice"), t).kind, Kind::kQueue);
  const auto q = d.Admit(Goal(3, "alice"), t);
  EXPECT_EQ(q.kind, Kind::kQuota);
  EXPECT_NE(q.why.find("max_queued_goals_per_client is 2"), std::string::npos) << q.why;
  EXPECT_NE(q.why.find("1 running of max_running_goals_per_client 1"), std::string::npos) << q.why;
  EXPECT_EQ(d.NextToStart(), nullptr) << "alice's queued goals wait for her running one";
  // bob takes the free slot past alice's queue
  auto b = Goal(4, "bob");
  EXPECT_EQ(d.Admit(b, t).kind, Kind::kStart);
  Start(d, b);
  End(d, a0, t);
  d.DropPublished();
  const RecordPtr next = d.NextToStart();
  ASSERT_NE(next, nullptr);
  EXPECT_EQ(next->id, Goal(1, "alice")->id) << "then alice's first queued goal";
}

TEST(GoalDispatcher, ARedeliveryIsKnownAndAnotherClientsIdIsADuplicate) {
  GoalDispatcher d(Limits(1, 1));
  auto g = Goal(7, "alice");
  d.Admit(g, Clock::now());
  EXPECT_EQ(d.Lookup(g->id, "alice"), GoalDispatcher::Seen::kRedelivery);
  EXPECT_EQ(d.Lookup(g->id, "mallory"), GoalDispatcher::Seen::kOtherClient);
  EXPECT_EQ(d.Lookup(Goal(8, "alice")->id, "alice"), GoalDispatcher::Seen::kNew);
}

TEST(GoalDispatcher, ACancelThatCameFirstEndsItsOwnersGoalOnArrivalForThirtySeconds) {
  GoalDispatcher d(Limits(2, 2));
  const auto t = Clock::now();
  Secret token{};
  token[0] = 42;
  d.RememberEarlyCancel(Goal(1, "alice")->id, "alice", token, t);
  // someone else's goal under that id, or without the token, is not canceled
  EXPECT_EQ(d.Admit(Goal(1, "alice"), t).kind, Kind::kStart) << "without the token";
  d.RememberEarlyCancel(Goal(2, "alice")->id, "alice", token, t);
  EXPECT_EQ(d.Admit(Goal(2, "alice", token), t + std::chrono::seconds(29)).kind, Kind::kCanceledEarly);
  d.RememberEarlyCancel(Goal(3, "alice")->id, "alice", token, t);
  d.Sweep(t + std::chrono::seconds(31));
  EXPECT_EQ(d.Admit(Goal(3, "alice", token), t + std::chrono::seconds(31)).kind, Kind::kStart)
      << "an early cancel is forgotten after 30 s";
}

TEST(GoalDispatcher, EndedGoalsAreForgottenAfterRetentionOrBeyondTheCountButNotBeforeTheirRunnerIsJoined) {
  DispatchLimits l = Limits(4, 0);
  l.max_retained_goals = 2;
  l.result_retention_s = 60.0;
  GoalDispatcher d(l);
  const auto t = Clock::now();
  for (int i = 0; i < 3; ++i) {
    auto g = Goal(i, "alice");
    d.Admit(g, t);
    Start(d, g);
    End(d, g, t);
  }
  d.Sweep(t);
  EXPECT_EQ(d.Find(Goal(0, "alice")->id), nullptr) << "beyond max_retained_goals";
  EXPECT_NE(d.Find(Goal(1, "alice")->id), nullptr);
  d.Sweep(t + std::chrono::seconds(61));
  EXPECT_EQ(d.known(), 0u) << "past result_retention_s";
  // a goal whose runner thread is not joined stays
  auto r = Goal(9, "bob");
  d.Admit(r, t);
  Start(d, r);
  r->worker = std::make_unique<GoalWorker>(ValidGoal{}, WorkerEnv{}, std::make_shared<GoalOutbox>(), [] {});
  End(d, r, t);
  d.Sweep(t + std::chrono::seconds(120));
  EXPECT_NE(d.Find(r->id), nullptr);
  ASSERT_EQ(d.Joinable(false).size(), 1u);
  r->worker_joined = true;
  d.Sweep(t + std::chrono::seconds(120));
  EXPECT_EQ(d.Find(r->id), nullptr);
}

TEST(GoalDispatcher, ACancelReachesOnlyUnendedGoalsAndUnqueueTakesAQueuedOne) {
  GoalDispatcher d(Limits(1, 2));
  const auto t = Clock::now();
  auto run = Goal(0, "alice"), queued = Goal(1, "alice"), other = Goal(2, "bob");
  d.Admit(run, t);
  Start(d, run);
  d.Admit(queued, t);
  d.Admit(other, t);
  const auto alices = d.Unended([](const GoalRecord& r) { return r.client_id == "alice"; });
  EXPECT_EQ(alices.size(), 2u);
  EXPECT_TRUE(d.Unqueue(queued));
  EXPECT_FALSE(d.Unqueue(queued));
  EXPECT_FALSE(d.Unqueue(run)) << "running, not queued";
  EXPECT_EQ(d.load().queued, 1);
  End(d, run, t);
  EXPECT_EQ(d.Unended([](const GoalRecord& r) { return r.client_id == "alice"; }).size(), 1u)
      << "the ended one is out of reach; the unqueued one is the caller's to end";
  EXPECT_EQ(d.TakeQueue().size(), 1u);
  EXPECT_EQ(d.load().queued, 0);
}

}  // namespace
}  // namespace tactex::dds::detail

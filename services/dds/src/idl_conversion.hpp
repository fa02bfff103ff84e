#pragma once
// Private: the one place where IDL wire types and core types meet.
#include <cstdint>
#include <string>
#include <vector>

#include "tactex/dds/protocol.hpp"
#include "tactex_msgs.h"

namespace tactex::dds::detail {

msg::GoalRequest ToIdl(const GoalSpec& goal, const std::string& service, const std::string& client_id);
/// Assumes the sample passed ValidateGoal (no checks here).
GoalSpec FromIdl(const msg::GoalRequest& m);

msg::SceneObject ToIdl(const hal::ObjectSpec& o);
hal::ObjectSpec FromIdl(const msg::SceneObject& m);
msg::ObjectEstimate ToIdl(const exploration::ObjectEstimate& e);
exploration::ObjectEstimate FromIdl(const msg::ObjectEstimate& m);

msg::GoalStatus ToIdl(const GoalStatusInfo& s);
GoalStatusInfo FromIdl(const msg::GoalStatus& m);

msg::Progress ToIdl(const GoalId& id, const std::string& client_id, const exploration::ProgressSample& p,
                   std::uint64_t stamp_ns);
exploration::ProgressSample FromIdl(const msg::Progress& m);

msg::CloudPoint ToIdl(const exploration::ContactPoint& c);
exploration::ContactPoint FromIdl(const msg::CloudPoint& m);

msg::ReconfigurationEvent ToIdl(const GoalId& id, const std::string& client_id, std::uint32_t seq,
                                const exploration::ReconfigurationEvent& e);
exploration::ReconfigurationEvent FromIdl(const msg::ReconfigurationEvent& m);

/// The result's cloud as parallel arrays; `out` keeps its capacity.
void ToIdl(const std::vector<exploration::ContactPoint>& cloud, msg::CloudArrays* out);
/// Every array holds the same number of points and has_normal is 0 or 1.
bool ConsistentCloud(const msg::CloudArrays& m);
/// Empty unless ConsistentCloud(m).
std::vector<exploration::ContactPoint> FromIdl(const msg::CloudArrays& m);

void ToIdl(const GoalResult& r, const std::string& client_id, msg::Result* out);
/// The cloud is empty unless ConsistentCloud(m.cloud()): check that first.
GoalResult FromIdl(const msg::Result& m);

msg::ServiceInfo ToIdl(const ServiceDescription& d);
ServiceDescription FromIdl(const msg::ServiceInfo& m);

}  // namespace tactex::dds::detail

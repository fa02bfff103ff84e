#pragma once

#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "sim_backend.hpp"
#include "tactex/hal/hand_description.hpp"
#include "tactex/hal/object_spec.hpp"

namespace tactex::sim::test {

inline std::string SourcePath(const std::string& rel) { return std::string(TACTEX_SOURCE_DIR) + "/" + rel; }

inline std::shared_ptr<const hal::HandDescription> Hand() {
  static auto hand = hal::HandDescription::FromUrdfFile(SourcePath("models/tactex_hand.urdf"));
  return hand;
}

/// A backend configuration and the scene object it is configured with.
struct Setup {
  hal::BackendConfig config;
  std::optional<hal::ObjectSpec> object;
};

inline Setup Config(std::optional<hal::ObjectSpec> object, const std::string& options = "") {
  Setup c;
  c.config.hand = Hand();
  c.object = std::move(object);
  c.config.options_yaml = options;
  return c;
}

/// Sets the object, then configures (a SimBackend or a HardwareHandle).
template <class B>
hal::Status Configure(B& b, const Setup& c) {
  hal::Status s = b.SetObject(c.object);
  if (!s.ok()) return s;
  if constexpr (std::is_same_v<B, SimBackend>) return b.OnConfigure(c.config);
  else return b.Configure(c.config);
}

inline Eigen::Isometry3d At(const Eigen::Vector3d& p, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

inline hal::ObjectSpec Sphere(const Eigen::Vector3d& p, double r) {
  hal::ObjectSpec o;
  o.kind = hal::ObjectSpec::Kind::kSphere;
  o.radius = r;
  o.X_WO = At(p);
  return o;
}

/// A configured and activated backend; fails the test if that fails.
inline std::unique_ptr<SimBackend> Make(const Setup& c) {
  auto b = std::make_unique<SimBackend>();
  hal::Status s = Configure(*b, c);
  EXPECT_TRUE(s.ok()) << s.ToString();
  if (!s.ok()) return nullptr;
  EXPECT_TRUE(b->OnActivate().ok());
  return b;
}

/// Advances n periods; returns the first non-ok status (or ok).
inline hal::Status Run(SimBackend& b, int n) {
  for (int i = 0; i < n; ++i) {
    hal::Status s = b.Advance();
    if (!s.ok()) return s;
  }
  return hal::Status::Ok();
}

inline hal::CartesianCommand Push(int rcp, const Eigen::Vector3d& v_W, double max_force = 0.0) {
  hal::CartesianCommand c;
  c.rcps.push_back({rcp, v_W, max_force});
  return c;
}

}  // namespace tactex::sim::test

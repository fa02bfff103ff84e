#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "object_model.hpp"
#include "pad_sensor_model.hpp"
#include "sim_params.hpp"
#include "sim_world.hpp"
#include "tactex/hal/backend.hpp"

namespace tactex::sim {

/// The ODE simulation as a HAL backend ("sim"). Joints, tactile pads, native
/// Cartesian virtual actuators and ground truth. OnConfigure builds a fresh
/// world (and so resets a fault); options come from BackendConfig::options_yaml
/// (see SimParams).
class SimBackend final : public hal::Backend,
                         public hal::JointInterface,
                         public hal::TactileInterface,
                         public hal::CartesianInterface,
                         public hal::SceneInterface {
 public:
  std::string name() const override { return "sim"; }
  hal::Status OnConfigure(const hal::BackendConfig& config) override;
  hal::Status OnActivate() override;
  hal::Status OnDeactivate() override;
  hal::Status Advance() override;
  double Now() const override;

  hal::JointInterface* joints() override { return this; }
  hal::TactileInterface* pads() override { return this; }
  hal::CartesianInterface* cartesian() override { return this; }
  hal::SceneInterface* scene() override { return this; }
  /// Every kind: analytic shapes as ODE primitives, meshes as trimeshes.
  std::vector<hal::ObjectSpec::Kind> SupportedKinds() const override;
  /// Checked (and a mesh loaded) at the next OnConfigure.
  hal::Status SetObject(const std::optional<hal::ObjectSpec>& object) override;
  const hal::GroundTruthInterface* ground_truth() const override { return object_.get(); }

  hal::Status ReadJoints(hal::JointState* out) override;
  hal::Status WriteJoints(const hal::JointCommand& cmd) override;
  hal::Status ReadPads(std::vector<hal::PadReading>* out) override;
  hal::Status WriteCartesian(const hal::CartesianCommand& cmd) override;

  /// The world, for tests and benchmarks (nullptr before OnConfigure).
  SimWorld* world() { return world_.get(); }

 private:
  /// Runs f; an ODE assertion inside it faults the world instead of escaping.
  template <class F>
  hal::Status Guarded(F&& f);

  std::shared_ptr<const hal::HandDescription> hand_;
  std::shared_ptr<const ObjectModel> object_;
  std::optional<hal::ObjectSpec> next_object_;
  std::unique_ptr<SimWorld> world_;
  std::optional<PadSensorModel> sensor_;
  std::vector<hal::PadReading> readings_;
  double t_activated_ = 0.0;
};

}  // namespace tactex::sim

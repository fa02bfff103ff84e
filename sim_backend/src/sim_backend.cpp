#include "sim_backend.hpp"

#include <exception>

namespace tactex::sim {

template <class F>
hal::Status SimBackend::Guarded(F&& f) {
  try {
    return f();
  } catch (const OdeFatalError& e) {
    world_->MarkFaulted(e.what());
    return hal::Status::Fault(std::string("sim backend: ") + e.what());
  }
}

std::vector<hal::ObjectSpec::Kind> SimBackend::SupportedKinds() const {
  using K = hal::ObjectSpec::Kind;
  return {K::kSphere, K::kCylinder, K::kBox, K::kCapsule, K::kMesh};
}

hal::Status SimBackend::SetObject(const std::optional<hal::ObjectSpec>& object) {
  next_object_ = object;
  return hal::Status::Ok();
}

hal::Status SimBackend::OnConfigure(const hal::BackendConfig& config) {
  try {
    if (!config.hand) return hal::Status::InvalidArgument("BackendConfig.hand is required");
    SimParams params = SimParams::FromYaml(config.options_yaml);
    auto object = next_object_ ? std::make_shared<const ObjectModel>(*next_object_) : nullptr;
    auto world = std::make_unique<SimWorld>(config.hand, object, params, config.control_period_s);
    PadSensorModel sensor(*config.hand, params);
    // commit only once everything was built
    world_.reset();
    hand_ = config.hand;
    object_ = std::move(object);
    world_ = std::move(world);
    sensor_.emplace(std::move(sensor));
    readings_ = sensor_->Apply(*world_, 0.0);
    t_activated_ = 0.0;
    return hal::Status::Ok();
  } catch (const std::exception& e) {
    return hal::Status::InvalidArgument(e.what());
  }
}

hal::Status SimBackend::OnActivate() {
  if (!world_) return hal::Status::WrongState("sim backend: activate before configure");
  t_activated_ = world_->time();
  return hal::Status::Ok();
}

hal::Status SimBackend::OnDeactivate() {
  if (!world_) return hal::Status::WrongState("sim backend: deactivate before configure");
  return Guarded([&] {
    // release every actuator: the hand rests on its joint friction
    world_->actuators().SetCartesianCommand(*hand_, hal::CartesianCommand{});
    hal::JointCommand none;
    none.mode.assign(hand_->num_dofs(), hal::JointCommand::Mode::kNone);
    none.target = Eigen::VectorXd::Zero(hand_->num_dofs());
    world_->actuators().SetJointCommand(*hand_, none);
    return hal::Status::Ok();
  });
}

hal::Status SimBackend::Advance() {
  if (!world_) return hal::Status::WrongState("sim backend: Advance before configure");
  hal::Status s = world_->Advance();
  if (!s.ok()) return s;
  return Guarded([&] {
    readings_ = sensor_->Apply(*world_, Now());
    return hal::Status::Ok();
  });
}

double SimBackend::Now() const { return world_ ? world_->time() - t_activated_ : 0.0; }

hal::Status SimBackend::ReadJoints(hal::JointState* out) {
  if (!world_) return hal::Status::WrongState("sim backend: ReadJoints before configure");
  if (!out) return hal::Status::InvalidArgument("ReadJoints: out is null");
  return Guarded([&] {
    world_->ReadJoints(&out->position, &out->velocity, &out->effort);
    out->stamp_s = Now();
    return hal::Status::Ok();
  });
}

hal::Status SimBackend::WriteJoints(const hal::JointCommand& cmd) {
  if (!world_) return hal::Status::WrongState("sim backend: WriteJoints before configure");
  if (world_->faulted()) return hal::Status::Fault("sim backend: faulted, re-configure to reset");
  return Guarded([&] { return world_->actuators().SetJointCommand(*hand_, cmd); });
}

hal::Status SimBackend::ReadPads(std::vector<hal::PadReading>* out) {
  if (!world_) return hal::Status::WrongState("sim backend: ReadPads before configure");
  if (!out) return hal::Status::InvalidArgument("ReadPads: out is null");
  *out = readings_;
  return hal::Status::Ok();
}

hal::Status SimBackend::WriteCartesian(const hal::CartesianCommand& cmd) {
  if (!world_) return hal::Status::WrongState("sim backend: WriteCartesian before configure");
  if (world_->faulted()) return hal::Status::Fault("sim backend: faulted, re-configure to reset");
  return Guarded([&] { return world_->actuators().SetCartesianCommand(*hand_, cmd); });
}

}  // namespace tactex::sim

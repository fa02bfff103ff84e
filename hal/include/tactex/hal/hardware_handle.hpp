#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tactex/hal/backend.hpp"
#include "tactex/hal/kinematics.hpp"
#include "tactex/hal/plugin_loader.hpp"

namespace tactex::hal {

class DifferentialIkAdapter;

/// Owns one backend and enforces its lifecycle:
/// unconfigured -configure-> inactive -activate-> active -deactivate-> inactive.
/// Any call in the wrong state returns Status::WrongState and does nothing.
/// A backend fault moves the handle to kFault; only Deactivate is allowed then.
/// Cartesian commands go to the backend's native capability when it has one,
/// otherwise through a differential IK adapter over the joint interface; a
/// controller writes MotionCommands and never needs to know which.
class HardwareHandle final {
 public:
  enum class State { kUnconfigured, kInactive, kActive, kFault };
  /// CPU time of the calling thread spent in the backend's Advance() since
  /// Configure (for a simulation: the physics of each control period), kept
  /// only after EnableAdvanceTiming (two clock reads per period; tools only).
  struct AdvanceTiming {
    long calls = 0;
    double cpu_s = 0.0;      ///< total [s]
    double max_cpu_s = 0.0;  ///< longest single call [s]
  };

  explicit HardwareHandle(LoadedBackend loaded);
  ~HardwareHandle();
  HardwareHandle(const HardwareHandle&) = delete;
  HardwareHandle& operator=(const HardwareHandle&) = delete;

  State state() const { return state_; }
  const std::string& backend_name() const { return name_; }
  bool has_native_cartesian() const;

  Status Configure(const BackendConfig& config);
  Status Activate();
  Status Deactivate();

  Status ReadJoints(JointState* out);
  Status WriteJoints(const JointCommand& cmd);
  Status ReadPads(std::vector<PadReading>* out);
  Status WriteCartesian(const CartesianCommand& cmd);
  /// The period's command: tasks and joint command (MotionCommand); on a
  /// native backend the Cartesian part is written first, then the joints.
  Status Write(const MotionCommand& cmd);
  Status Advance();
  double Now() const;
  void EnableAdvanceTiming(bool on) { timing_on_ = on; }
  const AdvanceTiming& advance_timing() const { return timing_; }
  /// Called on the caller's thread after every backend Advance() returns
  /// (whatever its status), with the number of Advance calls since Activate.
  /// For supervisors (a watchdog's heartbeat); empty: none.
  void SetAdvanceCallback(std::function<void(long)> cb) { on_advance_ = std::move(cb); }

  /// The backend's scene capability (simulation, stub), nullptr if none.
  SceneInterface* scene();
  /// Sets the object the next Configure builds (SceneInterface::SetObject);
  /// kUnsupported when the backend hosts no objects. Not while active.
  Status SetObject(const std::optional<ObjectSpec>& object);
  /// Ground truth if the backend's scene has one (simulation); never for control.
  const GroundTruthInterface* ground_truth() const;
  const HandDescription& hand() const { return *hand_; }
  const Kinematics& kinematics() const { return *kinematics_; }

 private:
  Status Require(State s, const char* call) const;
  Status CheckJoints(const JointCommand& cmd) const;
  Status CheckCartesian(const CartesianCommand& cmd) const;
  Status Track(Status s);  // moves to kFault on backend faults

  LoadedBackend loaded_;
  std::string name_;
  State state_ = State::kUnconfigured;
  std::shared_ptr<const HandDescription> hand_;
  std::unique_ptr<Kinematics> kinematics_;
  std::unique_ptr<DifferentialIkAdapter> ik_;
  AdvanceTiming timing_;
  bool timing_on_ = false;
  std::function<void(long)> on_advance_;
  long advance_calls_ = 0;
};

const char* StateName(HardwareHandle::State s);

/// Realises Cartesian commands on a joint-only backend: reads joint state,
/// solves the damped-least-squares differential IK (the RCP tasks by their
/// priority levels and weights, the palm's orientation last), writes joint
/// velocities. The one IK policy for every joint-only backend.
class DifferentialIkAdapter final : public CartesianInterface {
 public:
  DifferentialIkAdapter(const Kinematics& kin, JointInterface* joints, DifferentialIkParams p = {});
  Status WriteCartesian(const CartesianCommand& cmd) override;
  /// As MotionCommand describes for a joint-only backend; `cmd` is valid
  /// (checked by the handle). A non-finite joint state or solution: kFault.
  Status Write(const MotionCommand& cmd);

 private:
  const Kinematics& kin_;
  JointInterface* joints_;
  DifferentialIkParams params_;
};

}  // namespace tactex::hal

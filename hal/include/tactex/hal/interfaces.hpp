#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tactex/hal/object_spec.hpp"
#include "tactex/hal/status.hpp"

namespace tactex::hal {

struct JointState {
  Eigen::VectorXd position;  ///< [rad or m], one per HandDescription coordinate
  Eigen::VectorXd velocity;  ///< [rad/s]
  Eigen::VectorXd effort;    ///< [N m]
  double stamp_s = 0.0;      ///< backend time of the reading [s]
};

/// Per-coordinate joint command. Modes may be mixed. Each write replaces the
/// previous command of every joint: a joint in kNone is not driven (it is
/// held only by its friction) until a later write commands it again.
struct JointCommand {
  enum class Mode : unsigned char { kNone, kPosition, kVelocity };
  std::vector<Mode> mode;       ///< one per coordinate
  Eigen::VectorXd target;       ///< position [rad] or velocity [rad/s]
  Eigen::VectorXd max_effort;   ///< force limit [N m]; <= 0 means the joint's URDF limit
  /// Convenience: all coordinates in one mode with the given targets.
  static JointCommand Uniform(Mode m, const Eigen::VectorXd& target);
};

/// Reading of one tactile pad. Only the first contact is reported when
/// several exist (paper IV.D); no force vector (paper III).
struct PadReading {
  bool in_contact = false;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< contact location in world [m]
  bool has_local = false;
  Eigen::Vector3d p_S = Eigen::Vector3d::Zero();  ///< contact location in the pad frame [m]
  double stamp_s = 0.0;
};

/// A velocity applied to one RCP by a force-limited virtual actuator.
struct RcpVelocityCommand {
  int rcp = -1;                                   ///< index into HandDescription::rcps()
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< [m/s]
  double max_force = 0.0;                         ///< [N], <= 0: backend default
  /// How the differential-IK adapter trades this task off against the others
  /// on a joint-only backend (a native backend's actuators each apply their
  /// own force limit and ignore both): the weight within its priority level
  /// (> 0), and the level, 0 served first, each level in the joint motion the
  /// lower ones leave free; -1: 0 for the TCP, 1 for every other RCP.
  double weight = 1.0;
  int priority = -1;
};

/// Force-limited palm orientation target (paper IV.F).
struct PalmOrientationCommand {
  bool enabled = false;
  Eigen::Vector3d n_target_W = Eigen::Vector3d::UnitZ();  ///< desired palm normal (unit)
  double gain = 2.0;        ///< angular velocity per radian of error [1/s]
  double max_torque = 0.0;  ///< [N m], <= 0: backend default
};

struct CartesianCommand {
  std::vector<RcpVelocityCommand> rcps;
  PalmOrientationCommand palm;
};

/// What a controller commands for one control period, the same for every
/// backend: Cartesian tasks and a joint-space command beside them. A backend
/// with native Cartesian control realises the tasks by its virtual actuators
/// and drives the joint command by its joint motors. On a joint-only backend
/// the differential-IK adapter solves the tasks for joint velocities, adds the
/// joint command's velocity entries to them (their effort limits do not
/// apply), takes its position entries as they are, and clamps the velocities
/// to the URDF limits. `joints` empty (no entries): no joint command.
struct MotionCommand {
  CartesianCommand cartesian;
  JointCommand joints;
};

/// Joint state read and joint command write.
class JointInterface {
 public:
  virtual ~JointInterface() = default;
  virtual Status ReadJoints(JointState* out) = 0;
  virtual Status WriteJoints(const JointCommand& cmd) = 0;
};

/// Tactile pad read, one reading per HandDescription::pads() entry.
class TactileInterface {
 public:
  virtual ~TactileInterface() = default;
  virtual Status ReadPads(std::vector<PadReading>* out) = 0;
};

/// Optional native Cartesian capability (virtual actuators). Commands stay in
/// force until replaced; an empty command releases all actuators.
class CartesianInterface {
 public:
  virtual ~CartesianInterface() = default;
  virtual Status WriteCartesian(const CartesianCommand& cmd) = 0;
};

/// Evaluation-only ground truth of the object; never used by the controller.
class GroundTruthInterface {
 public:
  virtual ~GroundTruthInterface() = default;
  /// Unsigned distance from a world point to the object's surface [m].
  virtual double DistanceToSurface(const Eigen::Vector3d& p_W) const = 0;
  /// n points uniformly distributed over the surface (seeded).
  virtual std::vector<Eigen::Vector3d> SampleSurface(int n, unsigned seed) const = 0;
};

/// Optional capability of a backend that hosts an object in front of the
/// hand: a simulation builds it, the stub feels a virtual one; a real hand
/// has none (its object is simply there). The object is set before
/// Configure, which builds it.
class SceneInterface {
 public:
  virtual ~SceneInterface() = default;
  /// The object kinds SetObject accepts; valid before any Configure.
  virtual std::vector<ObjectSpec::Kind> SupportedKinds() const = 0;
  /// The object the next Configure builds (nullopt: none). kUnsupported for
  /// a kind outside SupportedKinds(); a bad spec is kInvalidArgument here
  /// or at the next Configure (a mesh file is read there).
  virtual Status SetObject(const std::optional<ObjectSpec>& object) = 0;
  /// Evaluation-only ground truth of the configured object; nullptr if none.
  virtual const GroundTruthInterface* ground_truth() const = 0;
};

}  // namespace tactex::hal

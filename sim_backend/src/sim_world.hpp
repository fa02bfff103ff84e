#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <ode/ode.h>

#include "actuators.hpp"
#include "capsule_mesh_collider.hpp"
#include "ode_context.hpp"
#include "ode_trimesh.hpp"
#include "object_model.hpp"
#include "sim_params.hpp"
#include "tactex/hal/hand_description.hpp"
#include "tactex/hal/status.hpp"

namespace tactex::sim {

/// One link mapped onto an ODE body (links joined by fixed joints share one).
struct LinkRec {
  int body = -1;                                       ///< -1: static (the arm base)
  Eigen::Isometry3d X_BL = Eigen::Isometry3d::Identity();  ///< link frame in body frame
};

/// One non-fixed URDF joint realised as an ODE hinge or slider.
struct JointRec {
  dJointID id = nullptr;
  int joint = -1;          ///< index into HandDescription::joints()
  bool hinge = true;       ///< false: slider (prismatic)
  double q_offset = 0.0;   ///< URDF position at build time (ODE reads 0 there)
  dJointFeedback feedback{};
  // the rigid chain at ODE's zero, for the joint projection (parent body frame,
  // the world for a static parent)
  int parent_body = -1, child_body = -1;
  Eigen::Isometry3d X_PC0 = Eigen::Isometry3d::Identity();  ///< child body pose at q = 0
  Eigen::Vector3d anchor_P = Eigen::Vector3d::Zero(), axis_P = Eigen::Vector3d::UnitZ();
};

/// What a geom is, stored as its user data for the near callback.
struct GeomTag {
  enum class Kind { kRobot, kObject, kGround } kind = Kind::kRobot;
  int body = -1;  ///< robot body, -1 static
  int link = -1;
};

/// Raw (noise-free) first contact of one pad in the last control period.
struct RawPadContact {
  bool in_contact = false;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  int substep = -1;
};

/// The ODE world of one simulation instance: arm + hand bodies built from the
/// HandDescription at its home pose, the ground plane and the fixed object.
/// Not thread-safe; one instance per thread at a time. Deterministic: the same
/// scene, options and commands give bitwise the same states, also with other
/// worlds stepped in between on the same thread (ODE's random generator,
/// process-global, is saved and restored around each step); worlds stepped
/// concurrently on different threads stay valid but lose bitwise repeatability. Throws
/// std::invalid_argument from the constructor for a scene that cannot be
/// built (object intersecting the start pose, degenerate model).
class SimWorld {
 public:
  SimWorld(std::shared_ptr<const hal::HandDescription> hand, std::shared_ptr<const ObjectModel> object,
           const SimParams& params, double control_period_s);
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  /// Steps one control period (params.substeps physics steps). Returns
  /// Fault naming the body when a body goes non-finite or too fast; every
  /// later call returns Fault as well.
  hal::Status Advance();
  double time() const { return time_; }
  bool faulted() const { return !fault_.empty(); }

  /// Joint coordinates in HandDescription q order.
  void ReadJoints(Eigen::VectorXd* q, Eigen::VectorXd* qd, Eigen::VectorXd* effort) const;
  const std::vector<RawPadContact>& pad_contacts() const { return pad_hits_; }
  Eigen::Isometry3d LinkPose(int link) const;
  Eigen::Vector3d RcpPosition(int rcp) const;
  /// Mean outward palm normal in world (unit).
  Eigen::Vector3d PalmNormal() const;
  /// Pose of the object's collision geom (identity without an object).
  Eigen::Isometry3d ObjectPose() const;
  /// Number of dynamic bodies (the object has none: it is a static geom).
  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  /// Contact joints created in the last physics substep.
  int num_contacts() const { return num_contacts_; }
  /// Largest constraint violation of the joints now: for a hinge the distance
  /// between its anchor on the child and on the parent body [m] (diagnostics).
  double MaxJointSeparation() const;

  Actuators& actuators() { return actuators_; }
  const hal::HandDescription& hand() const { return *hand_; }

  /// Marks the world faulted for good (an ODE assertion outside Advance).
  void MarkFaulted(const std::string& why) { fault_ = why; }

  /// Test hook: overwrite the linear velocity of a link's body.
  void SetLinkVelocityForTest(int link, const Eigen::Vector3d& v_W);
  /// Test hook: the physics substep ODE is given (0 makes ODE assert).
  void SetSubstepForTest(double dt) { dt_ = dt; }

 private:
  friend class WorldBuilder;
  friend class Actuators;
  void ConfigureWorld();
  void Destroy();
  void Collide(int substep);
  static void NearCallback(void* data, dGeomID o1, dGeomID o2);
  void HandleContacts(dGeomID o1, dGeomID o2);
  /// The capsule (o1 or o2) against the mesh object through capsule_collider_.
  int CollideCapsuleMesh(dGeomID o1, dGeomID o2, dGeomID capsule, int max_contacts);
  /// Whether the capsule may touch the mesh object (capsule_collider_'s bound).
  bool CapsuleNearMesh(dGeomID cap) const;
  void CapsuleAxis(dGeomID cap, Eigen::Vector3d* a_O, Eigen::Vector3d* b_O, double* radius) const;
  int DropDuplicateContacts(int n);  // compacts contact_buf_[0, n), returns the count kept
  void RecordPadContact(int body, const Eigen::Vector3d& p_W);
  std::string CheckBodies() const;
  hal::Status Substep(int k);
  void ProjectJoints();

  OdeContext ode_;  // first member: ODE initialised before, closed after everything else
  std::shared_ptr<const hal::HandDescription> hand_;
  std::shared_ptr<const ObjectModel> object_;
  SimParams params_;
  double dt_ = 0.002;
  double time_ = 0.0;
  std::string fault_;

  dWorldID world_ = nullptr;
  // the world's own step threading implementation: without one every world
  // shares ODE's single default, whose job list is not thread-safe
  dThreadingImplementationID threading_ = nullptr;
  dSpaceID robot_space_ = nullptr;
  dJointGroupID contacts_ = nullptr;
  dGeomID ground_ = nullptr;
  dGeomID object_geom_ = nullptr;
  std::unique_ptr<OdeTriMeshData> mesh_data_;  // mesh objects
  std::unique_ptr<CapsuleMeshCollider> capsule_collider_;  // mesh objects: the tree over its triangles
  Eigen::Isometry3d X_OW_ = Eigen::Isometry3d::Identity();  // world in the object's frame
  bool own_capsule_contacts_ = false;  // capsule_mesh_collider == kTactex, read once

  std::vector<dBodyID> bodies_;
  std::vector<std::string> body_names_;
  std::vector<LinkRec> links_;
  std::vector<JointRec> joints_;
  std::vector<int> dof_joint_rec_;    // q coordinate -> joints_ index
  std::vector<int> joint_rec_of_;     // HandDescription joint -> joints_ index, -1 fixed
  std::vector<GeomTag> tags_;         // owned storage, geoms point into it (reserved, stable)
  std::vector<char> self_allowed_;    // (nb+1)^2 body pairs, index nb = static
  std::vector<RawPadContact> pad_hits_;
  std::vector<std::vector<int>> pads_of_body_;
  int substep_ = -1;
  int num_contacts_ = 0;
  unsigned long rand_seed_ = 0;  // this world's state of ODE's global dRand
  std::vector<dContact> contact_buf_;
  std::vector<double> proj_q_, proj_qd_;  // scratch of ProjectJoints
  Actuators actuators_;
};

}  // namespace tactex::sim

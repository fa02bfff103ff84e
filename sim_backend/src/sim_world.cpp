#include "sim_world.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ode_util.hpp"
#include "world_builder.hpp"

namespace tactex::sim {
namespace {

const GeomTag& Tag(dGeomID g) { return *static_cast<const GeomTag*>(dGeomGetData(g)); }

// distance from p (pad frame) to the outside of the pad shape, <= 0 inside
double OutsideDistance(const hal::Shape& s, const Eigen::Vector3d& p) {
  switch (s.kind) {
    case hal::Shape::Kind::kSphere: return p.norm() - s.radius;
    case hal::Shape::Kind::kBox: return (p.cwiseAbs() - 0.5 * s.size).maxCoeff();
    case hal::Shape::Kind::kCapsule: {
      double z = std::max(-0.5 * s.length, std::min(0.5 * s.length, p.z()));
      return (p - Eigen::Vector3d(0, 0, z)).norm() - s.radius;
    }
    case hal::Shape::Kind::kCylinder:
      return std::max(std::hypot(p.x(), p.y()) - s.radius, std::abs(p.z()) - 0.5 * s.length);
  }
  return 1e9;
}

}  // namespace

SimWorld::SimWorld(std::shared_ptr<const hal::HandDescription> hand, std::shared_ptr<const ObjectModel> object,
                   const SimParams& params, double control_period_s)
    : hand_(std::move(hand)), object_(std::move(object)), params_(params) {
  if (!hand_) throw std::invalid_argument("BackendConfig.hand is required");
  if (!(std::isfinite(control_period_s) && control_period_s > 0 && control_period_s <= 10))
    throw std::invalid_argument("BackendConfig.control_period_s must be in (0, 10] s");
  params_.Validate();
  dt_ = control_period_s / params_.substeps;
  own_capsule_contacts_ = params_.capsule_mesh_collider == CapsuleCollider::kTactex;
  world_ = dWorldCreate();
  threading_ = dThreadingAllocateSelfThreadedImplementation();
  if (!threading_) {
    dWorldDestroy(world_);
    world_ = nullptr;
    throw std::runtime_error("ODE: dThreadingAllocateSelfThreadedImplementation failed");
  }
  dWorldSetStepThreadingImplementation(world_, dThreadingImplementationGetFunctions(threading_), threading_);
  robot_space_ = dSimpleSpaceCreate(nullptr);
  contacts_ = dJointGroupCreate(0);
  ConfigureWorld();
  try {
    WorldBuilder::Build(*this);
  } catch (...) {
    Destroy();
    throw;
  }
  pad_hits_.assign(hand_->pads().size(), RawPadContact{});
  pads_of_body_.assign(bodies_.size(), {});
  for (size_t p = 0; p < hand_->pads().size(); ++p) {
    int b = links_[hand_->pads()[p].link].body;
    if (b >= 0) pads_of_body_[b].push_back(static_cast<int>(p));
  }
  contact_buf_.resize(params_.max_contacts_per_pair);
  actuators_.Build(*this);
}

SimWorld::~SimWorld() { Destroy(); }

void SimWorld::Destroy() {
  if (!world_) return;
  if (object_geom_) dGeomDestroy(object_geom_);
  if (ground_) dGeomDestroy(ground_);
  mesh_data_.reset();  // after the geom made from it
  dSpaceDestroy(robot_space_);  // destroys the robot geoms it contains
  dJointGroupDestroy(contacts_);
  dWorldDestroy(world_);  // destroys bodies and joints; frees a wait object through threading_
  dThreadingFreeImplementation(threading_);
  threading_ = nullptr;
  world_ = nullptr;
}

void SimWorld::ConfigureWorld() {
  dWorldSetGravity(world_, 0, 0, -9.81);
  dWorldSetERP(world_, params_.erp);
  dWorldSetCFM(world_, params_.cfm);
  dWorldSetContactMaxCorrectingVel(world_, params_.contact_max_correcting_vel);
  dWorldSetContactSurfaceLayer(world_, params_.contact_surface_layer);
  dWorldSetQuickStepNumIterations(world_, params_.solver_iterations);
  dWorldSetQuickStepW(world_, params_.sor);
  dWorldSetAutoDisableFlag(world_, 0);
}

hal::Status SimWorld::Advance() {
  if (faulted()) return hal::Status::Fault(fault_ + " (re-configure to reset)");
  OdeContext::PrepareThread();
  for (auto& h : pad_hits_) h = RawPadContact{};
  // a state corrupted between steps must never reach ODE (its asserts abort)
  fault_ = CheckBodies();
  if (faulted()) return hal::Status::Fault(fault_);
  for (int k = 0; k < params_.substeps; ++k) {
    hal::Status s;
    try {
      s = Substep(k);
    } catch (const OdeFatalError& e) {
      // ODE's state after the interrupted call is not trusted: fault for good
      std::ostringstream m;
      m << e.what() << " at t = " << time_ + dt_ * (k + 1) << " s";
      fault_ = m.str();
      return hal::Status::Fault(fault_);
    }
    if (!s.ok()) return s;
  }
  time_ += dt_ * params_.substeps;
  return hal::Status::Ok();
}

hal::Status SimWorld::Substep(int k) {
  actuators_.Apply(*this);
  Collide(k);
  // quickstep reorders constraints with ODE's process-wide random generator:
  // each world carries its own seed so results do not depend on other worlds
  {
    std::lock_guard<std::mutex> lock(OdeContext::StepMutex());
    dRandSetSeed(rand_seed_);
    if (params_.solver == Solver::kDirect) dWorldStep(world_, dt_);
    else dWorldQuickStep(world_, dt_);
    rand_seed_ = dRandGetSeed();
  }
  dJointGroupEmpty(contacts_);
  // quickstep's unconverged velocities do not survive the projection (it then
  // feeds energy into the arm): only the direct solver's nearly exact ones are projected
  if (params_.joint_projection && params_.solver == Solver::kDirect) ProjectJoints();
  std::vector<std::string> msgs = OdeContext::TakeMessages();
  if (!msgs.empty() && params_.fault_on_ode_message) fault_ = msgs.front();
  if (fault_.empty()) fault_ = CheckBodies();
  if (!faulted()) return hal::Status::Ok();
  std::ostringstream s;
  s << fault_ << " at t = " << time_ + dt_ * (k + 1) << " s";
  fault_ = s.str();
  return hal::Status::Fault(fault_);
}

std::string SimWorld::CheckBodies() const {
  for (size_t i = 0; i < bodies_.size(); ++i) {
    dBodyID b = bodies_[i];
    const Eigen::Vector3d p = ToEigen(dBodyGetPosition(b)), v = ToEigen(dBodyGetLinearVel(b));
    const Eigen::Vector3d w = ToEigen(dBodyGetAngularVel(b));
    const dReal* q = dBodyGetQuaternion(b);
    bool finite = p.allFinite() && v.allFinite() && w.allFinite();
    for (int k = 0; k < 4; ++k) finite = finite && std::isfinite(q[k]);
    const double speed = v.norm(), spin = w.norm();
    if (finite && speed <= params_.max_linear_speed && spin <= params_.max_angular_speed) continue;
    std::ostringstream s;  // only on the failure path: this runs every substep
    s << "body '" << body_names_[i] << "' ";
    if (!finite) s << "has a non-finite state";
    else if (speed > params_.max_linear_speed)
      s << "linear speed " << speed << " m/s exceeds max_linear_speed " << params_.max_linear_speed;
    else
      s << "angular speed " << spin << " rad/s exceeds max_angular_speed " << params_.max_angular_speed;
    return s.str();
  }
  return {};
}

void SimWorld::Collide(int substep) {
  substep_ = substep;
  num_contacts_ = 0;
  if (object_geom_) dSpaceCollide2(reinterpret_cast<dGeomID>(robot_space_), object_geom_, this, &NearCallback);
  dSpaceCollide2(reinterpret_cast<dGeomID>(robot_space_), ground_, this, &NearCallback);
  if (params_.self_collision) dSpaceCollide(robot_space_, this, &NearCallback);
}

void SimWorld::NearCallback(void* data, dGeomID o1, dGeomID o2) {
  // a C callback: nothing here may throw
  static_cast<SimWorld*>(data)->HandleContacts(o1, o2);
}

void SimWorld::HandleContacts(dGeomID o1, dGeomID o2) {
  const GeomTag& t1 = Tag(o1);
  const GeomTag& t2 = Tag(o2);
  if (t1.body < 0 && t2.body < 0) return;  // static against static
  const bool self = t1.kind == GeomTag::Kind::kRobot && t2.kind == GeomTag::Kind::kRobot;
  if (self) {
    const int nb = static_cast<int>(bodies_.size());
    int a = t1.body < 0 ? nb : t1.body, b = t2.body < 0 ? nb : t2.body;
    if (!self_allowed_[a * (nb + 1) + b]) return;
  }
  const bool object = t1.kind == GeomTag::Kind::kObject || t2.kind == GeomTag::Kind::kObject;
  const bool mesh = object && mesh_data_ != nullptr;
  int flags = static_cast<int>(contact_buf_.size());
  // the mesh colliders stop at the first max_contacts_per_pair contacts
  // instead of testing every touched triangle for deeper ones
  if (mesh && params_.mesh_first_contacts) flags |= CONTACTS_UNIMPORTANT;
  // a finger link's capsule against the mesh (null for any other pair)
  dGeomID capsule = nullptr;
  if (mesh) capsule = dGeomGetClass(o1) == dCapsuleClass ? o1 : (dGeomGetClass(o2) == dCapsuleClass ? o2 : nullptr);
  int n = 0;
  if (capsule && own_capsule_contacts_) {
    n = CollideCapsuleMesh(o1, o2, capsule, static_cast<int>(contact_buf_.size()));
  } else {
    // ODE's capsule-trimesh collider walks its tree even when nothing is
    // near: the mesh's own tree first tells whether anything may be
    if (capsule && !CapsuleNearMesh(capsule)) return;
    if (mesh) {
      std::lock_guard<std::mutex> lock(OdeContext::TrimeshMutex());
      n = dCollide(o1, o2, flags, &contact_buf_[0].geom, sizeof(dContact));
    } else {
      n = dCollide(o1, o2, flags, &contact_buf_[0].geom, sizeof(dContact));
    }
  }
  const GeomTag& robot = t1.kind == GeomTag::Kind::kRobot ? t1 : t2;
  // adjacent triangles report the same touch point: keep its first report only
  if (mesh) n = DropDuplicateContacts(n);
  for (int i = 0; i < n; ++i) {
    dContact& c = contact_buf_[i];
    c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
    c.surface.mu = params_.friction;
    c.surface.soft_erp = params_.contact_erp;
    c.surface.soft_cfm = params_.contact_cfm;
    dJointID j = dJointCreateContact(world_, contacts_, &c);
    ++num_contacts_;
    dJointAttach(j, t1.body >= 0 ? bodies_[t1.body] : nullptr, t2.body >= 0 ? bodies_[t2.body] : nullptr);
    if (object && robot.body >= 0) RecordPadContact(robot.body, ToEigen(c.geom.pos));
  }
}

void SimWorld::CapsuleAxis(dGeomID cap, Eigen::Vector3d* a_O, Eigen::Vector3d* b_O, double* radius) const {
  dReal r = 0, length = 0;
  dGeomCapsuleGetParams(cap, &r, &length);
  const dReal* R = dGeomGetRotation(cap);  // the capsule's axis is its z
  const Eigen::Vector3d c = ToEigen(dGeomGetPosition(cap)), z(R[2], R[6], R[10]);
  *a_O = X_OW_ * (c - 0.5 * length * z);
  *b_O = X_OW_ * (c + 0.5 * length * z);
  *radius = r;
}

bool SimWorld::CapsuleNearMesh(dGeomID cap) const {
  Eigen::Vector3d a, b;
  double r = 0.0;
  CapsuleAxis(cap, &a, &b, &r);
  // ODE reports contacts up to ~0.12 mm deep where the exact distance
  // exceeds the radius (three receiver episodes); 0.5 mm beyond lost none
  return capsule_collider_->MayTouch(a, b, r + 5e-4);
}

int SimWorld::CollideCapsuleMesh(dGeomID o1, dGeomID o2, dGeomID capsule, int max_contacts) {
  const bool first = capsule == o1;
  Eigen::Vector3d a, b;
  double radius = 0.0;
  CapsuleAxis(capsule, &a, &b, &radius);
  MeshContact found[3];
  const int n = capsule_collider_->Collide(a, b, radius, std::min(max_contacts, 3), params_.mesh_contact_merge_m, found);
  const Eigen::Isometry3d& X_WO = object_->spec().X_WO;
  for (int i = 0; i < n; ++i) {
    dContactGeom& g = contact_buf_[i].geom;
    const Eigen::Vector3d p = X_WO * found[i].p;
    // ODE's convention: moving o1 along the normal separates the pair
    const Eigen::Vector3d nrm = (first ? 1.0 : -1.0) * (X_WO.linear() * found[i].n);
    for (int k = 0; k < 3; ++k) {
      g.pos[k] = p[k];
      g.normal[k] = nrm[k];
    }
    g.depth = found[i].depth;
    g.g1 = o1;
    g.g2 = o2;
    g.side1 = g.side2 = -1;
  }
  return n;
}

int SimWorld::DropDuplicateContacts(int n) {
  const double r2 = params_.mesh_contact_merge_m * params_.mesh_contact_merge_m;
  if (r2 <= 0.0) return n;
  int kept = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = ToEigen(contact_buf_[i].geom.pos);
    bool dup = false;
    for (int k = 0; k < kept && !dup; ++k) dup = (ToEigen(contact_buf_[k].geom.pos) - p).squaredNorm() < r2;
    if (dup) continue;
    if (kept != i) contact_buf_[kept] = contact_buf_[i];
    ++kept;
  }
  return kept;
}

void SimWorld::RecordPadContact(int body, const Eigen::Vector3d& p_W) {
  // only the object counts, and only inside a pad's area (paper III)
  for (int p : pads_of_body_[body]) {
    RawPadContact& h = pad_hits_[p];
    if (h.substep == substep_) continue;  // first contact of this substep wins
    const hal::PadInfo& pad = hand_->pads()[p];
    const Eigen::Isometry3d X_WS = BodyPose(bodies_[body]) * links_[pad.link].X_BL * pad.shape.X_LS;
    if (OutsideDistance(pad.shape, X_WS.inverse() * p_W) > params_.pad_region_margin) continue;
    h.in_contact = true;
    h.p_W = p_W;
    h.substep = substep_;
  }
}

}  // namespace tactex::sim

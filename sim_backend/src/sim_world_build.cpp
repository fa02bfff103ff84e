// Construction of the ODE world from the HandDescription (bodies, joints,
// collision geoms, self-collision filter) and the scene object.
#include <cmath>
#include <stdexcept>

#include "ode_util.hpp"
#include "sim_world.hpp"
#include "world_builder.hpp"
#include "tactex/hal/kinematics.hpp"

namespace tactex::sim {

using hal::JointInfo;
using hal::Shape;


void WorldBuilder::Build(SimWorld& w) {
  const hal::Kinematics kin(w.hand_);
  // joints are created at q = 0 so ODE's zero angle is the URDF zero and the
  // URDF limits are ODE's stops; the bodies are then moved to the home pose
  const auto zero = kin.Forward(Eigen::VectorXd::Zero(w.hand_->num_dofs()));
  AssignBodies(w, zero.X_WL);
  BuildJoints(w, zero.X_WL);
  BuildGeoms(w);
  PlaceBodies(w, kin.Forward(w.hand_->home_q()).X_WL);
  BuildObject(w);
  BuildSelfFilter(w);
  CheckStartPose(w);
}

dMass WorldBuilder::BodyMass(const SimWorld& w, int primary, const std::vector<int>& members,
                             const std::vector<Eigen::Isometry3d>& X_WL, Eigen::Vector3d* com_P) {
  // combine the member links' inertials in the primary link frame P
  double m = 0.0;
  Eigen::Vector3d mc = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_o = Eigen::Matrix3d::Zero();  // about P's origin
  const Eigen::Isometry3d X_PW = X_WL[primary].inverse();
  for (int l : members) {
    const auto& in = w.hand_->links()[l].inertial;
    const Eigen::Isometry3d X_PL = X_PW * X_WL[l];
    const Eigen::Vector3d c = X_PL * in.com_L;
    const Eigen::Matrix3d R = X_PL.linear();
    I_o += R * in.inertia * R.transpose() + in.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    m += in.mass;
    mc += in.mass * c;
  }
  Eigen::Vector3d c = m > 0 ? Eigen::Vector3d(mc / m) : Eigen::Vector3d::Zero();
  Eigen::Matrix3d I = I_o - m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  for (int i = 0; i < 3; ++i) I(i, i) = std::max(I(i, i), w.params_.min_link_inertia);
  m = std::max(m, w.params_.min_link_mass);
  if (!(m > 0)) m = 1e-3;
  dMass dm;
  dMassSetParameters(&dm, m, 0, 0, 0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
  if (!dMassCheck(&dm))
    throw std::invalid_argument("link '" + w.hand_->links()[primary].name + "': inertia is not physically valid");
  *com_P = c;
  return dm;
}

void WorldBuilder::AssignBodies(SimWorld& w, const std::vector<Eigen::Isometry3d>& X_WL) {
  const auto& links = w.hand_->links();
  const auto& joints = w.hand_->joints();
  std::vector<int> primary(links.size(), -1);  // primary link of each link's body, -1 static
  for (const JointInfo& j : joints) {         // topological order
    primary[j.child_link] = j.type == JointInfo::Type::kFixed ? primary[j.parent_link] : j.child_link;
  }
  w.links_.assign(links.size(), LinkRec{});
  std::vector<std::vector<int>> members(links.size());
  for (size_t l = 0; l < links.size(); ++l)
    if (primary[l] >= 0) members[primary[l]].push_back(static_cast<int>(l));
  std::vector<Eigen::Isometry3d> X_WB(links.size(), Eigen::Isometry3d::Identity());
  std::vector<int> body_of_primary(links.size(), -1);
  for (size_t p = 0; p < links.size(); ++p) {
    if (members[p].empty()) continue;
    Eigen::Vector3d com_P;
    dMass dm = BodyMass(w, static_cast<int>(p), members[p], X_WL, &com_P);
    dBodyID b = dBodyCreate(w.world_);
    dBodySetMass(b, &dm);
    dBodySetGravityMode(b, 0);  // a controlled arm compensates gravity
    X_WB[p] = X_WL[p] * Eigen::Translation3d(com_P);
    SetBodyPose(b, X_WB[p]);
    body_of_primary[p] = static_cast<int>(w.bodies_.size());
    w.bodies_.push_back(b);
    w.body_names_.push_back(links[p].name);
  }
  for (size_t l = 0; l < links.size(); ++l) {
    LinkRec& r = w.links_[l];
    if (primary[l] < 0) {
      r.X_BL = X_WL[l];  // static: body frame is the world
    } else {
      r.body = body_of_primary[primary[l]];
      r.X_BL = X_WB[primary[l]].inverse() * X_WL[l];
    }
  }
}

void WorldBuilder::BuildJoints(SimWorld& w, const std::vector<Eigen::Isometry3d>& X_WL) {
  const auto& joints = w.hand_->joints();
  w.joints_.reserve(joints.size());  // feedback pointers must stay valid
  w.joint_rec_of_.assign(joints.size(), -1);
  w.dof_joint_rec_.assign(w.hand_->num_dofs(), -1);
  for (size_t ji = 0; ji < joints.size(); ++ji) {
    const JointInfo& j = joints[ji];
    if (j.type == JointInfo::Type::kFixed) continue;
    const int cb = w.links_[j.child_link].body, pb = w.links_[j.parent_link].body;
    if (cb < 0) throw std::invalid_argument("joint '" + j.name + "': child link is static");
    JointRec rec;
    rec.joint = static_cast<int>(ji);
    rec.hinge = j.type != JointInfo::Type::kPrismatic;
    rec.id = rec.hinge ? dJointCreateHinge(w.world_, nullptr) : dJointCreateSlider(w.world_, nullptr);
    dJointAttach(rec.id, w.bodies_[cb], pb >= 0 ? w.bodies_[pb] : nullptr);
    const Eigen::Vector3d a = X_WL[j.child_link].linear() * j.axis_J.normalized();
    const Eigen::Vector3d o = X_WL[j.child_link].translation();
    const bool limited = j.type != JointInfo::Type::kContinuous;
    if (rec.hinge) {
      dJointSetHingeAnchor(rec.id, o.x(), o.y(), o.z());
      dJointSetHingeAxis(rec.id, a.x(), a.y(), a.z());
      if (limited) {
        dJointSetHingeParam(rec.id, dParamLoStop, std::max(j.lower, -M_PI));
        dJointSetHingeParam(rec.id, dParamHiStop, std::min(j.upper, M_PI));
      }
    } else {
      dJointSetSliderAxis(rec.id, a.x(), a.y(), a.z());
      dJointSetSliderParam(rec.id, dParamLoStop, j.lower);
      dJointSetSliderParam(rec.id, dParamHiStop, j.upper);
    }
    // the chain's rigid geometry at ODE's zero (bodies are at q = 0 here)
    const Eigen::Isometry3d X_WP = pb >= 0 ? BodyPose(w.bodies_[pb]) : Eigen::Isometry3d::Identity();
    rec.parent_body = pb;
    rec.child_body = cb;
    rec.X_PC0 = X_WP.inverse() * BodyPose(w.bodies_[cb]);
    rec.anchor_P = X_WP.inverse() * o;
    rec.axis_P = X_WP.linear().transpose() * a;
    w.joint_rec_of_[ji] = static_cast<int>(w.joints_.size());
    if (j.dof_index >= 0) w.dof_joint_rec_[j.dof_index] = static_cast<int>(w.joints_.size());
    w.joints_.push_back(rec);
    dJointSetFeedback(w.joints_.back().id, &w.joints_.back().feedback);
  }
}

dGeomID WorldBuilder::MakeShape(dSpaceID space, const Shape& s) {
  switch (s.kind) {
    case Shape::Kind::kSphere: return dCreateSphere(space, s.radius);
    case Shape::Kind::kBox: return dCreateBox(space, s.size.x(), s.size.y(), s.size.z());
    case Shape::Kind::kCylinder: return dCreateCylinder(space, s.radius, s.length);
    case Shape::Kind::kCapsule: return dCreateCapsule(space, s.radius, s.length);
  }
  return nullptr;
}

void WorldBuilder::BuildGeoms(SimWorld& w) {
  const auto& links = w.hand_->links();
  size_t n = 2;
  for (const auto& l : links) n += l.collisions.size();
  w.tags_.reserve(n);  // geoms keep pointers into tags_
  for (size_t li = 0; li < links.size(); ++li) {
    const LinkRec& lr = w.links_[li];
    for (const Shape& s : links[li].collisions) {
      dGeomID g = MakeShape(w.robot_space_, s);
      const Eigen::Isometry3d X = lr.X_BL * s.X_LS;  // shape in body (or world) frame
      dMatrix3 R;
      RotationToOde(X.linear(), R);
      if (lr.body >= 0) {
        dGeomSetBody(g, w.bodies_[lr.body]);
        dGeomSetOffsetPosition(g, X.translation().x(), X.translation().y(), X.translation().z());
        dGeomSetOffsetRotation(g, R);
      } else {
        dGeomSetPosition(g, X.translation().x(), X.translation().y(), X.translation().z());
        dGeomSetRotation(g, R);
      }
      w.tags_.push_back(GeomTag{GeomTag::Kind::kRobot, lr.body, static_cast<int>(li)});
      dGeomSetData(g, &w.tags_.back());
    }
  }
  w.ground_ = dCreatePlane(nullptr, 0, 0, 1, 0);
  w.tags_.push_back(GeomTag{GeomTag::Kind::kGround, -1, -1});
  dGeomSetData(w.ground_, &w.tags_.back());
}

void WorldBuilder::PlaceBodies(SimWorld& w, const std::vector<Eigen::Isometry3d>& X_WL) {
  std::vector<char> done(w.bodies_.size(), 0);
  for (size_t l = 0; l < w.links_.size(); ++l) {
    const LinkRec& r = w.links_[l];
    if (r.body < 0 || done[r.body]) continue;
    SetBodyPose(w.bodies_[r.body], X_WL[l] * r.X_BL.inverse());
    done[r.body] = 1;
  }
}

}  // namespace tactex::sim

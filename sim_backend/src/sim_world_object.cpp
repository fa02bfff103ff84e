// The scene object, the self-collision filter and the start-pose check.
#include <stdexcept>

#include "ode_util.hpp"
#include "sim_world.hpp"
#include "world_builder.hpp"

namespace tactex::sim {
namespace {

using Kind = hal::ObjectSpec::Kind;

struct PairScan {
  std::vector<std::pair<dGeomID, dGeomID>> pairs;
};

// collects pairs of geoms that touch (no contact joints)
void ScanCallback(void* data, dGeomID o1, dGeomID o2) {
  dContactGeom c;
  const bool trimesh = dGeomGetClass(o1) == dTriMeshClass || dGeomGetClass(o2) == dTriMeshClass;
  std::unique_lock<std::mutex> lock(OdeContext::TrimeshMutex(), std::defer_lock);
  if (trimesh) lock.lock();
  if (dCollide(o1, o2, 1, &c, sizeof(dContactGeom)) > 0)
    static_cast<PairScan*>(data)->pairs.emplace_back(o1, o2);
}

const GeomTag& Tag(dGeomID g) { return *static_cast<const GeomTag*>(dGeomGetData(g)); }

}  // namespace

void WorldBuilder::BuildObject(SimWorld& w) {
  if (!w.object_) return;
  const hal::ObjectSpec& o = w.object_->spec();
  switch (o.kind) {
    case Kind::kSphere: w.object_geom_ = dCreateSphere(nullptr, o.radius); break;
    case Kind::kCylinder: w.object_geom_ = dCreateCylinder(nullptr, o.radius, o.length); break;
    case Kind::kCapsule: w.object_geom_ = dCreateCapsule(nullptr, o.radius, o.length); break;
    case Kind::kBox: w.object_geom_ = dCreateBox(nullptr, o.size.x(), o.size.y(), o.size.z()); break;
    case Kind::kMesh: {
      const TriangleMesh& m = w.object_->mesh();
      w.mesh_data_ = std::make_unique<OdeTriMeshData>(m);
      w.object_geom_ = dCreateTriMesh(nullptr, w.mesh_data_->id(), nullptr, nullptr, nullptr);
      // temporal coherence caches for the hand's primitive kinds
      for (int cls : {dSphereClass, dBoxClass, dCapsuleClass}) dGeomTriMeshEnableTC(w.object_geom_, cls, 1);
      w.capsule_collider_ = std::make_unique<CapsuleMeshCollider>(m);
      break;
    }
  }
  // static geom, no body: the object cannot move
  dMatrix3 R;
  RotationToOde(o.X_WO.linear(), R);
  dGeomSetPosition(w.object_geom_, o.X_WO.translation().x(), o.X_WO.translation().y(), o.X_WO.translation().z());
  dGeomSetRotation(w.object_geom_, R);
  w.X_OW_ = o.X_WO.inverse();
  w.tags_.push_back(GeomTag{GeomTag::Kind::kObject, -1, -1});
  dGeomSetData(w.object_geom_, &w.tags_.back());
}

void WorldBuilder::BuildSelfFilter(SimWorld& w) {
  const int nb = static_cast<int>(w.bodies_.size());
  auto idx = [nb](int b) { return b < 0 ? nb : b; };
  w.self_allowed_.assign((nb + 1) * (nb + 1), w.params_.self_collision ? 1 : 0);
  auto forbid = [&](int a, int b) {
    w.self_allowed_[idx(a) * (nb + 1) + idx(b)] = 0;
    w.self_allowed_[idx(b) * (nb + 1) + idx(a)] = 0;
  };
  for (int b = -1; b < nb; ++b) forbid(b, b);
  // neighbours: bodies joined by a joint
  for (const auto& j : w.joints_) {
    const auto& info = w.hand_->joints()[j.joint];
    forbid(w.links_[info.child_link].body, w.links_[info.parent_link].body);
  }
  // pairs already touching in the start pose (designed overlaps at the knuckles)
  PairScan scan;
  dSpaceCollide(w.robot_space_, &scan, &ScanCallback);
  for (const auto& [g1, g2] : scan.pairs) forbid(Tag(g1).body, Tag(g2).body);
}

void WorldBuilder::CheckStartPose(SimWorld& w) {
  if (!w.object_geom_) return;
  PairScan scan;
  dSpaceCollide2(reinterpret_cast<dGeomID>(w.robot_space_), w.object_geom_, &scan, &ScanCallback);
  for (const auto& [g1, g2] : scan.pairs) {
    const GeomTag& t = Tag(g1).kind == GeomTag::Kind::kRobot ? Tag(g1) : Tag(g2);
    throw std::invalid_argument("object.pose: the object intersects link '" + w.hand_->links()[t.link].name +
                                "' in the hand's start (home) pose");
  }
}

}  // namespace tactex::sim

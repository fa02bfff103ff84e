#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "tactex/exploration/object_estimate.hpp"
#include "tactex/scenes/scene.hpp"
#include "tactex_cli.hpp"

namespace tactex::cli {
namespace {

}  // namespace

dds::GoalSpec MakeGoal(const ObjectArgs& a) {
  dds::GoalSpec g;
  hal::ObjectSpec o;
  if (!a.scene.empty()) {
    const scenes::Scene s = scenes::LoadScene(a.scene);
    o = s.object;
    g.scene_name = s.name;
  } else {
    if (a.kind.empty()) throw std::invalid_argument("give --scene NAME or --object KIND");
    o.kind = hal::ParseObjectKind(a.kind);
    o.radius = a.radius;
    o.length = a.length;
    if (!a.size.empty()) {
      if (a.size.size() != 3) throw std::invalid_argument("--size needs X,Y,Z");
      o.size = Eigen::Vector3d(a.size[0], a.size[1], a.size[2]);
    }
    o.mesh_path = a.mesh.empty() ? a.mesh : std::filesystem::absolute(a.mesh).lexically_normal().string();
    o.mesh_scale = a.mesh_scale;
    if (!a.pose.empty()) {
      if (a.pose.size() != 6) throw std::invalid_argument("--pose needs X,Y,Z,ROLL,PITCH,YAW");
      const double k = a.rpy_deg ? M_PI / 180.0 : 1.0;
      o.X_WO = hal::PoseFromXyzRpy({a.pose[0], a.pose[1], a.pose[2]}, {k * a.pose[3], k * a.pose[4], k * a.pose[5]});
    } else {
      // in front of the hand's home pose (the paper's "close placement")
      o.X_WO.translation() = Eigen::Vector3d(0.38, 0.0, 0.27);
    }
    g.scene_name = "object:" + a.kind;
  }
  o.Validate();
  if (o.kind == hal::ObjectSpec::Kind::kMesh) g.estimate = exploration::EstimateFromMeshFile(o);
  g.object = o;
  return g;
}

}  // namespace tactex::cli

// tactex-hal_demo: loads the robot model and a backend plugin by name, runs
// the lifecycle, drives the index fingertip toward a virtual object through
// the HAL's Cartesian interface and prints what the pads report.
#include <cstdio>
#include <exception>
#include <string>

#include "tactex/hal/hardware_handle.hpp"
#include "tactex/hal/resources.hpp"
#include "tactex_version.hpp"

using namespace tactex::hal;

int main(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--version") {
    std::printf("%s\n", tactex::VersionLine("tactex-hal-demo").c_str());
    return 0;
  }
  const std::string backend = argc > 2 ? argv[2] : "stub";
  try {
    const std::string urdf = argc > 1 ? argv[1] : FindResource(ResourceKind::kModel, "tactex_hand.urdf");
    auto hand = HandDescription::FromUrdfFile(urdf);
    std::printf("model '%s': %zu links, %d dofs, %zu RCPs, %zu pads\n", hand->name().c_str(),
                hand->links().size(), hand->num_dofs(), hand->rcps().size(), hand->pads().size());
    Kinematics kin(hand);
    const KinematicsState home = kin.Forward(hand->home_q());
    for (size_t i = 0; i < hand->rcps().size(); ++i) {
      const Eigen::Vector3d p = kin.RcpPosition(home, static_cast<int>(i));
      std::printf("  rcp %-11s at (%.3f, %.3f, %.3f)\n", hand->rcps()[i].name.c_str(), p.x(), p.y(), p.z());
    }
    HardwareHandle hw(PluginLoader().Load(backend));
    BackendConfig cfg;
    cfg.hand = hand;
    ObjectSpec sphere;
    sphere.radius = 0.03;
    const int index = hand->FindRcp("index_tip");
    sphere.X_WO.translation() = kin.RcpPosition(home, index) + Eigen::Vector3d(0.05, 0, -0.01);
    cfg.options_yaml = "time_scale: 0";
    for (Status s : {hw.SetObject(sphere), hw.Configure(cfg), hw.Activate()}) {
      if (!s.ok()) { std::fprintf(stderr, "error: %s\n", s.ToString().c_str()); return 1; }
    }
    std::printf("backend '%s' active (native cartesian: %s)\n", hw.backend_name().c_str(),
                hw.has_native_cartesian() ? "yes" : "no, IK adapter");
    std::vector<PadReading> pads;
    for (int step = 0; step < 200; ++step) {
      CartesianCommand cmd;
      cmd.rcps.push_back({index, Eigen::Vector3d(0.05, 0, 0), 0.0});
      hw.WriteCartesian(cmd);
      if (Status s = hw.Advance(); !s.ok()) { std::fprintf(stderr, "error: %s\n", s.ToString().c_str()); return 1; }
      hw.ReadPads(&pads);
      const PadReading& r = pads[hand->rcps()[index].pad];
      if (r.in_contact) {
        std::printf("step %d (t = %.2f s): index pad touches at (%.3f, %.3f, %.3f), %.2f mm from the sphere surface\n",
                    step, hw.Now(), r.p_W.x(), r.p_W.y(), r.p_W.z(),
                    1e3 * std::abs(AnalyticSignedDistance(sphere, r.p_W)));
        return 0;
      }
    }
    std::printf("no contact within 200 steps\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

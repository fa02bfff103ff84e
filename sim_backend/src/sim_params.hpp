#pragma once

#include <map>
#include <string>

#include "tactex/hal/param_meta.hpp"

namespace tactex::sim {

/// Sensor model of one tactile pad. All effects off by default.
struct PadSensorParams {
  double resolution_m = 0.0;
  double noise_std_m = 0.0;
  double dropout = 0.0;

  template <class V>
  void Visit(V& v) {
    v("resolution", resolution_m, {"m", hal::Closed(0, 0.05), "quantisation step of the contact location; 0 = off"});
    v("noise_std", noise_std_m, {"m", hal::Closed(0, 0.05), "Gaussian noise on each coordinate"});
    v("dropout", dropout, {"", hal::Closed(0, 1), "probability a contact is not reported per read"});
  }
  void Validate(const std::string& prefix) const;  ///< throws std::invalid_argument naming the field
};

/// The constraint solver of a physics step.
enum class Solver {
  kDirect,     ///< dWorldStep, exact LCP
  kQuickstep,  ///< dWorldQuickStep, iterative SOR
};
inline constexpr const char* kSolverNames[] = {"direct", "quickstep"};  ///< by Solver value

/// Mesh objects: who collides the finger links' capsules with the mesh.
enum class CapsuleCollider {
  /// ODE's capsule-trimesh collider (also honours mesh_first_contacts), called
  /// only when the mesh's own tree (CapsuleMeshCollider) finds a triangle within the radius.
  kOde,
  /// CapsuleMeshCollider's contacts (exact distances, at most three spread
  /// contacts): cheaper, but the receivers explore worse with it (docs/BENCHMARKS.md).
  kTactex,
};
inline constexpr const char* kCapsuleColliderNames[] = {"ode", "tactex"};  ///< by CapsuleCollider value

/// Options of the ODE backend, parsed from BackendConfig::options_yaml: the
/// keys are the names of Visit (`tactex params --backend-params sim` lists them).
/// Every field has a default; unknown keys are refused.
struct SimParams {
  // time stepping
  int substeps = 10;
  Solver solver = Solver::kQuickstep;
  int solver_iterations = 16;  ///< with erp 0.7 the default (docs/RESULTS.md, "Defaults")
  double sor = 1.3;
  bool joint_projection = true;
  // constraint softness (world)
  double erp = 0.7;
  double cfm = 1e-7;
  // contacts
  double contact_erp = 0.2;
  double contact_cfm = 1e-6;
  double contact_max_correcting_vel = 0.05;
  double contact_surface_layer = 0.0005;
  double friction = 0.6;
  int max_contacts_per_pair = 3;
  double mesh_contact_merge_m = 0.001;  ///< adjacent triangles report the same touch point; each costs 3 rows
  bool mesh_first_contacts = true;      ///< cost and coverage: docs/BENCHMARKS.md
  CapsuleCollider capsule_mesh_collider = CapsuleCollider::kOde;
  bool self_collision = true;
  // actuators
  double rcp_max_force = 5.0;
  double tcp_max_force = 30.0;
  double palm_max_torque = 3.0;
  double position_gain = 10.0;
  double min_link_mass = 0.01;
  double min_link_inertia = 1e-5;  ///< keeps gram-scale finger links solvable at few iterations
  // staying alive
  double max_linear_speed = 5.0;
  double max_angular_speed = 200.0;
  bool fault_on_ode_message = false;
  // tactile pads
  PadSensorParams pads;                                  ///< model for every pad
  std::map<std::string, PadSensorParams> pad_overrides;  ///< per pad name (YAML pads.overrides.NAME), from pads
  double pad_region_margin = 0.002;
  unsigned seed = 1;

  /// The fields with a fixed name (pad_overrides is keyed by pad name).
  template <class V>
  void Visit(V& v) {
    using hal::Closed;
    using hal::OpenClosed;
    v("substeps", substeps, {"", Closed(1, 10000), "physics steps per control period"});
    v("solver", solver, hal::Choice(kSolverNames, "direct: dWorldStep, exact LCP; quickstep: iterative SOR"));
    v("solver_iterations", solver_iterations, {"", Closed(1, 1000), "dWorldQuickStep iterations (quickstep only)"});
    v("sor", sor, {"", OpenClosed(0, 2), "successive over-relaxation factor"});
    v("joint_projection", joint_projection, hal::Flag(
        "direct solver: after each substep every body is put back onto its joint chain; ignored by quickstep"));
    v("erp", erp, {"", Closed(0, 1), "joint error reduction parameter"});
    v("cfm", cfm, {"", Closed(0, 1), "joint constraint force mixing"});
    v("contact_erp", contact_erp, {"", Closed(0, 1), "contact error reduction parameter"});
    v("contact_cfm", contact_cfm, {"", Closed(0, 1), "contact constraint force mixing"});
    v("contact_max_correcting_vel", contact_max_correcting_vel, {"m/s", Closed(0, 100),
        "dWorldSetContactMaxCorrectingVel"});
    v("contact_surface_layer", contact_surface_layer, {"m", Closed(0, 0.01), "allowed penetration"});
    v("friction", friction, {"", Closed(0, 100), "Coulomb coefficient mu"});
    v("max_contacts_per_pair", max_contacts_per_pair, {"", Closed(1, 64), "contacts per colliding geom pair"});
    v("mesh_contact_merge", mesh_contact_merge_m, {"m", Closed(0, 0.01),
        "mesh objects: contacts closer than this to one already kept are dropped; 0 = keep all"});
    v("mesh_first_contacts", mesh_first_contacts, hal::Flag(
        "mesh objects: the collider returns the first max_contacts_per_pair contacts (CONTACTS_UNIMPORTANT)"));
    v("capsule_mesh_collider", capsule_mesh_collider, hal::Choice(kCapsuleColliderNames,
        "mesh objects: ode's capsule-trimesh collider or tactex's CapsuleMeshCollider for the finger links"));
    v("self_collision", self_collision, hal::Flag("collide non-neighbouring robot links with each other"));
    v("rcp_max_force", rcp_max_force, {"N", OpenClosed(0, 1e4), "default fingertip actuator force per axis"});
    v("tcp_max_force", tcp_max_force, {"N", OpenClosed(0, 1e4), "default TCP actuator force per axis"});
    v("palm_max_torque", palm_max_torque, {"N m", OpenClosed(0, 1e4), "default palm orientation torque"});
    v("position_gain", position_gain, {"1/s", OpenClosed(0, 1e4), "joint position P gain"});
    v("min_link_mass", min_link_mass, {"kg", Closed(0, 100), "floor for link masses"});
    v("min_link_inertia", min_link_inertia, {"kg m^2", Closed(0, 1), "floor for principal inertia moments"});
    v("max_linear_speed", max_linear_speed, {"m/s", OpenClosed(0, 1e6), "a body faster than this is a fault"});
    v("max_angular_speed", max_angular_speed, {"rad/s", OpenClosed(0, 1e6), "a body faster than this is a fault"});
    v("fault_on_ode_message", fault_on_ode_message, hal::Flag("treat ODE's non-fatal warnings as faults"));
    hal::VisitGroup(v, "pads", pads);
    v("pad_region_margin", pad_region_margin, {"m", Closed(0, 0.05),
        "contacts this close to a pad's shape belong to it"});
    v("seed", seed, {"", hal::AtLeast(0), "seed of the sensor noise / dropout"});
  }

  /// Throws std::invalid_argument naming the field and its allowed range.
  void Validate() const;
  /// Parses YAML text (empty text: defaults) and validates. Throws
  /// std::invalid_argument naming the field for unknown keys, bad types or
  /// ranges; enums take their names ("solver: direct").
  static SimParams FromYaml(const std::string& text);
};

}  // namespace tactex::sim

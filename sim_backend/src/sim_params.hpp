#pragma once

#include <map>
#include <string>

namespace tactex::sim {

/// Sensor model of one tactile pad. All effects off by default.
struct PadSensorParams {
  double resolution_m = 0.0;   ///< quantisation step of the contact location [m], 0 = off, [0, 0.05]
  double noise_std_m = 0.0;    ///< Gaussian noise on each coordinate [m], [0, 0.05]
  double dropout = 0.0;        ///< probability a contact is not reported per read, [0, 1]
  void Validate(const std::string& prefix) const;  ///< throws std::invalid_argument naming the field
};

/// Options of the ODE backend, parsed from BackendConfig::options_yaml.
/// Every field has a default; unknown keys are refused.
struct SimParams {
  // time stepping
  int substeps = 10;              ///< physics steps per control period, [1, 10000]
  std::string solver = "quickstep";  ///< "direct" (dWorldStep, exact LCP) or "quickstep" (iterative SOR)
  /// dWorldQuickStep iterations (quickstep only), [1, 1000]; with erp 0.7 the
  /// default (how it was chosen: docs/RESULTS.md, "Defaults").
  int solver_iterations = 16;
  double sor = 1.3;               ///< successive over-relaxation factor, (0, 2]
  bool joint_projection = true;   ///< direct solver: after each substep put every body back onto its
                                  ///< joint chain (poses, velocities from the joint coordinates);
                                  ///< ignored by quickstep
  // constraint softness (world)
  double erp = 0.7;               ///< joint error reduction parameter, [0, 1]
  double cfm = 1e-7;              ///< joint constraint force mixing, [0, 1]
  // contacts
  double contact_erp = 0.2;                  ///< [0, 1]
  double contact_cfm = 1e-6;                 ///< [0, 1]
  double contact_max_correcting_vel = 0.05;  ///< dWorldSetContactMaxCorrectingVel [m/s], [0, 100]
  double contact_surface_layer = 0.0005;     ///< allowed penetration [m], [0, 0.01]
  double friction = 0.6;                     ///< Coulomb coefficient mu, [0, 100]
  int max_contacts_per_pair = 3;             ///< [1, 64]
  /// Mesh objects: of the contacts one collider call returns, those closer
  /// than this to one already kept are dropped [m], [0, 0.01], 0 = keep all.
  /// Adjacent triangles report the same touch point; each costs the solver 3 rows.
  double mesh_contact_merge_m = 0.001;
  /// Mesh objects: the collider returns the first max_contacts_per_pair
  /// contacts it finds (ODE's CONTACTS_UNIMPORTANT) instead of testing every
  /// triangle the geom's box touches for deeper ones (cost and coverage:
  /// docs/BENCHMARKS.md).
  bool mesh_first_contacts = true;
  /// Mesh objects: who collides the finger links' capsules with the mesh.
  /// "ode": ODE's capsule-trimesh collider (also honours mesh_first_contacts),
  /// called only when the mesh's own tree (CapsuleMeshCollider) finds a
  /// triangle within the radius. "tactex": CapsuleMeshCollider's contacts
  /// (exact distances, at most three spread contacts): cheaper, but the
  /// receivers explore worse with it (docs/BENCHMARKS.md), so not the default.
  std::string capsule_mesh_collider = "ode";
  bool self_collision = true;     ///< collide non-neighbouring robot links with each other
  // actuators
  double rcp_max_force = 5.0;     ///< default fingertip virtual actuator force per axis [N], (0, 1e4]
  double tcp_max_force = 30.0;    ///< default TCP virtual actuator force per axis [N], (0, 1e4]
  double palm_max_torque = 3.0;   ///< default palm orientation torque [N m], (0, 1e4]
  double position_gain = 10.0;    ///< joint position P gain [1/s], (0, 1e4]
  double min_link_mass = 0.01;    ///< floor for link masses [kg], [0, 100]
  double min_link_inertia = 1e-5; ///< floor for principal inertia moments [kg m^2], [0, 1]; keeps
                                  ///< gram-scale finger links solvable at few iterations
  // staying alive
  double max_linear_speed = 5.0;    ///< a body faster than this is a fault [m/s], (0, 1e6]
  double max_angular_speed = 200.0; ///< [rad/s], (0, 1e6]
  bool fault_on_ode_message = false;  ///< treat ODE's non-fatal warnings as faults
  // tactile pads
  PadSensorParams pads;                           ///< model for every pad
  std::map<std::string, PadSensorParams> pad_overrides;  ///< per pad name
  double pad_region_margin = 0.002;  ///< contacts this close to a pad's shape belong to it [m], [0, 0.05]
  unsigned seed = 1;                 ///< seed of the sensor noise / dropout

  /// Throws std::invalid_argument naming the field and its allowed range.
  void Validate() const;
  /// Parses YAML text (empty text: defaults) and validates. Throws
  /// std::invalid_argument naming the field for unknown keys, bad types or ranges.
  static SimParams FromYaml(const std::string& text);
};

}  // namespace tactex::sim

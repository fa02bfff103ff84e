#pragma once

#include <array>
#include <string>

namespace tactex::exploration {

/// Attractive grid, repulsive sources and the dynamic field (paper IV.A, IV.B).
struct FieldParams {
  /// Nominal spacing of the attractive grid P_a [m], > 0. Each box axis of
  /// extent e gets round(e / grid_spacing) + 1 sources spanning it (|P_a| 216
  /// for the r = 5 cm sphere; the paper's counts need about 0.036; how the
  /// default was chosen: docs/RESULTS.md, "Defaults").
  double grid_spacing = 0.02;
  /// Contacts count as "inside the exploration space" up to this far outside
  /// the estimated box [m].
  double exploration_margin = 0.02;
  double C_a = 1.0;   ///< total attractive strength C_a [potential * m]
  double k_P = 0.5;   ///< C_r = k_P C_a, 0 < k_P < 1
  /// Softening eps of the harmonic kernel 1/sqrt(r^2 + eps^2) [m]; keeps the
  /// field bounded at a source (a contact lies on the fingertip itself).
  double softening = 0.006;
  /// An attractive source is deleted when a fingertip comes this close [m],
  /// > 0 (the paper: "somewhat larger than the fingertip"; the URDF's tip
  /// spheres are 1.4-1.56 cm across; docs/RESULTS.md, "Defaults").
  double d_min = 0.012;
  /// Edge of the voxel cells that cluster P_r (centroid + count per cell) [m].
  double cluster_cell = 0.008;
  /// Grid refinement (not in the paper; 0 = off, the paper's field) [steps],
  /// >= 0: once no attractive source has been consumed for this many steps,
  /// the centres of the grid's cells whose nearest contact lies in
  /// [refine_near_min, refine_near_max] and that no fingertip is within d_min
  /// of become attractive sources. Late in a run the grid's reachable sources
  /// are consumed while the surface between them is not covered
  /// (docs/RESULTS.md, "Defaults").
  int refine_after_stall_steps = 100;
  /// Refinement rounds, >= 1: each further stall adds the cell centres that
  /// qualify by then (the felt surface has grown) and were not added before.
  int refine_rounds = 2;
  double refine_near_min = 0.005;  ///< [m]
  /// Farthest a candidate's nearest contact may be [m], in (refine_near_min, 0.1].
  double refine_near_max = 0.025;
  /// A refined source is consumed when a fingertip comes this close [m]
  /// (d_min for the grid's own). Below d_min, a fingertip hovering over the
  /// felt surface does not consume the refined sources next to it without
  /// touching; <= 0: d_min.
  double refine_d_min = 0.0;
  /// Layers of grid cells outside the estimated box whose centres are also
  /// refinement candidates, [0, 3] (0: the box's cells only). The grid spans
  /// the box, so on a cylinder every cell centre lies inside the object and
  /// nothing refined would draw a finger over its caps; one layer adds
  /// candidates half a spacing beyond each face.
  int refine_outer_cells = 1;
  /// Each grid cell (and outer cell) offers the centres of subdivision^3
  /// equal sub-cells as candidates, [1, 4] (1: the cells' own centres).
  int refine_cell_subdivision = 2;
  void Validate() const;  ///< throws std::invalid_argument naming the field
};

/// Velocity generation (paper IV.C).
struct VelocityParams {
  int window_n = 3;               ///< N of the N^3 potential window, odd >= 3
  double window_spacing = 0.004;  ///< spacing of the window's grid points [m]
  bool analytic_gradient = false; ///< exact gradient instead of the window (option)
  double k_v = 0.004;             ///< eq. (2) gain [m/s per (potential/m)]
  /// RCP and TCP speed limits [m/s], > 0: eq. (2)'s speed is clamped to
  /// them (docs/RESULTS.md, "Defaults").
  double v_max_rcp = 0.10;
  double v_max_tcp = 0.04;
  /// Contribution of each finger to the TCP (thumb, index, middle, ring, little).
  std::array<double, 5> finger_weights{{1.0, 1.0, 1.0, 0.35, 0.35}};
  double k_cs = 0.6;       ///< k_c[0]: weight of the in-plane parts V_cs
  double k_cs_perp = 3.0;  ///< k_c[1]: weight of the orthogonal parts V_cs_perp, >= 0 (docs/RESULTS.md)
  /// Virtual actuator force limit [N], <= 0 backend default. Stronger
  /// actuators stretch the simulated finger chains (sim_backend/README.md).
  double rcp_max_force = 10.0;
  double tcp_max_force = 0.0;  ///< [N], <= 0 backend default
  void Validate() const;
};

/// Contact state and normal estimation (paper IV.D).
struct ContactParams {
  double normal_radius = 0.025;  ///< s: sources within s of the contact [m]
  int max_hull_points = 16;      ///< cap on the nearest cluster centroids used
  /// A finger's last normal is reused while its contact stays this close to
  /// where it was estimated [m] (the normal varies slowly; saves a qhull call).
  double normal_reuse_distance = 0.003;
  int normal_max_age = 10;       ///< ... and for at most this many steps
  /// Contact state: besides the tangent projection the RCP is pressed toward
  /// the surface (along -n_est) at this speed, so a finger sliding over a
  /// curved surface keeps its contact [m/s]; 0 = pure projection.
  double press_speed = 0.006;
  /// Contact state: the tangent projection keeps the primary velocity's
  /// length (true) or is the plain projection (false, the paper's literal
  /// reading). The projection alone leaves a finger whose primary velocity
  /// points mostly into the surface (late in a run, when the remaining
  /// attractive sources lie inside the object) crawling at a fraction of it
  /// (docs/RESULTS.md).
  bool keep_speed = true;
  void Validate() const;
};

/// Deadlock detection and reconfiguration (paper IV.E). Speeds [m/s].
struct DeadlockParams {
  double filter_tau = 0.5;       ///< low-pass time constant [s]
  /// The speeds fed to the filters are the mean velocity vectors over this
  /// many control periods (net displacement / time), so a fingertip jittering
  /// in contact reads as still; 1 = the instantaneous speed of the last
  /// period, >= 1 (docs/RESULTS.md).
  int speed_window_steps = 12;
  // thresholds on the windowed, filtered speeds (docs/RESULTS.md: their traces)
  double nu_tcp_min = 0.006;     ///< deadlock when nu_tcp below ...
  double nu_rcp_min = 0.012;     ///< ... and nu_rcp below
  double nu_rcp2_min = 0.004;    ///< large reconfiguration when nu_rcp below
  double nu_tcp_max = 0.012;     ///< small reconfiguration ends above
  int warmup_steps = 40;         ///< no detection during the first steps
  /// no detection this long after a reconfiguration [steps], >= 0
  int refractory_steps = 120;
  int max_small_steps = 75;      ///< a small reconfiguration ends after this anyway
  /// ... and lasts at least this long, whatever nu_tcp (0: the paper's end at nu_tcp_max)
  int min_small_steps = 0;
  int large_steps = 50;          ///< duration of the move back to the start [steps]
  /// Large reconfiguration on a backend with virtual actuators: the finger
  /// joints are driven back to their start angles by force-limited joint
  /// velocity motors (coupling.omega_max, coupling.F0) while only the TCP
  /// and palm actuators move the hand (true), or every RCP actuator pulls its
  /// RCP straight back to where the start configuration puts it (false). A
  /// finger lying on the object with its unsensed links cannot be pulled
  /// straight out through it: the hand stays wedged, and every further
  /// reconfiguration ends where it began.
  bool large_open_fingers = true;
  /// Small reconfiguration: the TCP's extra attractive source lies in the
  /// direction of the remaining P_a's mean as seen from the estimated object
  /// centre, at the TCP's present distance from that centre (true), or at the
  /// mean itself (false, the paper's literal reading). Late in a run the
  /// remaining sources are the ones inside the object, and the literal goal
  /// pulls the palm onto the object, where it stays.
  bool tcp_goal_around_object = true;
  /// Small reconfiguration: the remaining attractive sources enter that mean
  /// weighted by their distance to the nearest contact cluster (capped at
  /// contact.normal_radius), so the least explored region pulls the TCP most
  /// (true), or all alike (false, the paper). On a long object whose
  /// remaining sources lie inside it, end to end, their plain mean is its
  /// centre and the TCP stays where it is.
  bool tcp_goal_novelty_weighted = false;
  /// Escalation of a deadlock without progress (not in the paper; 0 = off,
  /// the paper's detector), [0, 100000]: a deadlock that comes after at least
  /// this many steps in which no attractive source was consumed, and with
  /// fewer than stall_min_clusters new P_r clusters over the last this many
  /// steps, starts a large reconfiguration instead of a small one (the count
  /// starts again at each large one; StallCounter). A hand clamped onto the object by its unsensed
  /// finger links (no pad in contact, the fingertips 1-2 cm off the surface)
  /// reads nu_rcp just above nu_rcp2_min: the small reconfigurations free it
  /// for a few steps only and it settles back into the same grasp
  /// (docs/RESULTS.md).
  int stall_steps = 150;
  int stall_min_clusters = 3;  ///< progress: this many new P_r clusters in stall_steps, [1, 100000]
  void Validate() const;
};

/// Palm reorientation (paper IV.F).
struct PalmParams {
  bool enabled = true;
  double d_m = 0.10;        ///< attractive sources within d_m of the TCP [m]
  double gain = 1.5;        ///< angular velocity per radian [1/s]
  double max_torque = 0.0;  ///< [N m], <= 0 backend default
  /// While a palm pad touches the object, the TCP velocity loses its part
  /// along the palm normal (toward the object), so the palm slides instead of
  /// pressing itself onto it. Off by default: the paper's palm only senses
  /// (docs/RESULTS.md).
  bool yield_in_contact = false;
  void Validate() const;
};

/// Finger motion coupling (paper IV.G).
struct CouplingParams {
  bool enabled = true;
  double omega_max = 0.6;   ///< [rad/s]
  double gamma_max = 0.8;   ///< error normalisation [rad]
  double F0 = 0.6;          ///< force limit scale [N m]
  double exponent = 1.0;    ///< F(x) = x^exponent, strictly increasing on [0,1]
  /// k_j per finger (thumb, index, middle, ring, little), each in [0, 1].
  std::array<double, 5> k{{0.3, 0.4, 0.4, 1.0, 1.0}};
  void Validate() const;
};

/// Initialisation (paper IV.A): trajectory control to a start configuration.
struct InitParams {
  /// TCP placed this far from the estimated box surface, on the side the hand
  /// comes from [m].
  double standoff = 0.06;
  int move_steps = 50;     ///< interpolated position commands [control periods]
  int settle_steps = 10;   ///< then held at the target
  int ik_iterations = 300;
  void Validate() const;
};

/// When a run ends (paper V: 2500 steps of T = 0.04 s).
struct TerminationParams {
  int max_steps = 2500;
  int contact_target = 0;        ///< raw contacts; 0 = off
  /// Fraction of P_a consumed (exploration-space coverage, known without
  /// ground truth); 0 = off.
  double coverage_target = 0.0;
  /// End when P_a is empty. Off: the paper runs its 2500 steps; remaining
  /// (even no) sources still leave the repulsive field and the palm contacts.
  bool stop_when_exhausted = false;
  void Validate() const;
};

/// Which strategy moves the fingers.
enum class Strategy {
  kPotentialField,  ///< the paper's dynamic potential field (default)
  kNaive,           ///< baseline: straight to random unvisited grid points of P_a
};
const char* StrategyName(Strategy s);  ///< "field" / "naive"
/// Parses "field" / "naive"; false (out untouched) for anything else.
bool ParseStrategy(const std::string& name, Strategy* out);

/// The naive comparison baseline (Strategy::kNaive): each finger heads
/// straight for a random not-yet-visited point of P_a; no field, no
/// reconfiguration, no palm reorientation; the TCP heads for the mean of the
/// fingers' targets. Same initialisation, contact recording, deletion at d_min
/// and termination as the field strategy.
struct NaiveParams {
  unsigned seed = 1;        ///< seed of the target choice
  double gain = 2.0;        ///< v = gain * (target - p), limited by v_max_rcp / v_max_tcp [1/s]
  /// A finger that has not reached its target after this many steps picks
  /// another (an unreachable target, e.g. inside the object, would hold it forever).
  int retarget_steps = 100;
  void Validate() const;
};

/// Every parameter of one exploration; one constant set for all objects.
struct ExplorationParams {
  double control_period = 0.04;  ///< T [s], used when the backend clock does not move
  Strategy strategy = Strategy::kPotentialField;
  NaiveParams naive;
  FieldParams field;
  VelocityParams velocity;
  ContactParams contact;
  DeadlockParams deadlock;
  PalmParams palm;
  CouplingParams coupling;
  InitParams init;
  TerminationParams termination;
  void Validate() const;  ///< validates every member; throws naming "field.d_min" etc.
};

}  // namespace tactex::exploration

#pragma once
// Every exploration parameter, described once in its struct's Visit: name,
// unit, allowed range and one-line meaning (tactex/hal/param_meta.hpp). The
// dotted overrides, Validate, the JSON in report.json and `tactex params` are
// visitors over these lists. Why a default is what it is: docs/RESULTS.md,
// "Defaults".
#include <array>
#include <string>

#include "tactex/hal/param_meta.hpp"

namespace tactex::exploration {

using hal::Above;
using hal::AnyFinite;
using hal::AtLeast;
using hal::AtMost;
using hal::Choice;
using hal::Closed;
using hal::ClosedOpen;
using hal::Flag;
using hal::Odd;
using hal::Open;
using hal::OpenClosed;
using hal::VisitArray;
using hal::VisitGroup;

/// Attractive grid, repulsive sources and the dynamic field (paper IV.A, IV.B).
struct FieldParams {
  double grid_spacing = 0.02;
  // The paper's |P_a| counts (Fig. 5) need a grid over the box grown on each
  // side: no spacing over the box alone gives them (docs/PAPER.md, "Grid").
  double grid_margin = 0.0;
  double exploration_margin = 0.02;
  double C_a = 1.0;
  double k_P = 0.5;
  double softening = 0.006;
  double d_min = 0.012;
  double cluster_cell = 0.008;
  // Grid refinement (not in the paper): late in a run the grid's reachable
  // sources are consumed while the surface between them is not covered; once
  // no source has been consumed for refine_after_stall_steps, the centres of
  // the grid's (sub-)cells whose nearest contact lies in [refine_near_min,
  // refine_near_max] and that no fingertip is within d_min of become sources.
  int refine_after_stall_steps = 100;
  int refine_rounds = 2;
  double refine_near_min = 0.005;
  double refine_near_max = 0.025;
  double refine_d_min = 0.0;
  int refine_outer_cells = 1;
  int refine_cell_subdivision = 2;

  template <class V>
  void Visit(V& v) {
    v("grid_spacing", grid_spacing, {"m", Closed(0.005, 0.5),
        "nominal spacing of the attractive grid P_a; an axis of extent e gets round(e / spacing) + 1 sources"});
    v("grid_margin", grid_margin, {"m", Closed(0, 0.1),
        "P_a spans the estimated box grown by this on each side (0: the box; 0.02 with spacing 0.05: the paper's "
        "counts)"});
    v("exploration_margin", exploration_margin, {"m", AtLeast(0),
        "contacts count as inside the exploration space up to this far outside the estimated box"});
    v("C_a", C_a, {"potential m", Above(0), "total attractive strength C_a"});
    v("k_P", k_P, {"", Open(0, 1), "repulsive strength C_r = k_P C_a"});
    v("softening", softening, {"m", AtLeast(0),
        "softening eps of the harmonic kernel 1/sqrt(r^2 + eps^2); keeps the field bounded at a source (0: 1/r, the "
        "paper, with r floored at 1 um at the source itself)"});
    v("d_min", d_min, {"m", Above(0), "an attractive source is deleted when a fingertip comes this close"});
    v("cluster_cell", cluster_cell, {"m", Closed(1e-4, 0.1),
        "edge of the voxel cells that cluster P_r (centroid + count per cell)"});
    v("refine_after_stall_steps", refine_after_stall_steps, {"steps", Closed(0, 1e6),
        "grid refinement after this many steps without a consumed source; 0 = off (the paper's field)"});
    v("refine_rounds", refine_rounds, {"", Closed(1, 100),
        "refinement rounds: each further stall adds the cell centres that qualify by then"});
    v("refine_near_min", refine_near_min, {"m", ClosedOpen(0, 0.1),
        "nearest a refinement candidate's nearest contact may be; < refine_near_max"});
    v("refine_near_max", refine_near_max, {"m", OpenClosed(0, 0.1),
        "farthest a refinement candidate's nearest contact may be"});
    v("refine_d_min", refine_d_min, {"m", AtMost(0.1),
        "a refined source is consumed when a fingertip comes this close; <= 0: d_min"});
    v("refine_outer_cells", refine_outer_cells, {"cells", Closed(0, 3),
        "layers of grid cells outside the box whose centres are also candidates (0: the box's cells only)"});
    v("refine_cell_subdivision", refine_cell_subdivision, {"", Closed(1, 4),
        "each cell offers the centres of subdivision^3 sub-cells as candidates (1: its own centre)"});
  }
  void Validate() const;  ///< throws std::invalid_argument naming the field
};

/// Velocity generation (paper IV.C).
struct VelocityParams {
  int window_n = 3;
  double window_spacing = 0.004;
  bool analytic_gradient = false;
  double k_v = 0.004;
  double v_max_rcp = 0.10;
  double v_max_tcp = 0.04;
  bool clamp_speed = true;
  std::array<double, 5> finger_weights{{1.0, 1.0, 1.0, 0.35, 0.35}};  ///< thumb, index, middle, ring, little
  double k_cs = 0.6;
  double k_cs_perp = 3.0;
  double rcp_max_force = 10.0;
  double tcp_max_force = 0.0;

  template <class V>
  void Visit(V& v) {
    v("window_n", window_n, {"", Odd(Closed(3, 15)), "N of the N^3 potential window"});
    v("window_spacing", window_spacing, {"m", Above(0), "spacing of the window's grid points"});
    v("analytic_gradient", analytic_gradient, Flag("exact gradient instead of the window"));
    v("k_v", k_v, {"m/s per potential/m", Above(0), "gain of eq. (2)"});
    v("v_max_rcp", v_max_rcp, {"m/s", Above(0), "RCP speed limit: eq. (2)'s speed is clamped to it"});
    v("v_max_tcp", v_max_tcp, {"m/s", Above(0), "TCP speed limit: eq. (2)'s speed is clamped to it"});
    v("clamp_speed", clamp_speed, Flag(
        "eq. (2)'s RCP and TCP speeds are clamped to v_max_rcp / v_max_tcp (0: v = -k_v grad as written, the paper; "
        "the backend's own limits still apply)"));
    VisitArray(v, "finger_weights", finger_weights, {"", AtLeast(0),
        "contribution of each finger (thumb .. little) to the TCP; their sum > 0"});
    v("k_cs", k_cs, {"", AtLeast(0), "k_c[0]: weight of the in-plane parts V_cs"});
    v("k_cs_perp", k_cs_perp, {"", AtLeast(0), "k_c[1]: weight of the orthogonal parts V_cs_perp"});
    // stronger actuators stretch the simulated finger chains (sim_backend/README.md)
    v("rcp_max_force", rcp_max_force, {"N", AnyFinite(), "virtual RCP actuator force limit; <= 0: backend default"});
    v("tcp_max_force", tcp_max_force, {"N", AnyFinite(), "virtual TCP actuator force limit; <= 0: backend default"});
  }
  void Validate() const;
};

/// Contact state and normal estimation (paper IV.D).
struct ContactParams {
  double normal_radius = 0.025;
  int max_hull_points = 16;
  double normal_reuse_distance = 0.003;
  int normal_max_age = 10;
  double press_speed = 0.006;
  // The projection alone leaves a finger whose primary velocity points mostly
  // into the surface (late in a run, when the remaining attractive sources lie
  // inside the object) crawling at a fraction of it (docs/RESULTS.md).
  bool keep_speed = true;
  // The paper projects in the contact state whatever the field; in a small
  // reconfiguration the primary velocity of P_r' pushes away from the surface.
  bool project_in_reconfiguration = false;

  template <class V>
  void Visit(V& v) {
    v("normal_radius", normal_radius, {"m", Above(0), "s: the sources within s of a contact estimate its normal"});
    v("max_hull_points", max_hull_points, {"", Closed(5, 256), "cap on the nearest cluster centroids used"});
    v("normal_reuse_distance", normal_reuse_distance, {"m", AtLeast(0),
        "a finger's last normal is reused while its contact stays this close to where it was estimated"});
    v("normal_max_age", normal_max_age, {"steps", AtLeast(0), "... and for at most this many steps"});
    v("press_speed", press_speed, {"m/s", AtLeast(0),
        "contact state: the RCP is also pressed toward the surface (-n_est) at this speed; 0 = pure projection"});
    v("keep_speed", keep_speed, Flag(
        "contact state: the tangent projection keeps the primary velocity's length (0: plain projection, the paper)"));
    v("project_in_reconfiguration", project_in_reconfiguration, Flag(
        "contact state also during a small reconfiguration: its velocity is projected too (1: the paper; 0: the "
        "primary velocity of P_r' unprojected)"));
  }
  void Validate() const;
};

/// Deadlock detection and reconfiguration (paper IV.E).
struct DeadlockParams {
  double filter_tau = 0.5;
  int speed_window_steps = 12;
  // thresholds on the windowed, filtered speeds (docs/RESULTS.md: their traces)
  double nu_tcp_min = 0.006;
  double nu_rcp_min = 0.012;
  double nu_rcp2_min = 0.004;
  double nu_tcp_max = 0.012;
  int warmup_steps = 40;
  int refractory_steps = 120;
  int max_small_steps = 75;
  int min_small_steps = 0;
  int large_steps = 50;
  // A filter starting at 0 reads a still hand, so with no warm-up a large
  // reconfiguration fires at step 0.
  bool filters_start_moving = false;
  // A finger lying on the object with its unsensed links cannot be pulled
  // straight out through it: the hand stays wedged, and every further
  // reconfiguration ends where it began.
  bool large_open_fingers = true;
  // Late in a run the remaining sources are the ones inside the object, and
  // the literal goal pulls the palm onto the object, where it stays.
  bool tcp_goal_around_object = true;
  // On a long object whose remaining sources lie inside it, end to end, their
  // plain mean is its centre and the TCP stays where it is.
  bool tcp_goal_novelty_weighted = false;
  // A hand clamped onto the object by its unsensed finger links reads nu_rcp
  // just above nu_rcp2_min: the small reconfigurations free it for a few
  // steps only and it settles back into the same grasp (docs/RESULTS.md).
  int stall_steps = 150;
  int stall_min_clusters = 3;

  template <class V>
  void Visit(V& v) {
    v("filter_tau", filter_tau, {"s", Above(0), "low-pass time constant of the speed filters"});
    v("speed_window_steps", speed_window_steps, {"steps", Closed(1, 1000),
        "the filtered speeds are mean velocities over this many periods (1: the last period's)"});
    v("nu_tcp_min", nu_tcp_min, {"m/s", Above(0), "deadlock when nu_tcp below this ..."});
    v("nu_rcp_min", nu_rcp_min, {"m/s", Above(0), "... and nu_rcp below this"});
    v("nu_rcp2_min", nu_rcp2_min, {"m/s", Above(0), "large reconfiguration when nu_rcp below this; < nu_rcp_min"});
    v("nu_tcp_max", nu_tcp_max, {"m/s", Above(0), "a small reconfiguration ends above this; > nu_tcp_min"});
    v("warmup_steps", warmup_steps, {"steps", AtLeast(0), "no detection during the first steps"});
    v("refractory_steps", refractory_steps, {"steps", AtLeast(0), "no detection this long after a reconfiguration"});
    v("max_small_steps", max_small_steps, {"steps", AtLeast(0),
        "a small reconfiguration ends after this anyway (0: only when nu_tcp exceeds nu_tcp_max, the paper)"});
    v("min_small_steps", min_small_steps, {"steps", AtLeast(0),
        "... and lasts at least this long, whatever nu_tcp (0: the paper); <= max_small_steps unless that is 0"});
    v("filters_start_moving", filters_start_moving, Flag(
        "the speed filters start at nu_tcp_max / nu_rcp_min, as after a large reconfiguration, so no warm-up is "
        "needed (0: at 0, a still hand)"));
    v("large_steps", large_steps, {"steps", AtLeast(1), "duration of the move back to the start"});
    v("large_open_fingers", large_open_fingers, Flag(
        "large reconfiguration: joints driven back to their start angles by force-limited motors (0: RCPs pulled "
        "straight back)"));
    v("tcp_goal_around_object", tcp_goal_around_object, Flag(
        "small reconfiguration: TCP goal toward the remaining P_a's mean at the TCP's distance from the object "
        "centre (0: the mean, the paper)"));
    v("tcp_goal_novelty_weighted", tcp_goal_novelty_weighted, Flag(
        "small reconfiguration: the sources enter that mean weighted by their distance to the nearest contact "
        "cluster (0: alike, the paper)"));
    v("stall_steps", stall_steps, {"steps", Closed(0, 100000),
        "a deadlock after this many steps without a consumed source and with few new P_r clusters starts a large "
        "reconfiguration; 0 = off"});
    v("stall_min_clusters", stall_min_clusters, {"", Closed(1, 100000),
        "progress: this many new P_r clusters within stall_steps"});
  }
  void Validate() const;
};

/// Palm reorientation (paper IV.F).
struct PalmParams {
  bool enabled = true;
  double d_m = 0.10;
  double gain = 1.5;
  double max_torque = 0.0;
  bool yield_in_contact = false;  ///< off by default: the paper's palm only senses (docs/RESULTS.md)
  // With no source within d_m the paper gives the palm no target, and it
  // keeps the orientation it has.
  bool fallback_to_mean = true;

  template <class V>
  void Visit(V& v) {
    v("enabled", enabled, Flag("palm reorientation on"));
    v("d_m", d_m, {"m", Above(0), "the attractive sources within d_m of the TCP orient the palm"});
    v("gain", gain, {"1/s", AtLeast(0), "angular velocity per radian"});
    v("max_torque", max_torque, {"N m", AnyFinite(), "palm torque limit; <= 0: backend default"});
    v("yield_in_contact", yield_in_contact, Flag(
        "while a palm pad touches, the TCP velocity loses its part along the palm normal (the palm slides)"));
    v("fallback_to_mean", fallback_to_mean, Flag(
        "with no attractive source within d_m the palm turns toward the mean of all of P_a (0: no target, the paper)"));
  }
  void Validate() const;
};

/// Finger motion coupling (paper IV.G).
struct CouplingParams {
  bool enabled = true;
  double omega_max = 0.6;
  double gamma_max = 0.8;
  double F0 = 0.6;
  double exponent = 1.0;
  std::array<double, 5> k{{0.3, 0.4, 0.4, 1.0, 1.0}};  ///< thumb, index, middle, ring, little

  template <class V>
  void Visit(V& v) {
    v("enabled", enabled, Flag("finger motion coupling on"));
    v("omega_max", omega_max, {"rad/s", Above(0), "coupling joint speed limit"});
    v("gamma_max", gamma_max, {"rad", Above(0), "error normalisation"});
    v("F0", F0, {"N m", Above(0), "force limit scale"});
    v("exponent", exponent, {"", OpenClosed(0, 10), "F(x) = x^exponent"});
    VisitArray(v, "k", k, {"", Closed(0, 1), "k_j of each finger (thumb .. little)"});
  }
  void Validate() const;
};

/// Initialisation (paper IV.A): trajectory control to a start configuration.
struct InitParams {
  double standoff = 0.06;
  int move_steps = 50;
  int settle_steps = 10;
  int ik_iterations = 300;

  template <class V>
  void Visit(V& v) {
    v("standoff", standoff, {"m", AtLeast(0),
        "the TCP starts this far from the estimated box surface, on the side the hand comes from"});
    v("move_steps", move_steps, {"steps", AtLeast(1), "interpolated position commands to the start"});
    v("settle_steps", settle_steps, {"steps", AtLeast(0), "then held at the target"});
    v("ik_iterations", ik_iterations, {"", AtLeast(1), "inverse kinematics iterations"});
  }
  void Validate() const;
};

/// When a run ends (paper V: 2500 steps of T = 0.04 s).
struct TerminationParams {
  int max_steps = 2500;
  int contact_target = 0;
  double coverage_target = 0.0;
  bool stop_when_exhausted = false;
  int no_contact_steps = 1500;

  template <class V>
  void Visit(V& v) {
    v("max_steps", max_steps, {"steps", AtLeast(1), "step budget"});
    v("no_contact_steps", no_contact_steps, {"steps", AtLeast(0),
        "end (the service: ABORTED no_contact) when no contact came in this many steps from the start: an object "
        "out of reach or misplaced; 0 = off"});
    v("contact_target", contact_target, {"", AtLeast(0), "end at this many raw contacts; 0 = off"});
    v("coverage_target", coverage_target, {"", Closed(0, 1),
        "end at this fraction of P_a consumed (known without ground truth); 0 = off"});
    v("stop_when_exhausted", stop_when_exhausted, Flag(
        "end when P_a is empty (0: the paper runs its steps; the repulsive field and the palm still act)"));
  }
  void Validate() const;
};

/// Which strategy moves the fingers.
enum class Strategy {
  kPotentialField,  ///< the paper's dynamic potential field (default)
  kNaive,           ///< baseline: straight to random unvisited grid points of P_a
};
inline constexpr const char* kStrategyNames[] = {"field", "naive"};  ///< by Strategy value
const char* StrategyName(Strategy s);  ///< "field" / "naive"
/// Parses "field" / "naive"; false (out untouched) for anything else.
bool ParseStrategy(const std::string& name, Strategy* out);

/// The naive comparison baseline (Strategy::kNaive): each finger heads
/// straight for a random not-yet-visited point of P_a; no field, no
/// reconfiguration, no palm reorientation; the TCP heads for the mean of the
/// fingers' targets. Same initialisation, contact recording, deletion at d_min
/// and termination as the field strategy.
struct NaiveParams {
  unsigned seed = 1;
  double gain = 2.0;
  int retarget_steps = 100;  ///< an unreachable target (e.g. inside the object) would hold a finger forever

  template <class V>
  void Visit(V& v) {
    v("seed", seed, {"", AtLeast(0), "seed of the target choice"});
    v("gain", gain, {"1/s", Above(0), "v = gain (target - p), limited by v_max_rcp / v_max_tcp"});
    v("retarget_steps", retarget_steps, {"steps", AtLeast(1),
        "a finger that has not reached its target after this many steps picks another"});
  }
  void Validate() const;
};

/// Every parameter of one exploration; one constant set for all objects.
struct ExplorationParams {
  double control_period = 0.04;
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

  template <class V>
  void Visit(V& v) {
    v("control_period", control_period, {"s", OpenClosed(0, 1),
        "control period T, used when the backend clock does not move"});
    v("strategy", strategy, Choice(kStrategyNames, "which strategy moves the fingers (naive: the baseline)"));
    VisitGroup(v, "naive", naive);
    VisitGroup(v, "field", field);
    VisitGroup(v, "velocity", velocity);
    VisitGroup(v, "contact", contact);
    VisitGroup(v, "deadlock", deadlock);
    VisitGroup(v, "palm", palm);
    VisitGroup(v, "coupling", coupling);
    VisitGroup(v, "init", init);
    VisitGroup(v, "termination", termination);
  }
  void Validate() const;  ///< validates every member; throws naming "field.d_min" etc.
};

}  // namespace tactex::exploration

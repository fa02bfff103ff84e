# tactex's defaults (`tactex explore --preset tactex`, the same as no preset).
# The keys are exactly the departures from the paper that config/presets/
# paper.yaml switches off, each at its default here; every other parameter is
# shared by both presets. What each one is for: docs/PAPER.md.
field:
  grid_spacing: 0.02              # m; a finer grid than the paper's
  grid_margin: 0.0                # m; P_a spans the estimated box
  d_min: 0.012                    # m; a little under the fingertips (1.4-1.56 cm across)
  softening: 0.006                # m, eps of 1/sqrt(r^2 + eps^2)
  refine_after_stall_steps: 100   # steps; grid refinement after a stall
velocity:
  clamp_speed: true               # eq. (2) clamped to v_max_rcp / v_max_tcp
  k_v: 0.004                      # m/s per potential/m, gain of eq. (2)
contact:
  press_speed: 0.006              # m/s toward the surface in contact
  keep_speed: true                # the projection keeps the speed
  project_in_reconfiguration: false
deadlock:
  speed_window_steps: 12          # periods the speeds are averaged over
  warmup_steps: 40
  refractory_steps: 120
  max_small_steps: 75
  filters_start_moving: false
  large_open_fingers: true
  tcp_goal_around_object: true
  stall_steps: 150
palm:
  fallback_to_mean: true

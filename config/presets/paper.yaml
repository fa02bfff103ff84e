# Bierbaum et al., section IV.A-G, as written (`tactex explore --preset paper`):
# every departure of tactex's defaults (config/presets/tactex.yaml lists the
# same keys) switched off. What each one changes: docs/PAPER.md.
field:
  grid_spacing: 0.05              # m; with grid_margin the paper's |P_a| (docs/PAPER.md, "Grid")
  grid_margin: 0.02               # m; P_a spans the box grown by this: the exploration space
  d_min: 0.016                    # m; "somewhat larger than the fingertip" (URDF tips 1.4-1.56 cm across)
  softening: 0.0                  # the harmonic kernel 1/r
  refine_after_stall_steps: 0     # the grid stays as built
velocity:
  clamp_speed: false              # v = -k_v grad
  k_v: 0.0004                     # m/s per potential/m: eq. (2) unclamped at 0.3-1.1 v_max_rcp (docs/PAPER.md)
contact:
  press_speed: 0.0                # contact state: the tangent projection alone
  keep_speed: false               # ... plain
  project_in_reconfiguration: true  # ... in every field
deadlock:
  speed_window_steps: 1           # the last period's speeds, low-pass filtered
  warmup_steps: 0
  refractory_steps: 0
  max_small_steps: 0              # a small reconfiguration ends when nu_tcp > nu_tcp_max
  filters_start_moving: true      # so no warm-up is needed
  large_open_fingers: false       # RCPs pulled straight back to the start
  tcp_goal_around_object: false   # TCP goal: the mean of P_a
  stall_steps: 0                  # large reconfiguration only below nu_rcp2_min
palm:
  fallback_to_mean: false         # no source within d_m: no palm target

# Closed-loop heave compensation on a box barge whose RAOs Capytaine computes (docs/vessels.md):
# `ocp vessel` shows the barge's RAOs and the pulley's motion, `ocp simulate` the MPC on it.
# The barge: 90 m x 24 m x 5 m draft, centre of gravity 2 m above the waterline (KG 7 m), its
# mass the displaced water's; the A-frame on its stern (45 m aft of midships), pulley 2 m beyond.
# The first run computes the RAOs (about a minute) and keeps them in the cache folder.
# Frame: x aft, z up, z = 0 at the water line. SI units, radians unless a key ends in _deg.
device: aframe
name: A-frame on a 90 m box barge's stern, Hs 2 m, Tp 8 s, bow-quartering seas

horizon_s: 60.0            # for `ocp solve` (the open-loop OCP over this sea)
interval_s: 0.1
steps_per_interval: 2
target_depth: -300.0

vessel:
  sea_state: {hs: 2.0, tp: 8.0, heading_deg: 150.0, seed: 1}
  hull:
    box: {length: 90.0, beam: 24.0, draft: 5.0}
    centre_of_gravity: [0.0, 0.0, 2.0]      # x forward, y port, z up from the waterline
    roll_damping_ratio: 0.05                # viscous roll damping, of critical
    panel_size: 3.0                         # a coarse mesh: 1 % on the heave period (benchmarks/)
    omega_range_rad_s: [0.2, 2.6]           # to 2.4 s: all but 1 % of a Tp 8 s sea
    n_omegas: 40
    heading_step_deg: 30.0

aframe:
  pulley: [47.0, 0.0, 12.0]
  drum_centre: [30.0, 0.0, 5.0]
  drum_radius: 1.0
  rope: {EA: 5.0265e8, damping: 1.557e4}
  load: {mass: 1.0e5, start: [47.0, 0.0, -300.0]}

limits:
  drum_starts_at_rest: true
  rope_speed: 2.5            # m/s
  rope_acceleration: 2.0     # m/s^2
  min_rope_tension: 0.0

closed_loop:
  duration_s: 600.0          # 10 minutes
  period_s: 0.1              # 10 Hz
  substeps: 10               # plant RK4 at 10 ms
  delay_s: 0.1               # every measurement is 0.1 s old
  history_s: 120.0           # MRU record before t = 0
  settle_s: 20.0
  plant: {rope_stiffness_factor: 0.8, load_mass_factor: 1.1}
  mru_noise: {position_m: 0.01, velocity_m_s: 0.01, acceleration_m_s2: 0.02}
  mpc:
    horizon_s: 3.0
    steps_per_interval: 2
    solver: sqp              # sqp (sqpmethod + qrqp) | sqp-rti (one QP per sample on hpipm, docs/realtime.md) | fatrop | ipopt
    hessian: gauss-newton    # fatrop always runs on the exact one
    predictor: multistep
    autoregressive: {order: 24, window_s: 120.0, refit_s: 10.0}
    weights: {load_depth_m: 0.01, rope_paid_out_m: 1.0, rope_acceleration_m_s2: 20.0}
  pid: {kp: 0.02, ki: 0.0, kd: 0.0, speed_gain: 10.0}

solver:
  method: ipopt

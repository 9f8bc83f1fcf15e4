# Operability of the A-frame heave compensation: `ocp operability`.
# The set-up of problems/aframe_mpc.yaml (the A-frame on the stern of the shipped 83 m supply
# vessel, a mismatched plant, a delayed and noisy MRU) run over a grid of sea states with
# three compensators; the limiting Hs per Tp and heading and the workability on the shipped
# MET Norway scatter diagram come out. duration_s is short for a quick table: each
# realisation's std carries a sampling error of about 5 % (docs/operability.md); a study
# for a real operation runs 1200 s or more.
device: aframe
name: A-frame heave compensation on a supply vessel's stern, operability
horizon_s: 60.0            # for `ocp solve` (the open-loop OCP over this sea)
interval_s: 0.1
steps_per_interval: 2
target_depth: -300.0

vessel:
  sea_state: {hs: 2.5, tp: 9.0, heading_deg: 180.0, seed: 1}

aframe:
  pulley: [38.0, 0.0, 13.0]
  drum_centre: [21.0, 0.0, 4.0]
  drum_radius: 1.0
  rope: {EA: 5.0265e8, damping: 1.557e4}
  load: {mass: 1.0e5, start: [38.0, 0.0, -300.0]}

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
    predictor: autoregressive
    autoregressive: {order: 24, window_s: 120.0, refit_s: 10.0}
    weights: {load_depth_m: 0.01, rope_paid_out_m: 1.0, rope_acceleration_m_s2: 20.0}
  pid: {kp: 0.02, ki: 0.0, kd: 0.0, speed_gain: 10.0}

solver:
  method: ipopt

operability:
  hs_m: [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0]
  tp_s: [5, 6, 7, 8, 9, 10, 11, 12, 14]
  headings_deg: [180, 150, 120, 90]      # relative wave heading, as vessel.sea_state (180: head seas)
  seeds: [1, 2, 3]                       # realisations per sea state; a cell passes when all pass
  duration_s: 120.0                      # per realisation (the rest of the sea as vessel.sea_state)
  controllers: [idle, pid, mpc]
  search: bisect                         # or grid
  criteria:
    load_heave_std_m: {max: 0.05}        # the load's heave about its mean, 1 sigma
    min_rope_tension_fraction: {min: 0.1}  # DNV slack criterion: tension >= 10 % of static
    max_rope_tension_kN: {max: 1500}
  scatter: {file: null}                  # the shipped MET Norway hindcast example
  alpha_factor: 1.0

windows:                                 # ocp windows: waiting times on the shipped 22-year hindcast
  duration_h: 12                         # T_POP, one lift
  contingency_h: 0                       # T_C (T_R = T_POP + T_C)
  alpha: null                            # null: operability.alpha_factor
  heading: best                          # a DP vessel turns to the study's best heading for each sea
  campaign: {operations: 10, baseline: pid}

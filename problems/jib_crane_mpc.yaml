# Closed-loop load stabilisation of the jib crane with its auxiliary system in an irregular
# sea (issue 7, the crane after the A-frame): `ocp simulate`.
# The crane of section 10.3 (Table 10.1) stands on the shipped 83 m supply vessel, its
# pedestal 10 m aft of the CG and 7 m to the side, and reaches over the side (slewed 90 deg);
# the load hangs 20 m below the water line. Frame: the vessel's (MSS RAO axes), z up.
# SI units, radians unless a key ends in _deg.
device: jib_crane
name: Jib crane on a supply vessel, Hs 2.5 m, Tp 9 s, bow-quartering seas
horizon_s: 20.0
interval_s: 0.05
steps_per_interval: 2

vessel:
  sea_state: {hs: 2.5, tp: 9.0, heading_deg: 150.0, seed: 1}

jib_crane:
  jib_length: 14.0           # d
  luffing_angle_deg: 50.0    # psi
  slewing_angle_deg: 90.0    # phi: over the side
  pedestal: [10.0, 7.0, 6.0]
  element_length: 5.0        # L_D
  drum_radius: 0.5
  rope: {EA: 1.0e8, damping_ratio: 0.05}
  load: {mass: 1.0e4, depth: -20.0}
  drag: 1.6e4

limits:
  drives_start_at_rest: false
  rope_speed: 2.5                 # m/s
  rope_acceleration: 2.5          # m/s^2
  element_angle_deg: 30.0
  element_rate_deg_s: 20.0
  element_acceleration_deg_s2: 20.0
  min_tension_fraction: 0.1

closed_loop:
  duration_s: 600.0          # 10 minutes
  period_s: 0.1              # 10 Hz
  substeps: 10               # plant RK4 at 10 ms
  delay_s: 0.1
  history_s: 120.0
  settle_s: 20.0
  plant: {rope_stiffness_factor: 0.8, load_mass_factor: 1.1}
  mru_noise: {position_m: 0.01, velocity_m_s: 0.01, angle_rad: 0.0005, angle_rate_rad_s: 0.0005}
  mru_filter_s: 1.0          # MRU values fused with its rates (complementary filter)
  mpc:
    horizon_s: 4.0             # about the load's slow swing (pendulum over the drag: 4.4 s)
    steps_per_interval: 1    # RK4 at 0.1 s: stable for the 2.6 Hz rope-load mode (h w = 1.65 < 2.8)
    solver: sqp
    hessian: gauss-newton
    predictor: multistep
    autoregressive: {order: 24, window_s: 120.0, refit_s: 10.0}

solver:
  method: ipopt

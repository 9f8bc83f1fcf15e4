# A-frame heave compensation with drive limits (the reference scenario).
# Section 10.2 of the source chapter; the document's Fig. 10.11 gives no numbers, so the
# geometry is ours. Frame: x aft, z up, z = 0 at the water line; ship-fixed points
# coincide with inertial ones at rest. SI units, radians unless a key ends in _deg.
device: aframe
name: A-frame heave compensation, 60 s, drive limits
horizon_s: 60.0
interval_s: 0.1            # 600 shooting intervals
steps_per_interval: 2      # RK4 steps per interval
target_depth: -300.0       # h of (10.37), m

vessel:
  motion:                  # (10.43): x_c = 1 sin(2 pi t / 6), z_c = 2 sin(2 pi t / 12)
    surge: [{amplitude: 1.0, period_s: 6.0}]
    heave: [{amplitude: 2.0, period_s: 12.0}]

aframe:
  pulley: [5.0, 0.0, 13.0]        # S
  drum_centre: [-12.0, 0.0, 4.0]  # H
  drum_radius: 1.0
  rope:
    EA: 5.0265e8                  # 0.08 m rope, E = 1e11 Pa; c_R = EA / l
    damping: 1.557e4              # d_R, N s/m
  load:
    mass: 1.0e5                   # 100 t
    start: [5.0, 0.0, -300.0]     # at rest, static equilibrium

limits:
  drum_starts_at_rest: true
  rope_speed: 2.0                 # m/s
  rope_acceleration: 1.0          # m/s^2
  min_rope_tension: 0.0           # N: the rope must not go slack

objective:
  kind: omega1                    # (10.37.1); omega2 is (10.37.2)

drive:
  kind: piecewise_constant        # drum acceleration per interval (multiple shooting)

solver:
  method: ipopt
  nelder_mead:
    drive: harmonic
    harmonic: {harmonics: 2}
    max_evaluations: 20000

full_model:                       # the RFEM frame for `ocp verify` (ours; Fig. 10.11 has no numbers)
  hinge_left: [0.0, -4.0, 3.0]    # A_L on the deck (z = 3 m)
  hinge_right: [0.0, 4.0, 3.0]    # A_R
  leg_top_left: [5.0, -4.0, 13.0]
  leg_top_right: [5.0, 4.0, 13.0] # the top beam's middle is the pulley (5, 0, 13)
  servo_deck_left: [-6.0, -4.0, 3.0]
  servo_deck_right: [-6.0, 4.0, 3.0]
  servo_leg_left: [2.5, -4.0, 8.0]
  servo_leg_right: [2.5, 4.0, 8.0]
  section: {width: 0.8, height: 0.8, wall: 0.02}     # steel box
  material: {E: 2.1e11, G: 8.1e10, density: 7850.0, damping_ratio: 0.02}
  elements_per_beam: 10
  time_step_s: 0.005
  drift_control: projection

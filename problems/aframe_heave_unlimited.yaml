# The document's own setting (section 10.2.3): the reference A-frame scenario without
# drive limits and with the drum's initial speed left free.
device: aframe
name: A-frame heave compensation, 60 s, no drive limits (the document's setting)
horizon_s: 60.0
interval_s: 0.1
steps_per_interval: 2
target_depth: -300.0

vessel:
  motion:
    surge: [{amplitude: 1.0, period_s: 6.0}]
    heave: [{amplitude: 2.0, period_s: 12.0}]

aframe:
  pulley: [5.0, 0.0, 13.0]
  drum_centre: [-12.0, 0.0, 4.0]
  drum_radius: 1.0
  rope: {EA: 5.0265e8, damping: 1.557e4}
  load: {mass: 1.0e5, start: [5.0, 0.0, -300.0]}

limits:
  drum_starts_at_rest: false
  rope_speed: null
  rope_acceleration: null
  min_rope_tension: null

objective:
  kind: omega1

drive:
  kind: piecewise_constant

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

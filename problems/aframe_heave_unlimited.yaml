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

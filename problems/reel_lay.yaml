# Reel-lay vessel unwinding a steel pipeline in waves (book section 10.4, Fig. 10.36).
# Passive: the operator's constant brake. Active: the electric drive (670 kW, 2000 kN)
# adds a moment from a feedforward on the measured vessel motion and a PI on reel speed.
device: reel_lay
name: "Reel lay, 12.75 in pipe in 300 m, A = 4 deg, T = 8 s"
horizon_s: 50.0
interval_s: 0.1            # the optimal drive's shooting grid (solver.method: ipopt)
steps_per_interval: 4
pipe:                      # 12.75 in x 19.1 mm steel: EA 3.79e9 N, 147 kg/m, 580 N/m submerged
  outer_diameter: 0.3239
  wall: 0.0191
seabed:
  depth: 300.0
pipeline:
  segments: 10
  top_tension_kN: 1300.0
  lying_length: 200.0
  tip_depth: 3.0
reel:
  radius: 8.0
  inertia: 3.0e7
  lay_speed_m_per_h: 2000.0
  brake: constant          # or friction (cannot turn the reel backwards)
ramp_tip:
  aft: 30.0
  above: 15.0
vessel_swaying:
  amplitude_deg: 4.0
  period_s: 8.0
  ramp_s: 10.0
drive:
  power_kW: 670.0
  force_kN: 2000.0
  reading: brake+drive     # or all-electric (no brake: the reel runs away)
controller:
  rate_hz: 50.0
  bandwidth_rad_s: 2.0
  knowledge:               # what the controller gets wrong
    inertia_factor: 1.0
    geometry_factor: 1.0
    delay_s: 0.0
sweep:
  amplitudes_deg: [1, 2, 3, 4]
  periods_s: [6, 8, 10, 12]
solver:
  method: pid              # ipopt: also the optimal drive moment (minutes; docs/reel-lay.md)
  ipopt:
    hessian: gauss-newton  # the optimal drive's objective is least squares
    path_curvature: false  # true: the power limit's curvature in the Hessian too (no gain measured here)
  contact_smoothing_m: null  # the optimal drive's model contact; 0.02 where the power limit
                             # binds (then the drive is replayed on the plant's 1 mm contact)

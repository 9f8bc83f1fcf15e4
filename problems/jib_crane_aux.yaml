# Offshore jib crane with the auxiliary stabilising system (section 10.3, Table 10.1).
# The hoist rope runs from the jib tip G along a stiff element of length L_D; tilting it by
# theta (radial) and gamma (tangential) and turning the drum (alpha) holds the load still
# while the ship moves in six DOF. SI units; keys ending in _deg are degrees.
device: jib_crane
name: Jib crane with auxiliary system, base motion (10.57), 20 s
horizon_s: 20.0
interval_s: 0.05
steps_per_interval: 2

vessel:
  motion:          # (10.57); its angles are in degrees
    surge:
      - {amplitude: 0.6, omega_rad_s: 0.52}
      - {amplitude: 0.15, omega_rad_s: 1.04}
      - {amplitude: 0.0666667, omega_rad_s: 1.56}
    sway:
      - {amplitude: 0.6, omega_rad_s: 0.52, phase: 3.14}
      - {amplitude: 0.15, omega_rad_s: 1.04, phase: 3.14}
      - {amplitude: 0.0666667, omega_rad_s: 1.56, phase: 3.14}
    heave:
      - {amplitude: 1.2, omega_rad_s: 0.52, phase: 3.14}
      - {amplitude: 0.3, omega_rad_s: 1.04, phase: 3.14}
      - {amplitude: 0.1333333, omega_rad_s: 1.56, phase: 3.14}
    roll:
      - {amplitude_deg: 3.0, omega_rad_s: 0.52, phase: 3.14}
      - {amplitude_deg: 0.75, omega_rad_s: 1.04, phase: 3.14}
      - {amplitude_deg: 0.3333333, omega_rad_s: 1.56, phase: 3.14}
    pitch:
      - {amplitude_deg: 5.0, omega_rad_s: 0.52}
      - {amplitude_deg: 1.25, omega_rad_s: 1.04}
      - {amplitude_deg: 0.5555556, omega_rad_s: 1.56}
    yaw:
      - {amplitude_deg: 5.0, omega_rad_s: 0.52}
      - {amplitude_deg: 1.25, omega_rad_s: 1.04}
      - {amplitude_deg: 0.5555556, omega_rad_s: 1.56}

jib_crane:
  jib_length: 14.0           # d
  luffing_angle_deg: 50.0    # psi
  slewing_angle_deg: 0.0     # phi
  pedestal: [0.0, 0.0, 1.025]
  element_length: 5.0        # L_D
  drum_radius: 0.5
  rope: {EA: 1.0e8, damping_ratio: 0.05}
  load: {mass: 1.0e4, depth: -20.0}   # 31.75 m below G
  drag: 1.6e4                # horizontal linear drag on the load, N s/m (our F, T)

limits:                      # for multiple shooting (the document's method has none)
  drives_start_at_rest: false
  rope_speed: 2.5                 # m/s (active heave-compensation winch)
  rope_acceleration: 2.5          # m/s^2
  element_angle_deg: 30.0
  element_rate_deg_s: 20.0
  element_acceleration_deg_s2: 20.0
  min_tension_fraction: 0.1

solver:
  method: ipopt
  nelder_mead:
    harmonics: 4
    max_evaluations: 20000

full_model:                  # the full model (Table 10.1) for `ocp verify`
  modes: 4                   # cantilever modes of the jib, 2 per bending plane
  section: {width: 0.6, height: 0.6, wall: 0.016}           # steel box jib, m
  material: {E: 2.1e11, G: 8.1e10, density: 7850.0, damping_ratio: 0.02}
  element: {mass: 500.0, inertia: null, com_fraction: 0.5}  # auxiliary element
  drum_inertia: 200.0        # kg m^2 (ours)
  drives:                    # kinematic driving through a parallel spring and damper
    slewing: {stiffness: 2.0e9, damping: 3.9e7}             # N m/rad, N m s/rad
    luffing: {stiffness: 2.0e9, damping: 5.4e7}
    drum:    {stiffness: 2.0e8, damping: 1.5e6}
    theta:   {stiffness: 2.0e9, damping: 5.8e6}
    gamma:   {stiffness: 2.0e9, damping: 5.8e6}
  time_step_s: 0.0025

"""The controllers and statistics of the reel lay's operability cases, without CasADi:
the schema checks a file's ``operability`` block against them when the file is read."""

CONTROLLERS = ("passive", "active")

# Each case's statistics over its whole record (t = 0 to operability.duration_s), in the
# units their names end in; the swaying's after the ramp-in (see operability.py).
STATISTICS = (
    "delta_U_F_kN",                 # (10.74) largest deviation of the top tension from t = 0
    "delta_omega_E_pct",            # (10.73) reel speed swing, % of the nominal speed
    "peak_power_kW",                # max |M_drive omega|
    "peak_moment_kNm",              # max |M_drive|
    "peak_structure_force_kN",      # max |M_brake + M_drive| / r_R
    "time_at_limits_s",             # time the drive sat on its power or force limit
    "tension_rms_deviation_kN",     # RMS of the top tension's deviation from t = 0
    "tension_min_kN",
    "tension_max_kN",
    "min_tension_fraction",         # min top tension / the static top tension at t = 0
    "max_tension_fraction",
    "reel_speed_min_rad_s",         # < 0: the reel turned backwards
    "reel_speed_max_rad_s",
    "swaying_std_deg",              # std of the applied psi: a check of the sea
    "swaying_significant_deg",      # 2 sigma
)

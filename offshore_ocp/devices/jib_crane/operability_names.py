"""What a jib crane operability case is run with and gives back (no CasADi needed to read it)."""

CONTROLLERS = ("idle", "pid", "mpc")
# the MPC too: a file whose MPC cannot be compiled runs its cases one by one in the batch
COMPILED = frozenset({"idle", "pid", "mpc"})

# every statistic of a case, the columns of cases.csv and the names a criterion may use
STATISTICS = (
    "rms_load_error_3d_m", "rms_load_error_x_m", "rms_load_error_y_m", "rms_load_error_z_m",
    "max_load_error_m", "load_heave_std_m", "load_heave_significant_m", "load_heave_mpm_m",
    "load_horizontal_std_m",
    "static_rope_tension_kN", "min_rope_tension_kN", "max_rope_tension_kN",
    "min_rope_tension_fraction", "max_rope_tension_fraction",
    "peak_rope_speed_m_s", "peak_theta_rate_rad_s", "peak_gamma_rate_rad_s", "peak_element_angle_rad",
    "time_at_limits_s", "solver_failures",
)

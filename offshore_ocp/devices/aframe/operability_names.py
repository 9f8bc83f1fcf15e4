"""What an A-frame operability case is run with and gives back (no CasADi needed to read it)."""

CONTROLLERS = ("idle", "pid", "mpc")
# the MPC too: a file whose MPC cannot be compiled runs its cases one by one in the batch
COMPILED = frozenset({"idle", "pid", "mpc"})

# every statistic of a case, the columns of cases.csv and the names a criterion may use
STATISTICS = (
    "load_heave_std_m", "load_heave_significant_m", "load_heave_mpm_m", "load_heave_tz_s",
    "load_heave_max_m", "pulley_heave_std_m", "efficiency_pct",
    "static_rope_tension_kN", "min_rope_tension_kN", "max_rope_tension_kN",
    "min_rope_tension_fraction", "max_rope_tension_fraction",
    "peak_rope_speed_m_s", "peak_rope_acceleration_m_s2", "peak_power_kW", "time_at_limits_s",
    "solver_failures",
)

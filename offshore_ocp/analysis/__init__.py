"""Statistics of runs: what a marine engineer reads off a time series."""

"""What the devices read off their runs: amplitude statistics of a time series, the cases of
an operability study and what a device offers to run them, compiled loops kept per process,
and the vessel's spectral response. A library below the devices: it imports none of them."""

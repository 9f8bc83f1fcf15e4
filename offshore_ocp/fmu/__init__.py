"""A device's controller and plant as FMI 2.0 co-simulation FMUs (``ocp export-fmu``).

- :mod:`.component`: what an FMU holds: its variables (names, units, ranges, start values)
  and two CasADi Functions, the first period and every next one, at a fixed period;
- :mod:`.discrete`: the components of a loop engine's law (the controller, with its delay
  buffer) and of its plant (RK4 substeps, the sea as a table of per-period columns);
- :mod:`.model_description`: modelDescription.xml;
- :mod:`.package`: the C sources (CasADi's generated functions and the FMI wrapper
  ``c/fmu.c``), the build with the machine's C compiler and the .fmu archive;
- :mod:`.osp`: OspSystemStructure.xml, the two FMUs connected for DNV's Open Simulation Platform.
"""

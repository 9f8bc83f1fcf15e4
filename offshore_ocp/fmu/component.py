"""What an FMU of ``ocp export-fmu`` holds: a discrete-time component stepping at one period.

``init`` (inputs, parameters, column 0) -> (state, outputs) gives the outputs at t = 0;
``step`` (state, inputs, parameters, column k, column k + 1) -> (next state, outputs) the
outputs at t_{k+1} from those at t_k. ``table`` (rows x columns) is per-period data the
component carries (a plant's sea), or None.
"""
import re
from dataclasses import dataclass, field

import numpy as np

C_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


@dataclass(frozen=True)
class Variable:
    name: str
    unit: str = ""
    description: str = ""
    start: float = 0.0
    min: float = -np.inf
    max: float = np.inf


@dataclass
class Component:
    identifier: str                    # a C identifier: the FMU's modelIdentifier and binary's name
    description: str
    period: float
    inputs: tuple
    outputs: tuple
    parameters: tuple
    init: object                       # casadi.Function
    step: object                       # casadi.Function
    n_state: int
    table: np.ndarray | None = None
    output_variability: str = "continuous"
    link: tuple = ()                   # extra compiler arguments (a QP solver's libraries)
    notes: dict = field(default_factory=dict)

    @property
    def variables(self):
        """Inputs, outputs, parameters: their value references are their places in this order."""
        return tuple(self.inputs) + tuple(self.outputs) + tuple(self.parameters)

    def check(self):
        names = [v.name for v in self.variables]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise ValueError(f"{self.identifier}: variables named twice: {', '.join(twice)}")
        if not C_IDENTIFIER.fullmatch(self.identifier):
            raise ValueError(f"{self.identifier!r}: not a C identifier (ASCII letters, digits, underscores)")

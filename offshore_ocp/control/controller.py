"""What a sampled-data controller is to the closed loops that call it from Python
(:func:`~offshore_ocp.control.stepped_loop.run_controller`, between the loop engine's
periods; :class:`~offshore_ocp.control.closed_loop.ClosedLoopSimulator`,
:func:`~offshore_ocp.control.fed_loop.run_fed_loop`).

The loop engine (:mod:`~offshore_ocp.control.loop_engine`) takes laws written in CasADi
operations instead, pure functions of an explicit memory, described there.
"""
from typing import Protocol

from numpy.typing import ArrayLike


class Controller(Protocol):
    """Called once per controller period T, at k = 0, 1, 2, ... in order; what it returns
    is held over the period (zero-order hold). A plain function of (k, measured) is one."""

    def __call__(self, k: int, measured: dict, /) -> ArrayLike:
        """The plant's input u_k for period k: a number, or one value per model input.

        k: the sample index, 0 at the loop's start; the sample time is t0 + k T.
        measured: {name: value} of what the controller sees at sample k, the loop's
            measurements of ``delay`` periods earlier (the first ones while the delay
            fills).
        """

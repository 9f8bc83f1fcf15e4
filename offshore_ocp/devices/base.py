"""What the core knows of a device: its name, its problem-file schema and the verbs it offers.

A device is a package under ``devices/`` that describes itself with one :class:`Device`.
The verbs' modules are imported only when a verb runs, so reading the registry (to validate
a file, to list the devices) costs no CasADi model building.

The modules a verb names, inside the device's package:

- ``problem`` (every device): ``build(cfg, method) -> Ocp`` and either the one-OCP report
  (``solve``, ``summary``, ``trajectory_table``, ``plot``, ``format_summary``) when
  ``solve_kind == "ocp"``, or ``report(cfg, ocp, method) -> (summary, table, plot, success)``
  and ``format_summary`` when ``solve_kind == "runs"`` (a set of closed-loop runs, the reel lay);
- ``verify``: ``COLUMNS``, ``verify(cfg, traj, horizon)``, ``format_report``, ``plot``;
- ``simulate``: ``simulate(cfg, controller, solver, predictor, progress, qp_solver=,
  compiled=, keep_record=)``, ``format_summary``, ``trajectory_table``, ``plot``, and
  ``CONTROLLERS``;
- ``sweep``: ``sweep(cfg, lay)``, ``format_sweep``;
- ``operability``: the cases of ``ocp operability`` (``analysis/cases.py`` says what it holds);
- ``codegen``: ``controller(cfg, qp_solver) -> (RealTimeIteration, limiter Function)``, the
  MPC step ``ocp codegen`` writes as C;
- ``vessel``: ``view(cfg, sea=None) -> VesselView`` (``analysis/vessel_response.py``): the file's
  RAO table, its sea (or ``sea``) and the device's points on the deck, for ``ocp vessel``;
- ``fmu``: ``components(cfg, name, controller) -> {instance name: Component}`` (controller,
  plant, ...: :class:`~offshore_ocp.fmu.component.Component`), what ``ocp export-fmu`` writes
  as FMUs.
"""
import importlib
from dataclasses import dataclass, field
from types import ModuleType

VERBS = ("verify", "simulate", "sweep", "operability", "codegen", "vessel", "fmu")


@dataclass(frozen=True)
class Device:
    name: str
    schema: type                    # the pydantic model of the whole problem file
    package: str                    # the device's package, e.g. "offshore_ocp.devices.aframe"
    methods: tuple[str, ...]        # what ``ocp solve --method`` takes for this device
    solve_kind: str = "ocp"         # "ocp": one optimal control problem; "runs": a set of runs
    verbs: frozenset = field(default_factory=frozenset)

    def __post_init__(self):
        unknown = set(self.verbs) - set(VERBS)
        if unknown:
            raise ValueError(f"device {self.name}: unknown verbs {sorted(unknown)}")
        if self.solve_kind not in ("ocp", "runs"):
            raise ValueError(f"device {self.name}: solve_kind {self.solve_kind!r}: 'ocp' or 'runs'")

    def offers(self, verb: str) -> bool:
        return verb in self.verbs

    def module(self, name: str) -> ModuleType:
        """The device's module for ``problem`` or one of its verbs."""
        if name != "problem" and name not in self.verbs:
            raise ValueError(f"device {self.name} has no {name}")
        return importlib.import_module(f"{self.package}.{name}")

    @property
    def problem(self) -> ModuleType:
        return self.module("problem")

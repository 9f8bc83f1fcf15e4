"""``ocp simulate`` on the A-frame runs idle, the PID and the replayed open-loop drive as
laws compiled in the loop engine, the MPC stepped from Python between the engine's
periods, with the numbers the Python loop gave (30 s of the shipped file)."""
import pytest
from conftest import PROBLEMS

from offshore_ocp.devices.aframe import loop
from offshore_ocp.devices.aframe import simulate as aframe_simulate
from offshore_ocp.io.config import load_config

# efficiency, load heave std (m), peak rope speed (m/s), peak rope acceleration (m/s^2),
# min rope tension (kN), the sum of the drum accelerations (rad/s^2): 30 s of
# problems/aframe_mpc.yaml as the numeric controllers in the Python loop computed them
REFERENCE = {
    "idle": (-0.04383365288993324, 0.6474034410925417, 0.0, 0.0, 810.7790821178202, 0.0),
    "pid": (0.9415938701854635, 0.036224478218480835, 0.7797463343754425, 2.0, 867.3520471566509,
            1.9384294527263108),
}
# the same floats on this machine (the same operations in the same order); the bound
# leaves room for another libm's last bit in the sea's trigonometry
REL = 1e-10


def thirty_seconds():
    cfg = load_config(PROBLEMS / "aframe_mpc.yaml")
    return cfg.model_copy(update={"closed_loop": cfg.closed_loop.model_copy(update={"duration_s": 30.0})})


@pytest.mark.parametrize("controller", ["idle", "pid"])
def test_simulate_compiles_the_law_and_keeps_its_numbers(controller, monkeypatch):
    calls = []
    compiled = loop.run_compiled
    monkeypatch.setattr(loop, "run_compiled", lambda *a, **k: calls.append(a[0]) or compiled(*a, **k))
    monkeypatch.setattr(loop, "run_controller", lambda *a, **k: pytest.fail("stepped from Python"))
    result, s = aframe_simulate.simulate(thirty_seconds(), controller)
    assert len(calls) == 1 and calls[0].n_column == 12 + 9     # the Hermite motion + the MRU's channels
    got = (s["efficiency"], s["load_heave_std_m"], s["peak_rope_speed_m_s"], s["peak_rope_acceleration_m_s2"],
           s["min_rope_tension_kN"], float(result.drum_acceleration.sum()))
    assert got == pytest.approx(REFERENCE[controller], rel=REL, abs=1e-12)
    assert s["periods"] == 300 and result.t.size == 300 * 10 + 1


# efficiency, load heave std (m), the sum of the drum accelerations (rad/s^2) as the Python
# loop computed them; the same floats on this machine, the bound is the MPC's 0.01 points
MPC_REFERENCE = {
    "open-loop": (0.9675066162976185, 0.020152950964381536, 1.9422072658734608),
    "mpc": (0.994376927751946, 0.0034875253473802634, 1.2685984836041966),
}


@pytest.mark.slow
@pytest.mark.parametrize("controller", ["open-loop", "mpc"])
def test_the_mpc_is_stepped_from_python_through_the_engine(controller, monkeypatch):
    """The MPC (sqp-rti here; the open loop's planner is the file's sqp) is a Python
    controller between the engine's periods; the planned drive is replayed compiled."""
    stepped, compiled = [], []
    run_controller, run_compiled = loop.run_controller, loop.run_compiled
    monkeypatch.setattr(loop, "run_controller", lambda *a, **k: stepped.append(a[4].name) or run_controller(*a, **k))
    monkeypatch.setattr(loop, "run_compiled", lambda *a, **k: compiled.append(1) or run_compiled(*a, **k))
    result, s = aframe_simulate.simulate(thirty_seconds(), controller, "sqp-rti" if controller == "mpc" else None)
    assert stepped == ["mpc"] and len(compiled) == (controller == "open-loop")
    eff, std, total = MPC_REFERENCE[controller]
    assert abs(s["efficiency"] - eff) < 1e-4
    assert s["load_heave_std_m"] == pytest.approx(std, rel=1e-3)
    assert float(result.drum_acceleration.sum()) == pytest.approx(total, rel=1e-3)

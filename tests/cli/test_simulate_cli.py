"""``ocp simulate``: outputs with what produced them, and one-line errors for bad input."""
import csv
import json

import pytest
from conftest import PROBLEMS, problem_data
from conftest import run_cli as run

from offshore_ocp.cli import main


def mpc_file(**changes):
    return problem_data("aframe_mpc.yaml", **{"closed_loop.duration_s": 30.0, **changes})


def test_simulate_mpc_writes_summary_times_and_plot(tmp_path, write_problem, capsys):
    path = write_problem(mpc_file())
    code, out, err = run(["simulate", path, "--out", tmp_path / "o", "--no-progress"], capsys)
    assert code == 0, err
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["controller"] == "mpc" and s["solver"] == "sqp" and s["predictor"] == "multistep"
    assert 0.9 < s["efficiency"] < 1.0
    assert not s["limits_violated"]
    assert {"median", "p99", "max", "mean"} <= set(s["solve_time_ms"])
    assert s["periods"] == 300 and s["delay_periods"] == 1
    assert s["plant"]["rope_EA"] == pytest.approx(0.8 * 5.0265e8)
    assert s["provenance"]["problem_file"].endswith("problem.yaml")
    assert "qpsol" in s["solver_options"]
    with open(tmp_path / "o" / "solve_times.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 300 and float(rows[10]["solve_time_s"]) > 0
    with open(tmp_path / "o" / "trajectories.csv") as f:
        rows = list(csv.DictReader(f))
    assert {"t_s", "load_z_m", "pulley_z_m", "rope_speed_m_s"} <= set(rows[0])
    assert (tmp_path / "o" / "simulate.png").stat().st_size > 10_000
    assert "compensation efficiency" in out


def test_simulate_pid_has_no_solve_times(tmp_path, write_problem, capsys):
    path = write_problem(mpc_file())
    code, _, err = run(["simulate", path, "--controller", "pid", "--out", tmp_path / "o",
                        "--no-plot", "--no-progress"], capsys)
    assert code == 0, err
    assert not (tmp_path / "o" / "solve_times.csv").exists()
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["controller"] == "pid" and "solve_time_ms" not in s


@pytest.mark.parametrize("key, value, message", [
    ("closed_loop.delay_s", 0.05, "closed_loop.delay_s"),
    ("closed_loop.mpc.horizon_s", 0.25, "mpc.horizon_s"),
    ("closed_loop.mpc.solver", "hpipm", "closed_loop.mpc.solver"),
    ("closed_loop.mpc.solvr", "sqp", "closed_loop.mpc.solvr"),
    ("closed_loop.plant.rope_stiffness_factor", -1, "rope_stiffness_factor"),
    ("limits.rope_speed", None, "limits.rope_speed"),
    ("closed_loop.settle_s", 40.0, "settle_s"),
])
def test_bad_closed_loop_keys_are_one_line_exit_2(tmp_path, write_problem, capsys, key, value, message):
    path = write_problem(mpc_file(**{key: value}))
    code, out, err = run(["simulate", path, "--out", tmp_path / "o", "--no-progress"], capsys)
    assert code == 2, err
    assert message in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


def test_simulate_other_devices_and_missing_files(tmp_path, capsys):
    code, _, err = run(["simulate", PROBLEMS / "reel_lay.yaml", "--out", tmp_path / "o"], capsys)
    assert code == 2 and "has no closed loop in a sea; the devices with one: aframe, jib_crane" in err
    assert not (tmp_path / "o").exists()
    code, _, err = run(["simulate", tmp_path / "nope.yaml"], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1
    with pytest.raises(SystemExit) as exit_:
        main(["simulate", str(PROBLEMS / "aframe_mpc.yaml"), "--controller", "lqr"])
    assert exit_.value.code == 2 and "invalid choice" in capsys.readouterr().err

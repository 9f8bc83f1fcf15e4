"""The ``ocp`` command: outputs, exit codes, one-line errors, nothing half-written."""
import csv
import json
import subprocess
import sys

import pytest
from conftest import PROBLEMS, problem_data

from offshore_ocp import load_problem
from offshore_ocp.cli import main

SUMMARY_KEYS = {"objective", "objective_name", "method", "status", "iterations", "build_time_s",
                "solve_time_s", "idle_amplitude_m", "residual_amplitude_m"}
CSV_COLUMNS = {"t_s", "load_x_m", "load_y_m", "load_z_m", "rope_tension_N", "drum_angle_rad",
               "drum_speed_rad_s", "drum_acceleration_rad_s2", "idle_load_z_m"}


def short(name="aframe_heave.yaml", **changes):
    data = problem_data(name)
    data["horizon_s"] = 12.0
    data.update(changes)
    return data


def run(argv, capsys):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_solve_writes_summary_trajectories_and_plot(tmp_path, write_problem, capsys):
    path = write_problem(short())
    code, out, err = run(["solve", path, "--out", tmp_path / "out"], capsys)
    assert code == 0, err
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert SUMMARY_KEYS <= set(summary)
    assert summary["method"] == "ipopt" and summary["status"] == "Solve_Succeeded"
    assert summary["residual_amplitude_m"] < summary["idle_amplitude_m"]
    prov = summary["provenance"]
    assert prov["problem_file"] == str(path) and len(prov["problem_sha256"]) == 64
    assert {"casadi", "offshore_ocp", "numpy", "scipy"} <= set(prov)
    with open(tmp_path / "out" / "trajectories.csv") as f:
        rows = list(csv.DictReader(f))
    assert CSV_COLUMNS <= set(rows[0])
    assert len(rows) == 12 / 0.1 * 2 + 1          # every RK4 step
    assert float(rows[-1]["t_s"]) == pytest.approx(12.0)
    assert (tmp_path / "out" / "result.png").stat().st_size > 10_000
    assert "objective (omega1)" in out and "iterations" in out


def test_cli_and_python_api_solve_the_same_problem(tmp_path, write_problem, capsys):
    path = write_problem(short())
    code, _, _ = run(["solve", path, "--out", tmp_path / "o", "--no-plot"], capsys)
    assert code == 0
    assert not (tmp_path / "o" / "result.png").exists()
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    res = load_problem(path).solve("ipopt")
    assert res.objective == pytest.approx(summary["objective"], rel=1e-9)


def test_nelder_mead_method(tmp_path, write_problem, capsys):
    data = short("aframe_heave_unlimited.yaml")
    data["solver"]["nelder_mead"]["max_evaluations"] = 3000
    path = write_problem(data)
    code, out, _ = run(["solve", path, "--method", "nelder-mead", "--out", tmp_path / "nm"], capsys)
    assert code == 0
    summary = json.loads((tmp_path / "nm" / "summary.json").read_text())
    assert summary["method"] == "nelder-mead"
    assert summary["evaluations"] <= 3000
    assert summary["drive"]["drum_acceleration"]["kind"] == "harmonic"
    assert summary["residual_amplitude_m"] < 0.1 * summary["idle_amplitude_m"]
    assert "evaluations" in out


def test_validate(capsys):
    code, out, _ = run(["validate", PROBLEMS / "aframe_heave.yaml"], capsys)
    assert code == 0 and "ok" in out and "600 intervals" in out


@pytest.mark.parametrize("change, key, reason", [
    (lambda d: d.update(colour="red"), "colour", "unknown key"),
    (lambda d: d["aframe"]["load"].update(mass=-5.0), "aframe.load.mass", "greater than 0"),
    (lambda d: d["aframe"]["rope"].update(EA="stiff"), "aframe.rope.EA", "valid number"),
    (lambda d: d.update(horizon_s=0.05), "horizon_s", "shorter than one interval"),
    (lambda d: d.update(interval_s=0.07), "horizon_s", "whole number of intervals"),
    (lambda d: d["limits"].update(rope_speed=-1), "limits.rope_speed", "greater than 0"),
    (lambda d: d["vessel"]["motion"]["heave"][0].update(amplitude_deg=3.0), "vessel.motion.heave.0",
     "exactly one of amplitude"),
    (lambda d: d["objective"].update(kind="omega3"), "objective.kind", "'omega1' or 'omega2'"),
    (lambda d: d.update(drive={"kind": "spline", "spline": {"nodes": 8}}), "drive.spline.nodes",
     "must divide"),
])
def test_bad_input_is_one_line_exit_2_nothing_written(tmp_path, write_problem, capsys,
                                                      change, key, reason):
    data = problem_data("aframe_heave.yaml")
    change(data)
    path = write_problem(data)
    out_dir = tmp_path / "out"
    for cmd in (["validate", path], ["solve", path, "--out", out_dir]):
        code, out, err = run(cmd, capsys)
        assert code == 2
        assert len(err.strip().splitlines()) == 1
        assert key in err and reason in err, err
        assert "Traceback" not in err
    assert not out_dir.exists()


def test_missing_file_and_bad_yaml(tmp_path, capsys):
    code, _, err = run(["solve", tmp_path / "nope.yaml"], capsys)
    assert code == 2 and "no such problem file" in err and len(err.strip().splitlines()) == 1
    bad = tmp_path / "bad.yaml"
    bad.write_text("device: aframe\nhorizon_s: [1, 2\n")
    code, _, err = run(["validate", bad], capsys)
    assert code == 2 and "not valid YAML at line" in err


def test_unknown_method_names_the_valid_ones(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["solve", str(PROBLEMS / "aframe_heave.yaml"), "--method", "newton"])
    err = capsys.readouterr().err
    assert exc.value.code == 2
    assert "ipopt" in err and "nelder-mead" in err and len(err.strip().splitlines()) == 1


def test_failed_solve_exit_1_and_nothing_written(tmp_path, write_problem, capsys):
    data = short()
    data["solver"]["ipopt"] = {"max_iter": 2}
    path = write_problem(data)
    out_dir = tmp_path / "out"
    code, out, err = run(["solve", path, "--out", out_dir], capsys)
    assert code == 1
    assert "Maximum_Iterations_Exceeded" in err and len(err.strip().splitlines()) == 1
    assert not out_dir.exists()
    assert not any(p.name.startswith(".out") for p in tmp_path.iterdir())   # no temp folder left


def test_infeasible_limits_exit_1(tmp_path, write_problem, capsys):
    data = short()
    data["limits"]["min_rope_tension"] = 9.9e5       # above the static tension m g = 981 kN
    code, _, err = run(["solve", write_problem(data), "--out", tmp_path / "out"], capsys)
    assert code == 1 and "Infeasible" in err
    assert not (tmp_path / "out").exists()


def test_console_script_runs_without_traceback(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("device: aframe\naframe: {load: {mass: 0}}\n")
    proc = subprocess.run([sys.executable, "-m", "offshore_ocp.cli", "validate", str(bad)],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.strip() == f"error: {bad}: aframe.load.mass: Input should be greater than 0"


def test_version(capsys):
    import offshore_ocp
    with pytest.raises(SystemExit) as exit_:
        main(["--version"])
    assert exit_.value.code == 0
    assert capsys.readouterr().out.strip() == f"ocp (offshore_ocp) {offshore_ocp.__version__}"


def test_an_internal_error_is_one_line_unless_the_stack_is_asked_for(monkeypatch, capsys):
    from offshore_ocp import cli

    def broken(args):
        raise ZeroDivisionError("a bug")
    monkeypatch.setattr(cli, "cmd_validate", broken)
    assert main(["validate", str(PROBLEMS / "aframe_heave.yaml")]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "internal error (ZeroDivisionError: a bug)" in err
    with pytest.raises(ZeroDivisionError, match="a bug"):
        main(["--traceback", "validate", str(PROBLEMS / "aframe_heave.yaml")])

"""``ocp codegen`` and ``ocp simulate --record/--compiled``: the generated C step gives the
Python controller's commands on a recorded 60 s sequence, in the replay program and in the
closed loop, for the A-frame and the jib crane; bad input is refused in one line."""
import json
import shutil
import subprocess

import numpy as np
import pytest
import yaml
from conftest import problem_data
from conftest import run_cli as run

NO_CC = shutil.which("cc") is None
needs_cc = pytest.mark.skipif(NO_CC, reason="no C compiler (cc) on this machine to build the generated code")
EQUAL = 1e-9
DEVICES = {"aframe": ("aframe_mpc.yaml", 1), "jib_crane": ("jib_crane_mpc.yaml", 3)}


def sixty_seconds(name):
    return problem_data(name, **{"closed_loop.duration_s": 60.0, "closed_loop.mpc.solver": "sqp-rti"})


def _record_commands(path, nu):
    return np.loadtxt(path)[:, -nu:]


@pytest.fixture(scope="module", params=sorted(DEVICES))
def generated(request, tmp_path_factory):
    """A device's 60 s sqp-rti run recorded, its step generated and built (by make for the
    A-frame, by --build for the jib crane)."""
    from offshore_ocp.cli import main
    name, nu = DEVICES[request.param]
    tmp = tmp_path_factory.mktemp(request.param)
    problem = tmp / "problem.yaml"
    problem.write_text(yaml.safe_dump(sixty_seconds(name)))
    assert main(["simulate", str(problem), "--record", "--out", str(tmp / "py"), "--no-plot", "--no-progress"]) == 0
    if NO_CC:                                  # the tests that need the build skip
        return request.param, tmp, problem, nu
    build = [] if request.param == "aframe" and shutil.which("make") else ["--build"]
    assert main(["codegen", str(problem), "--out", str(tmp / "cg"), *build]) == 0
    if not build:
        subprocess.run(["make", "-C", str(tmp / "cg")], check=True, capture_output=True)
    return request.param, tmp, problem, nu


@pytest.mark.slow
@needs_cc
def test_replay_prints_the_python_controllers_commands(generated):
    _, tmp, _, nu = generated
    record = tmp / "py" / "controller_record.txt"
    done = subprocess.run([str(tmp / "cg" / "replay"), str(record)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    commands = np.loadtxt(done.stdout.splitlines(), ndmin=2)
    recorded = _record_commands(record, nu)
    assert commands.shape == recorded.shape == (600, nu)
    assert np.abs(commands - recorded).max() <= EQUAL
    assert "feedback: median" in done.stderr and "0 QP failures" in done.stderr


@pytest.mark.slow
def test_the_rti_reports_its_phases_per_step(generated):
    from offshore_ocp.io.results import read_csv
    tmp = generated[1]
    steps = read_csv(tmp / "py" / "solve_times.csv")
    assert len(steps["t_s"]) == 600 and steps["success"].min() == 1.0 and steps["budget_cut"].max() == 0.0
    assert np.all(steps["preparation_s"] > 0) and np.all(steps["feedback_s"] > 0)
    assert np.allclose(steps["preparation_s"] + steps["feedback_s"], steps["solve_time_s"], rtol=1e-9)
    assert steps["iterations"].min() >= 1


@pytest.mark.slow
@needs_cc
def test_the_compiled_loop_gives_the_python_loops_commands(generated, capsys):
    _, tmp, problem, nu = generated
    code, out, err = run(["simulate", problem, "--compiled", tmp / "cg", "--record",
                          "--out", tmp / "c", "--no-plot", "--no-progress"], capsys)
    assert code == 0, err
    compiled, python = (_record_commands(tmp / d / "controller_record.txt", nu) for d in ("c", "py"))
    assert np.abs(compiled - python).max() <= EQUAL
    s, s_py = (json.loads((tmp / d / "summary.json").read_text()) for d in ("c", "py"))
    assert s["compiled"] and not s_py["compiled"] and s["qp_solver"] == s_py["qp_solver"] == "hpipm"
    assert "compiled" in out


@pytest.mark.slow
@needs_cc
def test_a_compiled_step_of_another_controller_is_refused(generated, tmp_path, write_problem, capsys):
    device, tmp, _, _ = generated
    name = DEVICES[device][0]
    longer = sixty_seconds(name)["closed_loop"]["mpc"].get("horizon_s", 3.0) + 1.0
    other = write_problem(problem_data(name, **{"closed_loop.duration_s": 60.0, "closed_loop.mpc.horizon_s": longer}))
    code, _, err = run(["simulate", other, "--compiled", tmp / "cg", "--no-plot", "--no-progress",
                        "--out", tmp_path / "o"], capsys)
    assert code == 2 and "generated for another controller" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
@needs_cc
def test_replay_refuses_a_record_of_other_dimensions(generated, tmp_path):
    _, tmp, _, _ = generated
    bad = tmp_path / "bad.txt"
    bad.write_text("# offshore_ocp mpc record 3 1 2 1 1\n1 2 3 4 5 6\n")
    done = subprocess.run([str(tmp / "cg" / "replay"), str(bad)], capture_output=True, text=True)
    assert done.returncode == 2 and "recorded for nx 3" in done.stderr


def test_codegen_refuses_a_folder_that_holds_files(tmp_path, write_problem, capsys):
    path = write_problem(sixty_seconds("aframe_mpc.yaml"))
    (tmp_path / "cg").mkdir()
    (tmp_path / "cg" / "keep.txt").write_text("mine")
    code, _, err = run(["codegen", path, "--out", tmp_path / "cg"], capsys)
    assert code == 2 and "not an empty folder" in err
    assert (tmp_path / "cg" / "keep.txt").read_text() == "mine"


def test_codegen_of_a_device_without_an_mpc_is_refused(tmp_path, write_problem, capsys):
    path = write_problem(problem_data("reel_lay.yaml"))
    code, _, err = run(["codegen", path, "--out", tmp_path / "cg"], capsys)
    assert code == 2 and "ocp codegen" in err and "aframe" in err
    assert not (tmp_path / "cg").exists()


def test_compiled_without_a_library_is_refused(tmp_path, write_problem, capsys):
    path = write_problem(sixty_seconds("aframe_mpc.yaml"))
    code, _, err = run(["codegen", path, "--out", tmp_path / "cg"], capsys)
    assert code == 0 and (tmp_path / "cg" / "Makefile").is_file() and (tmp_path / "cg" / "replay.c").is_file()
    code, _, err = run(["simulate", path, "--compiled", tmp_path / "cg", "--no-plot"], capsys)
    assert code == 2 and "no libmpc_step.so" in err and "make -C" in err


@pytest.mark.parametrize("argv, message", [
    (["--record", "--controller", "pid"], "records the MPC's inputs"),
    (["--compiled", "{tmp}", "--controller", "pid"], "runs the MPC"),
    (["--compiled", "{tmp}/nothing"], "no manifest.json"),
])
def test_simulate_record_and_compiled_refuse_bad_options(argv, message, tmp_path, write_problem, capsys):
    path = write_problem(sixty_seconds("aframe_mpc.yaml"))
    code, _, err = run(["simulate", path, *[a.format(tmp=tmp_path) for a in argv], "--no-plot"], capsys)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("manifest, message", [("[1, 2]\n", "is no manifest of ocp codegen (not a mapping)"),
                                               ("\xff{", "manifest.json cannot be read")])
def test_a_manifest_that_is_no_mapping_is_refused(tmp_path, write_problem, capsys, manifest, message):
    folder = tmp_path / "cg"
    folder.mkdir()
    (folder / "manifest.json").write_bytes(manifest.encode("latin-1"))
    (folder / "libmpc_step.so").write_bytes(b"\x7fELF not a library")
    path = write_problem(sixty_seconds("aframe_mpc.yaml"))
    code, _, err = run(["simulate", path, "--compiled", folder, "--no-plot", "--out", tmp_path / "o"], capsys)
    assert code == 2 and message in err and err.count("\n") == 1, err
    assert not (tmp_path / "o").exists()

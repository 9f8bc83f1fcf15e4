"""Bad output paths, bad --from tables, signals and non-finite results: one line, the right
exit code, and the user's files untouched, for every verb that writes."""
import os
import signal
import subprocess
import sys
import time

import pytest
from conftest import ROOT, problem_data, run_cli

# each writing verb with a file of a device that offers it and the options that keep it short
VERBS = {
    "solve": ("aframe_heave.yaml", []),
    "simulate": ("aframe_mpc.yaml", []),
    "verify": ("aframe_heave.yaml", []),
    "sweep": ("reel_lay.yaml", []),
    "vessel": ("aframe_mpc.yaml", []),
    "operability": ("aframe_operability.yaml", ["--workers", "0"]),
    "codegen": ("aframe_mpc.yaml", []),
    "windows": ("aframe_operability.yaml", ["--study", ROOT / "benchmarks" / "results" / "operability_aframe"]),
    "export-fmu": ("aframe_mpc.yaml", []),
}


def no_hidden_folders(folder):
    return [p.name for p in folder.iterdir() if p.name.startswith(".")] == []


@pytest.fixture
def problem(write_problem):
    return lambda verb: write_problem(problem_data(VERBS[verb][0]), f"{verb}.yaml")


def out_cases(tmp_path, problem_file):
    """(name, --out value, files that must stay as they are)."""
    regular = tmp_path / "notes.txt"
    regular.write_text("the user's notes\n")
    dangling = tmp_path / "link"
    dangling.symlink_to(tmp_path / "nowhere")
    holder = tmp_path / "holder"
    (holder / "summary.json").mkdir(parents=True)
    (holder / "vessel.json").mkdir()
    (holder / "verify.json").mkdir()
    (holder / "sweep.json").mkdir()
    (holder / "cases.csv").mkdir()
    (holder / "windows.json").mkdir()
    return [
        ("an existing file", regular, [regular]),
        ("a dangling link", dangling, []),
        ("/dev/null", "/dev/null", []),
        ("the problem file", problem_file, [problem_file]),
        ("a path under a file", regular / "out", [regular]),
        ("a name too long", tmp_path / ("x" * 300), []),
        ("an empty path", "", []),
    ], holder


@pytest.mark.parametrize("verb", sorted(VERBS))
def test_bad_out_is_refused_before_any_work(tmp_path, problem, capsys, verb):
    path = problem(verb)
    cases, holder = out_cases(tmp_path, path)
    for name, out, kept in cases:
        before = {p: p.read_bytes() for p in kept}
        start = time.perf_counter()
        code, stdout, err = run_cli([verb, path, "--out", out, *VERBS[verb][1]], capsys)
        assert code == 2, (name, err)
        assert len(err.strip().splitlines()) == 1 and "--out" in err, (name, err)
        assert stdout == "" and time.perf_counter() - start < 20, name       # refused before the work
        assert all(p.read_bytes() == b for p, b in before.items()), name
    if verb not in ("codegen", "export-fmu"):               # these want an empty folder anyway
        code, _, err = run_cli([verb, path, "--out", holder, *VERBS[verb][1]], capsys)
        assert code == 2 and "is not a regular file" in err, err
    assert no_hidden_folders(tmp_path)


def trajectories(tmp_path, capsys, write_problem):
    data = problem_data("aframe_heave.yaml", horizon_s=6.0)
    path = write_problem(data)
    code, _, err = run_cli(["solve", path, "--out", tmp_path / "s", "--no-plot"], capsys)
    assert code == 0, err
    return path, (tmp_path / "s" / "trajectories.csv").read_text()


def _with_time(lines, row, value):
    fields = lines[row].split(",")
    fields[0] = value
    return lines[:row] + [",".join(fields)] + lines[row + 1:]


@pytest.mark.slow
def test_verify_from_refuses_tables_that_are_not_the_files_drive(tmp_path, capsys, write_problem):
    path, text = trajectories(tmp_path, capsys, write_problem)
    lines = text.splitlines()
    header = lines[0].split(",")
    tension = header.index("rope_tension_N")
    nan_row = lines[:5] + [",".join("nan" if i == tension else v for i, v in enumerate(lines[5].split(",")))]
    cases = {
        "one row": (lines[:2], "1 row; a trajectory needs at least two"),
        "reversed": ([lines[0]] + lines[1:][::-1], "t_s starts at 6 s, not 0"),
        "repeated": (lines[:4] + [lines[3]] + lines[4:], "t_s does not increase"),
        "negative": (_with_time(lines, 1, "-1"), "t_s starts at -1 s"),
        "a million seconds": (_with_time(lines, len(lines) - 1, "1e6"), "t_s ends at 1e+06 s"),
        "NaN": (nan_row + lines[6:], "rope_tension_N is not finite (nan)"),
        "inf": ([v.replace(v.split(",")[tension], "inf") if i == 7 else v for i, v in enumerate(lines)],
                "rope_tension_N is not finite (inf)"),
        "other columns": ([lines[0].replace("drum_angle_rad", "theta_rad")] + lines[1:], "missing columns"),
    }
    for name, (rows, reason) in cases.items():
        folder = tmp_path / name.replace(" ", "_")
        folder.mkdir()
        (folder / "trajectories.csv").write_text("\n".join(rows) + "\n")
        code, _, err = run_cli(["verify", path, "--from", folder, "--no-plot"], capsys)
        assert code == 2 and reason in err and len(err.strip().splitlines()) == 1, (name, err)
        assert sorted(p.name for p in folder.iterdir()) == ["trajectories.csv"], name
    cut = tmp_path / "cut"
    cut.mkdir()
    (cut / "trajectories.csv").write_text(text[:-4])
    code, _, err = run_cli(["verify", path, "--from", cut, "--no-plot"], capsys)
    assert code == 2 and "cut off" in err


def test_a_non_finite_result_fails_and_writes_nothing(tmp_path, write_problem, capsys, monkeypatch):
    from offshore_ocp.devices.aframe import problem as aframe
    summary = aframe.summary
    monkeypatch.setattr(aframe, "summary", lambda *a: {**summary(*a), "residual_amplitude_m": float("nan")})
    path = write_problem(problem_data("aframe_heave.yaml", horizon_s=6.0))
    code, _, err = run_cli(["solve", path, "--out", tmp_path / "o"], capsys)
    assert code == 1, err
    assert "the result is not finite (summary.json: residual_amplitude_m); nothing written" in err
    assert not (tmp_path / "o").exists() and no_hidden_folders(tmp_path)


def test_a_swallowed_ctrl_c_still_stops_the_run(tmp_path, write_problem, capsys, monkeypatch):
    """A library that catches the KeyboardInterrupt (as a minimiser's loop may) and goes on:
    the run still ends with 130 and writes nothing."""
    from offshore_ocp.devices.aframe import problem as aframe
    solve = aframe.solve

    def swallowing(*args, **kwargs):
        try:
            signal.raise_signal(signal.SIGINT)
        except KeyboardInterrupt:
            pass
        return solve(*args, **kwargs)

    monkeypatch.setattr(aframe, "solve", swallowing)
    path = write_problem(problem_data("aframe_heave.yaml", horizon_s=6.0))
    code, _, err = run_cli(["solve", path, "--out", tmp_path / "o"], capsys)
    assert code == 130 and err.strip() == "error: interrupted; nothing written"
    assert not (tmp_path / "o").exists() and no_hidden_folders(tmp_path)


def test_sigterm_while_writing_leaves_no_temporary_folder(tmp_path, write_problem, capsys, monkeypatch):
    from offshore_ocp.io import results
    write_csv = results.write_csv

    def terminated(path, columns):
        write_csv(path, columns)
        signal.raise_signal(signal.SIGTERM)

    monkeypatch.setattr(results, "write_csv", terminated)
    path = write_problem(problem_data("aframe_heave.yaml", horizon_s=6.0))
    code, _, err = run_cli(["solve", path, "--out", tmp_path / "o"], capsys)
    assert code == 143 and err.strip() == "error: terminated; nothing written"
    assert not (tmp_path / "o").exists() and no_hidden_folders(tmp_path)


def test_the_command_loads_no_casadi_before_its_signal_handlers():
    """A Ctrl-C in the first fraction of a second would otherwise print a traceback from
    CasADi's import: the console script imports only the light front of the package."""
    code = "import sys, offshore_ocp.cli; print(sorted(m for m in ('casadi', 'numpy', 'scipy') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


@pytest.mark.slow
@pytest.mark.parametrize("signum, code, word", [(signal.SIGINT, 130, "interrupted"),
                                                (signal.SIGTERM, 143, "terminated")])
def test_a_signal_during_a_long_solve(tmp_path, write_problem, signum, code, word):
    """A 600 s horizon takes tens of seconds: the signal comes while the file is read, the
    problem built or IPOPT runs; in every phase the run ends with one line, nothing written."""
    path = write_problem(problem_data("aframe_heave.yaml", horizon_s=600.0))
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen([sys.executable, "-m", "offshore_ocp.cli", "solve", str(path), "--out",
                             str(tmp_path / "o")], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env, cwd=tmp_path)
    time.sleep(3.0)
    proc.send_signal(signum)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == code, err
    assert err.strip() == f"error: {word}; nothing written" and "Traceback" not in err
    assert not (tmp_path / "o").exists() and no_hidden_folders(tmp_path)


def test_a_name_that_is_broken_mathtext_is_drawn_as_plain_text(tmp_path, write_problem, capsys):
    data = problem_data("aframe_heave.yaml", horizon_s=6.0)
    data["name"] = "$\\frac{$ 50 % of $x"
    path = write_problem(data)
    code, _, err = run_cli(["solve", path, "--out", tmp_path / "o"], capsys)
    assert code == 0, err
    assert (tmp_path / "o" / "result.png").stat().st_size > 10_000


def test_main_called_from_python_gives_back_the_signal_handlers(tmp_path, capsys):
    before = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)
    run_cli(["validate", tmp_path / "missing.yaml"], capsys)
    assert (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)) == before

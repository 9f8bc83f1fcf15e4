"""``ocp operability``: the same cases whatever runs them, resumable, and one-line errors."""
import csv
import json
import os
import signal
import subprocess
import sys
import threading
import time

import pytest
from conftest import problem_data
from conftest import run_cli as run

from offshore_ocp.operability.store import CaseStore

BLOCK = {"hs_m": [0.5, 1.0, 1.5, 2.0], "tp_s": [7.0, 11.0], "headings_deg": [180.0, 120.0], "seeds": [1, 2],
         "duration_s": 60.0, "controllers": ["idle", "pid"],
         "criteria": {"load_heave_std_m": {"max": 0.05}, "min_rope_tension_fraction": {"min": 0.1}}}
VARYING = ("wall_time_s", "worker")       # what may differ between two runs of the same case


def study_file(write_problem, name="study.yaml", **block):
    return write_problem(problem_data("aframe_mpc.yaml", operability={**BLOCK, **block}), name)


def cases(folder):
    with open(folder / "cases.csv", newline="") as f:
        return [{k: v for k, v in row.items() if k not in VARYING} for row in csv.DictReader(f)]


def summary(folder):
    return json.loads((folder / "operability.json").read_text())


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    """The reference: every case in this process, no Dask."""
    import yaml

    from offshore_ocp.cli import main
    folder = tmp_path_factory.mktemp("serial")
    path = folder / "study.yaml"
    path.write_text(yaml.safe_dump(problem_data("aframe_mpc.yaml", operability=BLOCK)))
    assert main(["operability", str(path), "--out", str(folder / "out"), "--workers", "0", "--no-progress"]) == 0
    return path, folder / "out"


def test_the_study_writes_its_table_and_files(serial):
    _, out = serial
    s = summary(out)
    assert {p.name for p in out.iterdir()} >= {"cases.csv", "cases.jsonl", "operability.json", "operability.png",
                                             "polar.png"}
    assert s["cases_total"] == s["cases_computed"] == len(cases(out)) and s["cases_reused"] == 0
    assert s["cases_total"] < s["cases_of_the_full_grid"]            # bisect skipped cells
    for c in ("idle", "pid"):
        for h in ("180", "120"):
            assert set(s["limiting_hs_m"][c][h]) == {"7", "11"}
            assert 0.0 <= s["workability_pct"][c][h] <= s["workability_pct"][c]["best_heading"] <= 100.0
    # the compensator works in seas where the idle drum does not
    assert max(s["workability_pct"]["pid"].values()) > s["workability_pct"]["idle"]["best_heading"]
    assert s["provenance"]["problem_sha256"] and s["problem"]["operability"]["search"] == "bisect"
    row = cases(out)[0]
    assert {"hs_m", "tp_s", "heading_deg", "seed", "controller", "passed", "failed_criteria",
            "efficiency_pct", "max_rope_tension_kN"} <= set(row)


@pytest.mark.parametrize("workers", ["1", "2"])
def test_local_cluster_gives_the_serial_cases_digit_for_digit(serial, tmp_path, capsys, workers):
    path, reference = serial
    code, out, err = run(["operability", path, "--out", tmp_path / "o", "--workers", workers, "--no-progress"],
                         capsys)
    assert code == 0, err
    assert cases(tmp_path / "o") == cases(reference)
    assert summary(tmp_path / "o")["workers"] == int(workers)
    assert summary(tmp_path / "o")["limiting_hs_m"] == summary(reference)["limiting_hs_m"]


def _scheduler_address(scheduler_file, scheduler):
    """The address the scheduler (on a port of the system's choosing) wrote to its file."""
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and scheduler.poll() is None:
        try:
            return json.loads(scheduler_file.read_text())["address"]
        except (OSError, ValueError, KeyError):
            time.sleep(0.1)
    raise AssertionError(f"the dask scheduler wrote no address to {scheduler_file}")


def _kill_a_worker_once_cases_are_stored(store_path, worker, at_least):
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if store_path.exists() and len(store_path.read_text().splitlines()) >= at_least:
            worker.kill()
            return
        time.sleep(0.02)


def test_an_existing_cluster_on_localhost_even_when_a_worker_dies(serial, tmp_path, capsys):
    """A real `dask scheduler` and two `dask worker` processes; the second study loses a
    worker mid-run, its tasks go to the other, and the cases come out the same."""
    path, reference = serial
    bindir = os.path.dirname(sys.executable)
    dask = [os.path.join(bindir, "dask")] if os.path.exists(os.path.join(bindir, "dask")) else \
        [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    scheduler_file = tmp_path / "scheduler.json"
    procs = [subprocess.Popen(dask + ["scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                      "--scheduler-file", str(scheduler_file)], **quiet)]
    try:
        address = _scheduler_address(scheduler_file, procs[0])
        procs += [subprocess.Popen(dask + ["worker", address, "--nthreads", "1", "--nworkers", "1",
                                           "--no-dashboard"], **quiet) for _ in range(2)]
        from dask.distributed import Client
        with Client(address, timeout="60s") as client:
            client.wait_for_workers(2, timeout=120)
        code, out, err = run(["operability", path, "--out", tmp_path / "a", "--scheduler", address,
                              "--no-progress"], capsys)
        assert code == 0, err
        assert cases(tmp_path / "a") == cases(reference)
        assert summary(tmp_path / "a")["workers"] == 2
        killer = threading.Thread(target=_kill_a_worker_once_cases_are_stored,
                                  args=(tmp_path / "b" / "cases.jsonl", procs[1], 3))
        killer.start()
        code, out, err = run(["operability", path, "--out", tmp_path / "b", "--scheduler", address,
                              "--no-progress"], capsys)
        killer.join()
        assert code == 0, err
        assert procs[1].poll() is not None                    # the worker did die
        assert cases(tmp_path / "b") == cases(reference)
    finally:
        for p in procs:
            p.kill()
            p.wait(timeout=30)


def _default_interrupt():
    """In the child: SIGINT as a terminal delivers it, also when the tests were started in
    the background (where the shell sets it to be ignored, which Python then keeps)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


# a study long enough that the interrupt lands while cases are still running on any
# machine: seconds of compiled cases after the first five are stored
LONG_BLOCK = {"hs_m": [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0], "seeds": [1, 2, 3, 4]}


def test_an_interrupted_run_resumes_with_only_the_missing_cases(tmp_path, write_problem, capsys):
    path = study_file(write_problem, "long.yaml", **LONG_BLOCK)
    code, _, err = run(["operability", path, "--out", tmp_path / "reference", "--workers", "0", "--no-progress",
                        "--no-plot"], capsys)
    assert code == 0, err
    reference = tmp_path / "reference"
    out = tmp_path / "o"
    proc = subprocess.Popen([sys.executable, "-m", "offshore_ocp.cli", "operability", str(path), "--out", str(out),
                             "--workers", "0", "--no-progress"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, preexec_fn=_default_interrupt)
    store = out / "cases.jsonl"
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and proc.poll() is None:
        if store.exists() and len(store.read_text().splitlines()) >= 5:
            proc.send_signal(signal.SIGINT)
            break
        time.sleep(0.02)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 130, err
    assert "resumes" in err and err.count("\n") == 1 and "Traceback" not in err
    assert not (out / "cases.csv").exists()
    kept = len(CaseStore(store))
    with open(store, "a") as f:
        f.write('{"key": "cut sh')                           # a line cut by a killed process
    code, _, err = run(["operability", path, "--out", out, "--workers", "0", "--no-progress"], capsys)
    assert code == 0, err
    s = summary(out)
    assert s["cases_reused"] == kept >= 5 and s["cases_computed"] == s["cases_total"] - kept
    assert cases(out) == cases(reference)
    code, _, err = run(["operability", path, "--out", out, "--workers", "0", "--no-progress"], capsys)
    assert summary(out)["cases_computed"] == 0                # nothing left to run
    code, _, err = run(["operability", path, "--out", out, "--workers", "0", "--no-progress", "--fresh"], capsys)
    assert summary(out)["cases_computed"] == s["cases_total"]


def test_bisect_finds_the_grid_limits_with_fewer_cases(tmp_path, write_problem, capsys):
    block = {"hs_m": [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0], "tp_s": [8.0], "headings_deg": [180.0],
             "seeds": [1], "controllers": ["pid"], "criteria": {"load_heave_std_m": {"max": 0.03}}}
    limits = {}
    for search in ("grid", "bisect"):
        path = study_file(write_problem, f"{search}.yaml", **block, search=search)
        code, _, err = run(["operability", path, "--out", tmp_path / search, "--workers", "0", "--no-progress",
                            "--no-plot"], capsys)
        assert code == 0, err
        limits[search] = summary(tmp_path / search)
    assert limits["grid"]["limiting_hs_m"] == limits["bisect"]["limiting_hs_m"]
    assert limits["grid"]["limiting_hs_m"]["pid"]["180"]["8"] not in (None, 4.0)   # a limit inside the grid
    assert limits["grid"]["cases_computed"] == 8
    assert limits["bisect"]["cases_computed"] * 2 <= limits["grid"]["cases_computed"]


def test_a_case_that_diverges_is_kept_as_failed(tmp_path, write_problem, capsys):
    data = problem_data("aframe_mpc.yaml", operability={**BLOCK, "hs_m": [1.0], "tp_s": [8.0], "seeds": [1],
                                                         "headings_deg": [180.0], "controllers": ["idle"]})
    data["aframe"]["rope"]["EA"] = 1.0e11           # the stiffest rope the schema takes on a 100 kg load:
    data["aframe"]["load"]["mass"] = 100.0          # RK4 at 10 ms cannot hold it, the state blows up
    path = write_problem(data)
    code, _, err = run(["operability", path, "--out", tmp_path / "o", "--workers", "0", "--no-progress"], capsys)
    assert code == 0, err
    row = cases(tmp_path / "o")[0]
    assert row["passed"] == "false" and row["failed_criteria"] == "error" and "diverged" in row["error"]
    assert summary(tmp_path / "o")["cases_failed"] == 1


@pytest.mark.parametrize("extra, message", [
    (["--workers", "-1"], "--workers -1"),
    (["--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], "--workers and --scheduler"),
    (["--scheduler", "tcp://127.0.0.1:1"], "--scheduler tcp://127.0.0.1:1"),
])
def test_bad_execution_options_exit_2_in_one_line(serial, tmp_path, capsys, extra, message):
    path, _ = serial
    code, out, err = run(["operability", path, "--out", tmp_path / "o", "--no-progress", *extra], capsys)
    assert code == 2 and message in err and err.count("\n") == 1, err
    assert not (tmp_path / "o" / "cases.csv").exists()


def test_bad_files_and_folders_exit_2_in_one_line(tmp_path, write_problem, capsys):
    plain = write_problem(problem_data("aframe_mpc.yaml"), "plain.yaml")
    code, _, err = run(["operability", plain, "--out", tmp_path / "o"], capsys)
    assert code == 2 and "operability:" in err and err.count("\n") == 1
    path = study_file(write_problem)
    (tmp_path / "file").write_text("x")
    code, _, err = run(["operability", path, "--out", tmp_path / "file"], capsys)
    assert code == 2 and "--out" in err and "not a folder" in err
    for content, why in ((None, "no such scatter table"), ("HS/TP,oops\n1-2 | 3%,x\n", "scatter")):
        if content is not None:
            (tmp_path / "bad.csv").write_text(content)
        path = study_file(write_problem, "s.yaml", scatter={"file": "bad.csv" if content else "none.csv"})
        code, _, err = run(["operability", path, "--out", tmp_path / "o2"], capsys)
        assert code == 2 and "operability.scatter.file" in err and why in err and err.count("\n") == 1, err
        assert not (tmp_path / "o2").exists()


def test_the_reel_lay_study_passive_against_active(tmp_path, write_problem, capsys):
    block = {"hs_m": [1.0, 2.0, 3.0], "tp_s": [8.0], "headings_deg": [180.0], "seeds": [1], "duration_s": 30.0,
             "controllers": ["passive", "active"], "search": "grid",
             "criteria": {"delta_U_F_kN": {"max": 100.0}}}
    path = write_problem(problem_data("reel_lay.yaml", operability=block,
                                      **{"vessel_swaying.sea": {"n_components": 200}}))
    code, out, err = run(["operability", path, "--out", tmp_path / "o", "--workers", "0", "--no-progress",
                          "--no-plot"], capsys)
    assert code == 0, err
    s = summary(tmp_path / "o")
    rows = cases(tmp_path / "o")
    force = {(r["controller"], float(r["hs_m"])): float(r["delta_U_F_kN"]) for r in rows}
    # the active drive takes the pipe's tension swings off the passive brake in every sea
    assert all(force[("active", h)] < force[("passive", h)] for h in block["hs_m"])
    assert force[("passive", 3.0)] > force[("passive", 1.0)]
    limit = s["limiting_hs_m"]
    assert (limit["active"]["180"]["8"] or 0.0) >= (limit["passive"]["180"]["8"] or 0.0)

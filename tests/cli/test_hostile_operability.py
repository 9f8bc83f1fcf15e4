"""``ocp operability`` under hostile options and folders: refused in one line, exit 2, before
any process starts or anything is created; signals end in one line naming what was kept;
the local cluster closed to the network."""
import os
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request

import pytest
from conftest import problem_data
from conftest import run_cli as run

from offshore_ocp.operability import executors

BLOCK = {"hs_m": [0.5, 1.0], "tp_s": [7.0], "headings_deg": [180.0], "seeds": [1], "duration_s": 60.0,
         "controllers": ["idle"], "criteria": {"load_heave_std_m": {"max": 0.05}}}


@pytest.fixture
def study(write_problem):
    return write_problem(problem_data("aframe_mpc.yaml", operability=BLOCK), "study.yaml")


@pytest.fixture
def no_cluster(monkeypatch):
    """A Dask cluster started here fails the test: the refusal must come first."""
    def refuse(*args, **kwargs):
        raise AssertionError("a Dask cluster was started")
    monkeypatch.setattr(executors, "DaskExecutor", refuse)
    monkeypatch.setattr(executors, "local_cluster", refuse)


def one_line(err):
    return err.count("\n") == 1 and "Traceback" not in err and "internal error" not in err


@pytest.mark.parametrize("workers, message", [
    ("1000", f"--workers 1000: at most {4 * (os.cpu_count() or 1)} (4 per core"),
    (str(10**20), "--workers 100000... (21 digits): at most"),
    ("-1", "--workers -1: must be >= 0"),
])
def test_a_worker_count_past_the_bound_is_refused_before_any_process(study, tmp_path, capsys, no_cluster,
                                                                      workers, message):
    code, out, err = run(["operability", study, "--out", tmp_path / "o", "--workers", workers, "--no-progress"],
                         capsys)
    assert code == 2 and message in err and one_line(err), err
    assert not (tmp_path / "o").exists()


def test_workers_the_memory_cannot_hold_are_refused(study, tmp_path, capsys, no_cluster, monkeypatch):
    from offshore_ocp.ocp import size
    monkeypatch.setattr(size, "machine_memory_bytes", lambda: 1e9)
    code, _, err = run(["operability", study, "--out", tmp_path / "o", "--workers", "4"], capsys)
    assert code == 2 and "--workers 4: 4 worker processes need about 1.2 GB" in err and one_line(err), err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("extra, message", [
    (["--scheduler", ""], "--scheduler: an empty address"),
    (["--scheduler", "  "], "--scheduler: an empty address"),
    (["--scheduler", "tcp://127.0.0.1:1", "--dashboard"], "--dashboard and --scheduler"),
    (["--scheduler", "tcp://"], "--scheduler tcp://: no host"),
    (["--scheduler", "inproc://x"], "the scheme 'inproc' is none of tcp, tls"),
    (["--scheduler", "tcp://[::1"], "--scheduler tcp://[::1: not a scheduler address"),
    (["--scheduler", "tcp://h:99999"], "the port 99999 is not 1 to 65535"),
    (["--scheduler", "x" * 5000], "(5000 characters): a host name of 5000 characters"),
    (["--workers", "0", "--dashboard"], "--dashboard and --workers 0"),
])
def test_bad_cluster_options_are_refused(study, tmp_path, capsys, no_cluster, extra, message):
    code, _, err = run(["operability", study, "--out", tmp_path / "o", "--no-progress", *extra], capsys)
    assert code == 2 and message in err and one_line(err), err
    assert not (tmp_path / "o").exists()


def test_an_unreachable_scheduler_leaves_no_folder(study, tmp_path, capsys):
    code, _, err = run(["operability", study, "--out", tmp_path / "o", "--scheduler", "tcp://127.0.0.1:1",
                        "--no-progress"], capsys)
    assert code == 2 and "--scheduler tcp://127.0.0.1:1: cannot start or reach" in err and one_line(err), err
    assert not (tmp_path / "o").exists()


def test_a_bad_rao_file_leaves_no_folder(tmp_path, write_problem, capsys, no_cluster):
    (tmp_path / "bad.csv").write_text("heading_deg,omega_rad_s,dof,amplitude,phase_rad\n")
    data = problem_data("aframe_mpc.yaml", operability=BLOCK)
    data["vessel"]["sea_state"]["rao_file"] = "bad.csv"
    code, _, err = run(["operability", write_problem(data), "--out", tmp_path / "o", "--workers", "2"], capsys)
    assert code == 2 and "bad.csv: no rows" in err and one_line(err), err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("content", [b"\x00\x01\xff" * 20, b"\xff\xfe\x00garbage", b"time,value\n1,2\n"])
@pytest.mark.parametrize("fresh", [[], ["--fresh"]])
def test_a_cases_jsonl_that_is_no_store_is_refused_and_untouched(study, tmp_path, capsys, no_cluster, content,
                                                                 fresh):
    out = tmp_path / "o"
    out.mkdir()
    (out / "cases.jsonl").write_bytes(content)
    code, _, err = run(["operability", study, "--out", out, "--workers", "0", "--no-progress", *fresh], capsys)
    assert code == 2 and f"{out / 'cases.jsonl'}: " in err and "not a store" in err and one_line(err), err
    assert (out / "cases.jsonl").read_bytes() == content and os.listdir(out) == ["cases.jsonl"]


@pytest.mark.parametrize("out", ["/proc/ocp_out", "/proc", "/sys/ocp_out"])
def test_an_out_folder_on_a_pseudo_file_system_is_refused(study, capsys, no_cluster, out):
    if not os.path.isdir(out.rsplit("/", 1)[0] or "/"):
        pytest.skip("no such file system here")
    code, _, err = run(["operability", study, "--out", out, "--workers", "0"], capsys)
    assert code == 2 and err.startswith(f"error: --out {out}: cannot ") and one_line(err), err


def test_a_table_short_of_the_grid_seas_is_refused_before_the_study(tmp_path, write_problem, capsys, no_cluster):
    from test_hostile_vessel import short_table
    short_table(tmp_path / "short.4", 7.5)
    data = problem_data("aframe_mpc.yaml", operability={**BLOCK, "tp_s": [9.0]})
    data["vessel"]["sea_state"]["rao_file"] = "short.4"
    code, _, err = run(["operability", write_problem(data), "--out", tmp_path / "o", "--workers", "2"], capsys)
    assert code == 2 and "longest period is 7.5 s" in err and "lies at longer periods" in err and one_line(err)
    assert not (tmp_path / "o").exists()


# ----------------------------------------------------------------------------- the cluster and signals


def _listening_sockets():
    """{socket inode: (address, port)} of every TCP socket listening on this machine (Linux)."""
    found = {}
    for name in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            lines = open(name).read().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            fields = line.split()
            address, port_hex = fields[1].split(":")
            if fields[3] == "0A":
                raw = bytes.fromhex(address)
                if len(raw) == 4:
                    shown = ".".join(str(b) for b in raw[::-1])
                else:                             # IPv6: four little-endian words
                    words = b"".join(raw[i:i + 4][::-1] for i in range(0, 16, 4))
                    shown = socket.inet_ntop(socket.AF_INET6, words)
                found[int(fields[9])] = (shown, int(port_hex, 16))
    return found


def _sockets_of(pids):
    """The listening (address, port) pairs held by the processes ``pids``."""
    listening, held = _listening_sockets(), set()
    for pid in pids:
        for fd in os.listdir(f"/proc/{pid}/fd"):
            try:
                target = os.readlink(f"/proc/{pid}/fd/{fd}")
            except OSError:
                continue
            if target.startswith("socket:["):
                inode = int(target[8:-1])
                if inode in listening:
                    held.add(listening[inode])
    return held


def _cluster_pids(executor):
    workers = executor.client.run(os.getpid)
    nannies = executor.client.run(os.getppid)
    return {os.getpid(), *workers.values(), *nannies.values()}


def _status(port, path):
    try:
        with urllib.request.urlopen(f"http://127.0.0.1:{port}{path}", timeout=10) as reply:
            return reply.status
    except urllib.error.HTTPError as err:
        return err.code


@pytest.mark.parametrize("dashboard", [False, True])
def test_every_socket_of_the_local_cluster_is_on_the_loopback(dashboard):
    """Scheduler, nannies, workers and web server: all listen on 127.0.0.1 only; without
    --dashboard the web server answers the health check and serves no page of the study."""
    if not os.path.exists("/proc/net/tcp"):
        pytest.skip("no /proc/net/tcp to read the listening sockets from")
    executor = executors.DaskExecutor(workers=1, dashboard=dashboard)
    try:
        held = _sockets_of(_cluster_pids(executor))
        web = executor.client.scheduler_info()["services"]["dashboard"]
        assert len(held) >= 4 and (("127.0.0.1", web) in held), held   # scheduler, web, nanny, worker
        assert {address for address, _ in held} == {"127.0.0.1"}, held
        assert _status(web, "/health") == 200
        pages = [_status(web, p) for p in ("/status", "/info/main/workers.html", "/json/identity.json")]
        if dashboard:
            assert pages[0] == 200 and executor.dashboard_link.startswith(f"http://127.0.0.1:{web}/")
        else:
            assert pages == [404, 404, 404] and executor.dashboard_link is None
    finally:
        executor.close()


def _study_process(study, out, workers):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    return subprocess.Popen([sys.executable, "-m", "offshore_ocp.cli", "operability", str(study), "--out", str(out),
                             "--workers", workers, "--no-progress"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env, start_new_session=True)


def _catches(pid, signum):
    """Whether process ``pid`` has a handler of its own for ``signum`` (its SigCgt mask)."""
    try:
        status = open(f"/proc/{pid}/status").read()
    except OSError:
        return False
    mask = next(int(line.split()[1], 16) for line in status.splitlines() if line.startswith("SigCgt:"))
    return bool(mask >> (signum - 1) & 1)


def _group_size(pgid):
    count = 0
    for name in os.listdir("/proc"):
        if name.isdigit():
            try:
                count += os.getpgid(int(name)) == pgid
            except OSError:
                pass
    return count


def _wait_for_workers_then(proc, seconds=3.0, workers=0, limit=180.0):
    """Wait until the command catches SIGINT and SIGTERM (its handlers are installed: a
    loaded machine may take seconds to import) and, with ``workers``, until its group holds
    that many more processes; then ``seconds`` more."""
    if not os.path.exists("/proc/self/status"):
        time.sleep(seconds + 6.0)
        return
    start = time.monotonic()
    while not (_catches(proc.pid, signal.SIGINT) and _catches(proc.pid, signal.SIGTERM)
               and _group_size(proc.pid) >= 1 + workers):
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - start < limit, "the study did not start"
        time.sleep(0.2)
    time.sleep(seconds)
    assert proc.poll() is None, proc.communicate()


def test_ctrl_c_at_the_terminal_is_one_line_without_worker_tracebacks(tmp_path, write_problem):
    """SIGINT to the whole process group (as a terminal sends it) while the local cluster runs."""
    study = write_problem(problem_data("aframe_mpc.yaml", operability={**BLOCK, "hs_m": [0.5, 1.0, 1.5, 2.0],
                                                                          "duration_s": 300.0}), "s.yaml")
    proc = _study_process(study, tmp_path / "o", "1")
    _wait_for_workers_then(proc, 3.0, workers=2)        # a nanny and its worker
    os.killpg(proc.pid, signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert err.count("\n") == 1 and "Traceback" not in err and err.startswith("error: interrupted; "), err


def test_sigterm_says_terminated_and_names_the_store_only_when_it_holds_cases(tmp_path, write_problem):
    study = write_problem(problem_data("aframe_mpc.yaml", operability={**BLOCK, "duration_s": 3000.0}), "s.yaml")
    proc = _study_process(study, tmp_path / "o", "0")
    _wait_for_workers_then(proc, 3.0)
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 143, err
    assert err in ("error: terminated; no case finished, nothing written\n",   # in the study
                   "error: terminated; nothing written\n"), err                # while the cluster started
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("signum, code, word", [(signal.SIGTERM, 143, "terminated"), (signal.SIGINT, 130,
                                                                                      "interrupted")])
def test_a_signal_after_a_finished_case_names_the_store_that_holds_it(study, tmp_path, capsys, monkeypatch, signum,
                                                                      code, word):
    from offshore_ocp.operability import study as study_module

    def one_case_then_the_signal(cfg, device, executor, store, bar):
        store.add("k" * 64, {"statistics": {}, "error": None})
        os.kill(os.getpid(), signum)
        time.sleep(5)
        raise AssertionError("no signal came")
    monkeypatch.setattr(study_module, "run_study", one_case_then_the_signal)
    out = tmp_path / "o"
    result, _, err = run(["operability", study, "--out", out, "--workers", "0", "--no-progress"], capsys)
    assert result == code and err == (f"error: {word}; 1 finished cases kept in {out / 'cases.jsonl'}: the same "
                                      "command resumes\n"), err
    assert os.listdir(out) == ["cases.jsonl"]

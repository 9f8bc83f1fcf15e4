"""ocp windows: on the shipped A-frame study, on a fixed limit without a device, and its refusals."""
import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import PROBLEMS, ROOT, run_cli

from offshore_ocp.analysis.hindcast import read_hindcast
from offshore_ocp.analysis.windows import starts, waiting_steps

STUDY = ROOT / "benchmarks" / "results" / "operability_aframe"
AFRAME = PROBLEMS / "aframe_operability.yaml"


@pytest.fixture(scope="module")
def shipped(tmp_path_factory):
    from offshore_ocp.cli import main
    out = tmp_path_factory.mktemp("w") / "out"
    assert main(["windows", str(AFRAME), "--study", str(STUDY), "--out", str(out)]) == 0
    return out


def test_the_shipped_study_gives_windows_for_each_controller(shipped):
    s = json.loads((shipped / "windows.json").read_text())
    assert s["sources"] == ["idle", "pid", "mpc"]
    assert s["hindcast"]["steps"] == 64280 and s["operation"]["steps"] == 4
    # the study ran on an earlier version of the file: matched key by key
    assert s["study"]["match"]["rule"].startswith("every key in both problems equal")
    assert "windows.duration_h" not in s["study"]["match"]["keys_not_compared"]
    idle, pid, mpc = (s["windows"][c] for c in s["sources"])
    assert all(m["p50_h"] is None and m["start_probability"] == 0 for m in idle["monthly"])
    for p, q in zip(pid["monthly"], mpc["monthly"]):
        assert q["start_probability"] >= p["start_probability"]
        assert q["p90_h"] <= p["p90_h"]
    # ten 12 h lifts take at least 5 days; the MPC finishes sooner than the PID every month
    for p, q in zip(pid["campaign_by_start_month"], mpc["campaign_by_start_month"]):
        assert 5.0 <= q["p50_days"] < p["p50_days"]
    saved = s["campaign"]["days_saved_against_baseline"]["mpc"]
    assert s["campaign"]["baseline"] == "pid" and all(r["p50_days"] > 0 for r in saved)
    rows = (shipped / "windows.csv").read_text().splitlines()
    assert len(rows) == 1 + 3 * 12 and rows[0].startswith("source,month,")
    for name in ("windows.png", "campaign.png", "report.html"):
        assert (shipped / name).stat().st_size > 1000


def _fixed_file(tmp_path, hs=2.0, **keys):
    path = tmp_path / "fixed.yaml"
    path.write_text(yaml.safe_dump({"name": "fixed limit", "windows": {"duration_h": 12, "limit": {"hs_m": hs},
                                                                          **keys}}))
    return path


def test_a_fixed_limit_without_a_device_equals_the_definition(tmp_path, capsys):
    code, out, err = run_cli(["windows", _fixed_file(tmp_path), "--out", tmp_path / "o", "--no-plot"], capsys)
    assert code == 0, err
    s = json.loads((tmp_path / "o" / "windows.json").read_text())
    assert s["sources"] == ["fixed"] and "study" not in s
    h = read_hindcast()
    start = starts(h.hs_m <= 2.0, 4)
    wait = waiting_steps(start)[0] * 3.0
    july = (h.months == 7) & np.isfinite(wait)
    assert s["windows"]["fixed"]["monthly"][6]["p50_h"] == pytest.approx(np.percentile(wait[july], 50))
    assert s["windows"]["fixed"]["monthly"][6]["start_probability"] == pytest.approx(start[h.months == 7].mean())
    assert not (tmp_path / "o" / "windows.png").exists()


def test_a_user_csv_series_relative_to_the_file(tmp_path, capsys):
    times = np.arange("2001-01-01T00", "2001-03-01T00", 3, dtype="datetime64[h]")
    hs = np.where(np.arange(times.size) % 8 < 5, 1.0, 3.0)      # 15 h calm, 9 h rough, every day
    lines = ["time,hs_m,tp_s"] + [f"{t},{v},8" for t, v in zip(times, hs)]
    (tmp_path / "series.csv").write_text("\n".join(lines) + "\n")
    path = _fixed_file(tmp_path, hindcast={"file": "series.csv"})
    code, _, err = run_cli(["windows", path, "--out", tmp_path / "o", "--no-plot"], capsys)
    assert code == 0, err
    jan = json.loads((tmp_path / "o" / "windows.json").read_text())["windows"]["fixed"]["monthly"][0]
    # each day: starts at 00, 03 (12 h to 15 h calm), then waits of 18, 15, 12, 9, 6, 3 h
    assert jan["start_probability"] == pytest.approx(2 / 8)
    assert jan["mean_h"] == pytest.approx((0 + 0 + 18 + 15 + 12 + 9 + 6 + 3) / 8)


def _study_problem(tmp_path, **changes):
    data = yaml.safe_load(AFRAME.read_text())
    for key, value in changes.items():
        node = data
        *path, last = key.split(".")
        for p in path:
            node = node[p]
        node[last] = value
    path = tmp_path / "aframe_operability.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize("changes, args, message", [
    ({"operability.criteria": {"load_heave_std_m": {"max": 0.1}}}, ["--study", STUDY],
     "not a study of this problem: operability.criteria"),
    ({"closed_loop.mpc.horizon_s": 4.0}, ["--study", STUDY], "closed_loop.mpc.horizon_s is 3.0 there, 4.0"),
    ({}, ["--study", "nowhere"], "--study nowhere: no such folder"),
    ({}, ["--study", ROOT / "problems"], "no operability.json there: not a finished study"),
    ({"windows.campaign.baseline": "lqr"}, ["--study", STUDY], "windows.campaign.baseline: 'lqr' is not one of"),
    ({"windows.hindcast": {"file": "none.csv"}}, ["--study", STUDY], "windows.hindcast.file: no such file"),
    ({"windows.duration_h": -1}, ["--study", STUDY], "windows.duration_h"),
    ({"windows": None}, ["--study", STUDY], "windows: ocp windows needs this block"),
])
def test_refusals_name_the_key_in_one_line(tmp_path, capsys, changes, args, message):
    path = _study_problem(tmp_path, **changes)
    code, out, err = run_cli(["windows", path, *args, "--out", tmp_path / "o"], capsys)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "o").exists()


def test_a_bad_series_is_refused_by_row(tmp_path, capsys):
    (tmp_path / "s.csv").write_text("time,hs_m,tp_s\n2000-01-01T00:00,1,8\n2000-01-01T00:00,1,8\n")
    code, _, err = run_cli(["windows", _fixed_file(tmp_path, hindcast={"file": "s.csv"}), "--out", tmp_path / "o"],
                           capsys)
    assert code == 2 and "windows.hindcast.file:" in err and "row 3: time 2000-01-01T00:00:00 repeats" in err


def test_geographic_needs_a_direction_and_a_fixed_limit_has_no_heading(tmp_path, capsys):
    (tmp_path / "s.csv").write_text("time,hs_m,tp_s\n2000-01-01T00:00,1,8\n2000-01-01T03:00,1,8\n")
    path = _study_problem(tmp_path, **{"windows.heading": "geographic", "windows.heading_deg": 90,
                                       "windows.hindcast": {"file": str(tmp_path / "s.csv")}})
    code, _, err = run_cli(["windows", path, "--study", STUDY, "--out", tmp_path / "o"], capsys)
    assert code == 2 and "geographic needs the wave direction" in err
    code, _, err = run_cli(["windows", _fixed_file(tmp_path, heading="relative", heading_deg=180), "--out",
                            tmp_path / "o"], capsys)
    assert code == 2 and "a fixed limit has no heading" in err
    code, _, err = run_cli(["windows", tmp_path / "s.csv", "--out", tmp_path / "o"], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1


def test_out_on_a_file_is_refused_before_any_work(tmp_path, capsys):
    (tmp_path / "f").write_text("x")
    code, _, err = run_cli(["windows", _fixed_file(tmp_path), "--out", tmp_path / "f"], capsys)
    assert code == 2 and "exists and is not a folder" in err
    assert Path(tmp_path / "f").read_text() == "x"


def rounded(data):
    """``data`` with every float to 9 significant digits (a sum's last bits may differ by machine)."""
    if isinstance(data, dict):
        return {k: rounded(v) for k, v in data.items()}
    if isinstance(data, list):
        return [rounded(v) for v in data]
    return float(f"{data:.9g}") if isinstance(data, float) else data


def test_the_shipped_windows_and_the_readme_are_what_the_verb_gives(shipped):
    """benchmarks/results/windows_aframe and the README's campaign table: this run's numbers."""
    fresh = json.loads((shipped / "windows.json").read_text())
    kept = json.loads((ROOT / "benchmarks" / "results" / "windows_aframe" / "windows.json").read_text())
    assert rounded(kept["windows"]) == rounded(fresh["windows"])
    assert rounded(kept["campaign"]) == rounded(fresh["campaign"])
    readme = (ROOT / "README.md").read_text()
    rows = {line.split("|")[1].strip(): [c.strip() for c in line.split("|")[2:-1]]
            for line in readme.splitlines() if line.startswith(("| PID, P50", "| MPC, P50", "| MPC saves, P50"))}
    saved = fresh["campaign"]["days_saved_against_baseline"]["mpc"]
    for label, table in (("PID, P50 / P90", fresh["windows"]["pid"]["campaign_by_start_month"]),
                         ("MPC, P50 / P90", fresh["windows"]["mpc"]["campaign_by_start_month"]),
                         ("MPC saves, P50 / P90", saved)):
        assert rows[label] == [f"{r['p50_days']:.1f} / {r['p90_days']:.1f}" for r in table], label


SERIES_HEADER = "time,hs_m,tp_s\n"


@pytest.mark.parametrize("content, message", [
    ("2000-01-01T03:00,1,8\n2000-01-01T00:00,1,8\n", "row 3: time 2000-01-01T00:00:00 goes back in time"),
    ("2000-01-01T00:00,1,8\n2000-01-01T00:00,1,8\n", "row 3: time 2000-01-01T00:00:00 repeats the row before"),
    ("2000-01-01T00:00,1,8\n2000-01-01T03:00,1,8\n2000-01-01T05:00,1,8\n",
     "row 4: a step of 2 h is not a whole number of the series' step (3 h)"),
    ("2000-01-01T00:00,-0.5,8\n2000-01-01T03:00,1,8\n", "row 2: Hs -0.5 is outside (0, 30]"),
    ("2000-01-01T00:00,1,8\n2000-01-01T03:00,30.5,8\n", "row 3: Hs 30.5 is outside (0, 30]"),
    ("2000-01-01T00:00,1,8\n2000-01-01T03:00,1,40.5\n", "row 3: Tp 40.5 is outside [1, 40]"),
    (b"\x00\xff\xfe garbage", "not UTF-8 text"),
    (None, "a directory, not a hindcast file"),
])
def test_a_bad_series_is_one_line_naming_the_row_and_exit_2(tmp_path, capsys, content, message):
    series = tmp_path / "s.csv"
    if content is None:
        series.mkdir()
    elif isinstance(content, bytes):
        series.write_bytes(content)
    else:
        series.write_text(SERIES_HEADER + content)
    path = _fixed_file(tmp_path, hindcast={"file": "s.csv"})
    code, out, err = run_cli(["windows", path, "--out", tmp_path / "o"], capsys)
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1, err
    assert f"windows.hindcast.file: {series}: {message}" in err, err
    assert not (tmp_path / "o").exists()


def test_missing_columns_are_named(tmp_path, capsys):
    (tmp_path / "s.csv").write_text("time,hs_m\n2000-01-01T00:00,1\n2000-01-01T03:00,1\n")
    code, _, err = run_cli(["windows", _fixed_file(tmp_path, hindcast={"file": "s.csv"}), "--out", tmp_path / "o"],
                           capsys)
    assert code == 2 and "no tp_s or tp column" in err and len(err.strip().splitlines()) == 1


def test_a_gap_breaks_every_window_across_it(tmp_path, capsys):
    """Calm every step, but 06:00 and 09:00 missing: a 12 h operation (4 steps) cannot start at
    00:00 or 03:00; it can from 12:00."""
    times = ["2000-01-01T00:00", "2000-01-01T03:00"] + [f"2000-01-01T{h:02d}:00" for h in range(12, 24, 3)] \
        + [f"2000-01-02T{h:02d}:00" for h in range(0, 24, 3)]
    (tmp_path / "s.csv").write_text(SERIES_HEADER + "".join(f"{t},1,8\n" for t in times))
    code, _, err = run_cli(["windows", _fixed_file(tmp_path, hindcast={"file": "s.csv"}), "--out", tmp_path / "o",
                            "--no-plot"], capsys)
    assert code == 0, err
    s = json.loads((tmp_path / "o" / "windows.json").read_text())
    assert s["hindcast"]["gap_steps"] == 2 and s["hindcast"]["steps"] == 16
    jan = s["windows"]["fixed"]["monthly"][0]
    # starts: 12:00 .. 21:00 on day one and 00:00 .. 12:00 on day two (9 of 16 steps); the waits
    # from 00:00, 03:00 are 12 and 9 h, from the gap's steps 6 and 3 h
    assert jan["start_probability"] == pytest.approx(9 / 16)
    assert jan["mean_h"] == pytest.approx((12 + 9 + 6 + 3) / 13)


@pytest.mark.slow
def test_run_study_runs_the_study_first_then_reads_it(tmp_path, capsys, write_problem):
    from conftest import problem_data
    path = write_problem(problem_data("aframe_operability.yaml", **{
        "operability.hs_m": [1.0, 3.0], "operability.tp_s": [9.0], "operability.headings_deg": [180.0],
        "operability.seeds": [1], "operability.controllers": ["idle", "pid"], "operability.duration_s": 30.0}))
    study = tmp_path / "study"
    args = ["windows", path, "--study", study, "--out", tmp_path / "w", "--no-plot", "--workers", "0",
            "--no-progress"]
    code, _, err = run_cli(args, capsys)
    assert code == 2 and "no such folder" in err                 # without --run-study: refused
    code, _, err = run_cli([*args, "--run-study"], capsys)
    assert code == 0, err
    assert (study / "operability.json").is_file()
    s = json.loads((tmp_path / "w" / "windows.json").read_text())
    assert s["sources"] == ["idle", "pid"] and s["study"]["match"]["rule"] == "same problem file hash"

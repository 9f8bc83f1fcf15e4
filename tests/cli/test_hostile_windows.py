"""``ocp windows`` on hostile hindcast files: a FIFO, a gzip bomb, a folder; each refused
in one line naming windows.hindcast.file, exit 2, nothing written."""
import gzip
import os

import pytest
import yaml
from conftest import run_cli as run

from offshore_ocp.analysis import hindcast


def fixed_file(tmp_path, series):
    path = tmp_path / "fixed.yaml"
    path.write_text(yaml.safe_dump({"name": "fixed limit", "windows": {"duration_h": 12, "limit": {"hs_m": 2.0},
                                                                          "hindcast": {"file": series}}}))
    return path


def one_line(err):
    return err.count("\n") == 1 and "Traceback" not in err and "internal error" not in err


def test_a_fifo_as_hindcast_is_refused_without_being_opened(tmp_path, capsys):
    os.mkfifo(tmp_path / "series.csv")
    code, _, err = run(["windows", fixed_file(tmp_path, "series.csv"), "--out", tmp_path / "o"], capsys)
    assert code == 2 and one_line(err), err
    assert "windows.hindcast.file: " in err and "a FIFO (named pipe), not a regular file" in err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("setup, reason", [
    (lambda p: p.mkdir(), "a directory, not a hindcast file"),
    (lambda p: p.write_bytes(b"\x1f\x8b\x08\x00garbage"), "not a readable gzip file"),
    (lambda p: p.write_bytes(gzip.compress(b"time,hs_m,tp_s\n2001-01-01T00,1,8\n" * 3)[:-12]),
     "not a readable gzip file"),
])
def test_a_hindcast_that_is_no_file_or_no_gzip_is_named(tmp_path, capsys, setup, reason):
    setup(tmp_path / "series.csv")
    code, _, err = run(["windows", fixed_file(tmp_path, "series.csv"), "--out", tmp_path / "o"], capsys)
    assert code == 2 and reason in err and one_line(err), err
    assert not (tmp_path / "o").exists()


def test_a_gzip_that_unpacks_past_the_limit_is_refused_before_it_is_unpacked_whole(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(hindcast, "MAX_BYTES", 2**20)
    (tmp_path / "series.csv").write_bytes(gzip.compress(b"0" * (8 * 2**20)))      # 8 kB that unpack to 8 MiB
    assert (tmp_path / "series.csv").stat().st_size < 2**20
    code, _, err = run(["windows", fixed_file(tmp_path, "series.csv"), "--out", tmp_path / "o"], capsys)
    assert code == 2 and "unpacks to more than 1 MiB" in err and one_line(err), err


def test_a_gzip_of_two_members_is_read_as_one_text(tmp_path):
    times = [f"2001-01-01T{h:02d}" for h in range(0, 24, 3)]
    rows = [f"{t},1.0,8" for t in times]
    (tmp_path / "s.csv.gz").write_bytes(gzip.compress(("time,hs_m,tp_s\n" + "\n".join(rows[:4]) + "\n").encode())
                                        + gzip.compress(("\n".join(rows[4:]) + "\n").encode()))
    assert len(hindcast.read_hindcast(tmp_path / "s.csv.gz").hs_m) == 8


def test_a_hindcast_line_past_the_csv_field_limit_is_one_line(tmp_path, capsys):
    (tmp_path / "series.csv").write_text("time,hs_m,tp_s\n" + "9" * 300_000 + "\n")
    code, _, err = run(["windows", fixed_file(tmp_path, "series.csv"), "--out", tmp_path / "o"], capsys)
    assert code == 2 and "series.csv: not a CSV table (field larger than field limit" in err and one_line(err), err


@pytest.mark.parametrize("content, reason", [
    (None, "operability.json: a FIFO (named pipe), not a regular file"),
    ("[" * 100_000 + "]" * 100_000, "operability.json cannot be read (RecursionError)"),
    ('{"controllers": [], "headings_deg": [], "tp_s": [], "limiting_hs_m": {}, "problem": {}, "provenance": [1]}',
     "operability.json: provenance is not a block"),
])
def test_a_study_folder_whose_summary_is_no_summary_is_refused(tmp_path, capsys, content, reason):
    from conftest import PROBLEMS
    study = tmp_path / "study"
    study.mkdir()
    if content is None:
        os.mkfifo(study / "operability.json")
    else:
        (study / "operability.json").write_text(content)
    code, _, err = run(["windows", PROBLEMS / "aframe_operability.yaml", "--study", study, "--out", tmp_path / "o"],
                       capsys)
    assert code == 2 and f"--study {study}: " in err and reason in err and one_line(err), err
    assert not (tmp_path / "o").exists()


def test_run_study_runs_the_study_then_the_windows(tmp_path, write_problem, capsys):
    from conftest import problem_data
    block = {"hs_m": [0.5, 1.0], "tp_s": [7.0], "headings_deg": [180.0], "seeds": [1], "duration_s": 60.0,
             "controllers": ["idle"], "criteria": {"load_heave_std_m": {"max": 0.05}}}
    data = problem_data("aframe_mpc.yaml", operability=block, windows={"duration_h": 12})
    path = write_problem(data, "study.yaml")
    code, out, err = run(["windows", path, "--study", tmp_path / "s", "--run-study", "--workers", "0", "--out",
                          tmp_path / "w", "--no-plot", "--no-progress"], capsys)
    assert code == 0, err
    assert (tmp_path / "s" / "operability.json").is_file() and (tmp_path / "w" / "windows.json").is_file()

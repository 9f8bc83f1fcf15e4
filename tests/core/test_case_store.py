"""The store of finished cases: keys from content and parameters, resume after a kill."""
import math

import pytest

from offshore_ocp.operability.store import CaseStore, case_key


def test_keys_depend_on_content_and_parameters_not_on_their_order():
    a = case_key("device: aframe\n", {"hs_m": 2.0, "tp_s": 9.0, "seed": 1})
    assert a == case_key("device: aframe\n", {"seed": 1, "tp_s": 9.0, "hs_m": 2.0})
    assert a != case_key("device: aframe\n", {"hs_m": 2.0, "tp_s": 9.0, "seed": 2})
    assert a != case_key("device: aframe  \n", {"hs_m": 2.0, "tp_s": 9.0, "seed": 1})


def test_a_rerun_finds_the_finished_cases_and_drops_a_cut_line(tmp_path):
    path = tmp_path / "cases.jsonl"
    store = CaseStore(path)
    for seed in (1, 2, 3):
        store.add(case_key("x", {"seed": seed}), {"seed": seed, "std": 0.01 * seed, "mpm": math.nan})
    with open(path, "a") as f:
        f.write('{"key": "cut", "seed": 4, "st')           # a process killed mid-line
    again = CaseStore(path)
    assert len(again) == 3 and case_key("x", {"seed": 2}) in again and "cut" not in again
    assert again.cases[case_key("x", {"seed": 3})]["std"] == 0.03
    assert math.isnan(again.cases[case_key("x", {"seed": 1})]["mpm"])
    again.add(case_key("x", {"seed": 4}), {"seed": 4})       # the rerun's case after the cut line
    assert len(CaseStore(path)) == 4
    fresh = CaseStore(path, fresh=True)
    assert len(fresh) == 0 and len(CaseStore(path)) == 4        # forgotten, the file kept until a case
    fresh.add(case_key("x", {"seed": 5}), {"seed": 5})
    assert list(CaseStore(path).cases) == [case_key("x", {"seed": 5})]


def test_another_version_or_code_hash_makes_another_key(tmp_path):
    from offshore_ocp.operability.store import code_identity
    ours = code_identity()
    assert set(ours) == {"offshore_ocp", "code_sha256"} and len(ours["code_sha256"]) == 64
    store = CaseStore(tmp_path / "cases.jsonl")
    store.add(case_key("x", {"seed": 1}), {"seed": 1})
    again = CaseStore(tmp_path / "cases.jsonl")
    assert case_key("x", {"seed": 1}) in again
    assert case_key("x", {"seed": 1}, ours) == case_key("x", {"seed": 1})
    upgraded = {**ours, "offshore_ocp": ours["offshore_ocp"] + ".post1"}
    edited = {**ours, "code_sha256": "0" * 64}
    assert case_key("x", {"seed": 1}, upgraded) not in again
    assert case_key("x", {"seed": 1}, edited) not in again


def test_the_code_hash_follows_the_package_files(tmp_path):
    """The hash of a copy of the package with one byte changed in one module differs."""
    import shutil
    import subprocess
    import sys
    from pathlib import Path

    import offshore_ocp
    src = Path(offshore_ocp.__file__).parent
    for name in ("a", "b"):
        shutil.copytree(src, tmp_path / name / "offshore_ocp", ignore=shutil.ignore_patterns("__pycache__", "data"))
    edited = tmp_path / "b" / "offshore_ocp" / "analysis" / "cases.py"
    edited.write_text(edited.read_text() + "\n# one more line\n")
    code = "from offshore_ocp.operability.store import code_identity; print(code_identity()['code_sha256'])"
    hashes = [subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                             cwd=tmp_path, env={"PYTHONPATH": str(tmp_path / name), "PATH": ""}).stdout.strip()
              for name in ("a", "a", "b")]
    assert hashes[0] == hashes[1] != hashes[2] and len(hashes[0]) == 64


def test_each_stored_case_records_its_provenance(tmp_path):
    from offshore_ocp.analysis.cases import Case
    from offshore_ocp.operability.executors import SerialExecutor
    from offshore_ocp.operability.store import FORMAT, code_identity
    from offshore_ocp.operability.study import StudyRun, _run_round

    class Device:
        name = "fake"

        def module(self, _):
            return type("M", (), {"COMPILED": ()})

    class Executor(SerialExecutor):
        def run(self, device, cfg, tasks, on_done):
            for batch in tasks:
                for case in batch:
                    from offshore_ocp.operability.store import case_provenance
                    on_done(case, {"statistics": {"x": case.hs_m}, "error": None, "wall_time_s": 0.1,
                                   "worker": "w:1", "provenance": case_provenance("w:1")})

    store, run = CaseStore(tmp_path / "cases.jsonl"), StudyRun()
    cases = [Case("pid", 180.0, 9.0, hs, 0) for hs in (1.0, 2.0)]
    _run_round(None, Device(), Executor(), store, run, cases, "problem", None)
    again = CaseStore(tmp_path / "cases.jsonl")
    assert len(again) == 2
    for record in again.cases.values():
        p = record["provenance"]
        assert p["code_sha256"] == code_identity()["code_sha256"] and p["worker"] == "w:1"
        assert p["format"] == FORMAT and p["finished_utc"].endswith("+00:00")


def test_a_case_from_a_worker_of_other_code_is_not_stored(tmp_path):
    from offshore_ocp.analysis.cases import Case
    from offshore_ocp.operability.executors import SerialExecutor
    from offshore_ocp.operability.study import StudyRun, _run_round

    class Device:
        name = "fake"

        def module(self, _):
            return type("M", (), {"COMPILED": ()})

    class OldCluster(SerialExecutor):
        def run(self, device, cfg, tasks, on_done):
            for case in [c for batch in tasks for c in batch]:
                on_done(case, {"statistics": {"x": 1.0}, "error": None, "wall_time_s": 0.1, "worker": "old:1",
                               "provenance": {"offshore_ocp": "0.0.9", "code_sha256": "f" * 64}})

    store, run = CaseStore(tmp_path / "cases.jsonl"), StudyRun()
    case = Case("pid", 180.0, 9.0, 1.0, 0)
    _run_round(None, Device(), OldCluster(), store, run, [case], "problem", None)
    assert len(store) == 0 and not (tmp_path / "cases.jsonl").exists()
    assert "computed by offshore_ocp 0.0.9" in run.records[case]["error"]



@pytest.mark.parametrize("content, reason", [
    (b"\x89PNG\r\n\x1a\n" + bytes(range(256)), "a binary file (PNG image)"),
    (b"\xff\xfe\x00\x01garbage", "a UTF-16 file"),
    (b"seed,std\n1,0.01\n", "line 1 is no case"),
    (b'{"name": "another program"}\n', "line 1 is no case"),
    (b'{"key": "a", "format": "offshore_ocp operability case 2"}\nplain text\n', "line 2 is no case"),
])
def test_a_file_that_is_no_store_is_refused_and_left_as_it_is(tmp_path, content, reason):
    from offshore_ocp.operability.store import StoreError
    path = tmp_path / "cases.jsonl"
    path.write_bytes(content)
    for fresh in (False, True):
        with pytest.raises(StoreError) as err:
            CaseStore(path, fresh=fresh)
        message = str(err.value)
        assert message.startswith(f"{path}: ") and reason in message and "\n" not in message
        assert path.read_bytes() == content


def test_a_fifo_where_the_store_goes_is_refused_without_blocking(tmp_path):
    import os

    from offshore_ocp.operability.store import StoreError
    path = tmp_path / "cases.jsonl"
    os.mkfifo(path)
    with pytest.raises(StoreError, match="a FIFO"):
        CaseStore(path)

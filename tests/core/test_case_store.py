"""The store of finished cases: keys from content and parameters, resume after a kill."""
import math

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
    assert len(CaseStore(path, fresh=True)) == 0 and not path.exists()

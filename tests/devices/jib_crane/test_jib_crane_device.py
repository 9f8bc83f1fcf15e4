"""The jib crane end to end: IPOPT with drive limits, the IK and Nelder-Mead methods, the CLI."""
import json

import pytest
from conftest import problem_data

from offshore_ocp.cli import main
from offshore_ocp.devices import build_problem
from offshore_ocp.devices.jib_crane.problem import solve, summary
from offshore_ocp.io.config import parse_config


def problem(horizon=10.0, method="ipopt", **limits):
    data = problem_data("jib_crane_aux.yaml")
    data["horizon_s"] = horizon
    data["limits"].update(limits)
    cfg = parse_config(data)
    return cfg, build_problem(cfg, method=method)


@pytest.mark.slow
def test_ipopt_holds_the_load_within_the_reference_limits():
    cfg, ocp = problem()
    res = solve(cfg, ocp, "ipopt", {"threads": 2})
    assert res.success, res.stats["status"]
    s = summary(ocp, res, ocp.simulate())
    assert res.objective < 1e-6                                   # the target (goal 10.59)
    assert s["goal"] < 1e-8 * s["idle_goal"]
    assert res.stats["max_violation"] < 1e-6
    assert s["peak_rope_speed_m_s"] <= 2.5 + 1e-6
    assert s["peak_theta_deg"] <= 30 + 1e-6 and s["peak_gamma_deg"] <= 30 + 1e-6
    assert s["peak_theta_rate_deg_s"] <= 20 + 1e-5 and s["peak_gamma_rate_deg_s"] <= 20 + 1e-5
    assert s["min_rope_tension_N"] >= 0.1 * 1e4 * 9.81 - 1.0
    # the dynamic coefficient (10.58) stays near 1 when the load is held still (away from
    # the horizon's end, where nothing after T is asked of the drives and they drift)
    inner = res.t <= 0.9 * ocp.horizon
    eta = res.y["dynamic_coefficient"][inner]
    assert 0.99 < eta.min() and eta.max() < 1.01
    idle_eta = s["dynamic_coefficient"]
    assert idle_eta["idle_max"] - idle_eta["idle_min"] > 0.2


@pytest.mark.slow
def test_binding_limits_are_honoured_and_cost_goal():
    cfg, ocp = problem(rope_speed=1.5, element_rate_deg_s=8.0)
    res = solve(cfg, ocp, "ipopt", {"threads": 2})
    assert res.success
    s = summary(ocp, res, ocp.simulate())
    assert s["peak_rope_speed_m_s"] <= 1.5 + 1e-6
    assert s["peak_theta_rate_deg_s"] <= 8 + 1e-5 and s["peak_gamma_rate_deg_s"] <= 8 + 1e-5
    ik = solve(cfg, build_problem(cfg, method="ik"), "ik", {})
    ik_s = summary(ocp, ik, ocp.simulate())
    assert ik_s["peak_rope_speed_m_s"] > 1.5            # the IK drives break this limit ...
    assert res.objective > 1e-3                         # ... so holding the load still costs goal
    assert res.objective < 0.05 * s["idle_goal"]


def test_cli_methods_and_verify(tmp_path, write_problem, capsys):
    data = problem_data("jib_crane_aux.yaml")
    data["horizon_s"] = 10.0
    data["solver"]["nelder_mead"] = {"harmonics": 2, "max_evaluations": 150}
    path = write_problem(data)
    ik_dir, nm_dir = tmp_path / "ik", tmp_path / "nm"
    assert main(["solve", str(path), "--method", "ik", "--out", str(ik_dir)]) == 0
    s = json.loads((ik_dir / "summary.json").read_text())
    assert s["method"] == "ik" and s["goal"] < 1e-4 * s["idle_goal"]
    assert {"controlled_min", "controlled_max", "idle_min", "idle_max"} <= set(s["dynamic_coefficient"])
    assert (ik_dir / "result.png").stat().st_size > 10_000
    assert main(["solve", str(path), "--method", "nelder-mead", "--out", str(nm_dir), "--no-plot"]) == 0
    nm = json.loads((nm_dir / "summary.json").read_text())
    assert nm["method"] == "nelder-mead" and nm["evaluations"] <= 150
    assert nm["goal"] < 0.05 * nm["idle_goal"]           # the Fourier start already holds it well
    assert main(["verify", str(path), "--from", str(ik_dir), "--no-plot"]) == 0
    report = json.loads((ik_dir / "verify.json").read_text())
    full, simplified = report["full"], report["simplified"]
    # the document's Figs. 10.20-10.23: on the full model too the drives hold the load
    for axis in "xyz":
        assert full["controlled"][f"{axis}_peak_m"] < 0.05 * full["idle"][f"{axis}_peak_m"]
    assert simplified["controlled"]["z_peak_m"] < full["controlled"]["z_peak_m"]
    capsys.readouterr()


def test_ik_method_only_for_the_jib_crane(capsys):
    from conftest import PROBLEMS
    assert main(["solve", str(PROBLEMS / "aframe_heave.yaml"), "--method", "ik"]) == 2
    assert "aframe takes one of ipopt, sqp, nelder-mead" in capsys.readouterr().err

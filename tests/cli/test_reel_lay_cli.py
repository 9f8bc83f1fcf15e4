"""``ocp solve`` / ``ocp sweep`` on reel-lay files: outputs, and one-line errors for bad input."""
import csv
import json

import pytest
from conftest import PROBLEMS, problem_data
from conftest import run_cli as run

BLOCK_KEYS = {"delta_omega_E_pct", "delta_U_F_kN", "peak_power_kW", "peak_moment_kNm",
              "time_at_limits_s"}


def reel(**changes):
    return problem_data("reel_lay.yaml", **changes)


def test_solve_writes_passive_and_active_blocks(tmp_path, capsys):
    code, out, err = run(["solve", PROBLEMS / "reel_lay.yaml", "--out", tmp_path / "o"], capsys)
    assert code == 0, err
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    for block in ("passive", "active", "velocity"):
        assert BLOCK_KEYS <= set(s[block])
    assert s["passive"]["peak_power_kW"] == 0.0
    assert s["active"]["delta_U_F_kN"] < s["passive"]["delta_U_F_kN"] / 3
    assert s["active"]["peak_power_kW"] <= 670.0 + 1e-6
    assert s["lay_power_kW"] == pytest.approx(715, abs=5)          # 1287 kN x 2000 m/h
    assert s["provenance"]["problem_file"].endswith("reel_lay.yaml")
    with open(tmp_path / "o" / "trajectories.csv") as f:
        rows = list(csv.DictReader(f))
    assert {"t_s", "passive_tension_N", "active_tension_N", "active_reel_speed_rad_s"} <= set(rows[0])
    assert len(rows) == 2500
    assert (tmp_path / "o" / "result.png").stat().st_size > 10_000
    assert "passive / active" in out


@pytest.mark.slow
def test_optimal_drive_on_a_small_model(tmp_path, write_problem, capsys):
    path = write_problem(reel(**{"horizon_s": 12.0, "interval_s": 0.2, "pipeline.segments": 4,
                                 "vessel_swaying.ramp_s": 4.0, "solver.method": "ipopt"}))
    code, out, err = run(["solve", path, "--out", tmp_path / "o", "--no-plot"], capsys)
    assert code == 0, err
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    opt = s["optimal"]
    assert opt["success"] and opt["max_bound_violation"] < 1e-6
    assert opt["tension_rms_deviation_kN"] < s["passive"]["tension_rms_deviation_kN"]
    assert opt["peak_power_kW"] <= 670.0 * (1 + 1e-6)


@pytest.mark.slow
def test_optimal_drive_through_a_power_continuation(tmp_path, write_problem, capsys):
    """solver.continuation: solved with the power limit x2 first, then with the file's limit
    on the exact Hessian from there; both stages are recorded, the totals add up, and the
    result keeps the limit everywhere (the end point included)."""
    path = write_problem(reel(**{"horizon_s": 12.0, "interval_s": 0.2, "pipeline.segments": 4,
                                 "vessel_swaying.ramp_s": 4.0, "solver.method": "ipopt",
                                 "solver.continuation": {"power_factors": [2.0]}}))
    code, out, err = run(["solve", path, "--out", tmp_path / "o", "--no-plot"], capsys)
    assert code == 0, err
    opt = json.loads((tmp_path / "o" / "summary.json").read_text())["optimal"]
    assert opt["success"] and opt["max_bound_violation"] < 1e-6
    assert opt["hessian"] == "exact"
    [stage] = opt["continuation"]
    assert stage["power_factor"] == 2.0 and stage["success"] and stage["power_limit_kW"] == pytest.approx(1340)
    assert opt["iterations"] > stage["iterations"] and opt["solve_time_s"] > stage["solve_time_s"]
    assert opt["peak_power_kW"] <= 670.0 * (1 + 1e-6)


@pytest.mark.slow
def test_optimal_drive_on_a_smoothed_contact_is_replayed_on_the_plant(tmp_path, write_problem, capsys):
    """solver.contact_smoothing_m: the drive is found on a model whose seabed contact is
    smoothed over 2 cm and replayed open loop on the plant (1 mm): the summary's figures
    are the replay's, still far below the PI's, with the model's own beside them."""
    path = write_problem(reel(**{"horizon_s": 12.0, "interval_s": 0.2, "pipeline.segments": 4,
                                 "vessel_swaying.ramp_s": 4.0, "solver.method": "ipopt",
                                 "solver.contact_smoothing_m": 0.02}))
    code, out, err = run(["solve", path, "--out", tmp_path / "o", "--no-plot"], capsys)
    assert code == 0, err
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    opt = s["optimal"]
    assert opt["success"]
    assert opt["optimisation_model"]["contact_smoothing_m"] == 0.02
    assert opt["plant"]["contact_smoothing_m"] == 0.001 and opt["plant"]["limiter"]
    # the model's optimum and its replay differ (the contact), both well below the PI
    assert opt["delta_U_F_kN"] != opt["optimisation_model"]["delta_U_F_kN"]
    for block in (opt, opt["optimisation_model"]):
        assert block["tension_rms_deviation_kN"] < 0.3 * s["active"]["tension_rms_deviation_kN"]
    assert opt["peak_power_kW"] <= 670.0 * (1 + 1e-6)


def test_path_curvature_needs_gauss_newton(tmp_path, write_problem, capsys):
    path = write_problem(reel(**{"solver.ipopt": {"hessian": "exact", "path_curvature": True}}))
    code, _, err = run(["validate", path], capsys)
    assert code == 2 and "path_curvature" in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("factors", [[1.0], [1.2, 1.5], []])
def test_continuation_factors_are_checked(tmp_path, write_problem, capsys, factors):
    path = write_problem(reel(**{"solver.continuation": {"power_factors": factors}}))
    code, _, err = run(["validate", path], capsys)
    assert code == 2 and "solver.continuation" in err and len(err.strip().splitlines()) == 1


def test_sweep_writes_the_four_surfaces(tmp_path, write_problem, capsys):
    path = write_problem(reel(**{"horizon_s": 20.0, "sweep.amplitudes_deg": [1, 4],
                                 "sweep.periods_s": [6, 10]}))
    code, out, err = run(["sweep", path, "--out", tmp_path / "s"], capsys)
    assert code == 0, err
    t = json.loads((tmp_path / "s" / "sweep.json").read_text())
    assert t["cases"] == 4
    for mode in ("passive", "active"):
        for key in ("delta_omega_E_pct", "delta_U_F_kN"):
            assert len(t[mode][key]) == 2 and len(t[mode][key][0]) == 2
    # bigger and shorter waves: more dynamic force, passive
    assert t["passive"]["delta_U_F_kN"][1][0] > t["passive"]["delta_U_F_kN"][0][1]
    assert (tmp_path / "s" / "sweep.png").stat().st_size > 10_000


@pytest.mark.parametrize("changes, key", [
    ({"reel.brake": "disc"}, "reel.brake"),
    ({"drive.reading": "hybrid"}, "drive.reading"),
    ({"controller.knowledge.delay_s": 0.013}, "controller.knowledge.delay_s"),
    ({"pipeline.segments": 2}, "pipeline.segments"),
    ({"vessel": {"motion": {}}}, "vessel"),
    ({"pipe.wall": 0.2}, "pipe.wall"),
    ({"sweep.periods_s": [1, 8]}, "sweep.periods_s"),
    ({"reel.radius": "big"}, "reel.radius"),
])
def test_bad_reel_input_is_one_line_exit_2(tmp_path, write_problem, capsys, changes, key):
    path = write_problem(reel(**changes))
    code, out, err = run(["solve", path, "--out", tmp_path / "o"], capsys)
    assert code == 2
    assert err.count("\n") == 1 and all(part in err for part in key.split("."))
    assert not (tmp_path / "o").exists()


def test_sweep_and_pid_are_reel_only(tmp_path, capsys):
    code, _, err = run(["sweep", PROBLEMS / "aframe_heave.yaml", "--out", tmp_path / "s"], capsys)
    assert code == 2 and "has no sweep; the devices with one: reel_lay" in err and err.count("\n") == 1
    code, _, err = run(["solve", PROBLEMS / "aframe_heave.yaml", "--method", "pid"], capsys)
    assert code == 2 and "--method pid" in err
    code, _, err = run(["solve", PROBLEMS / "reel_lay.yaml", "--method", "nelder-mead"], capsys)
    assert code == 2 and "reel_lay takes one of pid, ipopt" in err


def test_a_partial_ipopt_block_keeps_the_reel_defaults():
    """A file naming only some IPOPT keys keeps the reel's defaults for the rest (tol 1e-6,
    200 iterations, Gauss-Newton): not the generic 1e-8 / 1000 of the other devices."""
    from offshore_ocp.io.config import parse_config
    ip = parse_config(reel(**{"solver.ipopt": {"path_curvature": True}})).solver.ipopt
    assert (ip.tol, ip.max_iter, ip.hessian, ip.path_curvature) == (1e-6, 200, "gauss-newton", True)


def test_verify_is_refused_for_a_device_without_a_full_model(tmp_path, capsys):
    code, _, err = run(["verify", PROBLEMS / "reel_lay.yaml", "--out", tmp_path / "v"], capsys)
    assert code == 2 and err.count("\n") == 1
    assert "reel_lay has no full model; the devices with one: aframe, jib_crane" in err
    assert not (tmp_path / "v").exists()

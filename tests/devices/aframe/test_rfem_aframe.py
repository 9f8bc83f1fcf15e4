"""The full RFEM A-frame: statics, the simplified-model limit, the time step, drift control,
and the replay of an optimised drive (the document's Figs. 10.12 and 10.14)."""
import json

import numpy as np
import pytest
from conftest import problem_data

from offshore_ocp.cli import main
from offshore_ocp.devices import build_problem
from offshore_ocp.devices.aframe.full_model import GRAVITY, full_aframe_from_config
from offshore_ocp.io.config import parse_config
from offshore_ocp.motion import VesselMotion
from offshore_ocp.motion.vessel import vessel_motion


def config(name="aframe_heave.yaml", **full):
    data = problem_data(name)
    data["full_model"].update(full)
    return parse_config(data)


def idle(t):
    return np.zeros_like(t), np.zeros_like(t)


@pytest.fixture(scope="module")
def frame():
    return full_aframe_from_config(config())


def test_generalised_coordinates_and_reactions(frame):
    n = 3 * 10                                   # spring-damping elements, 10 per beam
    assert frame.n + 1 == 6 * (1 + n) + 4        # (10.33): frame, load, drum angle
    assert frame.Dt.shape[0] == 8                # (10.35): S_R, S_L, R_AR, R_AL
    assert frame.pulley_rfe == frame.chain.rfe_containing((5.0, 0.0, 13.0))


def test_static_equilibrium_balances_weight_and_rope(frame):
    c = frame.chain
    weight = np.array([0.0, 0.0, -c.total_mass * GRAVITY])
    s = frame.pulley0 + frame.P_pulley @ frame.q_static[: c.n_q]
    tension = frame.load_mass * GRAVITY
    eu = (s - frame.drum_centre) / np.linalg.norm(s - frame.drum_centre)
    ed = (s - frame.load_start) / np.linalg.norm(s - frame.load_start)
    rope = -tension * (eu + ed)
    servo, hinge_r, hinge_l = frame.reaction_forces(frame.R_static)
    supports = servo[0] * frame.servo_axes[0] + servo[1] * frame.servo_axes[1] + hinge_r + hinge_l
    applied = weight + rope
    assert np.linalg.norm(supports + applied) < 1e-3 * np.linalg.norm(applied)     # 0.1%
    # moments about the left hinge balance too
    g = frame.geometry
    arm = lambda p: np.asarray(p) - np.asarray(g.hinge_left)
    moment = (np.cross(arm(g.servo_leg_right), servo[0] * frame.servo_axes[0])
              + np.cross(arm(g.servo_leg_left), servo[1] * frame.servo_axes[1])
              + np.cross(arm(g.hinge_right), hinge_r) + np.cross(arm(s), rope)
              + sum(np.cross(arm(ci), frame._rfe_mass[i] * np.array([0, 0, -GRAVITY]))
                    for i, ci in enumerate(c.centres)))
    assert np.linalg.norm(moment) < 1e-3 * np.linalg.norm(applied) * 10.0
    # symmetric frame, symmetric reactions; the servos push (positive along deck -> leg)
    assert servo[0] == pytest.approx(servo[1], rel=1e-9)
    assert servo[0] > 0


def test_at_rest_the_full_model_stays_in_equilibrium(frame):
    out = frame.simulate(VesselMotion(), idle, 2.0, 0.005)
    assert np.abs(out["load_z"] + 300.0).max() < 1e-6
    np.testing.assert_allclose(out["servo_R"], frame.R_static[0], rtol=1e-3)
    np.testing.assert_allclose(out["hinge_L"][-1], frame.R_static[5:8], rtol=1e-3, atol=1.0)


@pytest.mark.slow
def test_stiff_frame_converges_to_the_simplified_model():
    cfg = config()
    data = problem_data("aframe_heave.yaml")
    data["horizon_s"] = 20.0
    simple = build_problem(parse_config(data)).simulate()
    errors = []
    base = config(material={"E": 2.1e11, "G": 8.1e10, "density": 7850.0, "damping_ratio": 0.02})
    for scale in (1.0, 1e2, 1e4):
        # past any steel (the schema's range stops at 1e12 Pa): the rigid limit, set unvalidated
        material = base.full_model.material.model_copy(update={"E": 2.1e11 * scale, "G": 8.1e10 * scale})
        cfg = base.model_copy(update={"full_model": base.full_model.model_copy(update={"material": material})})
        out = full_aframe_from_config(cfg).simulate(vessel_motion(cfg), idle, 20.0, 0.005)
        z_simple = np.interp(out["t"], simple.t, simple.y["load_z"])
        errors.append(np.sqrt(np.mean((out["load_z"] - z_simple) ** 2)))
    # the document's Fig. 10.12: almost the same with the real frame (cm on a 2 m motion) ...
    assert errors[0] < 0.05
    # ... and the difference is the frame's flexibility: it vanishes as the frame stiffens,
    # down to the time-stepping error (measured 6e-5 m at 5 ms; 9e-6 m at 2.5 ms)
    assert errors[1] < 0.05 * errors[0] and errors[2] < errors[1]
    assert errors[2] < 1e-4


def test_time_step_is_small_enough(frame):
    cfg = config()
    motion = vessel_motion(cfg)
    coarse = frame.simulate(motion, idle, 10.0, 0.005, record_every=2)
    fine = frame.simulate(motion, idle, 10.0, 0.0025, record_every=4)
    np.testing.assert_allclose(coarse["t"], fine["t"])
    assert np.abs(coarse["load_z"] - fine["load_z"]).max() < 1e-3
    # the start (the rope's damper meets the deck's initial velocity) rings the frame's high
    # modes, which the two steps damp differently; past 0.5 s the servo forces agree to 1%
    settled = fine["t"] >= 0.5
    servo_error = np.abs(coarse["servo_L"] - fine["servo_L"])[settled].max()
    assert servo_error < 0.01 * np.abs(fine["servo_L"]).max()
    # the first frame modes are resolved: at least 20 steps per period of the second mode
    f = frame.natural_frequencies_hz(3)
    assert 0.005 * f[1] < 1 / 20


@pytest.mark.parametrize("drift", ["none", "baumgarte", "projection"])
def test_drift_control_keeps_the_constraints(frame, drift):
    cfg = config()
    out = frame.simulate(vessel_motion(cfg), idle, 5.0, 0.005, drift_control=drift)
    # linear constraints and a linear implicit rule: even the bare acceleration form only
    # drifts by round-off; projection holds D^T q = 0 to machine precision
    assert out["constraint_position"].max() < (1e-13 if drift == "projection" else 1e-9)


@pytest.mark.slow
def test_optimised_drive_keeps_the_load_still_on_the_full_model(tmp_path, write_problem, capsys):
    path = write_problem(problem_data("aframe_heave.yaml"))      # the reference, 60 s
    out = tmp_path / "run"
    assert main(["solve", str(path), "--out", str(out), "--no-plot"]) == 0
    assert main(["verify", str(path), "--from", str(out)]) == 0
    capsys.readouterr()
    report = json.loads((out / "verify.json").read_text())
    assert {"simplified", "full", "idle", "full_model"} <= set(report)
    for block in ("simplified", "full"):
        assert {"residual_amplitude_m", "omega1_m2s", "omega2_m", "peak_rope_tension_N"} <= set(report[block])
    full = report["full"]
    assert {"S_L", "S_R"} == set(full["peak_servo_force_N"])
    assert {"A_L", "A_R"} == set(full["peak_deck_reaction_N"])
    # the document: load amplitude from about 2 m to near zero, on the full model too
    assert report["idle"]["full_amplitude_m"] == pytest.approx(2.0, abs=0.15)
    assert full["residual_amplitude_m"] < 0.01 * report["idle"]["full_amplitude_m"]
    assert report["simplified"]["residual_amplitude_m"] < full["residual_amplitude_m"]
    assert 0.005 < full["peak_frame_tip_deflection_m"] < 0.05
    assert (out / "verify.png").stat().st_size > 10_000


def test_verify_needs_the_full_model_block(tmp_path, write_problem, capsys):
    data = problem_data("aframe_heave.yaml")
    del data["full_model"]
    path = write_problem(data)
    assert main(["verify", str(path), "--out", str(tmp_path / "o")]) == 2
    assert "full_model: required" in capsys.readouterr().err
    assert main(["verify", str(write_problem(problem_data("aframe_heave.yaml"), "p2.yaml")),
                 "--from", str(tmp_path / "nothing")]) == 2
    assert "no trajectories.csv" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_servomotor_must_sit_on_a_leg():
    """The problem file's schema refuses it, naming the key and the distance."""
    with pytest.raises(ValueError, match=r"full_model.servo_leg_left: \[2.0, -4.0, 8.0\] is not on the left leg's "
                                         r"centreline \(hinge_left to leg_top_left; 0.447 m off\)"):
        full_aframe_from_config(config(servo_leg_left=[2.0, -4.0, 8.0]))

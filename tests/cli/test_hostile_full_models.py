"""``ocp verify`` and the size estimates under hostile problem files: a frame that cannot
stand, a full model too large for the memory, a drive table beyond the drive's range, and
each estimate applied to what the method builds; one line, exit 2, nothing written."""
import os
import subprocess
import sys
import tracemalloc

import numpy as np
import pytest
from conftest import problem_data
from conftest import run_cli as run

from offshore_ocp.devices.aframe import full_model_size, verify
from offshore_ocp.io.config import parse_config
from offshore_ocp.ocp import size


def one_line(err):
    return err.count("\n") == 1 and "Traceback" not in err and "internal error" not in err


@pytest.mark.parametrize("change, message", [
    ({"full_model.hinge_right": [0.0, -4.0, 3.0]}, "hinge_left and hinge_right: the two deck hinges at one point"),
    ({"full_model.servo_deck_left": [2.5, -4.0, 8.0]},
     "servo_deck_left and servo_leg_left: the left servomotor has no length"),
    ({"full_model.servo_deck_right": [2.5, 4.0, 8.0]},
     "servo_deck_right and servo_leg_right: the right servomotor has no length"),
    ({"full_model.leg_top_left": [0.0, -4.0, 3.0]}, "hinge_left and leg_top_left: the left leg has no length"),
    ({"full_model.servo_leg_left": [2.5, -3.0, 8.0]}, "servo_leg_left: [2.5, -3.0, 8.0] is not on the left leg"),
    ({"full_model.hinge_left": [5.0, -4.0, 3.0], "full_model.hinge_right": [5.0, 4.0, 3.0],
      "full_model.leg_top_left": [5.0, -4.0, 13.0], "full_model.leg_top_right": [5.0, -4.0, 23.0]},
     "on one line; the frame spans no plane"),
])
def test_a_frame_that_cannot_stand_is_refused_naming_the_keys(tmp_path, write_problem, capsys, change, message):
    path = write_problem(problem_data("aframe_heave.yaml", **change))
    for verb in (["validate", path], ["verify", path, "--out", tmp_path / "o", "--no-plot"]):
        code, out, err = run(verb, capsys)
        assert code == 2 and "full_model" in err and message in err and one_line(err), (verb[0], err)
        assert not (tmp_path / "o").exists()


def test_the_shipped_full_frames_stand():
    for name in ("aframe_heave.yaml", "aframe_heave_unlimited.yaml"):
        assert parse_config(problem_data(name)).full_model is not None


# ----------------------------------------------------------------------------- the full model's size


def test_200_elements_per_beam_are_refused_by_the_estimate_before_anything_runs(tmp_path, write_problem, capsys):
    """The schema allows 200; their two replays over the 60 s horizon are 3.1e11 steps x n^2,
    hours on one core (on any machine: the bound is of the work, not of this machine)."""
    path = write_problem(problem_data("aframe_heave.yaml", **{"full_model.elements_per_beam": 200}))
    code, _, err = run(["verify", path, "--out", tmp_path / "o", "--no-plot"], capsys)
    assert code == 2 and one_line(err), err
    assert ("full_model.elements_per_beam / time_step_s: 200 elements per beam over 60 s in steps of 0.005 s are "
            "3.1e+11 steps x coordinates^2 of replay (2 runs x 12001 steps x 3609^2), past 1e+11") in err, err
    assert not (tmp_path / "o").exists()
    verify.check_size(parse_config(problem_data("aframe_heave.yaml")))


def test_the_work_is_that_of_two_replays_of_dense_steps():
    assert full_model_size.replay_work(10, 60.0, 0.005) == 2 * 12001 * 189**2
    assert full_model_size.replay_work(200, 6.0, 0.005) < full_model_size.MOST_REPLAY_WORK     # a shorter run


def test_a_full_model_past_the_memory_is_refused_with_the_estimate(monkeypatch):
    """100 elements per beam pass the work bound and need about 1.1 GB."""
    cfg = parse_config(problem_data("aframe_heave.yaml", **{"full_model.elements_per_beam": 100}))
    monkeypatch.setattr(size, "machine_memory_bytes", lambda: 64e9)
    verify.check_size(cfg)
    monkeypatch.setattr(size, "machine_memory_bytes", lambda: 1e9)
    with pytest.raises(ValueError, match=r"100 elements per beam over 60 s in steps of 0.005 s need about 1\.1 GB, "
                                         r"this machine has 1\.0 GB"):
        verify.check_size(cfg)


def test_the_estimate_bounds_the_measured_peak_of_the_frame_and_its_body_forces():
    """tracemalloc peaks of building a 20-element frame and of its body forces over 2000
    steps, each below its term of the estimate and above half of it (a tight bound)."""
    from offshore_ocp.devices.aframe.full_model import full_aframe_from_config
    cfg = parse_config(problem_data("aframe_heave.yaml", **{"full_model.elements_per_beam": 20}))
    tracemalloc.start()
    try:
        frame = full_aframe_from_config(cfg)
        build = tracemalloc.get_traced_memory()[1]
        tracemalloc.reset_peak()
        base = tracemalloc.get_traced_memory()[0]
        steps = 2000
        frame.frame_body_forces(np.tile(np.eye(3), (steps, 1, 1)), *[np.zeros((steps, 3))] * 3)
        body = tracemalloc.get_traced_memory()[1] - base
    finally:
        tracemalloc.stop()
    assert frame.n == 6 * (3 * 20 + 1) + 3 and frame.chain.n_rfe == 3 * 20 + 1
    build_term = full_model_size.BYTES_PER_COORDINATE_PAIR * frame.n**2
    body_term = full_model_size.BYTES_PER_STEP_AND_ELEMENT * steps * frame.chain.n_rfe
    assert 0.5 * build_term < build < build_term, (build, build_term)
    assert 0.5 * body_term < body < body_term, (body, body_term)


# ----------------------------------------------------------------------------- a drive table beyond range


def _drive_table(folder, horizon_s=60.0, angle=0.0, speed=0.0, dt=0.5):
    folder.mkdir()
    t = np.arange(0.0, horizon_s + dt / 2, dt)
    columns = {"t_s": t, "drum_angle_rad": np.full_like(t, angle), "drum_speed_rad_s": np.full_like(t, speed),
               "load_z_m": np.full_like(t, -300.0), "rope_tension_N": np.full_like(t, 1e6),
               "idle_load_z_m": np.full_like(t, -300.0)}
    lines = [",".join(columns)] + [",".join(repr(float(c[i])) for c in columns.values()) for i in range(len(t))]
    (folder / "trajectories.csv").write_text("\n".join(lines) + "\n")
    return folder


@pytest.mark.parametrize("angle, speed, column", [(1e300, 0.0, "drum_angle_rad"), (-1e300, 0.0, "drum_angle_rad"),
                                                  (0.0, 1e300, "drum_speed_rad_s"), (400.0, 0.0, "drum_angle_rad"),
                                                  (0.0, 2.5, "drum_speed_rad_s")])
def test_a_drive_beyond_the_drives_range_is_refused_by_verify_from(tmp_path, write_problem, capsys, angle, speed,
                                                                   column):
    """The rope at rest is 320 m (pulley to drum 17.5 m, to the load 313 m): 400 rad of a
    1 m drum is more; the file's rope-speed limit is 2 m/s: 2.5 rad/s is past it."""
    path = write_problem(problem_data("aframe_heave.yaml"))
    folder = _drive_table(tmp_path / "from", angle=angle, speed=speed)
    code, _, err = run(["verify", path, "--from", folder, "--no-plot"], capsys)
    assert code == 2 and one_line(err), err
    assert err.startswith(f"error: {folder / 'trajectories.csv'}:2: {column} ") and "beyond" in err, err
    assert os.listdir(folder) == ["trajectories.csv"]


def test_a_drive_within_range_passes_the_check():
    cfg = parse_config(problem_data("aframe_heave.yaml"))
    t = np.linspace(0.0, 60.0, 121)
    verify.check_drive(cfg, {"t_s": t, "drum_angle_rad": 300.0 * np.sin(t), "drum_speed_rad_s": 1.99 * np.cos(t)},
                       "x.csv")
    free = parse_config(problem_data("aframe_heave_unlimited.yaml"))
    assert free.limits.rope_speed is None
    verify.check_drive(free, {"t_s": t, "drum_angle_rad": 0 * t, "drum_speed_rad_s": 99.0 + 0 * t}, "x.csv")
    with pytest.raises(ValueError, match="none set: a speed no winch reaches"):
        verify.check_drive(free, {"t_s": t, "drum_angle_rad": 0 * t, "drum_speed_rad_s": 101.0 + 0 * t}, "x.csv")


# ----------------------------------------------------------------------------- each estimate for its method


def test_a_reel_of_60_segments_is_accepted_for_pid_and_refused_for_ipopt(tmp_path, write_problem, capsys,
                                                                         monkeypatch):
    """The pid method builds no NLP: the OCP estimate does not apply to it."""
    monkeypatch.setattr(size, "machine_memory_bytes", lambda: 8e9)
    path = write_problem(problem_data("reel_lay.yaml", **{"pipeline.segments": 60}))
    code, out, err = run(["validate", path], capsys)
    assert code == 0 and "method pid" in out and err == "", err
    ipopt = write_problem(problem_data("reel_lay.yaml", **{"pipeline.segments": 60, "solver.method": "ipopt"}),
                          "ipopt.yaml")
    code, _, err = run(["validate", ipopt], capsys)
    assert code == 2 and "need about" in err and "this machine has 8.0 GB" in err and one_line(err), err


def test_a_reel_ocp_whose_intervals_do_not_divide_the_loop_is_refused_by_validate(write_problem, capsys):
    path = write_problem(problem_data("reel_lay.yaml", **{"solver.method": "ipopt", "horizon_s": 10,
                                                          "interval_s": 0.0625}))
    code, _, err = run(["validate", path], capsys)
    assert code == 2 and one_line(err), err
    assert "interval_s: the 160 shooting intervals of 0.0625 s must divide the closed loop's 500 controller" in err


# ----------------------------------------------------------------------------- the memory this process may use


def test_a_ulimit_lowers_the_memory_the_estimates_use():
    code = ("import resource; from offshore_ocp.ocp import size; "
            "resource.setrlimit(resource.RLIMIT_AS, (3 * 2**30, resource.getrlimit(resource.RLIMIT_AS)[1])); "
            "print(size.memory_limit())")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    physical = size.physical_memory_bytes()
    if physical is not None and physical < 3 * 2**30:
        pytest.skip("the machine has less than the limit")
    assert out.strip() == f"({3 * 2**30}, \"the process's ulimit allows\")", out


@pytest.mark.parametrize("v1", [False, True])
def test_a_control_groups_limit_is_read_from_the_group_and_its_parents(tmp_path, v1):
    root = tmp_path / "cgroup"
    name = "memory.limit_in_bytes" if v1 else "memory.max"
    mount = root / "memory" if v1 else root
    (mount / "user.slice" / "job").mkdir(parents=True)
    (mount / "user.slice" / name).write_text("2147483648\n")
    (mount / "user.slice" / "job" / name).write_text("9223372036854771712\n" if v1 else "max\n")
    (tmp_path / "self").write_text("12:memory:/user.slice/job\n" if v1 else "0::/user.slice/job\n")
    assert size.cgroup_memory_bytes(tmp_path / "self", root) == 2 * 2**30
    (mount / "user.slice" / name).write_text("max\n" if not v1 else "9223372036854771712\n")
    assert size.cgroup_memory_bytes(tmp_path / "self", root) is None


@pytest.mark.parametrize("column", ["drum_angle_rad", "drum_speed_rad_s", "theta_rad", "theta_rate_rad_s",
                                    "gamma_rad", "gamma_rate_rad_s"])
def test_a_jib_drive_of_1e300_is_refused_by_verify_from(tmp_path, write_problem, capsys, column):
    from offshore_ocp.devices.jib_crane import verify as jib
    path = write_problem(problem_data("jib_crane_aux.yaml"))
    folder = tmp_path / "from"
    folder.mkdir()
    t = np.linspace(0.0, 20.0, 41)
    table = {c: np.zeros_like(t) for c in jib.COLUMNS}
    table["t_s"], table["load_z_m"], table["dynamic_coefficient"] = t, t * 0 - 10.0, t * 0 + 1.0
    table[column] = t * 0 + 1e300
    lines = [",".join(table)] + [",".join(repr(float(v[i])) for v in table.values()) for i in range(t.size)]
    (folder / "trajectories.csv").write_text("\n".join(lines) + "\n")
    code, _, err = run(["verify", path, "--from", folder, "--no-plot"], capsys)
    assert code == 2 and one_line(err), err
    assert err.startswith(f"error: {folder / 'trajectories.csv'}:2: {column} 1e+300 is beyond ") and "crane" in err
    assert os.listdir(folder) == ["trajectories.csv"]

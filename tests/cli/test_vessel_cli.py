"""``ocp vessel``: the RAO plot and the motions of the vessel and the device's points; a WAMIT
file in a problem file; bad RAO files refused with the file, line and reason."""
import json

import pytest
from conftest import problem_data, run_cli

from offshore_ocp.motion.rao import load_rao
from offshore_ocp.motion.rao_wamit import write_wamit


def test_vessel_writes_plot_and_statistics_of_the_pulley(tmp_path, write_problem, capsys):
    path = write_problem(problem_data("aframe_mpc.yaml"))
    code, out, err = run_cli(["vessel", path, "--out", tmp_path / "v"], capsys)
    assert code == 0, err
    summary = json.loads((tmp_path / "v" / "vessel.json").read_text())
    assert summary["rao"]["headings"] == 36 and summary["rao"]["long_wave_heave_z"] == "down"
    stats = summary["statistics"]
    heave, pitch = stats["dofs"]["heave"], stats["dofs"]["pitch"]
    pulley_z = stats["points"]["pulley"]["z"]["significant_amplitude"]
    # the pulley 38 m aft: its heave is more than the vessel's and less than heave + 38 pitch
    assert heave["significant_amplitude"] < pulley_z < heave["significant_amplitude"] + 38 * pitch[
        "significant_amplitude"]
    assert 5.0 < heave["zero_crossing_period_s"] < 12.0
    assert len(summary["provenance"]["problem_sha256"]) == 64
    assert (tmp_path / "v" / "vessel.png").stat().st_size > 20_000
    assert "pulley z" in out


def test_reel_file_without_a_sea_gives_raos_and_with_hs_tp_the_ramp_tip(tmp_path, write_problem, capsys):
    path = write_problem(problem_data("reel_lay.yaml"))
    code, out, err = run_cli(["vessel", path, "--out", tmp_path / "a", "--no-plot"], capsys)
    assert code == 0, err
    assert json.loads((tmp_path / "a" / "vessel.json").read_text())["statistics"] is None
    assert "no sea state" in out
    code, out, err = run_cli(["vessel", path, "--hs", "2", "--tp", "8", "--out", tmp_path / "b", "--no-plot"],
                             capsys)
    assert code == 0, err
    stats = json.loads((tmp_path / "b" / "vessel.json").read_text())["statistics"]
    assert stats["points"]["ramp_tip"]["z"]["significant_amplitude"] > 0.1


@pytest.mark.parametrize("argv, message", [
    (["--hs", "2"], "--hs and --tp: give both"),
    (["--heading-deg", "90"], "--heading-deg: needs --hs and --tp"),
    (["--hs", "-1", "--tp", "8"], "--hs: Input should be greater than 0"),
])
def test_bad_sea_options_are_one_line_exit_2(tmp_path, write_problem, capsys, argv, message):
    path = write_problem(problem_data("reel_lay.yaml"))
    code, out, err = run_cli(["vessel", path, *argv, "--out", tmp_path / "o"], capsys)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


def test_a_wamit_file_in_a_problem_gives_the_shipped_tables_motions(tmp_path, write_problem, capsys):
    write_wamit(load_rao(), tmp_path / "supply.4", ulen=1.0)
    data = problem_data("aframe_mpc.yaml")
    data["vessel"]["sea_state"]["rao_file"] = "supply.4"              # relative to the problem file
    code, _, err = run_cli(["vessel", write_problem(data), "--out", tmp_path / "w", "--no-plot"], capsys)
    assert code == 0, err
    code, _, err = run_cli(["vessel", write_problem(problem_data("aframe_mpc.yaml"), "csv.yaml"),
                            "--out", tmp_path / "c", "--no-plot"], capsys)
    wamit = json.loads((tmp_path / "w" / "vessel.json").read_text())["statistics"]
    csv = json.loads((tmp_path / "c" / "vessel.json").read_text())["statistics"]
    for name in ("heave", "pitch", "surge"):
        assert wamit["dofs"][name]["significant_amplitude"] == pytest.approx(
            csv["dofs"][name]["significant_amplitude"], rel=1e-9)


@pytest.mark.parametrize("verb", ["validate", "vessel"])
def test_a_bad_wamit_file_is_refused_with_key_file_and_line(tmp_path, write_problem, capsys, verb):
    write_wamit(load_rao(), tmp_path / "supply.4", ulen=1.0)
    lines = (tmp_path / "supply.4").read_text().splitlines()
    fields = lines[41].split()
    fields[5] = "nan"
    lines[41] = " ".join(fields)
    (tmp_path / "supply.4").write_text("\n".join(lines) + "\n")
    data = problem_data("aframe_mpc.yaml")
    data["vessel"]["sea_state"]["rao_file"] = "supply.4"
    argv = [verb, write_problem(data)] + (["--out", tmp_path / "o"] if verb == "vessel" else [])
    code, out, err = run_cli(argv, capsys)
    assert code == 2, err
    assert "vessel.sea_state.rao_file: " in err and "supply.4:42: a value is not finite" in err
    assert len(err.strip().splitlines()) == 1 and not (tmp_path / "o").exists()


def test_vessel_is_offered_by_every_device():
    from offshore_ocp.devices import offering
    assert set(offering("vessel")) == {"aframe", "jib_crane", "reel_lay"}


def test_jib_crane_point_is_the_tip_of_10_52(tmp_path, write_problem, capsys):
    import math
    data = problem_data("jib_crane_mpc.yaml")
    path = write_problem(data)
    code, _, err = run_cli(["vessel", path, "--out", tmp_path / "j", "--no-plot"], capsys)
    assert code == 0, err
    summary = json.loads((tmp_path / "j" / "vessel.json").read_text())
    j = data["jib_crane"]
    d, psi, phi = j.get("jib_length", 14.0), math.radians(j["luffing_angle_deg"]), math.radians(
        j.get("slewing_angle_deg", 0.0))
    tip = [j["pedestal"][0] + d * math.cos(psi) * math.cos(phi), j["pedestal"][1] + d * math.cos(psi) * math.sin(phi),
           j["pedestal"][2] + d * math.sin(psi)]
    assert summary["points"]["crane_tip"] == pytest.approx(tip, abs=1e-9)
    assert summary["statistics"]["points"]["crane_tip"]["z"]["significant_amplitude"] > 0.1

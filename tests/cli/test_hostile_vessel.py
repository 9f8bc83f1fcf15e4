"""``ocp vessel`` and ``ocp validate`` on hostile tables and named files: a table short of the
sea's periods, a problem file that is a FIFO or holds a control character or a set, and the
files an operability block names; each refused in one line, exit 2."""
import math
import os

import pytest
import yaml
from conftest import problem_data
from conftest import run_cli as run

from offshore_ocp.motion.rao import RaoTable, load_rao
from offshore_ocp.motion.rao_wamit import write_wamit

BLOCK = {"hs_m": [0.5, 1.0], "tp_s": [7.0], "headings_deg": [180.0], "seeds": [1], "duration_s": 60.0,
         "controllers": ["idle"], "criteria": {"load_heave_std_m": {"max": 0.05}}}


def short_table(path, longest_period_s):
    """The shipped table without its periods longer than ``longest_period_s``, as a WAMIT file."""
    table = load_rao()
    keep = table.omegas >= 2 * math.pi / longest_period_s - 1e-9
    write_wamit(RaoTable(table.headings_deg, table.omegas[keep], table.values[:, :, keep]), path, ulen=1.0)
    return path


def one_line(err):
    return err.count("\n") == 1 and "Traceback" not in err and "internal error" not in err


def test_a_wamit_table_that_stops_at_7_5_s_in_a_tp_9_s_sea_is_refused_with_the_share(tmp_path, write_problem,
                                                                                        capsys):
    short_table(tmp_path / "short.4", 7.5)
    data = problem_data("aframe_mpc.yaml")
    data["vessel"]["sea_state"]["rao_file"] = "short.4"
    path = write_problem(data)
    code, _, err = run(["vessel", path, "--hs", "2", "--tp", "9", "--out", tmp_path / "o"], capsys)
    assert code == 2 and one_line(err), err
    share = float(err.split("s, and ")[1].split(" %")[0])
    assert "longest period is 7.5 s" in err and "Tp 9 s lies at longer periods" in err and share > 10, err
    assert not (tmp_path / "o").exists()
    # the same sea on the full table is accepted
    full = problem_data("aframe_mpc.yaml")
    write_wamit(load_rao(), tmp_path / "full.4", ulen=1.0)
    full["vessel"]["sea_state"]["rao_file"] = "full.4"
    code, out, err = run(["vessel", write_problem(full, "full.yaml"), "--hs", "2", "--tp", "9", "--out",
                          tmp_path / "f", "--no-plot"], capsys)
    assert code == 0, err


def test_a_table_that_reaches_the_long_wave_limit_passes_the_band_check():
    from offshore_ocp.analysis.vessel_response import SeaPart, band_outside
    table = load_rao()                       # 0.105 rad/s (60 s) .. 3.14 rad/s, heave -> 1 at its first
    for tp in (4.0, 9.0, 20.0):
        below, above = band_outside(table, SeaPart(2.0, tp, 180.0, None, None))
        assert below == 0.0 and above == 0.0


def test_the_share_is_the_jonswap_energy_beyond_the_table():
    from offshore_ocp.analysis.vessel_response import SeaPart, band_outside
    from offshore_ocp.motion import spectrum as sp
    table = load_rao()
    keep = table.omegas >= 2 * math.pi / 7.5 - 1e-9
    short = RaoTable(table.headings_deg, table.omegas[keep], table.values[:, :, keep])
    below, _ = band_outside(short, SeaPart(2.0, 9.0, 180.0, None, None))
    wp = 2 * math.pi / 9.0
    w0 = float(short.omegas[0])
    expected = sp.jonswap_moment(0, 2.0, 9.0, None, 0.5 * wp, w0) / sp.jonswap_moment(0, 2.0, 9.0, None, 0.5 * wp,
                                                                                      4 * wp)
    assert below == pytest.approx(expected, rel=1e-9) and 0.1 < below < 0.9


def test_a_wamit_row_of_1e300_is_refused_by_vessel(tmp_path, write_problem, capsys):
    write_wamit(load_rao(), tmp_path / "supply.4", ulen=1.0)
    lines = (tmp_path / "supply.4").read_text().splitlines()
    fields = lines[8].split()
    fields[3] = fields[5] = "1e300"
    fields[6] = "0"
    lines[8] = " ".join(fields)
    (tmp_path / "supply.4").write_text("\n".join(lines) + "\n")
    data = problem_data("aframe_mpc.yaml")
    data["vessel"]["sea_state"]["rao_file"] = "supply.4"
    code, _, err = run(["vessel", write_problem(data), "--out", tmp_path / "o"], capsys)
    assert code == 2 and "beyond any physical bound" in err and one_line(err), err


def test_an_rao_csv_of_a_header_only_is_refused_by_vessel(tmp_path, write_problem, capsys):
    (tmp_path / "empty.csv").write_text("heading_deg,omega_rad_s,dof,amplitude,phase_rad\n")
    data = problem_data("aframe_mpc.yaml")
    data["vessel"]["sea_state"]["rao_file"] = "empty.csv"
    code, _, err = run(["vessel", write_problem(data), "--out", tmp_path / "o"], capsys)
    assert code == 2 and "empty.csv: no rows" in err and one_line(err), err


# ----------------------------------------------------------------------------- the problem file


def test_a_fifo_as_the_problem_file_is_refused(tmp_path, capsys):
    os.mkfifo(tmp_path / "problem.yaml")
    code, _, err = run(["validate", tmp_path / "problem.yaml"], capsys)
    assert (code, err) == (2, f"error: {tmp_path / 'problem.yaml'}: a FIFO (named pipe), not a regular file: "
                              "not read\n")


def test_a_control_character_names_its_line_and_column(tmp_path, capsys):
    text = yaml.safe_dump(problem_data("aframe_mpc.yaml"))
    line = next(i for i, t in enumerate(text.splitlines()) if t.startswith("name:"))
    lines = text.splitlines()
    lines[line] = "name: crane\x07one"
    (tmp_path / "p.yaml").write_text("\n".join(lines) + "\n")
    code, _, err = run(["validate", tmp_path / "p.yaml"], capsys)
    assert code == 2 and f"line {line + 1}, column 12: the control character U+0007" in err and one_line(err), err


def test_a_set_where_a_vector_belongs_is_refused(tmp_path, capsys):
    text = yaml.safe_dump(problem_data("aframe_mpc.yaml"))
    text = text.replace("aframe:\n", "aframe:\n  pulley: !!set {1.0: null, 2.0: null, 3.0: null}\n", 1)
    data = yaml.safe_load(text.replace("!!set", ""))            # the block without the tag is a file too
    assert data["aframe"]["pulley"] is not None
    (tmp_path / "p.yaml").write_text(text)
    code, _, err = run(["validate", tmp_path / "p.yaml"], capsys)
    assert code == 2 and "a set (!!set) has no order: write a list" in err and one_line(err), err


# ----------------------------------------------------------------------------- files a problem names


@pytest.mark.parametrize("name, reason", [
    ("missing.csv", "no such scatter table"),
    ("folder", "a directory, not a scatter table"),
    ("/etc/passwd", "needs the columns hs_m, tp_s, probability"),
    ("study.yaml", "is the problem file itself"),
])
def test_validate_reads_the_scatter_file_as_the_study_would(tmp_path, write_problem, capsys, name, reason):
    if name == "/etc/passwd" and not os.path.isfile(name):
        pytest.skip("no /etc/passwd")
    (tmp_path / "folder").mkdir()
    path = write_problem(problem_data("aframe_mpc.yaml", operability={**BLOCK, "scatter": {"file": name}}),
                         "study.yaml")
    code, out, err = run(["validate", path], capsys)
    assert code == 2 and "operability.scatter.file: " in err and reason in err and one_line(err), err
    assert out == ""


def test_validate_accepts_a_good_scatter_file(tmp_path, write_problem, capsys):
    (tmp_path / "long.csv").write_text("hs_m,tp_s,probability\n1.0,8.0,0.5\n2.0,9.0,0.5\n")
    path = write_problem(problem_data("aframe_mpc.yaml", operability={**BLOCK, "scatter": {"file": "long.csv"}}))
    code, out, err = run(["validate", path], capsys)
    assert code == 0 and out.startswith(f"{path}: ok (aframe, ") and err == "", err


def test_an_integer_of_300000_digits_names_its_line(tmp_path, capsys):
    """Python refuses to convert an integer past 4300 digits (a ValueError of its own)."""
    (tmp_path / "p.yaml").write_text("name: x\nhorizon_s: " + "9" * 300_000 + "\n")
    code, _, err = run(["validate", tmp_path / "p.yaml"], capsys)
    assert code == 2 and one_line(err), err
    assert "line 2, column 12: an integer of 300000 digits (at most 100)" in err

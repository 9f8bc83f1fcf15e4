"""The reel-lay pipeline against MoorDyn v2, a lumped-mass line code nobody here wrote.

Both codes get the reference lay of problems/reel_lay.yaml (same mass, EA, damping, added
mass, drag, seabed) and the passive case's top path as a prescribed point (moordyn_lines),
at the same segment count. The tolerances come from the convergence study of
benchmarks/crosscheck_moordyn.py (20 / 40 / 80 / 160 segments, both codes): each is below
what the figure moves by between 40 and 80 segments (the touchdown: 20 and 40) in either
code, so a mismatch of the models smaller than the discretisation error still fails, and
20 times or more above what the two codes differ by at equal segment counts. Each is
tighter than the crosscheck's target (benchmarks/crosscheck_moordyn.py).
"""
import numpy as np
import pytest

pytest.importorskip("moordyn", reason="the MoorDyn crosscheck needs moordyn: pip install '.[crosscheck]'")

from benchmarks import moordyn_lines as ml

SEGMENTS = 40                # the comparison's resolution, both codes
STATIC_TOL = 1e-3            # target 1 %; the top segment's tension moves 0.2 % from 40 to 80 segments
TOUCHDOWN_TOL_M = 0.5        # the touchdown moves 0.7 m from 20 to 40 segments, in both codes
RANGE_TOL = 0.01             # target 5 %; the range moves 3 % from 40 to 80 segments
RMS_TOL = 0.005              # of the range; target 5 %; 40 vs 80 segments differ by 0.9 %
CATENARY_TOL = 2e-3          # top force against the elastic catenary (40 vs 80 segments: 0.03 %)


@pytest.fixture(scope="module")
def case():
    return ml.pipe_case()


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("moordyn_pipe")


@pytest.fixture(scope="module")
def project(case):
    return ml.project_pipe(case, SEGMENTS)


@pytest.fixture(scope="module")
def moordyn(case, folder):
    return ml.moordyn_pipe(case, SEGMENTS, folder)


@pytest.fixture(scope="module")
def static(case, folder):
    """Both codes' static lay (MoorDyn's with its node matrices)."""
    return (ml.project_pipe(case, SEGMENTS, dynamic=False),
            ml.moordyn_pipe(case, SEGMENTS, folder, dynamic=False, probe=_node_matrices))


def _node_matrices(system):
    """MoorDyn's mass matrix, weight and seabed force of every node of the static line."""
    import moordyn
    line = moordyn.GetLine(system, 1)
    nodes = range(moordyn.GetLineN(line) + 1)
    return {"mass": np.array([moordyn.GetLineNodeM(line, i) for i in nodes]),
            "weight": np.array([moordyn.GetLineNodeWeight(line, i) for i in nodes]),
            "seabed": np.array([moordyn.GetLineNodeSeabedForce(line, i) for i in nodes])}


def test_moordyn_line_carries_the_projects_masses_weight_and_seabed(case, static):
    pr, md = static
    p = case.pipe
    l0 = case.config(SEGMENTS).length / SEGMENTS
    inner = slice(1, SEGMENTS)
    # mass matrix: structural along the pipe, + Ca rho A normal (both normal directions in 3D)
    eig = np.sort(np.linalg.eigvalsh(md.probe["mass"][inner]), axis=1)
    assert eig[:, 0] == pytest.approx(p.mass_per_length * l0, rel=1e-9)
    assert eig[:, 1:] == pytest.approx((p.mass_per_length + p.added_mass_per_length) * l0, rel=1e-9)
    assert md.probe["weight"][inner, 2] == pytest.approx(-p.submerged_weight * l0, rel=1e-9)
    # the lying pipe rests at the same depth: kBot d l per node = the project's k_soil l0
    # (away from the anchor, which sits on the seabed line above the resting pipe)
    lying = pr.static_nodes[:, 0] < 0.5 * pr.touchdown(case)
    lying[:2] = False
    assert lying.sum() >= 2
    assert md.static_nodes[lying, 1] == pytest.approx(pr.static_nodes[lying, 1], abs=2e-4)
    assert md.probe["seabed"][lying, 2] == pytest.approx(p.submerged_weight * l0, rel=1e-3)
    assert np.all(md.probe["seabed"][:, :2] == 0.0)          # no seabed friction at rest


def test_static_top_tension_and_touchdown_agree(case, static):
    pr, md = static
    assert md.static_top_tension == pytest.approx(pr.static_top_tension, rel=STATIC_TOL)
    assert md.touchdown(case) == pytest.approx(pr.touchdown(case), abs=TOUCHDOWN_TOL_M)
    # the analytic limit both approach: the elastic catenary over the lying pipe's rest
    cat = ml.elastic_catenary(case)
    for run in (md, pr):
        assert run.top_force(case) == pytest.approx(cat["top_tension"], rel=CATENARY_TOL)
        assert run.touchdown(case) == pytest.approx(cat["touchdown_x"], abs=2 * TOUCHDOWN_TOL_M)


@pytest.mark.slow
def test_top_path_is_the_passive_reel_run(case):
    """The prescribed top path gives the project's pipeline the reel run's boundary
    condition: at the file's segments it reproduces the passive run's top tension (the reel
    loop's 50 Hz RK4 against CVODES, 0.5 % of nominal as in test_reel_drive)."""
    run = case.reel_run
    top = case.samples(run.t)
    assert top[:, 0] == pytest.approx(run.y["tip_x"], abs=1e-9)
    assert top[:, 1] == pytest.approx(run.y["tip_z"], abs=1e-9)
    pr = ml.project_pipe(case, case.lay.pipe.N)
    n = len(pr.t)
    assert np.allclose(pr.t, run.t[:n])
    assert np.max(np.abs(pr.top_tension - run.y["top_tension"][:n])) < 5e-3 * case.lay.T0


@pytest.mark.slow
def test_dynamic_top_tension_agrees(project, moordyn):
    assert np.allclose(project.t, moordyn.t)
    # the sea moves the tension by a good fraction of itself, or the comparison says little
    assert project.tension_range > 0.3 * project.static_top_tension
    assert moordyn.tension_range == pytest.approx(project.tension_range, rel=RANGE_TOL)
    assert ml.rms(moordyn.top_tension, project.top_tension) < RMS_TOL * project.tension_range


@pytest.mark.slow
def test_bending_stiffness_the_project_leaves_out_stays_within_the_targets(case, folder, project):
    """MoorDyn with the pipe's steel EI (the project's pipe has none) against the project."""
    bent = ml.moordyn_pipe(case, SEGMENTS, folder, bending=True)
    assert bent.static_top_tension == pytest.approx(project.static_top_tension, rel=0.01)
    assert bent.tension_range == pytest.approx(project.tension_range, rel=0.05)
    assert ml.rms(bent.top_tension, project.top_tension) < 0.05 * project.tension_range

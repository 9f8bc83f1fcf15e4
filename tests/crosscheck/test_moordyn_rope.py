"""The A-frame rope and load (drum idle) against MoorDyn v2: a line hanging from the moving
pulley to a point mass, matched to the project's massless spring-damper rope (moordyn_lines).

MoorDyn's line needs some mass; the difference it makes is its inertia, which halving the
mass halves (the project's massless rope is MoorDyn's limit). The segment count and the
time step change nothing measurable (benchmarks/crosscheck_moordyn.py), so the tolerances
are set by the line's mass: a few times what it causes, and tighter than the crosscheck's targets
(load amplitude 2 %, RMS difference 5 cm).
"""
import numpy as np
import pytest

pytest.importorskip("moordyn", reason="the MoorDyn crosscheck needs moordyn: pip install '.[crosscheck]'")

from benchmarks import moordyn_lines as ml

SEGMENTS = 10
AMPLITUDE_TOL = 0.005        # target 2 %
RMS_TOL_M = 0.01             # target 5 cm


@pytest.fixture(scope="module")
def case():
    return ml.rope_case()


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("moordyn_rope")


@pytest.fixture(scope="module")
def project(case):
    return ml.project_rope(case)


def test_moordyn_line_has_the_projects_rope_stiffness_and_rest(case):
    """The shorter MoorDyn line (no span over the pulley) has the rope's stiffness EA / l0
    and holds the load at the project's static depth."""
    p = case.params
    assert case.line_EA / case.hanging_length == pytest.approx(p.rope_EA / p.unstretched_length, rel=1e-12)
    hanging = case.hanging_length * (1.0 + p.load_mass * p.gravity / case.line_EA)
    assert p.pulley[2] - hanging == pytest.approx(p.load_start[2], abs=1e-9)


@pytest.mark.slow
def test_load_depth_agrees(case, folder, project):
    md = ml.moordyn_rope(case, SEGMENTS, folder)
    assert np.allclose(md.t, project.t)
    assert md.load_z[0] == pytest.approx(case.params.load_start[2], abs=1e-3)    # MoorDyn's static solve
    # the pulley heaves 2 m: the load must follow by about as much for the test to mean anything
    assert project.load_amplitude > 1.5
    assert md.load_amplitude == pytest.approx(project.load_amplitude, rel=AMPLITUDE_TOL)
    assert ml.rms(md.load_z, project.load_z) < RMS_TOL_M


@pytest.mark.slow
def test_the_difference_is_the_lines_mass(case, folder, project):
    """Halving MoorDyn's line mass halves its difference from the massless rope."""
    heavy = ml.moordyn_rope(case, 5, folder, mass_per_length=2.0 * ml.ROPE_MASS_PER_LENGTH)
    light = ml.moordyn_rope(case, 5, folder, mass_per_length=ml.ROPE_MASS_PER_LENGTH)
    ratio = ml.rms(light.load_z, project.load_z) / ml.rms(heavy.load_z, project.load_z)
    assert 0.35 < ratio < 0.65

"""The FMUs' binaries under valgrind: instantiated, stepped, rolled back, reset and freed
twice (``lifecycle.c``) without a leak or an invalid memory access."""
import shutil

import pytest
import yaml
from conftest import problem_data
from valgrind_lifecycle import check_lifecycle

needs_valgrind = pytest.mark.skipif(shutil.which("valgrind") is None, reason="valgrind is not on this machine")


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler (cc) on this machine to build the FMUs")
@needs_valgrind
@pytest.mark.parametrize("name", ["aframe_mpc.yaml", "jib_crane_mpc.yaml"])
def test_instantiate_reset_free_twice_without_leaks(tmp_path, name):
    from offshore_ocp.cli import main
    problem = tmp_path / "short.yaml"
    problem.write_text(yaml.safe_dump(problem_data(name, **{"closed_loop.duration_s": 25.0})))
    assert main(["export-fmu", str(problem), "--out", str(tmp_path / "fmu")]) == 0
    for part in ("controller", "plant"):
        check_lifecycle(tmp_path / "fmu" / f"short_{part}.fmu", tmp_path)

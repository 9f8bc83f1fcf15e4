"""The FMUs' binaries under valgrind: instantiated, stepped, rolled back, reset and freed
twice (``lifecycle.c``) without a leak or an invalid memory access."""
import shutil
import subprocess
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

import pytest
import yaml
from conftest import problem_data

HERE = Path(__file__).resolve().parent
FMI_HEADERS = HERE.parents[1] / "offshore_ocp" / "fmu" / "c" / "fmi2"


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler (cc) on this machine to build the FMUs")
@pytest.mark.skipif(shutil.which("valgrind") is None, reason="valgrind is not on this machine")
def test_instantiate_reset_free_twice_without_leaks(tmp_path):
    from offshore_ocp.cli import main
    problem = tmp_path / "short.yaml"
    problem.write_text(yaml.safe_dump(problem_data("aframe_mpc.yaml", **{"closed_loop.duration_s": 25.0})))
    assert main(["export-fmu", str(problem), "--out", str(tmp_path / "fmu")]) == 0
    harness = tmp_path / "lifecycle"
    subprocess.run(["cc", "-O1", "-g", str(HERE / "lifecycle.c"), f"-I{FMI_HEADERS}", "-o", str(harness), "-ldl"],
                   check=True)
    for part in ("controller", "plant"):
        fmu = tmp_path / "fmu" / f"short_{part}.fmu"
        with zipfile.ZipFile(fmu) as z:
            z.extractall(tmp_path / part)
            guid = ET.fromstring(z.read("modelDescription.xml")).get("guid")
        binary = tmp_path / part / "binaries" / "linux64" / f"short_{part}.so"
        done = subprocess.run(["valgrind", "--leak-check=full", "--errors-for-leak-kinds=definite,indirect",
                               "--error-exitcode=3", str(harness), str(binary), guid, "0.1", "40"],
                              capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, done.stderr[-2000:]
        assert done.stdout.strip().endswith("ok")
        assert "ERROR SUMMARY: 0 errors" in done.stderr

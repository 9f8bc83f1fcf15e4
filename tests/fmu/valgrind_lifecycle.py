"""Runs ``lifecycle.c`` on an FMU's binary under valgrind (the tests of tests/fmu share it)."""
import subprocess
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

HERE = Path(__file__).resolve().parent
FMI_HEADERS = HERE.parents[1] / "offshore_ocp" / "fmu" / "c" / "fmi2"


def check_lifecycle(fmu, tmp, steps=40):
    """valgrind's verdict on instantiate / step / roll back / reset / free, twice: asserts
    no error, no definite or indirect leak, and every call's expected status."""
    fmu, tmp = Path(fmu), Path(tmp)
    harness = tmp / "lifecycle"
    if not harness.exists():
        subprocess.run(["cc", "-O1", "-g", str(HERE / "lifecycle.c"), f"-I{FMI_HEADERS}", "-o", str(harness), "-ldl"],
                       check=True)
    with zipfile.ZipFile(fmu) as z:
        z.extractall(tmp / fmu.stem)
        md = ET.fromstring(z.read("modelDescription.xml"))
    identifier = md.find("CoSimulation").get("modelIdentifier")
    period = md.find("DefaultExperiment").get("stepSize")
    binary = tmp / fmu.stem / "binaries" / "linux64" / f"{identifier}.so"
    done = subprocess.run(["valgrind", f"--suppressions={HERE / 'loader.supp'}", "--leak-check=full",
                           "--errors-for-leak-kinds=definite,indirect",
                           "--error-exitcode=3", str(harness), str(binary), md.get("guid"), period, str(steps)],
                          capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr[-2000:] + done.stdout[-2000:]
    assert done.stdout.strip().endswith("ok")
    assert "ERROR SUMMARY: 0 errors" in done.stderr

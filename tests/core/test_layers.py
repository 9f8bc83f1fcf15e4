"""The layers of pyproject.toml's import-linter contracts (docs/design.md): the package keeps
them, every package and device is named in them, and a violation planted in a copy of the
package breaks the contract it should."""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import offshore_ocp

if sys.version_info >= (3, 11):
    import tomllib
else:                                   # import-linter brings tomli on 3.10
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = Path(offshore_ocp.__file__).resolve().parent
CONTRACTS = {c["name"]: c for c in tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]
             ["contracts"]}
LAYERS = "front ends over devices over the core"
INDEPENDENT_DEVICES = "no device imports another"
THROUGH_REGISTRY = "the front ends reach a device through the registry"


def lint_imports(package_parent):
    """(exit code, output) of ``lint-imports`` with the project's contracts, on the
    ``offshore_ocp`` package found in ``package_parent``."""
    script = Path(sys.executable).with_name("lint-imports")
    done = subprocess.run([str(script), str(ROOT / "pyproject.toml"), "--no-cache"],
                          cwd=package_parent, env={"PYTHONPATH": str(package_parent), "PATH": ""},
                          capture_output=True, text=True, timeout=300)
    return done.returncode, done.stdout + done.stderr


def test_the_package_keeps_its_layers():
    code, out = lint_imports(PACKAGE.parent)
    assert code == 0, out
    assert f"{len(CONTRACTS)} kept, 0 broken" in out, out


def test_every_top_level_module_is_in_a_layer():
    tops = {p.stem if p.is_file() else p.name for p in PACKAGE.iterdir()
            if (p.suffix == ".py" and p.name != "__init__.py") or (p / "__init__.py").is_file()}
    named = {name.strip() for layer in CONTRACTS[LAYERS]["layers"] for name in layer.split("|")}
    assert tops == named


def test_every_device_package_is_registered_and_independent():
    from offshore_ocp.devices import REGISTRY
    packages = {p.name for p in (PACKAGE / "devices").iterdir() if (p / "__init__.py").is_file()}
    assert packages == set(REGISTRY)
    for name, device in REGISTRY.items():
        assert device.name == name and device.package == f"offshore_ocp.devices.{name}"
    modules = {f"offshore_ocp.devices.{name}" for name in REGISTRY}
    assert set(CONTRACTS[INDEPENDENT_DEVICES]["modules"]) == modules
    assert set(CONTRACTS[THROUGH_REGISTRY]["forbidden_modules"]) == modules


#: (module that gets the import, the import, the contract it breaks)
PLANTED = {
    "the core imports a device": ("ocp/solve.py", "from ..devices.aframe import model", LAYERS),
    "the core imports the registry": ("motion/rao.py", "from .. import devices", LAYERS),
    "a lower core layer imports a higher one": ("ocp/result.py", "from ..motion import rao", LAYERS),
    "siblings in one layer": ("control/pid.py", "from ..rfem import beam", LAYERS),
    "the library imports the study": ("analysis/statistics.py", "from ..operability import store", LAYERS),
    "a device imports a front end": ("devices/reel_lay/sweep.py", "from ...io import results", LAYERS),
    "a device imports another": ("devices/jib_crane/problem.py", "from ..aframe import model", INDEPENDENT_DEVICES),
    "a front end names a device": ("cli_vessel.py", "from .devices.reel_lay import vessel", THROUGH_REGISTRY),
}


@pytest.fixture(scope="module")
def copy_of_package(tmp_path_factory):
    """A copy of the package's Python files, to plant violations in."""
    parent = tmp_path_factory.mktemp("layers")
    shutil.copytree(PACKAGE, parent / "offshore_ocp",
                    ignore=lambda folder, names: [n for n in names if not n.endswith(".py")
                                                  and not (Path(folder) / n).is_dir() or n == "__pycache__"])
    return parent


@pytest.mark.parametrize("violation", list(PLANTED))
def test_a_planted_violation_breaks_its_contract(copy_of_package, violation):
    module, line, contract = PLANTED[violation]
    path = copy_of_package / "offshore_ocp" / module
    original = path.read_text()
    assert line not in original
    try:
        path.write_text(f"{original}\n\ndef _planted():\n    {line}\n")     # inside a function counts too
        code, out = lint_imports(copy_of_package)
    finally:
        path.write_text(original)
    assert code == 1, out
    assert f"{contract} BROKEN" in out, out       # (a core module importing a device also joins the devices)

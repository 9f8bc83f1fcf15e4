"""The layering: the core imports no device, no device imports another, and the front
ends (cli, io, analysis) reach devices only through the registry."""
import ast
from pathlib import Path

import offshore_ocp

PACKAGE = Path(offshore_ocp.__file__).resolve().parent
CORE = ("ocp", "models", "drives", "motion", "rfem", "control", "schema")
FRONT = ("cli", "cli_operability", "cli_codegen", "cli_vessel", "io", "analysis", "__init__")
REGISTRY_MODULES = {"offshore_ocp.devices", "offshore_ocp.devices.base"}


def module_name(path, root=PACKAGE):
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def is_module(name, root):
    path = root.parent.joinpath(*name.split("."))
    return path.with_suffix(".py").is_file() or (path / "__init__.py").is_file()


def imported_modules(path, root=PACKAGE):
    """Every offshore_ocp module a file imports, at the top or inside a function."""
    name = module_name(path, root)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module
            found.add(target)
            found |= {f"{target}.{a.name}" for a in node.names     # "from . import aframe"
                      if is_module(f"{target}.{a.name}", root)}
    return {m for m in found if m and m.split(".")[0] == "offshore_ocp"}


def device_of_module(module):
    """'aframe' for offshore_ocp.devices.aframe.x; None outside a device package."""
    parts = module.split(".")
    if len(parts) >= 3 and parts[1] == "devices" and parts[2] != "base":
        return parts[2]
    return None


def violations(root=PACKAGE):
    found = []
    for path in sorted(root.rglob("*.py")):
        me = module_name(path, root)
        top = me.split(".")[1] if "." in me else "__init__"
        mine = device_of_module(me)
        for target in imported_modules(path, root):
            theirs = device_of_module(target)
            if theirs is None or theirs == mine:
                continue
            if top in CORE:
                found.append(f"{me} (core) imports device {target}")
            elif mine is not None:
                found.append(f"{me} (device {mine}) imports device {target}")
            elif top in FRONT:
                found.append(f"{me} reaches {target} around the registry")
    return found


def test_the_package_keeps_the_import_rule():
    assert violations() == []


def test_every_module_is_core_front_or_device():
    tops = {p.stem if p.is_file() else p.name for p in PACKAGE.iterdir()
            if (p.suffix == ".py") or (p / "__init__.py").is_file()}
    assert tops - set(CORE) - set(FRONT) - {"devices"} == set()


def test_every_device_package_is_registered():
    from offshore_ocp.devices import REGISTRY
    packages = {p.name for p in (PACKAGE / "devices").iterdir() if (p / "__init__.py").is_file()}
    assert packages == set(REGISTRY)
    for name, device in REGISTRY.items():
        assert device.name == name and device.package == f"offshore_ocp.devices.{name}"


def test_the_check_finds_each_kind_of_violation(tmp_path):
    root = tmp_path / "offshore_ocp"
    files = {
        "__init__.py": "",
        "ocp/__init__.py": "",
        "ocp/bad.py": "def f():\n    from ..devices.aframe import model\n",
        "devices/__init__.py": "from .aframe import DEVICE\n",
        "devices/base.py": "",
        "devices/aframe/__init__.py": "from ..base import Device\n",
        "devices/aframe/model.py": "from ...ocp import bad\n",
        "devices/reel/__init__.py": "",
        "devices/reel/x.py": "from ..aframe.model import thing\n",
        "cli.py": "from .devices import REGISTRY\nfrom offshore_ocp.devices.reel import x\n",
    }
    for rel, text in files.items():
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_text(text)
    found = violations(root)
    assert any(v.startswith("offshore_ocp.ocp.bad (core)") for v in found)
    assert any(v.startswith("offshore_ocp.devices.reel.x (device reel)") for v in found)
    assert any(v.startswith("offshore_ocp.cli reaches offshore_ocp.devices.reel") for v in found)
    # the registry's own imports and a device's own modules are fine
    assert {v.split(" ")[0] for v in found} == {"offshore_ocp.ocp.bad", "offshore_ocp.devices.reel.x",
                                                "offshore_ocp.cli"}

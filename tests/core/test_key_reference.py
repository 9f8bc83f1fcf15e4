"""The problem-file key reference (docs/problem-file-keys.md) is generated from the schemas:
it must be current, every key must be documented, and every key the shipped files use must
be in it."""
import re
from pathlib import Path

import pytest
import yaml

from offshore_ocp.devices import REGISTRY
from offshore_ocp.io.reference import DEFAULT_PATH, device_tables, leaf_fields, main, reference

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / DEFAULT_PATH
PROBLEMS = sorted((ROOT / "problems").glob("*.yaml"))
REGENERATE = f"python -m offshore_ocp.io.reference --write {DEFAULT_PATH}"

# the words a unit is made of ("N s/m per m", "kg m^2", "1/(m s)", "m or rad", "-")
UNIT_WORDS = {"-", "m", "s", "ms", "kg", "N", "kN", "Pa", "rad", "deg", "Hz", "kW", "h", "samples", "per", "or"}


def test_checked_in_page_is_what_the_generator_writes():
    assert PAGE.is_file(), f"{DEFAULT_PATH} is missing: run {REGENERATE}"
    assert PAGE.read_text() == reference(), f"{DEFAULT_PATH} is stale: run {REGENERATE}"


def test_check_option_tells_a_stale_page(tmp_path, capsys):
    page = tmp_path / "keys.md"
    assert main(["--write", str(page)]) == 0
    assert main(["--check", str(page)]) == 0
    page.write_text(page.read_text().replace("| `horizon_s` |", "| `horizon` |", 1))
    assert main(["--check", str(page)]) == 1
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "stale" in err and "--write" in err


@pytest.mark.parametrize("device", sorted(REGISTRY))
def test_every_leaf_field_has_a_description(device):
    missing = [key for key, field in leaf_fields(REGISTRY[device].schema) if not (field.description or "").strip()]
    assert not missing, f"{device}: fields without a description: {', '.join(missing)}"


@pytest.mark.parametrize("device", sorted(REGISTRY))
def test_every_block_has_a_description_and_a_docstring(device):
    tables = device_tables(REGISTRY[device].schema)
    assert all(t.purpose for t in tables), [t.path for t in tables if not t.purpose]
    undocumented = [r.key for t in tables for r in t.rows if not r.description.strip()]
    assert not undocumented, f"{device}: keys without a description: {', '.join(undocumented)}"


def _has_unit(description):
    """Whether one of the description's comma-separated parts is a unit."""
    for part in description.split(", "):
        part = re.split(r" \(|;", part)[0].strip()
        words = [w for w in re.split(r"[\s/^()*]+|\d+", part) if w]
        if part and (part == "-" or words) and all(w in UNIT_WORDS for w in words):
            return True
    return False


@pytest.mark.parametrize("device", sorted(REGISTRY))
def test_every_number_names_its_unit(device):
    numeric = re.compile(r"\b(float|int)\b")
    missing = [key for key, field in leaf_fields(REGISTRY[device].schema)
               if numeric.search(repr(field.annotation)) and not _has_unit(field.description or "")]
    assert not missing, f"{device}: numbers whose description names no unit: {', '.join(missing)}"


def _file_keys(node, path=""):
    """Every dotted key of a parsed problem file; the items of a list of mappings are ``key[]``."""
    for name, value in node.items():
        key = f"{path}.{name}" if path else str(name)
        yield key
        if isinstance(value, dict):
            yield from _file_keys(value, key)
        elif isinstance(value, list):
            for item in value:
                if isinstance(item, dict):
                    yield from _file_keys(item, key + "[]")


def _page_keys():
    """The keys the page lists for each device: its own tables' and the shared tables it uses."""
    keys = {name: set() for name in REGISTRY}
    section, users = None, ()
    for line in PAGE.read_text().splitlines():
        if line.startswith("## "):
            section, users = line[3:].strip(), ()
        elif line.startswith("### "):
            users = ()
        elif (m := re.search(r"Used by ([\w, ]+)\.$", line)) and section == "Shared keys":
            users = tuple(u.strip() for u in m.group(1).split(","))
        elif line.startswith("| `"):
            key = line.split("`")[1]
            for name in (users if section == "Shared keys" else (section,)):
                keys[name].add(key)
    return keys


@pytest.mark.parametrize("problem", PROBLEMS, ids=lambda p: p.name)
def test_every_key_of_a_shipped_problem_is_in_the_page(problem):
    data = yaml.safe_load(problem.read_text())
    listed = _page_keys()[data["device"]]
    # a mapping of names the user chooses (operability.criteria.<name>) matches any name
    patterns = {k[:k.index("<name>") + len("<name>")] for k in listed if "<name>" in k} | \
        {k for k in listed if "<name>" in k}
    named = [re.compile(re.escape(k).replace(re.escape("<name>"), r"[^.]+") + "$") for k in patterns]
    absent = [key for key in _file_keys(data) if key not in listed and not any(p.match(key) for p in named)]
    assert not absent, f"{problem.name}: keys not in {DEFAULT_PATH}: {', '.join(absent)} (run {REGENERATE})"

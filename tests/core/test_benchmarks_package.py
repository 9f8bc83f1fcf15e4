"""The benchmarks are one package: they edit no ``sys.path``, import nothing from ``tests/``,
and reach the shared code through the harness rather than copies of it."""
import ast
from pathlib import Path

import pytest

BENCHMARKS = Path(__file__).resolve().parents[2] / "benchmarks"
MODULES = sorted(p for p in BENCHMARKS.glob("*.py") if p.name != "__init__.py")


def imported(tree):
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            yield "." * node.level + (node.module or "")


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.stem)
def test_a_benchmark_is_a_module_of_the_package(path):
    text = path.read_text()
    tree = ast.parse(text)
    assert "sys.path" not in text
    assert not [m for m in imported(tree) if m == "tests" or m.startswith("tests.")]
    assert "_environment" not in set(imported(tree))


@pytest.mark.parametrize("path", [p for p in MODULES if not p.stem.startswith("_") and p.stem != "harness"
                                  and p.stem != "moordyn_lines"], ids=lambda p: p.stem)
def test_a_benchmark_runs_in_a_fresh_interpreter_through_the_harness(path):
    text = path.read_text()
    assert "subprocess.run([sys.executable" not in text and "sys.executable, __file__" not in text
    assert "from .harness import" in text


def test_the_fresh_run_reads_the_last_line_or_the_result_file(tmp_path, monkeypatch):
    from benchmarks import harness
    (tmp_path / "benchmarks").mkdir()
    (tmp_path / "benchmarks" / "__init__.py").write_text("")
    (tmp_path / "benchmarks" / "probe.py").write_text(
        "import json, sys\n"
        "print('chatter')\n"
        "if '--result' in sys.argv:\n"
        "    open(sys.argv[sys.argv.index('--result') + 1], 'w').write(json.dumps({'file': 1}))\n"
        "else:\n"
        "    print(json.dumps({'line': 2}))\n"
        "if '--fail' in sys.argv:\n"
        "    sys.exit('it broke')\n")
    monkeypatch.setattr(harness, "ROOT", tmp_path)
    figures, printed = harness.fresh_run("probe", [])
    assert figures == {"line": 2} and "chatter" in printed
    assert harness.fresh_run("probe", [], result_option="--result")[0] == {"file": 1}
    with pytest.raises(harness.FreshRunError, match="exit 1: it broke"):
        harness.fresh_run("probe", ["--fail"])
    assert harness.median([3.0, None, 1.0, 2.0]) == 2.0 and harness.median([None]) is None


def test_the_shared_modules_find_the_repository():
    from benchmarks import harness, moordyn_lines
    assert harness.ROOT == moordyn_lines.ROOT == BENCHMARKS.parent
    assert (harness.ROOT / "problems").is_dir()

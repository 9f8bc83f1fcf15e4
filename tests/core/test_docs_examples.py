"""Every example in README.md and docs/*.md runs.

Each fenced block is one test (its id: file and line). The fence's language says what
happens to it; a block without one fails, so no example slips through unrun:

- ``python``: the block runs as a script in a fresh interpreter, in an empty temporary
  folder holding ``problems/`` (the repository's problem files, shortened as below).
- ``bash`` / ``sh``: every line (blank lines and ``#`` comments left out, a trailing ``\\``
  joins the next line) runs through bash from the repository root and must exit 0.
- ``console``: a line starting with ``$ `` is a command, run as a bash line; the lines
  after it are its output as shown, and every one of them must appear in what the
  command printed, with each number masked (timings and iteration counts differ from
  machine to machine, and so do the shortened runs' figures) and runs of blanks made
  one, except a line ``exit code N``, which must match exactly.
- ``yaml``: a whole problem file (it has ``device:``) is validated against the schema; a
  fragment must name, in a comment on its first line, the shipped file it goes into
  (``# in problems/aframe_mpc.yaml``): it is merged into that file and the result is
  validated. Fragments are checked by the schema only (``parse_config``), so a
  ``rao_file`` named there need not exist.
- ``text``: an output listing or a layout, not run.

Rewrites, the only ones:

- ``results`` and ``results/...`` (git-ignored) in a shell line become ``<tmp>/results``
  and ``<tmp>/results/...``, so the examples write nothing into the tree. A command that writes files (``ocp solve``,
  ``verify``, ``sweep``, ``simulate``) must therefore name ``--out results/...``
  (``ocp verify`` may name ``--from results/...`` instead); the test refuses one that
  does not.
- ``problems/NAME.yaml`` becomes a shortened copy when NAME is a key of :data:`SHORT`:
  the long jobs (reel-lay solves, ten-minute closed loops, Nelder-Mead with its full
  evaluation cap) run with the shorter horizon, duration, cap or tolerance given there.
  A key's block must be in the file, and every shortened copy must pass the schema, so a
  typo in SHORT fails too. ``./problems/NAME.yaml`` is the shipped file as it is (``ocp
  windows`` reads a shipped study, which only the unshortened file matches).
- ``pip install`` lines are not run (they would reinstall the package under test). They
  must be exactly the two Quick-start lines of README.md, and appear nowhere else.

Run: ``timeout 600 python -m pytest -q tests/core/test_docs_examples.py``.
"""
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
LANGUAGES = {"python", "bash", "sh", "console", "yaml", "text"}
QUICK_START = ['pip install . && ocp solve problems/aframe_heave.yaml',
               'pip install ".[test,bem,crosscheck]" && python -m pytest -q -n auto']
# pages that another tool writes (offshore_ocp/io/reference.py): a link to one may dangle
GENERATED = {ROOT / "docs" / "problem-file-keys.md"}
WRITING_VERBS = ("solve", "verify", "sweep", "simulate", "operability", "codegen", "export-fmu", "vessel", "windows")
TIMEOUT_S = 600

#: The shortened copies the examples run on: file -> {dotted key: value}.
SHORT = {
    # ocp verify replays the drive on two 12000-step RFEM runs: 30 s instead of 60 s
    "aframe_heave.yaml": {"horizon_s": 30.0, "solver.nelder_mead.max_evaluations": 400},
    "aframe_heave_unlimited.yaml": {"solver.nelder_mead.max_evaluations": 400},
    "aframe_mpc.yaml": {"closed_loop.duration_s": 10.0, "closed_loop.settle_s": 2.0},
    "aframe_barge.yaml": {"closed_loop.duration_s": 10.0, "closed_loop.settle_s": 2.0},
    # a study of hours: two sea states, the compiled controllers, 30 s realisations
    "aframe_operability.yaml": {"operability.hs_m": [1.0, 3.0], "operability.tp_s": [9.0],
                                "operability.headings_deg": [180.0], "operability.seeds": [1],
                                "operability.controllers": ["idle", "pid"], "operability.duration_s": 30.0},
    "jib_crane_operability.yaml": {"operability.hs_m": [1.0, 3.0], "operability.tp_s": [9.0],
                                   "operability.headings_deg": [150.0], "operability.seeds": [1],
                                   "operability.controllers": ["idle", "pid"],
                                   "operability.duration_s": 30.0},
    "jib_crane_aux.yaml": {"horizon_s": 3.0, "solver.nelder_mead.max_evaluations": 200},
    "jib_crane_mpc.yaml": {"closed_loop.duration_s": 6.0, "closed_loop.settle_s": 2.0},
    "reel_lay.yaml": {"horizon_s": 2.0, "solver.ipopt.tol": 1e-3,
                      "sweep.amplitudes_deg": [2.0, 4.0], "sweep.periods_s": [6.0, 8.0]},
}

FENCE = re.compile(r"^```([^\n`]*)\n(.*?)^```[ \t]*$", re.M | re.S)
NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
EXIT_CODE = re.compile(r"^exit code \d+$")


def blocks():
    """(page, line, language, text) of every fenced block."""
    found = []
    for page in PAGES:
        source = page.read_text()
        for m in FENCE.finditer(source):
            line = source.count("\n", 0, m.start()) + 1
            found.append((page, line, m.group(1).strip(), m.group(2)))
    return found


BLOCKS = blocks()


def block_id(block):
    page, line, language, _ = block
    return f"{page.relative_to(ROOT)}:{line}:{language or 'untagged'}"


# ---------------------------------------------------------------- the problem files
def set_key(data, dotted, value, source):
    """Set a dotted key; its block must be in the file already (a leaf may be new: the
    schema check of the shortened copy catches a misspelt one)."""
    node, *path, last = [data, *dotted.split(".")]
    for key in path:
        if not isinstance(node.get(key), dict):
            raise KeyError(f"SHORT[{source!r}]: {dotted}: no block {key!r} in the file")
        node = node[key]
    node[last] = value


def short_problems(folder):
    """Copies of every shipped problem file in ``folder``, those of SHORT shortened."""
    folder.mkdir(parents=True, exist_ok=True)
    for path in sorted((ROOT / "problems").glob("*.yaml")):
        data = yaml.safe_load(path.read_text())
        for key, value in SHORT.get(path.name, {}).items():
            set_key(data, key, value, path.name)
        (folder / path.name).write_text(yaml.safe_dump(data, sort_keys=False))
    return folder


def test_every_shortened_file_is_valid(tmp_path):
    from offshore_ocp.io.config import load_config
    assert set(SHORT) <= {p.name for p in (ROOT / "problems").glob("*.yaml")}
    folder = short_problems(tmp_path)
    for name in SHORT:
        load_config(folder / name)      # a misspelt or out-of-range SHORT key fails here


# ---------------------------------------------------------------- shell lines
def shell_lines(text):
    lines, pending = [], ""
    for raw in text.splitlines():
        line = pending + raw.strip()
        if line.endswith("\\"):
            pending = line[:-1] + " "
            continue
        pending = ""
        if line and not line.startswith("#"):
            lines.append(line)
    assert not pending, "a line continues past the end of the block"
    return lines


def rewrite(line, tmp):
    """The line as the test runs it (module docstring); refuses a writing command
    without an output folder under results/."""
    for command in re.split(r"&&|\|\||;|\|", line):
        words = command.split()
        if len(words) >= 2 and words[0] == "ocp" and words[1] in WRITING_VERBS:
            out = re.search(r"--out\s+results/", command)
            source = words[1] == "verify" and re.search(r"--from\s+results/", command)
            assert out or source, (f"{command.strip()!r}: name --out results/... so the example "
                                   "writes under the git-ignored results/ folder")
    for name in SHORT:
        line = re.sub(rf"(?<![\w./-])problems/{re.escape(name)}\b", f"{tmp}/problems/{name}", line)
    return re.sub(r"(?<![\w./-])results(?=/|\s|;|&|\||$)", f"{tmp}/results", line)


def environment():
    env = dict(os.environ)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    env["MPLBACKEND"] = "Agg"
    return env


def run_shell(line, tmp):
    done = subprocess.run(rewrite(line, tmp), shell=True, executable="/bin/bash", cwd=ROOT,
                          env=environment(), capture_output=True, text=True, timeout=TIMEOUT_S)
    printed = (done.stdout + done.stderr).replace(f"{tmp}/", "")
    assert done.returncode == 0, f"{line!r} exited {done.returncode}:\n{printed[-3000:]}"
    return printed


def masked(line):
    """A line with its numbers masked and its runs of blanks made one (column widths
    follow the numbers)."""
    line = " ".join(line.split())
    return line if EXIT_CODE.match(line) else NUMBER.sub("#", line)


def console_commands(text):
    """[(command, [shown output lines])] of a console block."""
    commands = []
    for line in text.splitlines():
        if line.startswith("$ "):
            commands.append((line[2:].strip(), []))
        elif commands:
            if line.strip():
                commands[-1][1].append(line)
        elif line.strip():
            raise AssertionError(f"console block: output {line!r} before any '$ ' command")
    assert commands, "a console block needs at least one '$ ' command"
    return commands


# ---------------------------------------------------------------- one test per block
def workspace(tmp_path):
    (tmp_path / "results").mkdir()
    short_problems(tmp_path / "problems")
    return tmp_path


def deep_merge(base, extra):
    for key, value in extra.items():
        if isinstance(value, dict) and isinstance(base.get(key), dict):
            deep_merge(base[key], value)
        else:
            base[key] = value
    return base


def solves(block):
    """Whether the block runs a solve or a simulation (the slow examples), by its text."""
    return any(f"ocp {verb} " in block[3] for verb in WRITING_VERBS) or ".solve(" in block[3]


@pytest.mark.parametrize("block", [pytest.param(b, marks=pytest.mark.slow) if solves(b) else b for b in BLOCKS],
                         ids=[block_id(b) for b in BLOCKS])
def test_example_runs(block, tmp_path):
    page, line, language, text = block
    assert language in LANGUAGES, (f"tag the block at {page.name}:{line} with one of "
                                   f"{sorted(LANGUAGES)} (output listings: text)")
    if language == "text":
        return
    tmp = workspace(tmp_path)
    if language == "python":
        script = tmp / "example.py"
        script.write_text(text)
        done = subprocess.run([sys.executable, str(script)], cwd=tmp, env=environment(),
                              capture_output=True, text=True, timeout=TIMEOUT_S)
        assert done.returncode == 0, f"python example exited {done.returncode}:\n{done.stderr[-3000:]}"
    elif language in ("bash", "sh"):
        for command in shell_lines(text):
            if "pip install" in command:
                continue            # not run: test_pip_lines_are_the_quick_start checks them
            run_shell(command, tmp)
    elif language == "console":
        for command, shown in console_commands(text):
            assert "pip install" not in command, "pip install lines belong to the Quick start only"
            printed = {masked(p) for p in run_shell(command, tmp).splitlines()}
            missing = [s for s in shown if masked(s) not in printed]
            assert not missing, f"{command!r} did not print {missing}; it printed {sorted(printed)}"
    elif language == "yaml":
        from offshore_ocp.io.config import parse_config
        data = yaml.safe_load(text)
        target = re.match(r"\s*#.*?\bproblems/([\w.-]+\.yaml)", text)
        if target:
            base = yaml.safe_load((ROOT / "problems" / target.group(1)).read_text())
            data = deep_merge(base, data)
        else:
            assert isinstance(data, dict) and "device" in data, (
                "a YAML fragment names its file on its first line: '# in problems/NAME.yaml'")
        parse_config(data, f"{page.name}:{line}")


# ---------------------------------------------------------------- whole-page checks
def test_pip_lines_are_the_quick_start():
    """The pip lines are not run; they must be the two Quick-start lines, in the README
    only (CI runs the second one as written)."""
    pip = [(b[0], line) for b in BLOCKS if b[2] in ("bash", "sh", "console")
           for line in shell_lines(b[3]) if "pip install" in line]
    assert [line for _, line in pip] == QUICK_START
    assert all(page.name == "README.md" for page, _ in pip)
    readme = (ROOT / "README.md").read_text()
    quick = readme.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    assert f"```bash\n{QUICK_START[0]}\n{QUICK_START[1]}\n```" in quick


def test_ci_runs_the_readme_test_command():
    """.ci/run installs the extras the README's second line names and runs its test command."""
    install, test = QUICK_START[1].split(" && ")
    ci = (ROOT / ".ci" / "run").read_text()
    command = next(line for line in ci.splitlines() if line.startswith("pip install"))
    assert command.startswith(f"{install} && ") and command.endswith(f" && {test}"), command


LINK = re.compile(r"\]\(([^)\s#]*)(?:#([^)\s]*))?\)")


def anchors(page):
    """GitHub's heading anchors of a Markdown page."""
    found = set()
    for heading in re.findall(r"^#+ (.+)$", FENCE.sub("", page.read_text()), re.M):
        slug = re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")
        found.add(slug)
    return found


def test_relative_links_resolve():
    """Every relative link names an existing file (a generated page may be missing) and,
    with #anchor, one of its headings."""
    broken = []
    for page in PAGES:
        for target, anchor in LINK.findall(page.read_text()):
            if re.match(r"[a-z]+:", target):
                continue
            path = (page.parent / target).resolve() if target else page
            if not path.exists():
                if path not in GENERATED:
                    broken.append(f"{page.relative_to(ROOT)} -> {target}")
            elif anchor and path.suffix == ".md" and anchor not in anchors(path):
                broken.append(f"{page.relative_to(ROOT)} -> {target}#{anchor}")
    assert broken == []

"""Bad values and keys, generated from the schemas, on the shipped problem files.

For every field of every device's schema (``REGISTRY[name].schema``) the generator makes
mutations of a shipped file that holds the field's block: a wrong type, a bool, NaN, +-inf,
null, text, a list or a block for a number; negative, zero, huge and tiny numbers, the
bounds and just past them; an unknown key and a misspelt key in every block; and the
file's device swapped for each other one. Whether a mutation must be refused follows from
the field's constraints: a bool, NaN, inf, a wrong type, an unknown or misspelt key always;
a number only outside the field's range. A refusal is one ConfigError line naming the key;
an in-range value is accepted or refused by a rule across keys (a cross-check: a horizon
that is no whole number of intervals), never by a type or a range. No warning is emitted.

The cases are drawn from ``random.Random(SEED)``: a failure prints its case, and the same
seed makes the same cases. A sample also runs as files through ``load_config``.
"""
import copy
import dataclasses
import functools
import math
import random
import types
import typing
import warnings
from collections import Counter
from pathlib import Path

import annotated_types
import pytest
import yaml
from pydantic import BaseModel
from pydantic.fields import FieldInfo

from offshore_ocp.devices import REGISTRY
from offshore_ocp.io.config import ConfigError, load_config, parse_config
from offshore_ocp.io.problem_text import read_problem_text

SEED = 20240611
FLOOR = 3000                    # fewer cases than this: the generator lost fields
FILE_CASES = 200                # the sample run through load_config as files
ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted((ROOT / "problems").glob("*.yaml"))
ITEM = object()                 # in a path: an item of a list or of a mapping of blocks
UNUSED_MARK = "not used"        # a field the device refuses in any form (the reel's vessel)
BOX = {"length": 80.0, "beam": 18.0, "draft": 6.0}
MOTION = {**{dof: [{"amplitude": 0.5, "period_s": 8.0}] for dof in ("surge", "sway", "heave")},
          **{dof: [{"amplitude_deg": 1.0, "omega_rad_s": 0.8, "phase": 0.5}] for dof in ("roll", "pitch", "yaw")}}

# blocks no shipped file has, added to a copy of one: (file, dotted path, block)
ADDED_BLOCKS = (
    ("aframe_heave.yaml", "vessel.motion", MOTION),
    ("aframe_mpc.yaml", "vessel.sea_state.swell", {"hs": 1.0, "tp": 14.0}),
    ("aframe_mpc.yaml", "vessel.sea_state.change", {"hs": 3.0, "duration_s": 700.0}),
    ("aframe_mpc.yaml", "vessel.hull", {"box": BOX}),
    ("jib_crane_mpc.yaml", "vessel.sea_state.swell", {"hs": 1.0, "tp": 14.0}),
    ("jib_crane_mpc.yaml", "vessel.sea_state.change", {"hs": 3.0, "duration_s": 700.0}),
    ("jib_crane_mpc.yaml", "vessel.hull", {"box": BOX}),
    ("reel_lay.yaml", "solver.continuation", {"power_factors": [4.0, 2.0]}),
    ("reel_lay.yaml", "vessel_swaying.sea.hull", {"box": BOX}),
    ("reel_lay.yaml", "operability", {"hs_m": [1.0, 2.0], "tp_s": [8.0, 10.0], "controllers": ["passive"],
                                      "criteria": {"delta_U_F_kN": {"max": 300.0}}}),
    ("aframe_operability.yaml", "windows", {"duration_h": 24.0, "heading": "relative", "heading_deg": 150.0,
                                            "alpha_table": {"t_pop_h": [12.0, 48.0], "hs_m": [1.0, 3.0],
                                                            "values": [[0.8, 0.85], [0.7, 0.75]]}}),
    ("aframe_operability.yaml", "windows.limit", {"hs_m": 2.0, "tp_s": [5.0, 15.0]}),
    ("jib_crane_operability.yaml", "windows", {"duration_h": 6.0, "heading": "geographic", "heading_deg": 30.0,
                                               "alpha_table": {"t_pop_h": [12.0], "hs_m": [2.0],
                                                               "values": [[0.8]]}}),
    ("jib_crane_operability.yaml", "windows", {"duration_h": 6.0, "limit": {"hs_m": 2.0, "tp_s": [6.0, 12.0]}}),
    ("reel_lay.yaml", "windows", {"duration_h": 48.0, "contingency_h": 12.0, "alpha": 0.8,
                                  "limit": {"hs_m": 2.5, "tp_s": [4.0, 16.0]}, "campaign": {"operations": 3}}),
    ("reel_lay.yaml", "windows", {"duration_h": 12.0, "limit": {"hs_m": 2.5},
                                  "alpha_table": {"t_pop_h": [24.0], "hs_m": [2.0], "values": [[0.9]]}}),
)


# ----------------------------------------------------------------------------- the schema's fields


@dataclasses.dataclass(frozen=True)
class Leaf:
    path: tuple             # keys, with ITEM for an item of a list or a mapping
    field: FieldInfo
    owner: type             # the block model the field is in


def _strip(annotation):
    """(annotation without None and Annotated, nullable, metadata of the Annotated)."""
    nullable = False
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(annotation) if a is not type(None)]
        nullable, annotation = len(args) < len(typing.get_args(annotation)), args[0]
    metadata = ()
    if typing.get_origin(annotation) is typing.Annotated:
        annotation, *metadata = typing.get_args(annotation)
    return annotation, nullable, tuple(metadata)


def _is_model(t):
    return isinstance(t, type) and issubclass(t, BaseModel)


def _block(annotation):
    """(block model, holds a list/mapping of them) of a field, or (None, False)."""
    inner = _strip(annotation)[0]
    if _is_model(inner):
        return inner, False
    if typing.get_origin(inner) in (list, dict) and _is_model(typing.get_args(inner)[-1]):
        return typing.get_args(inner)[-1], True
    return None, False


def leaves(model, path=()):
    """Every field of ``model`` and of its blocks, depth first."""
    for name, field in model.model_fields.items():
        yield Leaf(path + (name,), field, model)
        block, many = _block(field.annotation)
        if block is not None and not (field.description or "").startswith(UNUSED_MARK):
            yield from leaves(block, path + (name,) + ((ITEM,) if many else ()))


def constraints(metadata):
    """The gt/ge/lt/le/min_length constraints in ``metadata``, a Field(...) in it unpacked."""
    out = []
    for m in metadata:
        out += constraints(m.metadata) if isinstance(m, FieldInfo) else [m]
    return [m for m in out if isinstance(m, (annotated_types.Gt, annotated_types.Ge, annotated_types.Lt,
                                             annotated_types.Le, annotated_types.MinLen))]


def in_range(value, limits):
    checks = {annotated_types.Gt: lambda m: value > m.gt, annotated_types.Ge: lambda m: value >= m.ge,
              annotated_types.Lt: lambda m: value < m.lt, annotated_types.Le: lambda m: value <= m.le}
    return all(checks[type(m)](m) for m in limits if type(m) in checks)


def bounds(limits):
    """(low, high) of the limits, None where open."""
    low = next((getattr(m, "gt", getattr(m, "ge", None)) for m in limits
                if isinstance(m, (annotated_types.Gt, annotated_types.Ge))), None)
    high = next((getattr(m, "lt", getattr(m, "le", None)) for m in limits
                 if isinstance(m, (annotated_types.Lt, annotated_types.Le))), None)
    return low, high


# ----------------------------------------------------------------------------- mutations


@dataclasses.dataclass(frozen=True)
class Mutation:
    label: str
    value: object
    refuse: bool            # must be refused; else accepted or refused by a cross-check
    reason: tuple = ()      # the message holds one of these when refused


TYPE_WORDS = ("valid", "Input should be", "true/false")
RANGE_WORDS = ("greater than", "less than")


def _probe_numbers(low, high, integer, rng):
    """Negative, zero, huge, tiny, the bounds, just past them and a draw inside."""
    values = [-1, 0, 10**12, -10**12] if integer else [-1.0, 0.0, 1e300, -1e300, 1e-300, -1e-300]
    for b, side in ((low, -1), (high, 1)):
        if b is not None:
            step = 1 if integer else max(abs(b), 1.0) * 1e-6
            values += [b, b + side * step, b - side * step]
    if low is not None and high is not None:
        if integer:
            values.append(rng.randint(int(math.ceil(low)), int(math.floor(high))))
        elif low > 0 and high / low > 100:
            values.append(math.exp(rng.uniform(math.log(low), math.log(high))))
        else:
            values.append(rng.uniform(low, high))
    return [int(v) if integer else float(v) for v in values]


def number_mutations(limits, integer, nullable, rng):
    kind = "integer" if integer else "number"
    wrong = [("true", True), ("false", False), ("text", "abc"), ("text of a number", "1.5"), ("list", [1]),
             ("block", {"a": 1})]
    wrong += [("nan", math.nan), ("inf", math.inf), ("-inf", -math.inf)]
    if integer:
        wrong += [("integral float", 2.0), ("fraction", 2.5)]
    out = [Mutation(f"{kind}: {label}", v, True, TYPE_WORDS + ("finite",)) for label, v in wrong]
    out.append(Mutation(f"{kind}: null", None, not nullable, TYPE_WORDS))
    low, high = bounds(limits)
    for v in _probe_numbers(low, high, integer, rng):
        ok = in_range(v, limits)
        out.append(Mutation(f"{kind}: {v!r}", v, not ok, RANGE_WORDS))
    if not integer and low is not None and high is not None and math.ceil(low) <= high:
        whole = int(max(math.ceil(low), min(high, 1)))          # an int where a float is meant
        out.append(Mutation(f"{kind}: int {whole}", whole, not in_range(whole, limits), RANGE_WORDS))
    return out


def sequence_mutations(inner, nullable, rng):
    """A tuple of numbers or a list of numbers: its items as numbers, and the wrong shapes."""
    origin, args = typing.get_origin(inner), typing.get_args(inner)
    items = list(args) if origin is tuple else [args[0]]
    out = [Mutation("sequence: a number", 1.0, True, TYPE_WORDS), Mutation("sequence: null", None, not nullable,
                                                                           TYPE_WORDS)]
    if origin is tuple:
        out += [Mutation("tuple: one item short", [1.0] * (len(items) - 1), True, ("item", "valid", "Field")),
                Mutation("tuple: one item more", [1.0] * (len(items) + 1), True, ("item", "valid", "Field"))]
    return out, items


def scalar_mutations(inner, rng):
    """true/false, a choice, text."""
    if inner is bool:
        return [Mutation("flag: 1", 1, True, TYPE_WORDS), Mutation("flag: yes", "yes", True, TYPE_WORDS),
                Mutation("flag: true", True, False), Mutation("flag: false", False, False)]
    if typing.get_origin(inner) is typing.Literal:
        return ([Mutation("choice: nonsense", "no-such-choice", True, TYPE_WORDS),
                 Mutation("choice: a number", 5, True, TYPE_WORDS)]
                + [Mutation(f"choice: {c}", c, False) for c in typing.get_args(inner)])
    if inner is str:
        return [Mutation("text: a number", 5, True, TYPE_WORDS), Mutation("text: a list", ["a"], True, TYPE_WORDS),
                Mutation("text: plain", "x" + str(rng.randint(0, 99)), False)]
    return []


def block_mutations(nullable):
    return [Mutation("block: a number", 5, True, TYPE_WORDS), Mutation("block: text", "x", True, TYPE_WORDS),
            Mutation("block: null", None, not nullable, TYPE_WORDS)]


def field_mutations(leaf, rng):
    """(mutations of the field's value, of one item of its tuple/list: (index, mutations))."""
    inner, nullable, metadata = _strip(leaf.field.annotation)
    if (leaf.field.description or "").startswith(UNUSED_MARK):
        return [Mutation("unused: a block", {}, True, ("not used",)), Mutation("unused: null", None, False)], []
    if _block(leaf.field.annotation)[0] is not None:
        return block_mutations(nullable), []
    limits = constraints(leaf.field.metadata) + constraints(metadata)
    if inner in (float, int):
        return number_mutations(limits, inner is int, nullable, rng), []
    if typing.get_origin(inner) in (tuple, list):
        out, items = sequence_mutations(inner, nullable, rng)
        per_item = []
        for index, item in enumerate(items):
            base, _, item_meta = _strip(item)
            if base in (float, int):
                per_item.append((index, number_mutations(constraints(item_meta), base is int, False, rng)))
            elif base is str:
                per_item.append((index, scalar_mutations(str, rng)))
        if any(isinstance(m, annotated_types.MinLen) and m.min_length > 0 for m in limits):
            out.append(Mutation("list: empty", [], True, ("at least",)))
        return out, per_item
    return scalar_mutations(inner, rng), []


def misspell(key, taken, rng):
    """A misspelling of ``key`` that is no other key of its block, or None."""
    for _ in range(20):
        i = rng.randrange(len(key))
        op = rng.choice(("swap", "drop", "double")) if len(key) > 2 else "double"
        if op == "swap" and i + 1 < len(key) and key[i] != key[i + 1]:
            word = key[:i] + key[i + 1] + key[i] + key[i + 2:]
        elif op == "drop":
            word = key[:i] + key[i + 1:]
        else:
            word = key[:i] + key[i] + key[i:]
        if word != key and word not in taken:
            return word
    return None


# ----------------------------------------------------------------------------- bases and cases


def _get(data, path):
    node = data
    for part in path:
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and part < len(node):
            node = node[part]
        else:
            return None
    return node


def _set(data, path, value):
    node = data
    for part in path[:-1]:
        if isinstance(node, dict) and not isinstance(node.get(part), (dict, list)):
            node[part] = {}
        node = node[part]
    node[path[-1]] = value


def concrete(path, data):
    """``path`` with each ITEM the first item present in ``data``; None when a list or mapping
    along it is empty or absent."""
    out, node = [], data
    for part in path:
        if part is ITEM:
            if isinstance(node, list) and node:
                part = 0
            elif isinstance(node, dict) and node:
                part = next(iter(node))
            else:
                return None
        out.append(part)
        node = node.get(part) if isinstance(node, dict) else (node[part] if isinstance(node, list) else None)
    return tuple(out)


def variants():
    """(label, device, data) of each shipped file, and the copies with the blocks none has."""
    shipped = {p.name: read_problem_text(p) for p in SHIPPED}
    out = [(name, data["device"], data) for name, data in shipped.items()]
    for name, where, block in ADDED_BLOCKS:
        data = copy.deepcopy(shipped[name])
        _set(data, tuple(where.split(".")), copy.deepcopy(block))
        out.append((f"{name} + {where}", data["device"], data))
    return out


def valid(data):
    try:
        parse_config(copy.deepcopy(data))
        return True
    except ConfigError:
        return False


@dataclasses.dataclass
class Case:
    label: str
    key: str                # the dotted key the message must name
    data: dict
    mutation: Mutation


def _dotted(path):
    return ".".join(str(p) for p in path)


def _base_for(leaf, device_variants, rng):
    """(label, data, concrete path) of a variant holding the field's block; a variant where
    creating the block's missing parents still passes if none holds it."""
    holding, creatable = [], []
    for label, data in device_variants:
        path = concrete(leaf.path, data)
        if path is None:
            continue
        if isinstance(_get(data, path[:-1]), dict):
            holding.append((label, data, path))
        else:
            created = copy.deepcopy(data)
            _set(created, path[:-1] + ("__probe__",), None)
            _get(created, path[:-1]).pop("__probe__")
            if valid(created):
                creatable.append((label, created, path))
    pool = holding or creatable
    return rng.choice(pool) if pool else None


def value_cases(leaf, base, rng):
    label, data, path = base
    values, per_item = field_mutations(leaf, rng)
    cases = []
    for m in values:
        mutated = copy.deepcopy(data)
        _set(mutated, path, copy.deepcopy(m.value))
        cases.append(Case(f"{label}: {_dotted(path)} = {m.label}", _dotted(path), mutated, m))
    current = _get(data, path)
    if per_item and not isinstance(current, list):
        current = [_inside(item) for item in typing.get_args(_strip(leaf.field.annotation)[0])]
    for index, mutations in per_item:
        for m in mutations:
            mutated = copy.deepcopy(data)
            items = copy.deepcopy(current)
            items[min(index, len(items) - 1)] = copy.deepcopy(m.value)
            _set(mutated, path, items)
            # a list's own checks (no booleans, ascending) name the list, not the item
            cases.append(Case(f"{label}: {_dotted(path)}[{index}] = {m.label}", _dotted(path), mutated, m))
    return cases


def _inside(item):
    """A value inside an item's range, for a tuple the file leaves out."""
    base, _, metadata = _strip(item)
    low, high = bounds(constraints(metadata))
    if base is str:
        return "x"
    value = (low + high) / 2 if low is not None and high is not None else (low or high or 1)
    return int(value) if base is int else float(value)


def key_cases(label, data, schema, rng):
    """An unknown key and a misspelt key in every block the file holds."""
    cases = []
    for leaf in leaves(schema):
        block = _block(leaf.field.annotation)[0]
        path = concrete(leaf.path + ((ITEM,) if _block(leaf.field.annotation)[1] else ()), data)
        node = _get(data, path) if path is not None else None
        if block is None or not isinstance(node, dict):
            continue
        cases += _block_key_cases(label, data, path, block, node, rng)
    cases += _block_key_cases(label, data, (), schema, data, rng)
    return cases


def _block_key_cases(label, data, path, block, node, rng):
    unknown = f"zz_unknown_{rng.randint(0, 999)}"
    mutated = copy.deepcopy(data)
    _set(mutated, path + (unknown,), 1.0)
    cases = [Case(f"{label}: unknown key {_dotted(path + (unknown,))}", _dotted(path + (unknown,)), mutated,
                  Mutation("unknown key", 1.0, True, ("unknown key",)))]
    present = [k for k in node if k in block.model_fields]
    if present:
        key = rng.choice(present)
        word = misspell(key, set(block.model_fields), rng)
        if word is not None:
            mutated = copy.deepcopy(data)
            parent = _get(mutated, path) if path else mutated
            parent[word] = parent.pop(key)
            reason = (f"did you mean {key}?",) if block.model_fields[key].is_required() else ("unknown key",)
            cases.append(Case(f"{label}: misspelt {_dotted(path + (key,))} as {word}", _dotted(path + (word,)),
                              mutated, Mutation("misspelt key", word, True, reason)))
    return cases


def device_cases(label, data):
    cases = []
    for other in sorted(REGISTRY):
        if other != data["device"]:
            mutated = dict(copy.deepcopy(data), device=other)
            cases.append(Case(f"{label}: device {other}", "", mutated,
                              Mutation("other device", other, True, (f"but device is {other}",))))
    return cases


@functools.lru_cache(maxsize=1)
def generate(seed):
    """Every case, in a fixed order for the seed (each test copies a case's data before use)."""
    rng = random.Random(seed)
    all_variants = variants()
    cases = []
    for device in sorted(REGISTRY):
        mine = [(label, data) for label, dev, data in all_variants if dev == device]
        for leaf in leaves(REGISTRY[device].schema):
            if leaf.path == ("device",):
                continue
            base = _base_for(leaf, mine, rng)
            assert base is not None, f"{device}: no problem file holds {_dotted(leaf.path)}'s block"
            cases += value_cases(leaf, base, rng)
        for label, data in mine:
            cases += key_cases(label, data, REGISTRY[device].schema, rng)
    for label, _, data in all_variants[:len(SHIPPED)]:
        cases += device_cases(label, data)
    return cases


# ----------------------------------------------------------------------------- running a case


def outcome(case, message):
    """(how the case ended, what is wrong with it or None)."""
    m = case.mutation
    if message is None:
        return "accepted", ("accepted, must be refused" if m.refuse else None)
    if "\n" in message:
        return "refused", f"the message has {message.count(chr(10)) + 1} lines: {message!r}"
    if not m.refuse:
        if "Input should" in message or "unknown key" in message or "Field required" in message:
            return "refused", f"an in-range value refused by a type or range check: {message}"
        return "cross-check", None
    if case.key and case.key not in message:
        return "refused", f"the message does not name {case.key}: {message}"
    if m.reason and not any(word in message for word in m.reason):
        return "refused", f"the message says none of {m.reason}: {message}"
    return "refused", None


def validate(data, source):
    """The ConfigError's message, or None; a warning is an error here."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            parse_config(data, source)
        except ConfigError as err:
            return str(err)
    return None


def test_generated_bad_inputs_are_refused_in_one_line_and_good_ones_pass(record_property):
    cases = generate(SEED)
    ends, problems = Counter(), []
    for i, case in enumerate(cases):
        message = validate(copy.deepcopy(case.data), "fuzz.yaml")
        end, problem = outcome(case, message)
        ends[f"{end} ({'must refuse' if case.mutation.refuse else 'in range'})"] += 1
        if problem is not None:
            problems.append(f"case {i} (seed {SEED}) {case.label}: {problem}")
    print(f"\n{len(cases)} generated cases: " + ", ".join(f"{n} {end}" for end, n in sorted(ends.items())))
    record_property("cases", len(cases))
    for end, n in ends.items():
        record_property(end, n)
    assert len(cases) >= FLOOR
    assert not problems, f"{len(problems)} of {len(cases)} cases went wrong:\n" + "\n".join(problems[:30])


def _as_file(case):
    """Cases a file can hold as they are: no file names (load_config resolves those)."""
    text = repr(case.data)
    return "rao_file" not in text and "mesh" not in text


def test_a_sample_as_files_gives_the_same_messages(tmp_path):
    rng = random.Random(SEED + 1)
    cases = rng.sample([c for c in generate(SEED) if _as_file(c)], FILE_CASES)
    for i, case in enumerate(cases):
        path = tmp_path / f"case{i}.yaml"
        path.write_text(yaml.safe_dump(case.data, sort_keys=False))
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            try:
                load_config(path)
                from_file = None
            except ConfigError as err:
                from_file = str(err).replace(str(path), "fuzz.yaml", 1)
        assert from_file == validate(copy.deepcopy(case.data), "fuzz.yaml"), f"case {i} (seed {SEED}): {case.label}"


@pytest.mark.parametrize("problem", SHIPPED, ids=lambda p: p.name)
def test_shipped_files_pass(problem):
    assert load_config(problem).device == read_problem_text(problem)["device"]


def test_the_bases_with_added_blocks_pass():
    for label, _, data in variants():
        assert valid(data), label


CLI_CASES = 60                  # the sample run through ``ocp validate`` in this process
CONSOLE_CASES = 4               # and through the installed console script


def _refused_sample(seed, n):
    rng = random.Random(seed)
    return rng.sample([c for c in generate(SEED) if _as_file(c) and c.mutation.refuse], n)


def test_a_sample_through_ocp_validate_is_one_line_exit_2(tmp_path, capsys):
    from offshore_ocp.cli import main
    for i, case in enumerate(_refused_sample(SEED + 2, CLI_CASES)):
        path = tmp_path / f"case{i}.yaml"
        path.write_text(yaml.safe_dump(case.data, sort_keys=False))
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            code = main(["validate", str(path)])
        out, err = capsys.readouterr()
        expected = validate(copy.deepcopy(case.data), "fuzz.yaml").replace("fuzz.yaml", str(path), 1)
        assert (code, out, err) == (2, "", f"error: {expected}\n"), f"case {i} (seed {SEED}): {case.label}"


@pytest.mark.slow
def test_a_sample_through_the_console_script(tmp_path):
    import subprocess
    import sys
    # the script installed with the interpreter that runs the tests (PATH may not hold its folder)
    ocp = Path(sys.executable).with_name("ocp")
    assert ocp.exists(), f"the ocp console script is not installed beside {sys.executable}"
    for i, case in enumerate(_refused_sample(SEED + 3, CONSOLE_CASES)):
        path = tmp_path / f"case{i}.yaml"
        path.write_text(yaml.safe_dump(case.data, sort_keys=False))
        run = subprocess.run([ocp, "validate", str(path)], capture_output=True, text=True, timeout=120)
        assert run.returncode == 2 and run.stdout == "", case.label
        assert len(run.stderr.splitlines()) == 1 and "Traceback" not in run.stderr, case.label

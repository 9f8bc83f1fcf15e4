"""The key reference of problem files, written from the schemas.

Every device of the registry is walked field by field: one Markdown table per block
(``aframe.load``, ``solver.ipopt``, ...) with each key's dotted path, type, default,
valid range, description (with its unit) and, where the description says so, what null
means (the part after ``; null: ``). A default is the one a file gets when it leaves the
key out, so a block whose parent sets other defaults (``solver.nelder_mead.spline``)
shows the parent's. A table that is the same in several devices is listed once under
*Shared keys*. A field whose description starts with "not used" is listed, but its
block is not expanded (the device refuses it in any form).

    python -m offshore_ocp.io.reference --write docs/problem-file-keys.md
    python -m offshore_ocp.io.reference --check docs/problem-file-keys.md

The output depends on the schemas only (declaration order, no dates), so ``--check``
can tell a stale page.
"""
import argparse
import re
import sys
import types
import typing
from dataclasses import dataclass
from pathlib import Path

import annotated_types
from pydantic import BaseModel
from pydantic.fields import FieldInfo

from ..devices import REGISTRY

DEFAULT_PATH = "docs/problem-file-keys.md"
COMMAND = "python -m offshore_ocp.io.reference --write"
NULL_MARK = "; null: "
UNUSED_MARK = "not used"
REQUIRED = object()


@dataclass(frozen=True)
class Row:
    key: str
    type: str
    default: str
    range: str
    description: str
    null: str


@dataclass(frozen=True)
class Table:
    path: str               # the block's dotted path; "" for the file's top level
    purpose: str            # the block's model docstring
    rows: tuple[Row, ...]
    parent: str | None      # the enclosing table's path; None for the top level


# ----------------------------------------------------------------------------- walking the schema


def _optional(annotation):
    """(the annotation without None, whether None is allowed)."""
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(annotation) if a is not type(None)]
        if len(args) == 1 < len(typing.get_args(annotation)):
            return args[0], True
    return annotation, False


def _is_model(t):
    return isinstance(t, type) and issubclass(t, BaseModel)


def _block(annotation):
    """(the block model, the suffix its keys take: "" one block, "[]" a list of them,
    ".<name>" a mapping of names the user chooses to them) of a field, or (None, "")."""
    inner, _ = _optional(annotation)
    if _is_model(inner):
        return inner, ""
    if typing.get_origin(inner) is list and _is_model(typing.get_args(inner)[0]):
        return typing.get_args(inner)[0], "[]"
    if typing.get_origin(inner) is dict and _is_model(typing.get_args(inner)[1]):
        return typing.get_args(inner)[1], ".<name>"
    return None, ""


# what a user writes for each scalar type (schema/numbers.py: a number is finite, never a bool)
SCALAR_NAMES = {float: "number", int: "integer", bool: "true/false", str: "text"}


def _base(annotation):
    """(the type under an Annotated, its metadata); (annotation, ()) for any other."""
    if typing.get_origin(annotation) is typing.Annotated:
        base, *metadata = typing.get_args(annotation)
        return base, tuple(metadata)
    return annotation, ()


def _type_name(annotation):
    inner, nullable = _optional(annotation)
    inner = _base(inner)[0]
    origin, args = typing.get_origin(inner), typing.get_args(inner)
    if inner in SCALAR_NAMES:
        name = SCALAR_NAMES[inner]
    elif _is_model(inner):
        name = "block"
    elif origin is typing.Literal:
        name = " | ".join(str(a) for a in args)
    elif origin is tuple:
        name = "[" + ", ".join(_type_name(a) for a in args) + "]"
    elif origin is list:
        name = "list of " + ("blocks" if _is_model(args[0]) else _type_name(args[0]))
    elif origin is dict:
        name = "name -> " + ("block" if _is_model(args[1]) else _type_name(args[1]))
    elif isinstance(inner, type):
        name = inner.__name__
    else:
        name = str(inner)
    return f"{name} or null" if nullable else name


def _number(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if v == 0 or 1e-3 <= abs(v) < 1e5:
        return repr(v)
    mantissa, exponent = f"{v:.12e}".split("e")
    return f"{mantissa.rstrip('0').rstrip('.')}e{int(exponent)}"


def _value(v):
    if v is None:
        return "null"
    if isinstance(v, str):
        return v if v else '""'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, (int, float)):
        return _number(v)
    return str(v)


def _constraints(metadata):
    """The annotated_types constraints in ``metadata``, those a ``Field(...)`` in it holds too."""
    for m in metadata:
        if isinstance(m, FieldInfo):
            yield from m.metadata
        else:
            yield m


def _item_interval(annotation):
    """The interval of a tuple's or list's items ("each in [a, b]", or one per item of a tuple
    joined by x), "" when they have none."""
    inner = _base(_optional(annotation)[0])[0]
    if typing.get_origin(inner) not in (tuple, list):
        return ""
    items = [_interval(_constraints(_base(a)[1])) for a in typing.get_args(inner)]
    if not any(items):
        return ""
    if len(set(items)) == 1:
        return f"each in {items[0]}" if items[0][0] in "[(" else f"each {items[0]}"
    return " x ".join(i or "any" for i in items)


def _interval(constraints):
    """'[a, b]', '(a, b]', '> a', '<= b' ... of gt/ge/lt/le constraints, or ""."""
    low = high = ""
    for m in constraints:
        if isinstance(m, annotated_types.Gt):
            low = f"> {_number(m.gt)}"
        elif isinstance(m, annotated_types.Ge):
            low = f">= {_number(m.ge)}"
        elif isinstance(m, annotated_types.Lt):
            high = f"< {_number(m.lt)}"
        elif isinstance(m, annotated_types.Le):
            high = f"<= {_number(m.le)}"
    if low and high:
        return ("(" if low[1] == " " else "[") + low.split()[1] + ", " + high.split()[1] + \
            (")" if high[1] == " " else "]")
    return low or high


def _range(field: FieldInfo):
    parts = [p for p in (_interval(field.metadata), _item_interval(field.annotation)) if p]
    for m in field.metadata:
        if isinstance(m, annotated_types.MinLen):
            parts.append(f"at least {m.min_length} item{'s' if m.min_length != 1 else ''}")
        elif isinstance(m, annotated_types.MaxLen):
            parts.append(f"at most {m.max_length} item{'s' if m.max_length != 1 else ''}")
    return "; ".join(parts)


def _purpose(model):
    """The model's docstring on one line, reST literals as Markdown's."""
    doc = " ".join((model.__doc__ or "").split())
    return re.sub(r"``(.+?)``", r"`\1`", doc)


def _walk(model, path, defaults, parent, out):
    """Append the tables of ``model`` (at dotted ``path``) and of its blocks to ``out``;
    ``defaults`` is the parent's default instance of this block, or None."""
    rows, children = [], []
    for name, field in model.model_fields.items():
        key = f"{path}.{name}" if path else name
        if defaults is not None:
            value = getattr(defaults, name)
        else:
            value = REQUIRED if field.is_required() else field.default
        if value is REQUIRED:
            shown = "(required)"
        elif isinstance(value, BaseModel):
            shown = ""          # its own table has the defaults
        else:
            shown = f"`{_value(value)}`"
        text = field.description or ""
        description, _, null = text.partition(NULL_MARK)
        rows.append(Row(key, _type_name(field.annotation), shown, _range(field), description, null))
        block, suffix = _block(field.annotation)
        if block is not None and not text.startswith(UNUSED_MARK):
            children.append((block, key + suffix, value if isinstance(value, BaseModel) else None))
    out.append(Table(path, _purpose(model), tuple(rows), parent))
    for block, key, value in children:
        _walk(block, key, value, path, out)
    return out


def device_tables(schema) -> list[Table]:
    """The tables of one problem-file schema, its top level first, then depth first."""
    return _walk(schema, "", None, None, [])


def leaf_fields(schema):
    """(dotted key, FieldInfo) of every field of the schema that is not a block."""
    def walk(model, path):
        for name, field in model.model_fields.items():
            key = f"{path}.{name}" if path else name
            block, suffix = _block(field.annotation)
            if block is None:
                yield key, field
            else:
                yield from walk(block, key + suffix)
    yield from walk(schema, "")


# ----------------------------------------------------------------------------- Markdown


def _cell(text):
    return text.replace("|", "\\|")


def _slug(heading):
    """GitHub's anchor of a heading."""
    text = re.sub(r"[^\w\- ]", "", heading.lower())
    return text.replace(" ", "-")


def _heading(device, path):
    return f"{device}: `{path}`" if path else f"{device}: top-level keys"


def _render_table(lines, heading, table, note=""):
    lines += [f"### {heading}", ""]
    if table.purpose or note:
        lines += [" ".join(p for p in (table.purpose, note) if p), ""]
    lines += ["| key | type | default | range | description | null means |",
              "| --- | --- | --- | --- | --- | --- |"]
    for r in table.rows:
        lines.append("| " + " | ".join(_cell(c) for c in (
            f"`{r.key}`", r.type, r.default, r.range, r.description, r.null)) + " |")
    lines.append("")


def reference() -> str:
    """The whole Markdown page."""
    devices = sorted(REGISTRY)
    tables = {name: device_tables(REGISTRY[name].schema) for name in devices}
    users = {}
    for name in devices:
        for t in tables[name]:
            users.setdefault(t, []).append(name)
    shared = [t for t in dict.fromkeys(t for name in devices for t in tables[name]) if len(users[t]) > 1]
    shared_set = set(shared)

    lines = ["# Problem-file keys", "",
             f"Generated from the schemas by `{COMMAND} {DEFAULT_PATH}`; do not edit by hand "
             f"(`--check` tells whether this page is stale).", "",
             "SI units and radians; a key in degrees ends in `_deg`. A key left out takes its default; "
             "`(required)` has none. A range is inclusive where it says `>=`, `<=`, `[` or `]`. "
             "Null switches something off or picks another source, as the last column says. "
             "Unknown keys are refused.", "",
             "A *number* is an integer or a decimal (`500`, `0.5`, `5.0e8`), finite: `.nan` and `.inf` are "
             "refused everywhere (null is how a key says none). An *integer* is written without a decimal "
             "point. Neither is `true`/`false`. A range is what is physically sensible: a value outside it is "
             "taken for a typo ([problem-files.md](problem-files.md#limits-of-problem-files)).", "",
             "Devices: " + ", ".join(f"[{name}](#{_slug(name)})" for name in devices)
             + ("; [shared keys](#shared-keys)" if shared else "") + ".", ""]
    for name in devices:
        lines += [f"## {name}", ""]
        by_path = {t.path: t for t in tables[name]}
        for t in tables[name]:
            if t in shared_set:
                parent = by_path.get(t.parent)
                if parent is None or parent not in shared_set:
                    heading = _heading("shared", t.path)
                    inner = " and the blocks in it" if any(c.parent == t.path for c in tables[name]) else ""
                    lines += [f"`{t.path}`{inner}: see [{heading}](#{_slug(heading)}).", ""]
                continue
            _render_table(lines, _heading(name, t.path), t)
    if shared:
        lines += ["## Shared keys", "", "Blocks that are the same in several devices.", ""]
        for t in shared:
            _render_table(lines, _heading("shared", t.path), t, f"Used by {', '.join(users[t])}.")
    return "\n".join(lines).rstrip("\n") + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m offshore_ocp.io.reference",
                                     description="Write or check the problem-file key reference.")
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--write", nargs="?", const=DEFAULT_PATH, metavar="PATH",
                       help=f"write the page (default {DEFAULT_PATH})")
    group.add_argument("--check", nargs="?", const=DEFAULT_PATH, metavar="PATH",
                       help="exit 1 if the page differs from what --write would write")
    args = parser.parse_args(argv)
    text = reference()
    if args.write:
        path = Path(args.write)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        return 0
    if args.check:
        path = Path(args.check)
        if not path.is_file() or path.read_text() != text:
            state = "is stale" if path.is_file() else "does not exist"
            print(f"{path} {state}: run {COMMAND} {path}", file=sys.stderr)
            return 1
        return 0
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

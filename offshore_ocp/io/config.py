"""YAML problem files: schema, units and loading.

Every number a user can set is a field of the schema (``schema/`` for the shared pieces,
``devices/<device>/schema.py`` for each device's, picked through the device registry) with
its unit, its default and its valid range.
SI units and radians inside; a key in degrees ends in ``_deg`` and is converted on load.
A bad file raises :class:`ConfigError` with one line naming the key path and the reason.
"""
import difflib
import types
import typing
from pathlib import Path

from pydantic import BaseModel, ValidationError

from ..devices import REGISTRY
from ..schema.numbers import describe
from .problem_text import ProblemTextError, read_problem_text

# how alike a misspelt key and a key of its block are for "did you mean" (difflib's ratio)
SUGGESTION_CUTOFF = 0.6


class ConfigError(ValueError):
    """A problem file that cannot be used; the message is one line: 'key.path: reason'."""


def _format(err: ValidationError, device=None) -> str:
    """The one error of ``err`` most useful to the user, as 'key.path: reason'."""
    errors = err.errors()
    schema = REGISTRY[device].schema if device in REGISTRY else None
    missing = {tuple(e["loc"]) for e in errors if e["type"] == "missing"}
    e = _most_useful(errors, missing, device)
    loc = ".".join(str(p) for p in e["loc"])
    msg = e["msg"].removeprefix("Value error, ")
    if e["type"] == "extra_forbidden":
        msg = _unknown_key(e["loc"], schema, device, missing)
    # a model validator names its key first ("delay_s: ..."): join it to the path
    head, sep, rest = msg.partition(": ")
    if loc and sep and head.replace("_", "").replace(".", "").isalnum() and " " not in head:
        return f"{loc}.{head}: {rest}"
    return f"{loc}: {msg}" if loc else msg


def _most_useful(errors, missing, device):
    """A block of another device (the file's device is wrong, or the block is), else an unknown
    key that is a required key misspelt (pydantic reports the required key missing first), else
    the first error."""
    unknown = [e for e in errors if e["type"] == "extra_forbidden"]
    for e in unknown:
        if len(e["loc"]) == 1 and _owners(e["loc"][0], device):
            return e
    for e in unknown:
        if _close(e["loc"][-1], _missing_beside(e["loc"], missing)) is not None:
            return e
    return errors[0]


def _missing_beside(loc, missing):
    """The required keys missing from the block the key at ``loc`` is in."""
    return [m[-1] for m in missing if m[:-1] == tuple(loc[:-1]) and isinstance(m[-1], str)]


def _close(key, candidates):
    """The candidate most like ``key`` (difflib), or None."""
    if not isinstance(key, str):
        return None
    close = difflib.get_close_matches(key, candidates, n=1, cutoff=SUGGESTION_CUTOFF)
    return close[0] if close else None


def _owners(key, device):
    """The other devices whose files have the top-level ``key``."""
    return [name for name, entry in REGISTRY.items()
            if name != device and key in entry.schema.model_fields]


def _unknown_key(loc, schema, device, missing):
    owners = _owners(loc[0], device) if len(loc) == 1 else []
    if owners and device is not None:
        field = REGISTRY[owners[0]].schema.model_fields[loc[0]]
        kind = "block" if _block_of(field.annotation)[0] is not None else "key"
        return f"a {kind} of device {' and '.join(owners)}, but device is {device}"
    guess = _close(loc[-1], _missing_beside(loc, missing))
    if guess is None and schema is not None:
        model = _model_at(schema, loc[:-1])
        guess = _close(loc[-1], list(model.model_fields)) if model is not None else None
    return f"unknown key (did you mean {guess}?)" if guess is not None else "unknown key"


def _model_at(model, path):
    """The block model at ``path`` (keys, and the index or name of an item of a list or a
    mapping of blocks) under ``model``, or None where the path leaves the blocks."""
    item = False                # the next part picks an item of a list or a mapping
    for part in path:
        if item:
            item = False
            continue
        field = model.model_fields.get(part) if isinstance(part, str) else None
        if field is None:
            return None
        model, item = _block_of(field.annotation)
        if model is None:
            return None
    return None if item else model


def _block_of(annotation):
    """(the block model of a field's annotation, whether the field holds a list or a mapping
    of them), or (None, False)."""
    args = typing.get_args(annotation)
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        blocks = [b for b in map(_block_of, args) if b[0] is not None]
        return blocks[0] if len(blocks) == 1 else (None, False)
    if typing.get_origin(annotation) in (list, dict):
        return _block_of(args[-1])[0], True
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation, False
    return None, False


def parse_config(data, source="<dict>"):
    """The validated problem (an AFrameProblem, JibCraneProblem, ...) for a dict."""
    if not isinstance(data, dict):
        what = "nothing (an empty file)" if data is None else describe(data)
        raise ConfigError(f"{source}: the file must hold a mapping of keys, not {what}")
    device = data.get("device")
    if device is None:
        near = _close("device", [k for k in data if isinstance(k, str)])
        if near is not None:
            raise ConfigError(f"{source}: {near}: unknown key (did you mean device?)")
        raise ConfigError(f"{source}: device: required, one of {', '.join(REGISTRY)}")
    if not isinstance(device, str) or device not in REGISTRY:
        raise ConfigError(f"{source}: device: {device!r} is not one of {', '.join(REGISTRY)}")
    try:
        cfg = REGISTRY[device].schema.model_validate(data)
    except ValidationError as err:
        raise ConfigError(f"{source}: {_format(err, device)}") from None
    return cfg


def load_config(path):
    """Read and validate a YAML problem file (problem_text.py: its size, encoding and YAML)."""
    path = Path(path)
    try:
        data = read_problem_text(path)
    except ProblemTextError as err:
        raise ConfigError(f"{path}: {err}") from None
    _resolve_rao_file(data, path)
    return parse_config(data, str(path))


def _resolve_rao_file(data, path):
    """A relative RAO file or hull mesh (``vessel.sea_state.rao_file``, ``vessel.hull.mesh``, the
    reel's ``vessel_swaying.sea.rao_file`` and ``.hull.mesh``) is relative to the problem file;
    it must exist."""
    for keys in (("vessel", "sea_state", "rao_file"), ("vessel", "hull", "mesh"),
                 ("vessel_swaying", "sea", "rao_file"), ("vessel_swaying", "sea", "hull", "mesh")):
        block = data
        for key in keys[:-1]:
            block = block.get(key) if isinstance(block, dict) else None
        if isinstance(block, dict) and isinstance(block.get(keys[-1]), str):
            file = Path(block[keys[-1]])
            if not file.is_absolute():
                file = path.parent / file
            if not file.is_file():
                raise ConfigError(f"{path}: {'.'.join(keys)}: no such file {file}")
            block[keys[-1]] = str(file)


def load_windows_file(path):
    """A file of a fixed-limit ``windows`` block and no device (``schema/windows.py``'s
    WindowsFile), or None when the file names a device (read it with :func:`load_config`)."""
    from ..schema.windows import WindowsFile
    path = Path(path)
    try:
        data = read_problem_text(path)
    except ProblemTextError as err:
        raise ConfigError(f"{path}: {err}") from None
    if not isinstance(data, dict) or "device" in data or "windows" not in data:
        return None
    try:
        return WindowsFile.model_validate(data)
    except ValidationError as err:
        raise ConfigError(f"{path}: {_format(err)}") from None

"""YAML problem files: schema, units and loading.

Every number a user can set is a field of the schema (``schema/`` for the shared pieces,
``devices/<device>/schema.py`` for each device's, picked through the device registry) with
its unit, its default and its valid range.
SI units and radians inside; a key in degrees ends in ``_deg`` and is converted on load.
A bad file raises :class:`ConfigError` with one line naming the key path and the reason.
"""
from pathlib import Path

import yaml
from pydantic import ValidationError

from ..devices import REGISTRY


class ConfigError(ValueError):
    """A problem file that cannot be used; the message is one line: 'key.path: reason'."""


def _format(err: ValidationError) -> str:
    e = err.errors()[0]
    loc = ".".join(str(p) for p in e["loc"])
    msg = e["msg"].removeprefix("Value error, ")
    if e["type"] == "extra_forbidden":
        msg = "unknown key"
    # a model validator names its key first ("delay_s: ..."): join it to the path
    head, sep, rest = msg.partition(": ")
    if loc and sep and head.replace("_", "").replace(".", "").isalnum() and " " not in head:
        return f"{loc}.{head}: {rest}"
    return f"{loc}: {msg}" if loc else msg


def parse_config(data, source="<dict>"):
    """The validated problem (an AFrameProblem, JibCraneProblem, ...) for a dict."""
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: the file must hold a mapping of keys, not {type(data).__name__}")
    device = data.get("device")
    if device is None:
        raise ConfigError(f"{source}: device: required, one of {', '.join(REGISTRY)}")
    if not isinstance(device, str) or device not in REGISTRY:
        raise ConfigError(f"{source}: device: {device!r} is not one of {', '.join(REGISTRY)}")
    try:
        cfg = REGISTRY[device].schema.model_validate(data)
    except ValidationError as err:
        raise ConfigError(f"{source}: {_format(err)}") from None
    return cfg


def load_config(path):
    """Read and validate a YAML problem file."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: no such problem file")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        raise ConfigError(f"{path}: not valid YAML{where}") from None
    _resolve_rao_file(data, path)
    return parse_config(data, str(path))


def _resolve_rao_file(data, path):
    """A relative RAO file (``vessel.sea_state.rao_file``, the reel's
    ``vessel_swaying.sea.rao_file``) is relative to the problem file; it must exist."""
    for outer, inner in (("vessel", "sea_state"), ("vessel_swaying", "sea")):
        block = data.get(outer) if isinstance(data, dict) else None
        sea = block.get(inner) if isinstance(block, dict) else None
        if isinstance(sea, dict) and isinstance(sea.get("rao_file"), str):
            rao = Path(sea["rao_file"])
            if not rao.is_absolute():
                rao = path.parent / rao
            if not rao.is_file():
                raise ConfigError(f"{path}: {outer}.{inner}.rao_file: no such file {rao}")
            sea["rao_file"] = str(rao)

"""Reading a problem file's text: its bytes, their encoding and the YAML in them.

A problem file is a few kilobytes of UTF-8 YAML. What is not is refused with one line before
it costs anything: a file past :data:`MAX_BYTES` without reading it all, an image or an
archive by its first bytes, another encoding by its byte-order mark or its first bad byte,
and YAML whose aliases would expand past :data:`MAX_NODES` values ("billion laughs": a few
lines whose aliases nest a billion values) while it is being composed, before anything is
built from it. A key given twice in a block is refused too: YAML keeps the last one silently.

Numbers with an exponent and no dot (``5.0265e8``) are numbers here, as in YAML 1.2; PyYAML,
a YAML 1.1 reader, takes them as text.
"""
import os
import re
import stat

import yaml

from ..schema.numbers import EXPONENT_FORM

MAX_BYTES = 4 * 1024 * 1024
MAX_NODES = 10_000
MAX_DEPTH = 50

# first bytes of the files most often given by mistake (none of them starts a YAML text)
MAGIC = (
    (b"\x89PNG\r\n\x1a\n", "a binary file (PNG image)"),
    (b"\xff\xd8\xff", "a binary file (JPEG image)"),
    (b"GIF87a", "a binary file (GIF image)"),
    (b"GIF89a", "a binary file (GIF image)"),
    (b"%PDF-", "a binary file (PDF document)"),
    (b"\x1f\x8b", "a gzip file: decompress it first"),
    *((b"BZh%d1AY&SY" % level, "a bzip2 file: decompress it first") for level in range(1, 10)),
    (b"\xfd7zXZ\x00", "an xz file: decompress it first"),
    (b"\x28\xb5\x2f\xfd", "a zstd file: decompress it first"),
    (b"PK\x03\x04", "a zip archive (or an Office document)"),
    (b"7z\xbc\xaf\x27\x1c", "a 7-zip archive"),
    (b"\x7fELF", "a binary file (an executable)"),
    (b"\x89HDF\r\n\x1a\n", "a binary file (HDF5 or netCDF-4 data)"),
    (b"CDF\x01", "a binary file (netCDF data)"),
    (b"CDF\x02", "a binary file (netCDF data)"),
    (b"\x93NUMPY", "a binary file (NumPy array)"),
)
BOMS = (
    (b"\xff\xfe\x00\x00", "a UTF-32 file: save it as UTF-8"),
    (b"\x00\x00\xfe\xff", "a UTF-32 file: save it as UTF-8"),
    (b"\xff\xfe", "a UTF-16 file: save it as UTF-8"),
    (b"\xfe\xff", "a UTF-16 file: save it as UTF-8"),
)
UTF8_BOM = b"\xef\xbb\xbf"
MERGE_TAG = "tag:yaml.org,2002:merge"


class ProblemTextError(ValueError):
    """Why a file's text is no problem file; one line, without the file's name."""


def read_problem_text(path):
    """The YAML document of the file at ``path`` (a dict for a problem file), or ProblemTextError."""
    return load_yaml(decode(read_bytes(path)))


# ----------------------------------------------------------------------------- bytes


def read_bytes(path):
    """The file's bytes, at most MAX_BYTES of them; every OSError as one line."""
    try:
        with open(path, "rb") as f:
            info = os.fstat(f.fileno())
            if stat.S_ISREG(info.st_mode) and info.st_size > MAX_BYTES:
                raise ProblemTextError(_too_large(info.st_size))
            data = f.read(MAX_BYTES + 1)       # a pipe or a device tells no size
    except FileNotFoundError:
        raise ProblemTextError("no such problem file") from None
    except IsADirectoryError:
        raise ProblemTextError("a directory, not a problem file") from None
    except OSError as err:
        raise ProblemTextError(f"cannot read it: {err.strerror or err}") from None
    if len(data) > MAX_BYTES:
        raise ProblemTextError(_too_large(None))
    return data


def _too_large(size):
    shown = f" ({size / 1e6:.1f} MB)" if size is not None else ""
    return f"larger than {MAX_BYTES // (1024 * 1024)} MB{shown}: not a problem file"


# ----------------------------------------------------------------------------- encoding


def decode(data):
    """The text of ``data``: UTF-8, a UTF-8 byte-order mark dropped."""
    for head, what in BOMS + MAGIC:
        if data.startswith(head):
            raise ProblemTextError(what)
    data = data.removeprefix(UTF8_BOM)
    if b"\x00" in data:
        raise ProblemTextError(_what_has_nul(data))
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as err:
        line = data.count(b"\n", 0, err.start) + 1
        raise ProblemTextError(f"not UTF-8 text (byte 0x{data[err.start]:02x} at line {line}): "
                               f"save it as UTF-8") from None


def _what_has_nul(data):
    """UTF-16 without a byte-order mark has a NUL in every other byte of ASCII text."""
    head = data[:512]
    if head[1::2].count(0) > 0.4 * len(head[1::2]) or head[0::2].count(0) > 0.4 * len(head[0::2]):
        return "a UTF-16 file: save it as UTF-8"
    line = data.count(b"\n", 0, data.index(b"\x00")) + 1
    return f"a binary file (a NUL byte at line {line})"


# ----------------------------------------------------------------------------- YAML


# an implicit resolver matches at the start only
EXPONENT_FLOAT = re.compile(f"^(?:{EXPONENT_FORM.pattern})$")


class ProblemLoader(yaml.SafeLoader):
    """PyYAML's safe loader that counts the values it composes (an alias counts what it
    expands to), refuses deep nesting and a key given twice in a block."""

    def __init__(self, stream):
        super().__init__(stream)
        self._nodes = 0
        self._depth = 0
        self._sizes = {}        # id(node) -> values in it, aliases expanded

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            self._count_alias(self.peek_event())
            return super().compose_node(parent, index)
        self._depth += 1
        if self._depth > MAX_DEPTH:
            raise ProblemTextError(f"line {self.peek_event().start_mark.line + 1}: nested more than "
                                   f"{MAX_DEPTH} levels deep: not a problem file")
        before = self._nodes
        node = super().compose_node(parent, index)
        self._depth -= 1
        self._count(1, node.start_mark.line + 1, "")
        self._sizes[id(node)] = self._nodes - before
        return node

    def _count_alias(self, event):
        target = self.anchors.get(event.anchor)
        if target is None:
            return              # the composer refuses the undefined alias
        size = self._sizes.get(id(target))
        line = event.start_mark.line + 1
        if size is None:
            raise ProblemTextError(f"line {line}: the alias *{event.anchor} is inside the block it names")
        self._count(size, line, f" (the alias *{event.anchor} holds {size})")

    def _count(self, n, line, why):
        self._nodes += n
        if self._nodes > MAX_NODES:
            raise ProblemTextError(f"line {line}: more than {MAX_NODES} values, aliases expanded{why}: "
                                   f"not a problem file")

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            _no_duplicate_keys(self, node)
        return super().construct_mapping(node, deep=deep)


ProblemLoader.add_implicit_resolver("tag:yaml.org,2002:float", EXPONENT_FLOAT, list("-+0123456789."))


def _no_duplicate_keys(loader, node):
    seen = set()
    for key_node, _ in node.value:
        if key_node.tag == MERGE_TAG:
            continue            # a merged block's keys may be overridden
        key = loader.construct_object(key_node, deep=True)
        try:
            duplicate = key in seen
            seen.add(key)
        except TypeError:
            continue            # an unhashable key: the constructor refuses it
        if duplicate:
            raise ProblemTextError(f"line {key_node.start_mark.line + 1}: duplicate key {key}")


def load_yaml(text):
    """The one YAML document in ``text``; ProblemTextError naming the line of what is wrong."""
    loader = ProblemLoader(text)
    try:
        return loader.get_single_data()
    except yaml.MarkedYAMLError as err:
        mark = err.problem_mark or err.context_mark
        where = f" at line {mark.line + 1}" if mark is not None else ""
        reason = f": {err.problem}" if err.problem else ""
        raise ProblemTextError(f"not valid YAML{where}{reason}") from None
    except yaml.YAMLError as err:
        raise ProblemTextError(f"not valid YAML: {' '.join(str(err).split())}") from None
    finally:
        loader.dispose()

"""Reading a problem file's text: its bytes, their encoding and the YAML in them.

A problem file is a few kilobytes of UTF-8 YAML. What is not is refused with one line before
it costs anything: by the reader of every input file (:mod:`.input_file`), anything but a
regular file, a file past :data:`MAX_BYTES` without reading it all, an image or an archive by
its first bytes, another encoding by its byte-order mark or its first bad byte; here,
a control character the YAML reader refuses (its line and column named),
and YAML whose aliases would expand past :data:`MAX_NODES` values ("billion laughs": a few
lines whose aliases nest a billion values) while it is being composed, before anything is
built from it. A key given twice in a block is refused too: YAML keeps the last one silently.

Numbers with an exponent and no dot (``5.0265e8``) are numbers here, as in YAML 1.2; PyYAML,
a YAML 1.1 reader, takes them as text.
"""
import re

import yaml

from ..input_file import InputFileError, decode_text, read_input_bytes
from ..schema.numbers import EXPONENT_FORM

MAX_BYTES = 4 * 1024 * 1024
MAX_NODES = 10_000
MAX_DEPTH = 50

MERGE_TAG = "tag:yaml.org,2002:merge"
# YAML types no key of a problem file holds, refused where they are written (pydantic would
# take a set's items, in no order, as a vector's, and the bytes of !!binary as a text)
FOREIGN_TAGS = {"tag:yaml.org,2002:set": "a set (!!set) has no order: write a list [x, y, z]",
                "tag:yaml.org,2002:omap": "an ordered map (!!omap): write a block of keys",
                "tag:yaml.org,2002:pairs": "a list of pairs (!!pairs): write a block of keys",
                "tag:yaml.org,2002:binary": "binary data (!!binary): no key of a problem file holds it"}


class ProblemTextError(ValueError):
    """Why a file's text is no problem file; one line, without the file's name."""


def read_problem_text(path):
    """The YAML document of the file at ``path`` (a dict for a problem file), or ProblemTextError."""
    return load_yaml(decode(read_bytes(path)))


# ----------------------------------------------------------------------------- bytes and encoding


def read_bytes(path):
    """The file's bytes (a regular file of at most MAX_BYTES); every OSError as one line."""
    try:
        return read_input_bytes(path, limit=MAX_BYTES, what="problem file")
    except InputFileError as err:
        raise ProblemTextError(err.reason) from None


def decode(data):
    """The text of ``data``: UTF-8, a UTF-8 byte-order mark dropped."""
    try:
        return decode_text(data)
    except ValueError as err:
        raise ProblemTextError(str(err)) from None


# ----------------------------------------------------------------------------- YAML


#: the longest integer read; Python refuses to convert one past 4300 digits, and no count
#: of a problem file needs more than a few
MAX_INTEGER_DIGITS = 100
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
        if node.tag in FOREIGN_TAGS:
            raise ProblemTextError(f"line {node.start_mark.line + 1}, column {node.start_mark.column + 1}: "
                                   f"{FOREIGN_TAGS[node.tag]}")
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

    def construct_yaml_int(self, node):
        digits = len(node.value)
        if digits > MAX_INTEGER_DIGITS:
            raise ProblemTextError(f"line {node.start_mark.line + 1}, column {node.start_mark.column + 1}: an integer "
                                   f"of {digits} digits (at most {MAX_INTEGER_DIGITS}): not a problem file's number")
        return super().construct_yaml_int(node)

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            _no_duplicate_keys(self, node)
        return super().construct_mapping(node, deep=deep)


ProblemLoader.add_constructor("tag:yaml.org,2002:int", ProblemLoader.construct_yaml_int)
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
    try:
        loader = ProblemLoader(text)        # the reader refuses a control character at once
    except yaml.reader.ReaderError as err:
        raise ProblemTextError(_control_character(text, err)) from None
    try:
        return loader.get_single_data()
    except yaml.reader.ReaderError as err:
        raise ProblemTextError(_control_character(text, err)) from None
    except yaml.MarkedYAMLError as err:
        mark = err.problem_mark or err.context_mark
        where = f" at line {mark.line + 1}" if mark is not None else ""
        reason = f": {err.problem}" if err.problem else ""
        raise ProblemTextError(f"not valid YAML{where}{reason}") from None
    except yaml.YAMLError as err:
        raise ProblemTextError(f"not valid YAML: {' '.join(str(err).split())}") from None
    finally:
        loader.dispose()


def _control_character(text, err):
    """Where the YAML reader found a character YAML does not allow (a BEL, an escape ...)."""
    at = max(0, min(err.position, len(text)))
    line = text.count("\n", 0, at) + 1
    column = at - (text.rfind("\n", 0, at) + 1) + 1
    char = err.character if isinstance(err.character, int) else ord(str(err.character)[:1] or "?")
    return (f"line {line}, column {column}: the control character U+{char:04X}, which YAML does not allow; "
            "remove it")

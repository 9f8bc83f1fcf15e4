"""The problem-file reader (io/problem_text.py through load_config): size, encoding, YAML
aliases, nesting, duplicate keys and OS errors, each refused in one line naming the file."""
import errno
import gzip
import os
import time
from pathlib import Path

import pytest
from conftest import run_cli

from offshore_ocp import input_file
from offshore_ocp.io import problem_text
from offshore_ocp.io.config import ConfigError, load_config
from offshore_ocp.io.problem_text import MAX_BYTES, MAX_DEPTH, MAX_NODES, read_problem_text

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "problems" / "aframe_heave.yaml"
TEXT = SHIPPED.read_text()


def refusal(path):
    """load_config's one-line message for ``path``, the path itself left out."""
    with pytest.raises(ConfigError) as err:
        load_config(path)
    message = str(err.value)
    assert "\n" not in message and message.startswith(f"{path}: "), message
    return message.removeprefix(f"{path}: ")


def written(tmp_path, content, name="problem.yaml"):
    path = tmp_path / name
    if isinstance(content, str):
        content = content.encode()
    path.write_bytes(content)
    return path


def line_of(text, needle, nth=1):
    lines = [i + 1 for i, line in enumerate(text.splitlines()) if line.startswith(needle)]
    return lines[nth - 1]


# ----------------------------------------------------------------------------- encoding


def test_a_utf8_byte_order_mark_is_accepted(tmp_path):
    path = written(tmp_path, b"\xef\xbb\xbf" + TEXT.encode())
    assert load_config(path) == load_config(SHIPPED)


def test_latin1_text_names_the_byte_and_its_line(tmp_path):
    text = TEXT.replace("name: A-frame", "name: A-fr\u00e9me")
    path = written(tmp_path, text.encode("latin-1"))
    assert refusal(path) == f"not UTF-8 text (byte 0xe9 at line {line_of(text, 'name:')}): save it as UTF-8"


@pytest.mark.parametrize("encoding, what", [("utf-16", "UTF-16"), ("utf-16-le", "UTF-16"), ("utf-32", "UTF-32")])
def test_other_unicode_encodings_are_named(tmp_path, encoding, what):
    path = written(tmp_path, TEXT.encode(encoding))
    assert refusal(path) == f"a {what} file: save it as UTF-8"


@pytest.mark.parametrize("content, what", [
    (b"\x89PNG\r\n\x1a\n" + bytes(range(256)), "a binary file (PNG image)"),
    (gzip.compress(TEXT.encode()), "a gzip file: decompress it first"),
    (b"PK\x03\x04" + bytes(64), "a zip archive (or an Office document)"),
    (b"device: aframe\n" + bytes(range(256)) * 8, "a binary file (a NUL byte at line 2)"),
])
def test_binary_files_are_named(tmp_path, content, what):
    assert refusal(written(tmp_path, content)) == what


# ----------------------------------------------------------------------------- size and YAML bombs


def test_a_file_past_the_size_limit_is_refused_without_reading_it(tmp_path):
    path = tmp_path / "huge.yaml"
    with open(path, "wb") as f:
        f.truncate(1 << 30)                     # 1 GiB, sparse: nothing to read if the size is checked
    start = time.perf_counter()
    assert refusal(path) == "larger than 4 MB (1073.7 MB): not a problem file"
    assert time.perf_counter() - start < 0.5


def test_the_size_limit_is_exact(tmp_path, monkeypatch):
    # a smaller limit for the test: PyYAML reads a 4 MB file in seconds
    limit = len(TEXT.encode()) + 1000
    monkeypatch.setattr(problem_text, "MAX_BYTES", limit)
    padding = "#" * (limit - len(TEXT.encode()) - 1) + "\n"
    assert load_config(written(tmp_path, TEXT + padding)) == load_config(SHIPPED)
    assert refusal(written(tmp_path, TEXT + padding + "\n")).startswith("larger than")


def test_billion_laughs_is_refused_in_well_under_a_second(tmp_path):
    lines = ["device: aframe", "a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, 9)]   # 10^9 values
    start = time.perf_counter()
    message = refusal(written(tmp_path, "\n".join(lines) + "\n"))
    assert time.perf_counter() - start < 0.5
    assert f"more than {MAX_NODES} values, aliases expanded (the alias *a" in message


def test_two_million_items_are_refused_quickly(tmp_path):
    path = written(tmp_path, "device: aframe\nx: [" + ",".join(["0"] * 2_000_000) + "]\n")
    assert path.stat().st_size < MAX_BYTES          # the node count refuses it, not the size
    start = time.perf_counter()
    assert f"more than {MAX_NODES} values" in refusal(path)
    assert time.perf_counter() - start < 10         # about 0.5 s: the reader stops at the node limit


def test_an_alias_inside_its_own_block_is_refused(tmp_path):
    assert refusal(written(tmp_path, "device: aframe\nx: &a [1, *a]\n")) == \
        "line 2: the alias *a is inside the block it names"


def test_deep_nesting_is_refused(tmp_path):
    depth = 100_000
    message = refusal(written(tmp_path, "device: aframe\nx: " + "[" * depth + "]" * depth + "\n"))
    assert message == f"line 2: nested more than {MAX_DEPTH} levels deep: not a problem file"


def test_anchors_and_merge_keys_within_the_limits_are_read(tmp_path):
    jib = ROOT / "problems" / "jib_crane_aux.yaml"
    text = jib.read_text().replace("slewing: {stiffness: 2.0e9, damping: 3.9e7}",
                                   "slewing: &spring {stiffness: 2.0e9, damping: 3.9e7}")
    text = text.replace("luffing: {stiffness: 2.0e9, damping: 5.4e7}", "luffing: {<<: *spring, damping: 5.4e7}")
    assert "*spring" in text
    assert load_config(written(tmp_path, text)) == load_config(jib)


def test_numbers_with_an_exponent_are_numbers(tmp_path):
    data = read_problem_text(written(tmp_path, "a: 5.0265e8\nb: 1e-3\nc: -2E+4\nd: '1e5'\ne: 1.0e+5\n"))
    assert data == {"a": 5.0265e8, "b": 1e-3, "c": -2e4, "d": "1e5", "e": 1e5}
    assert all(isinstance(data[k], float) for k in "abce")


# ----------------------------------------------------------------------------- duplicate keys


def test_a_key_given_twice_names_the_second(tmp_path):
    text = TEXT + "horizon_s: 30.0\n"
    assert refusal(written(tmp_path, text)) == f"line {line_of(text, 'horizon_s:', 2)}: duplicate key horizon_s"


def test_a_block_given_twice_names_the_second(tmp_path):
    text = TEXT + "aframe:\n  drum_radius: 1.0\n"
    assert refusal(written(tmp_path, text)) == f"line {line_of(text, 'aframe:', 2)}: duplicate key aframe"


def test_a_key_twice_in_an_inner_block(tmp_path):
    text = TEXT.replace("  drum_radius: 1.0\n", "  drum_radius: 1.0\n  drum_radius: 2.0\n")
    assert refusal(written(tmp_path, text)) == f"line {line_of(text, '  drum_radius:', 2)}: duplicate key drum_radius"


def test_bad_yaml_names_its_line_and_the_problem(tmp_path):
    message = refusal(written(tmp_path, "device: aframe\nhorizon_s: [1, 2\n"))
    assert message.startswith("not valid YAML at line 3: ") and "expected ','" in message


@pytest.mark.parametrize("content, what", [
    ("", "the file must hold a mapping of keys, not nothing (an empty file)"),
    ("- 1\n- 2\n", "the file must hold a mapping of keys, not a list"),
    ("a: 1\n---\nb: 2\n", "not valid YAML at line 2: but found another document"),
])
def test_what_a_file_must_hold(tmp_path, content, what):
    assert refusal(written(tmp_path, content)) == what


# ----------------------------------------------------------------------------- the operating system


def test_a_missing_file_and_a_directory(tmp_path):
    assert refusal(tmp_path / "nope.yaml") == "no such problem file"
    assert refusal(tmp_path) == "a directory, not a problem file"


def test_a_name_too_long(tmp_path):
    assert refusal(tmp_path / ("x" * 300 + ".yaml")).startswith("cannot read it: ")


@pytest.mark.parametrize("code", [errno.EACCES, errno.EIO])
def test_any_os_error_is_one_line(tmp_path, monkeypatch, code):
    def refuse(*args, **kwargs):
        raise OSError(code, os.strerror(code))
    monkeypatch.setattr(input_file.os, "open", refuse)
    path = written(tmp_path, TEXT)
    assert refusal(path) == f"cannot read it: {os.strerror(code)}"


def test_the_cli_gives_the_same_line_and_exit_2(tmp_path, capsys):
    path = written(tmp_path, b"\x89PNG\r\n\x1a\n" + bytes(64), "picture.yaml")
    code, _, err = run_cli(["validate", path], capsys)
    assert code == 2 and err.strip() == f"error: {path}: a binary file (PNG image)"

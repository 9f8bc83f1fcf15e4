"""The reader of every input file (input_file.py) and the readers built on it: scatter
tables, RAO CSV and WAMIT files, trajectories; FIFOs, devices, huge and foreign files refused
in one line naming the file, without reading them."""
import math
import os
import signal
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest

from offshore_ocp.input_file import TABLE_BYTES, InputFileError, read_input_bytes, read_input_text
from offshore_ocp.io.trajectory_file import read_trajectories
from offshore_ocp.motion.rao import COLUMNS, MAX_RAO, RaoTable, load_rao
from offshore_ocp.motion.rao_wamit import read_wamit, write_wamit
from offshore_ocp.operability.scatter import read_scatter

ONE_GIB = 1 << 30


@contextmanager
def no_blocking(seconds=20):
    """Fail instead of hanging when a reader blocks (a FIFO opened for reading does)."""
    def expire(signum, frame):
        raise AssertionError(f"blocked for {seconds} s")
    previous = signal.signal(signal.SIGALRM, expire)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def sparse(path, size=ONE_GIB):
    """A file of ``size`` bytes that holds none (no newline in it either)."""
    with open(path, "wb") as f:
        f.truncate(size)
    return path


# ----------------------------------------------------------------------------- the reader


def test_a_fifo_is_refused_without_being_opened(tmp_path):
    fifo = tmp_path / "pipe.csv"
    os.mkfifo(fifo)
    with no_blocking(), pytest.raises(InputFileError) as err:
        read_input_text(fifo, key="operability.scatter.file")
    assert str(err.value) == f"operability.scatter.file: {fifo}: a FIFO (named pipe), not a regular file: not read"


def test_a_device_is_refused_not_read():
    with no_blocking(), pytest.raises(InputFileError, match=r"^/dev/zero: a character device, not a regular file"):
        read_input_bytes("/dev/zero")


def test_a_sparse_gibibyte_is_refused_by_its_size(tmp_path):
    path = sparse(tmp_path / "huge.csv")
    with pytest.raises(InputFileError) as err:
        read_input_text(path, what="scatter table")
    assert err.value.reason == f"larger than {TABLE_BYTES // 2**20} MB (1073.7 MB): not a scatter table"


def test_the_limit_is_exact_and_a_bom_is_dropped(tmp_path):
    path = tmp_path / "t.csv"
    path.write_bytes(b"\xef\xbb\xbf" + b"a" * 97)
    assert read_input_text(path, limit=100) == "a" * 97
    path.write_bytes(b"a" * 101)
    with pytest.raises(InputFileError, match="larger than 100 bytes"):
        read_input_text(path, limit=100)


@pytest.mark.parametrize("content, reason", [
    (b"\x89PNG\r\n\x1a\n" + bytes(64), "a binary file (PNG image)"),
    (b"hs_m,tp_s\n1,2\n\x00\x00", "a binary file (a NUL byte at line 3)"),
    ("hs_m,tp_s\n1,2\n".encode("utf-16"), "a UTF-16 file: save it as UTF-8"),
    ("hs_m,tp_s\nr\u00e9,2\n".encode("latin-1"), "not UTF-8 text (byte 0xe9 at line 2): save it as UTF-8"),
])
def test_foreign_bytes_are_named(tmp_path, content, reason):
    path = tmp_path / "t.csv"
    path.write_bytes(content)
    with pytest.raises(InputFileError) as err:
        read_input_text(path)
    assert err.value.reason == reason and str(err.value) == f"{path}: {reason}"


def test_missing_and_folder(tmp_path):
    with pytest.raises(InputFileError, match="no such RAO table$"):
        read_input_text(tmp_path / "none.csv", what="RAO table")
    with pytest.raises(InputFileError, match="a directory, not a RAO table$"):
        read_input_text(tmp_path, what="RAO table")


# ----------------------------------------------------------------------------- the readers on it


def test_a_gibibyte_scatter_table_without_a_newline_is_refused_by_size(tmp_path):
    with pytest.raises(ValueError, match=r"huge\.csv: larger than 64 MB \(1073\.7 MB\): not a scatter table"):
        read_scatter(sparse(tmp_path / "huge.csv"))


def test_a_scatter_line_past_the_csv_field_limit_is_one_line(tmp_path):
    path = tmp_path / "long.csv"
    path.write_text("hs_m,tp_s,probability\n\"" + "1" * 200_000 + "\n")
    with pytest.raises(ValueError, match=r"long\.csv: not a CSV table \(field larger than field limit"):
        read_scatter(path)


def test_a_gibibyte_wamit_file_is_refused_by_size(tmp_path):
    with pytest.raises(ValueError, match=r"big\.4: larger than 64 MB \(1073\.7 MB\): not a WAMIT file"):
        read_wamit(sparse(tmp_path / "big.4"))


def test_a_fifo_as_wamit_file_is_refused(tmp_path):
    os.mkfifo(tmp_path / "pipe.4")
    with no_blocking(), pytest.raises(ValueError, match="a FIFO"):
        read_wamit(tmp_path / "pipe.4", ulen=1.0)


def _wamit_lines(tmp_path):
    write_wamit(load_rao(), tmp_path / "supply.4", ulen=1.0)
    return (tmp_path / "supply.4").read_text().splitlines()


def test_a_wamit_rao_beyond_any_physical_bound_is_refused(tmp_path):
    lines = _wamit_lines(tmp_path)
    fields = lines[2].split()                      # heave of the first period and heading
    fields[3], fields[5], fields[6] = "1e300", "1e300", "0"
    lines[2] = " ".join(fields)
    (tmp_path / "supply.4").write_text("\n".join(lines) + "\n")
    with pytest.raises(ValueError) as err:
        read_wamit(tmp_path / "supply.4", ulen=1.0)
    message = str(err.value)
    assert "the heave RAO 1e+300 m/m" in message and f"beyond any physical bound ({MAX_RAO:g} m/m)" in message


def test_an_rao_csv_with_a_header_and_no_rows_is_refused(tmp_path):
    path = tmp_path / "empty.csv"
    path.write_text(",".join(COLUMNS) + "\n")
    with pytest.raises(ValueError, match=r"empty\.csv: no rows: the table holds no RAO$"):
        RaoTable.from_csv(path)


def test_an_rao_csv_amplitude_past_the_bound_is_refused(tmp_path):
    shipped = load_rao()
    rows = [",".join(COLUMNS)]
    for h, heading in enumerate(shipped.headings_deg):
        for k, omega in enumerate(shipped.omegas):
            for d, name in enumerate(("surge", "sway", "heave", "roll", "pitch", "yaw")):
                v = shipped.values[d, h, k]
                amplitude = 1e6 if (h, k, d) == (3, 4, 3) else abs(v)
                rows.append(f"{float(heading)!r},{float(omega)!r},{name},{float(amplitude)!r},{float(np.angle(v))!r}")
    (tmp_path / "t.csv").write_text("\n".join(rows) + "\n")
    with pytest.raises(ValueError, match=r"the roll RAO 1e\+06 rad/m .* beyond any physical bound"):
        RaoTable.from_csv(tmp_path / "t.csv")


def test_a_fifo_as_trajectories_is_refused(tmp_path):
    os.mkfifo(tmp_path / "trajectories.csv")
    with no_blocking(), pytest.raises(ValueError, match="a FIFO"):
        read_trajectories(tmp_path / "trajectories.csv", ("t_s",), 1.0)


def test_the_reader_has_no_other_open_of_an_input_file():
    """The readers of input files go through input_file.py: none opens its file itself."""
    root = Path(__file__).resolve().parents[2] / "offshore_ocp"
    for name in ("operability/scatter.py", "motion/rao_wamit.py", "io/trajectory_file.py", "io/problem_text.py",
                 "analysis/hindcast.py"):
        text = (root / name).read_text()
        assert "open(" not in text and ".read_text(" not in text, name
    assert math.isfinite(MAX_RAO)

"""Reading any file a problem names or a verb is given: one reader, one set of refusals.

Problem files, scatter tables, RAO tables (CSV, WAMIT ``.4`` and ``.out``), trajectories for
``ocp verify --from``, controller records, hindcasts: each is a regular file of at most some
megabytes, and what is not is refused in one line before it costs anything:

- anything but a regular file (a FIFO would block the reader until killed, a device such as
  ``/dev/zero`` would never end, a folder is no file), told from ``stat`` before it is opened
  and checked again on the open descriptor (opened non-blocking, so a FIFO swapped in between
  does not block either);
- a file larger than its ``limit``, by its size, without reading it (a sparse 1 GiB file costs
  nothing to refuse); the read itself stops at ``limit + 1`` bytes in case the file grows;
- for text: an image, an archive or a compressed file by its first bytes, UTF-16/32 by a
  byte-order mark or by its NUL bytes, another binary file by a NUL byte, any other encoding
  by its first byte that is not UTF-8 (its line named); a UTF-8 byte-order mark is dropped.

:func:`read_input_bytes` and :func:`read_input_text` raise :class:`InputFileError`, a
ValueError whose text is ``"<key>: <path>: <reason>"`` (the key left out when None); its
``reason`` is the same without the key and the path, for a caller that names the file itself.
"""
import os
import stat

#: the limit of a table (scatter, RAO, hindcast): a WAMIT .4 file of 200 periods x 72 headings x
#: 6 modes is about 9 MB, a long-format hindcast of 40 years of hourly sea states about 20 MB
TABLE_BYTES = 64 * 2**20

# first bytes of the files most often given by mistake (none of them starts a text file)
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

KINDS = ((stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISCHR, "a character device"),
         (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))


class InputFileError(ValueError):
    """A file that cannot be read as an input; one line naming the key (if any), the file and why."""

    def __init__(self, path, reason, key=None):
        self.path, self.reason, self.key = path, reason, key
        super().__init__(f"{key + ': ' if key else ''}{path}: {reason}")


def read_input_bytes(path, key=None, limit=TABLE_BYTES, what="file"):
    """The bytes of the regular file at ``path``, at most ``limit`` of them, else InputFileError.

    ``key``: the problem key or option that named the file, put first in the message;
    ``what``: the file's kind in the messages ("no such problem file").
    """
    def refuse(reason):
        return InputFileError(path, reason, key)

    try:
        _check_kind(os.stat(path).st_mode, what, refuse)
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
        with open(fd, "rb") as f:
            info = os.fstat(f.fileno())
            _check_kind(info.st_mode, what, refuse)
            if info.st_size > limit:
                raise refuse(_too_large(info.st_size, limit, what))
            data = f.read(limit + 1)
    except FileNotFoundError:
        raise refuse(f"no such {what}") from None
    except IsADirectoryError:
        raise refuse(f"a directory, not a {what}") from None
    except OSError as err:
        raise refuse(f"cannot read it: {err.strerror or err}") from None
    if len(data) > limit:
        raise refuse(_too_large(None, limit, what))
    return data


def read_input_text(path, key=None, limit=TABLE_BYTES, what="file"):
    """The UTF-8 text of the regular file at ``path`` (:func:`read_input_bytes`, then
    :func:`decode_text`), else InputFileError."""
    data = read_input_bytes(path, key, limit, what)
    try:
        return decode_text(data)
    except ValueError as err:
        raise InputFileError(path, str(err), key) from None


def check_input_file(path, key=None, limit=TABLE_BYTES, what="file"):
    """The checks of :func:`read_input_bytes` without reading, for a file a library opens
    itself (a netCDF dataset, a mesh): a regular file within ``limit``."""
    def refuse(reason):
        return InputFileError(path, reason, key)

    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise refuse(f"no such {what}") from None
    except OSError as err:
        raise refuse(f"cannot read it: {err.strerror or err}") from None
    _check_kind(info.st_mode, what, refuse)
    if info.st_size > limit:
        raise refuse(_too_large(info.st_size, limit, what))


def _check_kind(mode, what, refuse):
    if stat.S_ISREG(mode):
        return
    if stat.S_ISDIR(mode):
        raise refuse(f"a directory, not a {what}")
    kind = next((name for test, name in KINDS if test(mode)), "a special file")
    raise refuse(f"{kind}, not a regular file: not read")


def _too_large(size, limit, what):
    shown = f" ({size / 1e6:.1f} MB)" if size is not None else ""
    return f"larger than {_megabytes(limit)}{shown}: not a {what}"


def _megabytes(limit):
    return f"{limit // 2**20} MB" if limit >= 2**20 else f"{limit} bytes"


def decode_text(data):
    """The text of ``data``: UTF-8, a UTF-8 byte-order mark dropped; ValueError naming what it is."""
    for head, what in BOMS + MAGIC:
        if data.startswith(head):
            raise ValueError(what)
    data = data.removeprefix(UTF8_BOM)
    if b"\x00" in data:
        raise ValueError(_what_has_nul(data))
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as err:
        line = data.count(b"\n", 0, err.start) + 1
        raise ValueError(f"not UTF-8 text (byte 0x{data[err.start]:02x} at line {line}): save it as UTF-8") from None


def _what_has_nul(data):
    """UTF-16 without a byte-order mark has a NUL in every other byte of ASCII text."""
    head = data[:512]
    if head[1::2].count(0) > 0.4 * len(head[1::2]) or head[0::2].count(0) > 0.4 * len(head[0::2]):
        return "a UTF-16 file: save it as UTF-8"
    line = data.count(b"\n", 0, data.index(b"\x00")) + 1
    return f"a binary file (a NUL byte at line {line})"

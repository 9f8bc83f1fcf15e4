"""What the libraries print is kept off the ``ocp`` command's stderr, whose contract is one line.

CasADi writes its warnings (``CasADi - <time> WARNING("nlp_jac_fg failed: NaN detected ...")``,
an interrupted IPOPT's ``KeyboardInterruptException``) through Python's ``sys.stderr``; a
failure they announce reaches the user as the command's own one-line error (a failed status,
a non-finite result). Python warnings (numpy's RuntimeWarnings on overflow) are silenced the
same way: the result they concern is checked for finite numbers before it is written.
"""
import contextlib
import sys
import warnings

CASADI_PREFIX = "CasADi - "


class LibraryNoiseFilter:
    """A text stream that drops CasADi's message lines and passes everything else on."""

    def __init__(self, stream):
        self.stream = stream
        self.dropped = []
        self._in_message = False

    def write(self, text):
        if self._in_message or text.startswith(CASADI_PREFIX):
            self.dropped.append(text)
            self._in_message = not text.endswith("\n")
            return len(text)
        return self.stream.write(text)

    def flush(self):
        self.stream.flush()

    def isatty(self):
        return self.stream.isatty()

    def __getattr__(self, name):
        return getattr(self.stream, name)


@contextlib.contextmanager
def quiet_libraries(enabled=True):
    """Within: CasADi's messages dropped from stderr, Python warnings ignored."""
    if not enabled:
        yield
        return
    original = sys.stderr
    sys.stderr = LibraryNoiseFilter(original)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            yield
    finally:
        sys.stderr = original


def plain_text_plots():
    """Draw every text of the command's figures as it is: a file's ``name`` holding a ``$``
    would otherwise be parsed as mathtext, and a stray one fail after the whole run."""
    import matplotlib
    matplotlib.rcParams["text.parse_math"] = False

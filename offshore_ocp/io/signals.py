"""Ctrl-C and SIGTERM for the ``ocp`` command: remembered, raised as KeyboardInterrupt.

A solver in C (IPOPT through CasADi) turns the KeyboardInterrupt raised in its interrupt check
into a failed status, and a library may catch it; the flag kept here lets the command tell an
interrupted run from a failed one wherever the interrupt ends up, and lets the writing of the
results refuse to move anything into place once a signal has come.
"""
import signal

#: exit codes of a run stopped by a signal: 128 + the signal's number
EXIT_CODES = {signal.SIGINT: 130, signal.SIGTERM: 143}
_RECEIVED = []


def _handler(signum, frame):
    _RECEIVED.append(signum)
    raise KeyboardInterrupt


def install():
    """Handle SIGINT and SIGTERM in this (the main) process; returns the handlers replaced."""
    _RECEIVED.clear()
    return {signum: signal.signal(signum, _handler) for signum in EXIT_CODES}


def restore(previous):
    """Put back the handlers :func:`install` replaced (``ocp``'s main called from Python)."""
    for signum, handler in previous.items():
        signal.signal(signum, handler)


def received():
    """The first signal received since :func:`install`, or None."""
    return _RECEIVED[0] if _RECEIVED else None


def check():
    """Raise KeyboardInterrupt if a signal came, even if something swallowed it since."""
    if _RECEIVED:
        raise KeyboardInterrupt


def describe(signum):
    return "terminated" if signum == signal.SIGTERM else "interrupted"

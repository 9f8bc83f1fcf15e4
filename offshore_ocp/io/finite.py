"""A result with a NaN or an infinity in it is a failed run, not a result to write."""
import math

import numpy as np

#: blocks of a summary that echo the input or the machine, not results
NOT_RESULTS = ("problem", "provenance")


def first_non_finite(data, path=""):
    """The dotted key (or ``column[row]``) of the first NaN or infinity in ``data``, or None."""
    if isinstance(data, dict):
        for key, value in data.items():
            if not path and key in NOT_RESULTS:
                continue
            found = first_non_finite(value, f"{path}.{key}" if path else str(key))
            if found:
                return found
        return None
    if isinstance(data, (list, tuple)):
        for i, value in enumerate(data):
            found = first_non_finite(value, f"{path}[{i}]")
            if found:
                return found
        return None
    if isinstance(data, np.ndarray) and data.dtype.kind in "fc":
        bad = np.flatnonzero(~np.isfinite(data.ravel()))
        return f"{path}[{bad[0]}]" if bad.size else None
    if isinstance(data, (float, np.floating)) and not math.isfinite(float(data)):
        return path or "value"
    return None

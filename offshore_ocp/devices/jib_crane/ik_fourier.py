"""The document's method for the jib crane, eqs. (10.60)-(10.71): the quasi-static IK
drives (``ik.py``) over one period of the deck motion, their Fourier series (10.67)-(10.70),
the pseudo-harmonic drive functions (10.60) started from them within the bounds (10.66), and
Nelder-Mead on those drive functions.
"""
import numpy as np

from ...drive_functions.fourier import fourier_series, harmonic_parameters, sample_times
from ...ocp.controls import HarmonicDrive
from .ik import DRIVE_ANGLES, DRIVE_OF_CONTROL, crane_setup, quasi_static_drive_functions


def base_frequency(motion):
    """The lowest angular frequency of the deck motion (rad/s), omega = 2 pi / T of (10.67).

    The motion must be periodic with that frequency (every other one an integer multiple of
    it, as in (10.57)); otherwise pass ``omega`` to :func:`fourier_fits` yourself."""
    omegas = [w for name in ("surge", "sway", "heave", "roll", "pitch", "yaw")
              for a, w in zip(getattr(motion, name).amplitudes, getattr(motion, name).omegas)
              if a != 0.0 and w > 0.0]
    if not omegas:
        raise ValueError("the deck does not move: no base frequency")
    w0 = float(min(omegas))
    ratios = np.asarray(omegas) / w0
    if np.any(np.abs(ratios - np.round(ratios)) > 1e-9):
        raise ValueError(f"the deck motion's frequencies {sorted(set(omegas))} are not multiples of "
                         f"the lowest, {w0}: give the base frequency (omega) explicitly")
    return w0


def fourier_fits(params, motion, harmonics, samples=512, omega=None, functions=None):
    """Fourier analysis (10.67)-(10.70) of the quasi-static drive functions over one period T = 2 pi / omega.

    The IK (10.55) is solved at the N sample times i T / N themselves (no interpolation).
    ``harmonics``: one number for all drives or a dict by angle name. Returns
    ``{angle: {"x0", "amplitudes", "phases", "X"}}`` for drum_angle, theta, gamma, with X
    the pseudo-harmonic vector [A_0, A_1, w_1, phi_1, ...] and ``"omega"``, ``"ik"`` (the samples).
    """
    omega = base_frequency(motion) if omega is None else float(omega)
    times = sample_times(2.0 * np.pi / omega, samples)
    ik = quasi_static_drive_functions(params, motion, times, functions=functions)
    out = {"omega": omega, "ik": ik}
    for name in DRIVE_ANGLES:
        n = harmonics[name] if isinstance(harmonics, dict) else harmonics
        x0, A, ph = fourier_series(ik[name], n)
        out[name] = {"x0": x0, "amplitudes": A, "phases": ph, "X": harmonic_parameters(x0, A, ph, omega)}
    return out


def harmonic_box(X, omega, amplitude_factor=2.0, amplitude_margin=0.01,
                 frequency_fraction=0.1, phase_range=np.pi / 2):
    """Bounds (10.66) around a fitted pseudo-harmonic vector X = [A_0, A_1, w_1, phi_1, ...].

    - A_v in [0, amplitude_factor A_v + m], m = amplitude_margin x the drive's largest
      amplitude (a harmonic the fit found tiny may still grow; a negative amplitude only
      duplicates a phase shift of pi);
    - w_v within +-frequency_fraction of w_v, but never more than 0.45 omega away, so the
      bands of neighbouring harmonics (spaced omega) do not overlap;
    - phi_v within +-phase_range of phi_v;
    - A_0 within +-(amplitude_margin x the largest amplitude + 0.1 x the sum of the amplitudes).
    """
    X = np.asarray(X, dtype=float)
    A = X[1::3]
    big = float(A.max()) if A.size else 1.0
    m = amplitude_margin * big
    lo, hi = [X[0] - m - 0.1 * A.sum()], [X[0] + m + 0.1 * A.sum()]
    for v in range(A.size):
        a, w, ph = X[1 + 3 * v: 4 + 3 * v]
        dw = min(frequency_fraction * w, 0.45 * omega)
        lo += [0.0, w - dw, ph - phase_range]
        hi += [amplitude_factor * a + m, w + dw, ph + phase_range]
    return np.array(lo), np.array(hi)


def set_harmonic_drive_functions(ocp, fits, bounds="box", amplitude_scale=0.01, free_rates=True, **box):
    """Represent the three drive functions of ``ocp`` by pseudo-harmonic functions (10.60) started from
    ``fits`` (:func:`fourier_fits`) and return that start, theta0 (the initial approximation).

    A_0 is a decision (anchor=None: the Fourier mean is the constant term) and the drive functions
    give the chains' initial angles and rates, so those six start values are left free
    (``free_rates=False``: the rates keep their fixed start values, 0 for drives at rest,
    and the drive must meet them: a penalty in Nelder-Mead, an equality in multiple shooting).
    ``bounds``: "box" (:func:`harmonic_box`, ``**box`` its options) or None (the drive's
    defaults: frequencies within [0.05, 20] x the start). ``amplitude_scale`` x the drive's
    largest amplitude is the Nelder-Mead simplex step of its amplitudes (the frequencies
    and phases keep HarmonicDrive's steps, 5 % and 0.5 rad).
    """
    omega = fits["omega"]
    theta0 = []
    for control, (angle, _) in DRIVE_OF_CONTROL.items():
        X = fits[angle]["X"]
        n = (X.size - 1) // 3
        big = float(X[1::3].max())
        kwargs = dict(order=2, omegas=list(X[2::3]), anchor=None, amplitude_guess=big,
                      amplitude_scale=amplitude_scale * big)
        if bounds == "box":
            kwargs["bounds"] = harmonic_box(X, omega, **box)
        elif bounds is not None:
            raise ValueError(f"bounds {bounds!r}: expected 'box' or None")
        ocp.set_drive(control, HarmonicDrive(n, ocp.intervals, **kwargs))
        theta0.append(X)
    free = [a for a, _ in DRIVE_OF_CONTROL.values()]
    if free_rates:
        free += [r for _, r in DRIVE_OF_CONTROL.values()]
    ocp.initial_state(free=tuple(free))
    return np.concatenate(theta0)


def sea_frequency(cfg):
    """The base frequency of the Fourier analysis in an irregular sea, which has no period:
    its spectral peak 2 pi / Tp (None for a periodic motion: :func:`base_frequency` finds it)."""
    sea = getattr(getattr(cfg, "vessel", None), "sea_state", None)
    return None if sea is None else 2.0 * np.pi / sea.tp


def nelder_mead_from_fourier(cfg, ocp, harmonics=None, samples=512, **options):
    """The document's method (10.60)-(10.71): Nelder-Mead on pseudo-harmonic drive functions started
    from the Fourier analysis of the IK drive functions, within the bounds (10.66) of :func:`harmonic_box`.

    ``cfg``: the problem's config (``cfg.solver.nelder_mead``: harmonics, max_evaluations,
    penalty, amplitude_bound_factor, frequency_bound_fraction, phase_bound_rad;
    ``cfg.limits.drives_start_at_rest``) or None for the defaults; ``options`` go to
    ``ocp.solve('nelder-mead')`` and override the config (max_evaluations, penalty,
    progress, xatol, fatol). stats gain ``initial_goal`` and ``harmonics``.
    """
    nm = getattr(getattr(cfg, "solver", None), "nelder_mead", None)
    n = int(harmonics if harmonics is not None else getattr(nm, "harmonics", 4))
    box = {"amplitude_factor": getattr(nm, "amplitude_bound_factor", 2.0),
           "frequency_fraction": getattr(nm, "frequency_bound_fraction", 0.1),
           "phase_range": getattr(nm, "phase_bound_rad", np.pi / 2)}
    at_rest = bool(getattr(getattr(cfg, "limits", None), "drives_start_at_rest", False))
    for key in ("max_evaluations", "penalty"):
        if nm is not None and getattr(nm, key, None) is not None:
            options.setdefault(key, getattr(nm, key))
    params, motion = crane_setup(ocp)
    fits = fourier_fits(params, motion, n, samples=samples, omega=sea_frequency(cfg))
    theta0 = set_harmonic_drive_functions(ocp, fits, bounds="box", free_rates=not at_rest, **box)
    initial = ocp.simulate(theta0).objective
    result = ocp.solve("nelder-mead", initial_guess=theta0, **options)
    result.stats.update({"initial_goal": initial, "harmonics": n, "fourier_samples": int(samples),
                         "base_frequency_rad_s": fits["omega"], "bounds_10_66": box})
    return result

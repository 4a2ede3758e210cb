"""The paper's welding example and its printed numbers (PU Ya-song et al., 2020, Section 3).

The printed values below are transcribed from the paper (Tables 1-2 and the text) as reference
data to compare against; nothing in quatplan computes from them except where a function says so.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._algebra import (
    _conjugate,
    _exp_vec,
    _log_vec,
    _multiply,
    from_axis_angle,
    keys_from_axis_angles,
    normalize,
)
from .._functional import interpolate
from .._hopf import hopf
from .._squad import squad_controls
from ..validation import as_float_array, check_keys, check_parameter

#: The three key poses as the paper states them: (axis in the fixed frame, angle in degrees).
PAPER_POSES = (
    ((1.0, 0.0, 0.0), 45.0),  # "rotate 45 deg about the fixed X axis"
    ((0.0, 0.0, 1.0), 60.0),  # "rotate 60 deg about the fixed Z axis"
    ((1.0, 2.0, 3.0), 15.0),  # "rotate 15 deg about n = (1, 2, 3)"
)

#: The paper's local parameter values of Tables 1 and 2.
PAPER_T = np.array([0.0, 0.1, 0.2, 0.5, 0.8, 1.0])

#: Key quaternions Q1..Q3 as printed.
PRINTED_KEYS = np.array(
    [
        [0.924, 0.383, 0.0, 0.0],
        [0.866, 0.0, 0.0, 0.5],
        [0.991, 0.035, 0.07, 0.105],
    ]
)

#: Auxiliary quaternions S1..S3 as printed.
PRINTED_CONTROLS = np.array(
    [
        [0.924, 0.383, 0.0, 0.0],
        [0.724, -0.108, -0.008, 0.681],
        [0.991, 0.035, 0.07, 0.105],
    ]
)

#: Table 1 (SLERP) as printed: [segment, row, (q0, q1, q2, q3)] and [segment, row, (X, Y, Z)].
PRINTED_TABLE1_Q = np.array(
    [
        [
            [0.924, 0.383, 0, 0],
            [0.936, 0.349, 0, 0.054],
            [0.943, 0.314, 0, 0.107],
            [0.943, 0.202, 0, 0.264],
            [0.908, 0.082, 0, 0.410],
            [0.866, 0, 0, 0.5],
        ],
        [
            [0.866, 0, 0, 0.5],
            [0.886, 0.004, 0.007, 0.463],
            [0.905, 0.007, 0.014, 0.426],
            [0.950, 0.018, 0.036, 0.309],
            [0.980, 0.028, 0.056, 0.188],
            [0.991, 0.035, 0.07, 0.105],
        ],
    ]
)
PRINTED_TABLE1_HOPF = np.array(
    [
        [
            [0.707, 0, 0.707],
            [0.653, 0.1, 0.751],
            [0.592, 0.202, 0.780],
            [0.381, 0.497, 0.780],
            [0.147, 0.745, 0.650],
            [0, 0.866, 0.5],
        ],
        [
            [0, 0.866, 0.5],
            [0.013, 0.821, 0.571],
            [0.025, 0.770, 0.637],
            [0.056, 0.587, 0.808],
            [0.077, 0.365, 0.928],
            [0.084, 0.203, 0.976],
        ],
    ]
)

#: Table 2 (SQUAD) as printed, same layout.
PRINTED_TABLE2_Q = np.array(
    [
        [
            [0.924, 0.383, 0, 0],
            [0.934, 0.348, 0, 0.058],
            [0.943, 0.309, 0, 0.122],
            [0.930, 0.177, -0.002, 0.321],
            [0.884, 0.055, 0, 0.464],
            [0.866, 0, 0, 0.5],
        ],
        [
            [0.866, 0, 0, 0.5],
            [0.868, -0.014, 0.006, 0.496],
            [0.878, -0.021, 0.012, 0.478],
            [0.931, -0.011, 0.034, 0.363],
            [0.978, 0.021, 0.056, 0.202],
            [0.991, 0.035, 0.07, 0.105],
        ],
    ]
)
PRINTED_TABLE2_HOPF = np.array(
    [
        [
            [0.707, 0, 0.707],
            [0.651, 0.109, 0.752],
            [0.582, 0.231, 0.780],
            [0.328, 0.598, 0.731],
            [0.096, 0.821, 0.563],
            [0, 0.866, 0.5],
        ],
        [
            [0, 0.866, 0.5],
            [-0.019, 0.861, 0.508],
            [-0.026, 0.840, 0.542],
            [0.005, 0.677, 0.736],
            [0.064, 0.393, 0.918],
            [0.084, 0.203, 0.976],
        ],
    ]
)

#: Half a unit in the last printed decimal: the most a correctly rounded value can differ by.
PRINT_HALF_ULP = 0.0005


def print_rounded(values, decimals: int = 3, via: int | None = None) -> np.ndarray:
    """Values as a table prints them: rounded half up to ``decimals`` decimals, or first to
    ``via`` decimals and then to ``decimals`` (double rounding, as when a 4-decimal display,
    MATLAB's ``format short`` say, is rounded again by hand).

    Rounding is done in decimal on each value's shortest repr (exact: 0.5865 rounds to 0.587,
    although the float nearest 0.5865 is below it).

    Parameters
    ----------
    values : array-like
    decimals : int
    via : int, optional
        More decimals than ``decimals``: round to these first.

    Returns
    -------
    ndarray of float, the shape of ``values``.

    Examples
    --------
    >>> print_rounded([0.586460, 0.592487]).tolist(), print_rounded([0.586460], via=4).tolist()
    ([0.586, 0.592], [0.587])
    """
    from decimal import ROUND_HALF_UP, Decimal

    if via is not None and not via > decimals:
        raise ValueError(f"Expected via > decimals ({decimals}), got {via!r}")
    steps = ([] if via is None else [Decimal(1).scaleb(-via)]) + [Decimal(1).scaleb(-decimals)]
    a = np.asarray(values, dtype=float)

    def one(x):
        d = Decimal(repr(float(x)))
        for step in steps:
            d = d.quantize(step, rounding=ROUND_HALF_UP)
        return float(d)

    return np.vectorize(one, otypes=[float])(a) if a.size else a.copy()


def paper_key_poses() -> np.ndarray:
    """The three key quaternions of the paper's welding example, from its statements (eq. 6):
    45 deg about X; 60 deg about Z; 15 deg about n = (1, 2, 3).

    For other poses given as (axis, angle) pairs use :func:`quatplan.keys_from_axis_angles`.

    Returns
    -------
    keys : ndarray, shape (3, 4)
    """
    return keys_from_axis_angles(PAPER_POSES)


def is_paper_example(poses=None, times=None, t_values=None) -> bool:
    """Whether a notebook's parameters are the paper's example, so that comparisons with the
    printed numbers (and their asserts) apply.

    Parameters
    ----------
    poses : sequence of (axis, angle_degrees), or array-like (n, 4) of quaternions
        The key poses; (axis, angle) pairs are compared as stated (axes up to length), keys as
        rotations (sign-blind). Any other length or value gives False, never an error.
    times : array-like, optional
        Key times: the paper has none (or equally spaced ones), so other times give False.
    t_values : array-like, optional
        The local parameters of the tables; they must be :data:`PAPER_T` when given.
    """
    try:
        if poses is None:
            return False
        arr = np.asarray(poses, dtype=object)
        if arr.ndim == 2 and arr.shape[1] == 4:
            keys = check_keys(np.asarray(poses, dtype=float), "poses", normalize=True)
        else:
            keys = keys_from_axis_angles(poses)
        if keys.shape != (3, 4):
            return False
        same = np.abs(np.einsum("ij,ij->i", keys, paper_key_poses()))
        if not np.all(np.abs(same - 1.0) <= 1e-9):
            return False
        if times is not None:
            t = as_float_array(times, "times")
            if t.shape != (3,) or not np.isclose(t[2] - t[1], t[1] - t[0], rtol=1e-12):
                return False
        if t_values is not None:
            tv = as_float_array(t_values, "t_values")
            if tv.shape != PAPER_T.shape or not np.allclose(tv, PAPER_T, atol=1e-12):
                return False
        return True
    except ValueError:
        return False


def segment_tables(keys, method: str, t_values=PAPER_T, controls=None):
    """Quaternions and Hopf points of each segment at local parameters ``t_values``.

    This is the layout of the paper's Tables 1 (SLERP) and 2 (SQUAD): segment ``i`` at local
    ``t`` is the global ``u = i + t`` of :func:`quatplan.interpolate`.

    Parameters
    ----------
    keys : array-like, shape (n, 4)
    method : {"slerp", "squad"}
    t_values : array-like, shape (m,)
        Local parameters in ``[0, 1]``.
    controls : array-like, shape (n, 4), optional
        SQUAD only: auxiliary quaternions to use instead of eq. (9)'s (see
        :func:`quatplan.interpolate`); normalised first.

    Returns
    -------
    q : ndarray, shape (n - 1, m, 4)
    p : ndarray, shape (n - 1, m, 3)
    """
    k = check_keys(keys, "keys")
    t = check_parameter(t_values, "t_values", 0.0, 1.0)
    if t.ndim != 1:
        raise ValueError(f"Expected t_values with shape (m,), got shape {t.shape}")
    if controls is not None:
        controls = normalize(controls)
    u = np.arange(len(k) - 1)[:, None] + t[None, :]
    q = interpolate(k, u, method, **({} if controls is None else {"controls": controls}))
    return q, hopf(q)


def example_results():
    """Everything the paper's example prints, recomputed from :data:`PAPER_POSES`.

    Returns
    -------
    dict
        ``keys`` (3, 4), ``controls`` (3, 4), ``table1_q``/``table1_hopf`` (SLERP) and
        ``table2_q``/``table2_hopf`` (SQUAD) in the paper's layout, ``table2_printed_s_q`` /
        ``table2_printed_s_hopf`` (SQUAD recomputed with the paper's printed S2, normalised).
    """
    keys = paper_key_poses()
    t1q, t1p = segment_tables(keys, "slerp")
    t2q, t2p = segment_tables(keys, "squad")
    t2sq, t2sp = segment_tables(keys, "squad", controls=PRINTED_CONTROLS)
    return {
        "keys": keys,
        "controls": squad_controls(keys),
        "table1_q": t1q,
        "table1_hopf": t1p,
        "table2_q": t2q,
        "table2_hopf": t2p,
        "table2_printed_s_q": t2sq,
        "table2_printed_s_hopf": t2sp,
    }


def s2_variants(keys=None, printed=PRINTED_CONTROLS[1]):
    """The interior auxiliary quaternion S2 under plausible slips in applying eq. (9).

    Used to look for the cause of the paper's printed S2, which eq. (9) does not reproduce.
    Each variant changes one thing: the order or frame of the products, the sign or divisor of
    the exponent, an approximate log or exp, rounded inputs, or a misread key pose.

    Parameters
    ----------
    keys : array-like, shape (3, 4), optional
        Defaults to :func:`paper_key_poses`.
    printed : array-like, shape (4,)
        The value to compare with (the paper's S2).

    Returns
    -------
    list of (name, s2, max_abs_diff)
        Sorted by ``max_abs_diff`` (the largest component difference from ``printed``).
    """
    k = paper_key_poses() if keys is None else check_keys(keys, "keys")
    if len(k) != 3:
        raise ValueError(f"Expected 3 keys, got {len(k)}")

    def body(a, b, c, log=_log_vec, exp=_exp_vec, sign=-1.0, div=4.0):
        bi = _conjugate(b)
        return _multiply(b, exp(sign * (log(_multiply(bi, a)) + log(_multiply(bi, c))) / div))

    def world(a, b, c, exp_side="left"):
        bi = _conjugate(b)
        e = _exp_vec(-(_log_vec(_multiply(a, bi)) + _log_vec(_multiply(c, bi))) / 4.0)
        return _multiply(e, b) if exp_side == "left" else _multiply(b, e)

    def exp_cos_v(v):  # exp taken as (cos|v|, v), normalised
        q = np.concatenate((np.cos(np.linalg.norm(v, axis=-1))[..., None], v), axis=-1)
        return q / np.linalg.norm(q, axis=-1, keepdims=True)

    a, b, c = k
    rounded = normalize(PRINTED_KEYS)
    variants = {
        "eq. (9) as printed": body(a, b, c),
        "world-frame logs, exp on the left (same as eq. 9)": world(a, b, c),
        "world-frame logs, exp on the right": world(a, b, c, "right"),
        "body-frame logs, exp on the left": _multiply(
            _exp_vec(
                -(_log_vec(_multiply(_conjugate(b), a)) + _log_vec(_multiply(_conjugate(b), c)))
                / 4.0
            ),
            b,
        ),
        "Q_i^-1 missing (Q_i Q_i+-1)": _multiply(
            b, _exp_vec(-(_log_vec(_multiply(b, a)) + _log_vec(_multiply(b, c))) / 4.0)
        ),
        "+ sign in the exponent": body(a, b, c, sign=1.0),
        "/2 instead of /4": body(a, b, c, div=2.0),
        "log taken as the vector part": body(a, b, c, log=lambda q: q[..., 1:]),
        "exp taken as (cos|v|, v)": body(a, b, c, exp=exp_cos_v),
        "keys rounded to 3 decimals as printed": body(*rounded),
        "Q1 at -45 deg": body(from_axis_angle([1, 0, 0], -45, degrees=True), b, c),
        "Q3 at -15 deg": body(a, b, from_axis_angle([1, 2, 3], -15, degrees=True)),
        "Q3 about (3, 2, 1)": body(a, b, from_axis_angle([3, 2, 1], 15, degrees=True)),
        "Q3 about the unnormalised (1, 2, 3) in eq. (6)": body(
            a,
            b,
            normalize(
                np.r_[np.cos(np.radians(7.5)), np.sin(np.radians(7.5)) * np.array([1.0, 2.0, 3.0])]
            ),
        ),
    }
    printed = np.asarray(printed, dtype=float)
    rows = [(name, s, float(np.abs(s - printed).max())) for name, s in variants.items()]
    # sorted by the distance to 1e-9 (variants that are the same S2, rewritten, tie to the last
    # bits, which differ between CPUs), ties in the order above
    return sorted(rows, key=lambda r: round(r[2], 9))


@dataclass(frozen=True)
class S2Fit:
    """The unit S2 that best explains the printed Table 2 (see :func:`fit_s2_to_table2`)."""

    s2: np.ndarray  # the fitted auxiliary quaternion (w, x, y, z)
    residual_max: float  # largest |ours - printed| over the fitted cells
    residual_rms: float
    cells: int  # how many printed numbers were fitted
    cells_within_rounding: int  # of them, how many are within PRINT_HALF_ULP at the fit
    distance_to_printed: float  # largest component difference from the printed S2
    distance_to_eq9: float  # largest component difference from eq. (9)'s S2
    excluded: tuple  # (segment, row) of printed rows left out of the fit


def _table2_interior(s2, keys, rows):
    controls = np.array([keys[0], s2, keys[2]])
    q, _ = segment_tables(keys, "squad", PAPER_T, controls=controls)
    return np.stack([q[seg, row] for seg, row in rows])


def fit_s2_to_table2(exclude=()) -> S2Fit:
    """The inverse problem: the unit S2 whose SQUAD (eq. 9's first line, with S1 = Q1 and
    S3 = Q3) best reproduces the printed interior quaternions of Table 2, by least squares.

    S2 is parametrised on the unit sphere as ``S2_printed * exp(d)`` with ``d`` in R^3 (so every
    candidate is a unit quaternion), and ``scipy.optimize.least_squares`` minimises the squared
    differences over the printed interior rows (``t`` = 0.1, 0.2, 0.5 and 0.8 of both segments:
    the rows at ``t`` = 0 and 1 are the keys and do not depend on S2).

    Parameters
    ----------
    exclude : sequence of (segment, row)
        Printed rows to leave out (0-based; e.g. ``((0, 1),)``, the row that is not a unit
        quaternion).

    Returns
    -------
    S2Fit
    """
    from scipy.optimize import least_squares

    keys = paper_key_poses()
    rows = [(seg, row) for seg in (0, 1) for row in (1, 2, 3, 4) if (seg, row) not in exclude]
    if not rows:
        raise ValueError("exclude leaves no printed row to fit")
    printed = np.stack([PRINTED_TABLE2_Q[seg, row] for seg, row in rows])
    start = normalize(PRINTED_CONTROLS[1])

    def s2_of(d):
        return _multiply(start, _exp_vec(np.asarray(d, dtype=float)))

    def residual(d):
        return (_table2_interior(s2_of(d), keys, rows) - printed).ravel()

    sol = least_squares(residual, np.zeros(3), xtol=1e-14, ftol=1e-14, gtol=1e-14)
    s2 = s2_of(sol.x)
    res = np.abs(residual(sol.x))
    eq9 = squad_controls(keys)[1]
    return S2Fit(
        s2=s2,
        residual_max=float(res.max()),
        residual_rms=float(np.sqrt(np.mean(res**2))),
        cells=int(res.size),
        cells_within_rounding=int((res <= PRINT_HALF_ULP + 1e-12).sum()),
        distance_to_printed=float(np.abs(s2 - PRINTED_CONTROLS[1]).max()),
        distance_to_eq9=float(np.abs(s2 - eq9).max()),
        excluded=tuple(exclude),
    )

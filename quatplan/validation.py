"""Every check of quatplan's inputs, and the rules the checks share.

Every public function of quatplan validates its arguments here, at the public edge, and raises a
``ValueError`` that names the argument, the offending index of a batch, and what was wrong.
Private helpers elsewhere in the package (names starting with ``_``) skip these checks and say so.

- arrays: :func:`as_float_array`, :func:`check_quaternion`, :func:`check_keys`,
  :func:`check_times`, :func:`check_parameter`;
- options: :func:`check_choice`, :func:`check_positive`, :func:`check_bool`,
  :func:`angle_unit_scale`;
- the timing's: :func:`check_curve` (the curve interface it takes), :func:`check_limit`
  (within :data:`LIMIT_RANGE`);
- the rules, for checks that report in their own terms (the pose-file reader names a file's
  line, not an index): :func:`scaled_rows` (a norm that does not overflow), :func:`zero_norm`,
  :func:`off_unit_norm`, :func:`first_not_increasing`.
"""

from __future__ import annotations

import math
import numbers
import warnings
from typing import Literal, cast, overload

import numpy as np

#: Largest accepted deviation ``| ||q|| - 1 |`` of a quaternion that must be a unit quaternion.
#: Values printed to 3 decimals (as in the paper) are off by about 4e-4 and are refused with a
#: message pointing to ``normalize=True`` / :func:`quatplan.normalize`: accepting them silently
#: would hide the rounding error in every interpolated sample. Accepted quaternions are divided
#: by their norm, so every result is a unit quaternion to rounding.
UNIT_NORM_TOL = 1e-6
#: The units angular rates are shown in (``check --angle-unit``): the factor from radians.
ANGLE_UNITS = {"rad": 1.0, "deg": 180.0 / math.pi}

#: Below this norm (relative to the largest component) a quaternion or an axis counts as zero.
ZERO_NORM_TOL = 1e-12


def first_bad_index(mask: np.ndarray) -> str:
    """The index of the first True entry of ``mask`` formatted for a message ('' for 0-d)."""
    idx = np.argwhere(mask)[0]
    return "" if idx.size == 0 else "[" + ", ".join(str(int(i)) for i in idx) + "]"


def _describe(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def as_float_array(value, name: str, last: int | None = None, min_ndim: int = 0) -> np.ndarray:
    """Convert to a finite float64 array, optionally with a fixed last axis.

    Refused with a ``ValueError`` naming ``name``: ``None``, strings, complex numbers (their
    imaginary part would be dropped silently), ragged or non-numeric sequences, NaN, inf, and
    values that overflow float64.

    Parameters
    ----------
    value : array-like
    name : str
        Argument name used in messages.
    last : int, optional
        Required length of the last axis (4 for quaternions, 3 for vectors).
    min_ndim : int
        Minimum number of dimensions.
    """
    if value is None:
        raise ValueError(f"Expected {name} to be a numeric array, got None")
    if isinstance(value, (str, bytes)):
        raise ValueError(
            f"Expected {name} to be a numeric array, got the string {_describe(value)}"
        )
    if type(value) is np.ndarray and value.dtype == np.float64:
        arr = value  # nothing to convert or refuse: straight to the shape checks
    else:
        arr = _converted(value, name)
    return _checked_shape(arr, name, last, min_ndim)


def _converted(value, name: str) -> np.ndarray:
    """``value`` as a float64 array, or the ``ValueError`` of :func:`as_float_array`."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", np.exceptions.ComplexWarning)
            raw = np.asarray(value)
            if np.iscomplexobj(raw):
                raise ValueError(
                    f"Expected {name} to be real, got complex values {_describe(value)}: "
                    "quaternions and angles are real numbers"
                )
            if (
                raw.dtype.kind in "USV"
                or raw.dtype == object
                and any(
                    isinstance(v, (str, bytes, complex)) or v is None for v in raw.ravel().tolist()
                )
            ):
                raise ValueError(f"Expected {name} to be a numeric array, got {_describe(value)}")
            arr = np.asarray(raw, dtype=np.float64)
    except ValueError as exc:
        if str(exc).startswith("Expected"):
            raise
        raise ValueError(
            f"Expected {name} to be a numeric array, got {_describe(value)}: {exc}"
        ) from None
    except (TypeError, OverflowError, np.exceptions.ComplexWarning) as exc:
        raise ValueError(
            f"Expected {name} to be a numeric array, got {_describe(value)}: {exc}"
        ) from None
    return arr


def _checked_shape(arr: np.ndarray, name: str, last, min_ndim: int) -> np.ndarray:
    if last is not None and (arr.ndim < 1 or arr.shape[-1] != last):
        raise ValueError(
            f"Expected {name} with shape (..., {last}), got array with shape {arr.shape}"
        )
    if arr.ndim < min_ndim:
        raise ValueError(
            f"Expected {name} with at least {min_ndim} dimension(s), got shape {arr.shape}"
        )
    finite = np.isfinite(arr)
    if not finite.all():
        bad = ~finite
        if last is not None:
            bad = bad.any(axis=-1)
        where = first_bad_index(bad)
        raise ValueError(f"{name}{where} contains NaN or inf (or a value too large for float64)")
    return arr


def row_norm(arr: np.ndarray) -> np.ndarray:
    """``np.linalg.norm(arr, axis=-1)`` of a real float array without its dispatch: numpy's
    own operations for a vector norm (the square root of the add-reduce of ``arr * arr``), so
    the same values to the last bit, in a third of the time on a 50-row array. No
    validation."""
    return np.sqrt(np.add.reduce(arr * arr, axis=-1))


def scaled_rows(arr: np.ndarray):
    """``(scaled, m, s)`` of the rows (last axis) of ``arr``: ``m`` the largest absolute
    component of each, ``scaled`` the row divided by it (a zero row by 1) and ``s`` the norm
    of ``scaled``. The row's norm is ``m * s`` and its unit row ``scaled / s``, and neither
    overflows nor underflows on the way (``[1e200, 0, 0, 0]``: m = 1e200, s = 1). The one
    way quatplan takes a norm that must not overflow. No validation.

    Examples
    --------
    >>> scaled, m, s = scaled_rows(np.array([[3e200, 4e200], [0.0, 0.0]]))
    >>> scaled.tolist(), m.tolist(), s.tolist()
    ([[0.75, 1.0], [0.0, 0.0]], [4e+200, 0.0], [1.25, 0.0])
    """
    m = np.abs(arr).max(axis=-1)
    scaled = arr / np.where(m > 0, m, 1.0)[..., None]
    return scaled, m, row_norm(scaled)


def zero_norm(n) -> np.ndarray:
    """Which of the norms ``n`` count as zero: below :data:`ZERO_NORM_TOL` (a quaternion with
    no rotation, an axis with no direction). The rule for every such check."""
    return np.asarray(n) < ZERO_NORM_TOL


def off_unit_norm(n) -> np.ndarray:
    """Which of the norms ``n`` are not 1 for a unit quaternion: off by more than
    :data:`UNIT_NORM_TOL` (NaN is not off; inf is). The rule for every such check."""
    return np.abs(np.asarray(n) - 1.0) > UNIT_NORM_TOL


def safe_norm(arr: np.ndarray) -> np.ndarray:
    """Euclidean norm over the last axis without overflow or underflow: the vector is scaled by
    its largest absolute component first (:func:`scaled_rows`), so ``[1e200, 0, 0, 0]`` has
    norm 1e200, not inf. No validation."""
    _, m, s = scaled_rows(arr)
    return m * s


def unit_rows(arr: np.ndarray, name: str, what: str) -> np.ndarray:
    """``arr / |arr|`` over the last axis, overflow-safe; zero rows raise ``ValueError``.

    ``what`` names the thing in the message ("zero quaternion; it has no rotation").
    """
    scaled, m, s = scaled_rows(arr)
    zero = ~(m > 0)
    if zero.any():
        raise ValueError(f"{name}{first_bad_index(zero)} is a {what}")
    return scaled / s[..., None]


def angle_unit_scale(unit, name: str = "angle_unit") -> float:
    """The factor from radians to ``unit`` (a key of :data:`ANGLE_UNITS`: 1 for "rad",
    180/pi for "deg"); ``ValueError`` naming ``name`` otherwise. Rates stay in radians inside
    quatplan: the factor is for showing them."""
    if not isinstance(unit, str) or unit not in ANGLE_UNITS:
        raise ValueError(f"Expected {name} to be one of {', '.join(ANGLE_UNITS)}, got {unit!r}")
    return ANGLE_UNITS[unit]


def check_quaternion(q, name: str = "q", unit: bool = True, normalize: bool = False) -> np.ndarray:
    """Validate quaternions ``(w, x, y, z)`` of shape ``(..., 4)`` and return them as float64.

    Parameters
    ----------
    q : array-like, shape (..., 4)
    name : str
        Argument name used in messages.
    unit : bool
        Require unit norm within :data:`UNIT_NORM_TOL`; accepted quaternions are returned
        divided by their norm (so the result is unit to rounding).
    normalize : bool
        Divide by the norm instead of requiring unit norm (a zero quaternion is still refused).

    Returns
    -------
    q : ndarray, shape (..., 4)
        A new array (never a view of the caller's data).
    """
    arr = as_float_array(q, name, last=4)
    # the norm and the unit rows from one scaling by the largest component
    scaled, m, scaled_norm = scaled_rows(arr)
    n = m * scaled_norm
    zero = zero_norm(n)
    if zero.any():
        raise ValueError(f"{name}{first_bad_index(zero)} is a zero quaternion; it has no rotation")
    if not (normalize or unit):
        return arr.copy()
    if not normalize:
        off = off_unit_norm(n)
        if off.any():
            where = first_bad_index(off)
            bad_norm = float(n[tuple(np.argwhere(off)[0])]) if n.ndim else float(n)
            raise ValueError(
                f"{name}{where} has norm {bad_norm:.7g}, not 1 (tolerance {UNIT_NORM_TOL:g}); "
                "unit quaternions are required: pass normalize=True or call quatplan.normalize() "
                "first (values rounded to 3 decimals, as printed in the paper, need this)"
            )
    return scaled / scaled_norm[..., None]  # no zero row is left (refused above)


def check_keys(keys, name: str = "keys", normalize: bool = False, min_keys: int = 2) -> np.ndarray:
    """Validate a sequence of key quaternions, shape ``(n, 4)`` with ``n >= min_keys``."""
    arr = check_quaternion(keys, name, normalize=normalize)
    if arr.ndim != 2:
        raise ValueError(f"Expected {name} with shape (n, 4), got array with shape {arr.shape}")
    if arr.shape[0] < min_keys:
        raise ValueError(
            f"Expected at least {min_keys} key quaternions in {name}, got {arr.shape[0]}"
        )
    return arr


#: Key times must span at least this and at most the inverse (in any unit), and no interval may
#: be shorter than ``TIME_RESOLUTION`` times the span: beyond these, rates (1/dt), accelerations
#: (1/dt^2) and jerks (1/dt^3) leave float64's range or drown in the rounding of the times.
TIME_SPAN_LIMIT = 1e50
TIME_RESOLUTION = 1e-12


def first_not_increasing(t) -> int | None:
    """The index ``j`` of the first time that is not greater than the one before it
    (``t[j] <= t[j - 1]``, or NaN), or None if ``t`` (1-D) increases strictly. The rule for
    key times, in an array (:func:`check_times`) and in a file (:func:`quatplan.read_poses`).

    Examples
    --------
    >>> first_not_increasing([0.0, 1.0, 1.0, 2.0]), first_not_increasing([0.0, 0.5])
    (2, None)
    """
    with np.errstate(over="ignore", invalid="ignore"):
        bad = ~(np.diff(t) > 0)
    return int(np.argmax(bad)) + 1 if bad.any() else None


def check_times(times, n_keys: int, name: str = "times", lines=None) -> np.ndarray:
    """Validate key times: shape ``(n_keys,)``, finite, strictly increasing, within range.

    ``lines``: the file line of each key (1-based, as :func:`quatplan.read_poses` gives them);
    with it a message names the file's lines ("line 3: time ...") instead of the array's
    0-based indices ("times[1] - times[0] ...")."""
    t = as_float_array(times, name)
    if t.shape != (n_keys,):
        raise ValueError(f"Expected {name} with shape ({n_keys},), one per key, got {t.shape}")
    j = first_not_increasing(t)
    if j is not None and lines is not None:
        raise ValueError(
            f"line {int(lines[j])}: time {float(t[j])!r} is not greater than "
            f"{float(t[j - 1])!r} on line {int(lines[j - 1])}: key times must "
            "be strictly increasing"
        )
    if j is not None:
        raise ValueError(
            f"{name}[{j}] = {float(t[j])!r} is not greater than {name}[{j - 1}] = "
            f"{float(t[j - 1])!r}: key times must be strictly increasing"
        )
    with np.errstate(over="ignore", invalid="ignore"):
        dt = np.diff(t)
        span = float(t[-1] - t[0])
    if not (1.0 / TIME_SPAN_LIMIT <= span <= TIME_SPAN_LIMIT):
        what = name if lines is None else f"lines {int(lines[0])} to {int(lines[-1])}: times"
        raise ValueError(
            f"{what} span {span:g} (from {float(t[0]):g} to {float(t[-1]):g}) is "
            f"outside [{1 / TIME_SPAN_LIMIT:g}, {TIME_SPAN_LIMIT:g}]: rates in "
            "that unit would overflow; rescale the times"
        )
    short = dt < TIME_RESOLUTION * span
    if short.any() and lines is not None:
        j = int(np.argmax(short)) + 1

        def shown(x):  # as the file likely has it: shortest round trip, no ".0"
            return repr(float(x)).removesuffix(".0")

        raise ValueError(
            f"line {int(lines[j])}: time {shown(t[j])} is {float(dt[j - 1]):g} "
            f"after {shown(t[j - 1])} on line {int(lines[j - 1])}, less than "
            f"{TIME_RESOLUTION:g} of the whole span {span:g}: the two keys are "
            "numerically at the same time"
        )
    if short.any():
        j = int(np.argmax(short)) + 1
        raise ValueError(
            f"{name}[{j}] - {name}[{j - 1}] = {float(dt[j - 1]):g} is shorter than "
            f"{TIME_RESOLUTION:g} of the whole span {span:g}: the two keys are "
            "numerically at the same time"
        )
    return t


def check_parameter(value, name: str, low: float, high: float, what: str = "") -> np.ndarray:
    """Validate a finite parameter array within the closed interval ``[low, high]``.

    ``what`` is added to the message to say where the interval comes from ("the key times").
    """
    arr = as_float_array(value, name)
    out = (arr < low) | (arr > high)
    if out.any():
        where = first_bad_index(out)
        bad = float(arr[tuple(np.argwhere(out)[0])]) if arr.ndim else float(arr)
        extra = f" ({what})" if what else ""
        raise ValueError(f"{name}{where} = {bad!r} is outside [{low:g}, {high:g}]{extra}")
    return arr


def check_choice(value, name: str, choices) -> str:
    """Validate a string option against ``choices`` (any iterable of strings)."""
    options = list(choices)
    if not isinstance(value, str) or value not in options:
        raise ValueError(f"Expected {name} to be one of {sorted(options)}, got {_describe(value)}")
    return value


@overload
def check_positive(
    value, name: str, integer: Literal[True], minimum: float | None = None
) -> int: ...
@overload
def check_positive(
    value, name: str, integer: Literal[False] = False, minimum: float | None = None
) -> float: ...
def check_positive(value, name: str, integer: bool = False, minimum=None) -> float | int:
    """Validate a finite real number > 0 (or >= ``minimum``); ``integer=True`` requires an int."""
    if type(value) not in (float, int) and (
        isinstance(value, bool) or not isinstance(value, numbers.Real)
    ):
        kind = "an integer" if integer else "a number"
        raise ValueError(f"Expected {name} to be {kind}, got {_describe(value)}")
    number = cast(float, value)  # a numbers.Real: int() and float() take it
    if integer and int(number) != value:
        raise ValueError(f"Expected {name} to be an integer, got {_describe(value)}")
    v = int(number) if integer else float(number)
    if not np.isfinite(v):
        raise ValueError(f"Expected {name} to be finite, got {value!r}")
    if minimum is None:
        if not v > 0:
            raise ValueError(f"Expected {name} to be > 0, got {value!r}")
    elif v < minimum:
        raise ValueError(f"Expected {name} to be >= {minimum}, got {value!r}")
    return v


def check_bool(value, name: str) -> bool:
    """Validate a boolean flag (``True``/``False``, numpy bools included)."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"Expected {name} to be True or False, got {_describe(value)}")
    return bool(value)


#: The limits :func:`quatplan.time_optimal` accepts (rad/s and rad/s^2, or a tool path's length
#: unit per second and per second squared): far beyond any arm's, where the squared speeds of
#: the timing stay well inside double precision.
LIMIT_RANGE = (1e-12, 1e12)


def check_curve(curve):
    """Validate the duck-typed curve interface the timing takes (:func:`quatplan.time_optimal`):
    callable, with ``domain`` two finite numbers ``lo < hi`` and ``knots`` strictly increasing
    from ``lo`` to ``hi``; return ``(lo, hi, knots)``."""
    if not callable(curve):
        raise ValueError(f"Expected curve to be callable as curve(u, order, ...), got {curve!r}")
    for attr in ("domain", "knots"):
        if not hasattr(curve, attr):
            raise ValueError(
                f"Expected curve to have a '{attr}' attribute (the interface of quatplan.Curve)"
            )
    try:
        lo, hi = (float(v) for v in curve.domain)
    except (TypeError, ValueError):
        raise ValueError(
            f"Expected curve.domain to be two numbers (lo, hi), got {curve.domain!r}"
        ) from None
    if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
        raise ValueError(f"Expected curve.domain with finite lo < hi, got {(lo, hi)!r}")
    knots = as_float_array(curve.knots, "curve.knots")
    if knots.ndim != 1 or knots.size < 2:
        raise ValueError(f"Expected curve.knots of shape (n,) with n >= 2, got {knots.shape}")
    if np.any(np.diff(knots) <= 0):
        raise ValueError("Expected curve.knots to be strictly increasing")
    if knots[0] != lo or knots[-1] != hi:
        raise ValueError(
            f"Expected curve.knots to start at curve.domain[0] = {lo:g} and end at "
            f"curve.domain[1] = {hi:g}, got {knots[0]:g} .. {knots[-1]:g}"
        )
    return lo, hi, knots


def check_limit(value, name: str, per_axis: bool, unit: str = "rad/s or rad/s^2") -> np.ndarray:
    """Validate a limit of the timing (a velocity or an acceleration): positive, finite and
    within :data:`LIMIT_RANGE` (``unit`` names its unit in the message); a number, or with
    ``per_axis`` a number or 3 numbers, returned as shape (3,)."""
    arr = as_float_array(value, name)
    if per_axis:
        if arr.shape not in ((), (3,)):
            raise ValueError(
                f"Expected {name} to be a number or 3 numbers (per axis), got shape {arr.shape}"
            )
        arr = np.broadcast_to(arr, (3,)).astype(float)
    elif arr.shape != ():
        raise ValueError(
            f"Expected {name} to be a number (a limit on the norm; pass "
            f"per_axis=True for per-axis limits), got shape {arr.shape}"
        )
    if np.any(arr <= 0):
        raise ValueError(f"Expected {name} > 0, got {value!r}")
    if np.any(arr < LIMIT_RANGE[0]) or np.any(arr > LIMIT_RANGE[1]):
        raise ValueError(
            f"Expected {name} between {LIMIT_RANGE[0]:g} and {LIMIT_RANGE[1]:g} "
            f"({unit}), got {value!r}: quatplan times paths within these limits, "
            "far beyond any arm's, where the squared speeds of the timing stay "
            "well inside double precision"
        )
    return arr

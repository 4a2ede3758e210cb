"""Checks for curve methods, public so that a method's author (and quatplan's own tests) can run
the properties every method must have on the families of keys readers bring.

A new method's test can be as short as::

    from quatplan.testing import check_method

    def test_my_method_has_every_property():
        check_method("my_method")

which builds the method on every family of :data:`FAMILIES` (with no times, uniform times and
uneven times, a few seeds each) and checks, with messages naming the method, family and
property:

- unit norm to 1e-12, passing through the keys from both sides, finite rates;
- the same rotations whatever sign each key is given with (``q`` and ``-q``);
- angular velocity and acceleration equal to finite differences of the values and of the
  velocity (fourth-order central differences);
- the continuity the class declares (:attr:`quatplan.Curve.continuity`) found at every knot by
  :func:`quatplan.knot_smoothness`, and verdicts that do not change when every time is
  multiplied by k in 1e-3..1e3;
- a refusal only as a ``ValueError`` whose message names ``keys`` or ``times``.

The families are numpy-seeded (:func:`key_family`), so hypothesis can draw their parameters
(``tests/test_properties.py`` does) and a failure is reproduced from its seed. numpy only.
"""

from __future__ import annotations

import contextlib

import numpy as np

from ._algebra import conjugate, from_axis_angle, multiply, normalize
from ._curve import _REGISTRY, METHODS, Curve
from .smoothness import knot_smoothness

#: The families of keys, each a way readers' keys are hard: random poses; half turns; opposite
#: pairs (a key followed by its negative, the same pose); steps of 179.999 deg; near-identical
#: keys (1e-6 rad apart); holds (a key repeated); turns about the body y axis only (the Hopf
#: fibre); full turns (keys at multiples of 360 deg).
FAMILIES = (
    "random",
    "half turns",
    "opposite pairs",
    "179.999 deg",
    "near-identical",
    "holds",
    "about body y",
    "full turns",
)
#: Key times: none, uniform (0.25 apart), uneven (neighbouring intervals up to 1000 times apart).
TIMINGS = ("none", "uniform", "uneven")


def _unit(v) -> np.ndarray:
    v = np.asarray(v, float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def key_family(family: str, n: int, seed: int, timing: str = "none"):
    """Keys ``(n, 4)`` of one of :data:`FAMILIES` and times (``None`` or ``(n,)``) of one of
    :data:`TIMINGS`, from ``numpy.random.default_rng(seed)``."""
    if family not in FAMILIES:
        raise ValueError(f"Expected family to be one of {list(FAMILIES)}, got {family!r}")
    if timing not in TIMINGS:
        raise ValueError(f"Expected timing to be one of {list(TIMINGS)}, got {timing!r}")
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 2:
        raise ValueError(f"Expected n to be an integer >= 2, got {n!r}")
    rng = np.random.default_rng(seed)
    q0 = _unit(rng.normal(size=4))
    if family == "random":
        keys = _unit(rng.normal(size=(n, 4)))
    elif family in ("half turns", "179.999 deg", "near-identical"):
        angle = {"half turns": np.pi, "179.999 deg": np.radians(179.999), "near-identical": 1e-6}
        steps = from_axis_angle(_unit(rng.normal(size=(n - 1, 3))), angle[family])
        chain = [q0]
        for s in steps:
            chain.append(multiply(chain[-1], s))
        keys = np.array(chain)
    elif family == "opposite pairs":
        base = _unit(rng.normal(size=(n, 4)))
        keys = base.copy()
        keys[1::2] = -base[:-1:2][: len(keys[1::2])]
    elif family == "holds":
        keys = _unit(rng.normal(size=(n, 4)))
        repeat = rng.integers(0, 2, n).astype(bool)
        for j in range(1, n):
            if repeat[j]:
                keys[j] = keys[j - 1]
    elif family == "about body y":
        keys = multiply(q0, from_axis_angle([0, 1, 0], np.cumsum(rng.uniform(-2.5, 2.5, n))))
    else:  # full turns: keys at multiples of 360 deg about one axis, mixed with others
        axis = _unit(rng.normal(size=3))
        keys = from_axis_angle(axis, rng.choice([0.0, 2 * np.pi, np.pi / 3, 4 * np.pi], size=n))
    if timing == "none":
        times = None
    elif timing == "uniform":
        times = 0.25 * np.arange(n)
    else:
        times = np.concatenate(([0.0], np.cumsum(10.0 ** rng.uniform(-1.5, 1.5, n - 1))))
    return normalize(keys), times


def assert_same_rotation(a, b, atol: float = 1e-12, err_msg: str = "") -> None:
    """Assert that quaternions ``a`` and ``b`` are the same rotations: equal up to the sign of
    each (``q`` and ``-q``)."""
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    sign = np.where(np.einsum("...i,...i->...", a, b) < 0, -1.0, 1.0)[..., None]
    np.testing.assert_allclose(a, sign * b, atol=atol, rtol=0, err_msg=err_msg)


def random_unit_quaternions(rng, n: int) -> np.ndarray:
    """``n`` unit quaternions ``(n, 4)`` uniform on the sphere, from the numpy generator
    ``rng``."""
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def build(keys, method: str, times=None) -> Curve | None:
    """The curve, or ``None`` where the method refuses the keys with a ``ValueError`` that says
    why (its message names ``keys`` or ``times``); any other refusal fails."""
    try:
        return Curve(keys, method, times=times)
    except ValueError as exc:
        message = str(exc)
        assert "keys" in message or "times" in message, f"{method} refused: {message}"
        return None


def segment_samples(curve: Curve, per: int = 17):
    """Segment indices ``i``, local parameters ``h`` (``per - 2`` inside each segment, no knot)
    and the curve parameter ``u`` of those samples."""
    h = np.linspace(0.0, 1.0, per)[1:-1]
    i = np.repeat(np.arange(curve.n_keys - 1), h.size)
    hh = np.tile(h, curve.n_keys - 1)
    return i, hh, curve.knots[i] + hh * curve.dt[i]


def _central(curve: Curve, i, h, e, order: int) -> np.ndarray:
    """d/du of ``curve.on_segments(i, h, order)`` by the fourth-order central difference with
    step ``e`` in ``h`` (error O(e^4))."""

    def at(k):
        return curve.on_segments(i, h + k * e, order)

    return (8.0 * (at(1) - at(-1)) - (at(2) - at(-2))) / (12.0 * e * curve.dt[i])[:, None]


def check_values(curve: Curve, keys, label: str = "") -> None:
    """Unit norm, the keys passed from both sides, finite rates."""
    label = label or curve.method
    _, _, u = segment_samples(curve)
    q = curve(u)
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-12, err_msg=label)
    for side in ("left", "right"):
        assert_same_rotation(curve(curve.knots, side=side), keys, 1e-12, f"{label}, {side}")
    assert np.all(np.isfinite(curve(u, 1))) and np.all(np.isfinite(curve(u, 2))), label


def check_rates(curve: Curve, label: str = "") -> None:
    """Angular velocity and acceleration (world frame) against finite differences."""
    label = label or curve.method
    i, h, u = segment_samples(curve, per=7)
    w = curve(u, 1)
    # a step that turns the curve by at most ~1e-3 rad, in a fourth-order central difference:
    # accurate on fast segments too (uneven times can make a C2 curve turn thousands of rad in
    # one segment, where the values themselves carry 1e-11 of rounding: a second-order
    # difference over 1e-6 rad then errs by 1e-5)
    e = 1e-3 / (1.0 + np.linalg.norm(w, axis=1) * curve.dt[i])
    fd = 2 * multiply(_central(curve, i, h, e, 0), conjugate(curve.on_segments(i, h, 0)))
    scale = 1.0 + np.abs(w).max()
    np.testing.assert_allclose(w, fd[:, 1:], atol=1e-6 * scale, err_msg=f"{label}: velocity")
    fda = _central(curve, i, h, e, 1)
    if not curve.analytic_acceleration:  # one-sided differences inside the segment
        e = 1e-4
        h = np.clip(h, 2e-4, 1 - 2e-4)
        u = curve.knots[i] + h * curve.dt[i]
        wp, wm = curve.on_segments(i, h + e, 1), curve.on_segments(i, h - e, 1)
        fda = (wp - wm) / (2 * e * curve.dt[i])[:, None]
    a = curve(u, 2)
    np.testing.assert_allclose(
        a, fda, atol=1e-5 * (1.0 + np.abs(a).max()), err_msg=f"{label}: acceleration"
    )


def check_continuity(curve: Curve, label: str = "") -> None:
    """The continuity the curve's class declares, at every knot: ``continuity`` at any key
    times, ``continuity_without_times`` without them."""
    label = label or curve.method
    if curve.times is None:
        claim = curve.continuity_without_times or curve.continuity
    else:
        claim = curve.continuity
    rep = knot_smoothness(curve)
    if claim in ("C1", "C2"):
        assert rep.c1, f"{label}: declares {claim}, {rep.verdict}"
    if claim == "C2":
        assert rep.c2, f"{label}: declares {claim}, {rep.verdict}"


def check_sign_invariance(method: str, keys, times, flips, label: str = "") -> None:
    """The same rotations and rates whichever sign each key is given with (``flips``: +-1)."""
    label = label or method
    a = build(keys, method, times)
    b = build(keys * np.asarray(flips, float)[:, None], method, times)
    if a is None or b is None:
        assert a is None and b is None, f"{label}: refused one sign only"
        return
    _, _, u = segment_samples(a)
    assert_same_rotation(a(u), b(u), atol=1e-9, err_msg=label)
    wa = a(u, 1)
    np.testing.assert_allclose(wa, b(u, 1), atol=1e-7 * (1 + np.abs(wa).max()), err_msg=label)


def check_time_unit(method: str, keys, times, k: float, label: str = "") -> None:
    """The same knot verdicts, and the same relative jumps where they are real, when every
    time is multiplied by ``k``."""
    label = label or method
    times = np.arange(len(keys), dtype=float) if times is None else np.asarray(times, float)
    a, b = build(keys, method, times), build(keys, method, times * k)
    if a is None or b is None:
        return
    ra, rb = knot_smoothness(a), knot_smoothness(b)
    assert [(x.c1, x.c2) for x in ra] == [(x.c1, x.c2) for x in rb], label
    real = [x.omega_jump_rel > 1e-6 for x in ra]  # jumps above rounding scale exactly
    np.testing.assert_allclose(
        [x.omega_jump_rel for x, r in zip(ra, real, strict=True) if r],
        [x.omega_jump_rel for x, r in zip(rb, real, strict=True) if r],
        rtol=1e-6,
        err_msg=label,
    )


def check_case(method: str, family: str, n: int, seed: int, timing: str) -> bool:
    """Every check on one case of a family; False where the method refused the keys."""
    keys, times = key_family(family, n, seed, timing)
    label = f"{method}, {family}, n={n}, seed={seed}, times {timing}"
    curve = build(keys, method, times)
    if curve is None:
        return False
    check_values(curve, keys, label)
    check_rates(curve, label)
    check_continuity(curve, label)
    flips = np.where(np.random.default_rng(seed + 1).random(n) < 0.5, -1.0, 1.0)
    check_sign_invariance(method, keys, times, flips, label)
    for k in (1e-3, 1e3):
        check_time_unit(method, keys, times, k, label)
    return True


def check_method(method: str, seeds=(0, 1), sizes=(2, 5)) -> int:
    """Every check on every family and timing, for each seed and number of keys; returns the
    number of cases built (a method that refuses every case of a family fails)."""
    if method not in METHODS:
        raise ValueError(f"Expected method to be one of {list(METHODS)}, got {method!r}")
    built = 0
    for family in FAMILIES:
        here = sum(
            check_case(method, family, n, seed, timing)
            for timing in TIMINGS
            for n in sizes
            for seed in seeds
        )
        assert here > 0, f"{method} refused every case of the family {family!r}"
        built += here
    return built


@contextlib.contextmanager
def methods_defined_here():
    """A block in which ``Curve`` subclasses may be defined for a test: when it ends the
    registry is as it was before (the methods they registered removed, in its order), so other
    tests see :data:`quatplan.METHODS` unchanged."""
    before = dict(_REGISTRY)
    try:
        yield
    finally:
        _REGISTRY.clear()
        _REGISTRY.update(before)

"""Symbolic derivations with sympy: the Hopf map (eq. 10) and the construction curve (eq. 13).

Both are derived from sympy's own Hamilton product (:class:`sympy.algebras.Quaternion`), not
typed in, so they are an independent check of the numeric code in quatplan.
"""

from __future__ import annotations

import sympy as sp
from sympy.algebras.quaternion import Quaternion


def quaternion_symbols(prefix: str, start: int = 0, real: bool = True):
    """Four sympy symbols ``prefix{start}..prefix{start+3}``."""
    return sp.symbols(f"{prefix}{start}:{start + 4}", real=real)


def rotated_axis(q=None, axis=(0, 1, 0)):
    """Components of ``q (0, axis) q*`` (eq. 7, with ``q* = q^-1`` for a unit quaternion),
    as three sympy expressions in the components of ``q``."""
    if q is None:
        q = quaternion_symbols("q")
    qq = Quaternion(*q)
    v = qq * Quaternion(0, *axis) * Quaternion(q[0], -q[1], -q[2], -q[3])
    return tuple(sp.expand(c) for c in (v.b, v.c, v.d))


def hopf_map(q=None):
    r"""The Hopf map of eq. (10), derived from the quaternion product.

    The map is the body y-axis :math:`v = q\,(0, 0, 1, 0)\,q^*` with the components relabelled
    ``(X, Y, Z) = (v_z, -v_x, v_y)``; for a unit quaternion :math:`v_y = w^2 - x^2 + y^2 - z^2`
    exactly (no unit-norm substitution is made: the product gives that polynomial directly).

    Parameters
    ----------
    q : tuple of 4 sympy expressions, optional
        Defaults to real symbols ``q0, q1, q2, q3`` (``q0 = w``).

    Returns
    -------
    (X, Y, Z) : tuple of sympy expressions
    """
    vx, vy, vz = rotated_axis(q, axis=(0, 1, 0))
    return (vz, -vx, vy)


def construction_curve_expansion(a=None, b=None, c=None):
    r"""Eq. (13): the components (W, X, Y, Z) of :math:`s = P_0^{-1} P(t)\, s_0` (eq. 12).

    Parameters
    ----------
    a : tuple of 4 sympy expressions, optional
        ``P0``; defaults to symbols ``a0..a3``. Its inverse is taken as the conjugate (unit
        quaternion), as the paper does.
    b : tuple of 4, optional
        ``P(t)``; defaults to ``b0..b3``.
    c : tuple of 3, optional
        ``s0 = (0, c1, c2, c3)``; defaults to ``c1, c2, c3``.

    Returns
    -------
    (W, X, Y, Z) : tuple of sympy expressions, expanded
    """
    if a is None:
        a = quaternion_symbols("a")
    if b is None:
        b = quaternion_symbols("b")
    if c is None:
        c = sp.symbols("c1:4", real=True)
    s = (Quaternion(a[0], -a[1], -a[2], -a[3]) * Quaternion(*b)) * Quaternion(0, *c)
    return tuple(sp.expand(x) for x in (s.a, s.b, s.c, s.d))


def printed_hopf_map_reading(q=None):
    """Eq. (10) as read in :func:`quatplan.hopf`, typed in for comparison with the derivation."""
    if q is None:
        q = quaternion_symbols("q")
    w, x, y, z = q
    return (2 * (w * x + y * z), 2 * (w * z - x * y), w**2 - x**2 + y**2 - z**2)


def printed_construction_curve(a=None, b=None, c=None, expand: bool = True):
    """Eq. (13) transcribed from the paper, term by term, for comparison with the derivation.

    With ``expand=False`` the four brackets that the printed form shares between components are
    kept, as an implementation would compute them (for :func:`operation_counts`).
    """
    if a is None:
        a = quaternion_symbols("a")
    if b is None:
        b = quaternion_symbols("b")
    if c is None:
        c = sp.symbols("c1:4", real=True)
    a0, a1, a2, a3 = a
    b0, b1, b2, b3 = b
    c1, c2, c3 = c
    d = a0 * b0 + a1 * b1 + a2 * b2 + a3 * b3
    e1 = a0 * b1 - a1 * b0 - a2 * b3 + a3 * b2
    e2 = a0 * b2 - a2 * b0 + a1 * b3 - a3 * b1
    e3 = a0 * b3 - a1 * b2 + a2 * b1 - a3 * b0
    W = -c1 * e1 - c2 * e2 - c3 * e3
    X = c1 * d - c2 * e3 + c3 * e2
    Y = c2 * d + c1 * e3 - c3 * e1
    Z = c3 * d - c1 * e2 + c2 * e1
    return tuple(sp.expand(v) if expand else v for v in (W, X, Y, Z))


def printed_hopf_map(q=None):
    """Eq. (10) exactly as printed, in the paper's five symbols ``q0..q4`` (an index slip)."""
    if q is None:
        q = sp.symbols("q0:5", real=True)
    q0, q1, q2, q3, q4 = q
    return (2 * (q0 * q1 + q3 * q4), 2 * (q0 * q4 - q2 * q3), q0**2 - q1**2 + q3**2 - q4**2)


#: How many ways there are to read the printed eq. (10)'s five symbols ``q0..q4`` as components
#: of ``(w, x, y, z)``: each as one of four, 4**5 (:func:`eq10_readings` tries each).
EQ10_READINGS = 4**5


def eq10_readings(points, images, tol: float):
    """Every way to read the printed eq. (10)'s five symbols as components of ``(w, x, y, z)``.

    Each of ``q0..q4`` is mapped to one of ``w, x, y, z`` (4**5 = 1024 readings); a reading is
    kept when it maps every quaternion of ``points`` to its image in ``images`` within ``tol``.

    Parameters
    ----------
    points : array-like, shape (m, 4)
        Quaternions ``(w, x, y, z)``.
    images : array-like, shape (m, 3)
        Their Hopf images as printed.
    tol : float
        Largest accepted absolute difference.

    Returns
    -------
    list of dict
        The matching readings, each a dict ``{"q0": "w", ...}``.
    """
    import itertools

    import numpy as np

    points = np.asarray(points, dtype=float)
    images = np.asarray(images, dtype=float)
    syms = sp.symbols("q0:5", real=True)
    f = sp.lambdify(syms, printed_hopf_map(syms), "numpy")
    names = "wxyz"
    found = []
    choices = list(itertools.product(range(4), repeat=5))
    assert len(choices) == EQ10_READINGS
    for choice in choices:
        vals = f(*(points[:, c] for c in choice))
        img = np.stack([np.broadcast_to(v, points.shape[:1]) for v in vals], axis=1)
        if np.abs(img - images).max() <= tol:
            found.append({f"q{j}": names[c] for j, c in enumerate(choice)})
    return found


def operation_counts(exprs, shared: bool = True) -> dict:
    """Arithmetic operations needed to evaluate ``exprs``, counted by sympy.

    Parameters
    ----------
    exprs : sequence of sympy expressions
    shared : bool
        Count after common-subexpression elimination (``sympy.cse``), as an implementation
        that computes each shared bracket once would.

    Returns
    -------
    dict
        ``{"mul": ..., "add": ..., "total": ...}``; a subtraction counts as an addition, a square
        as a multiplication, and a multiplication by -1 is not counted.
    """
    exprs = list(exprs)
    if shared:
        reps, reduced = sp.cse(exprs)
        parts = [e for _, e in reps] + list(reduced)
    else:
        parts = exprs
    counts = {"mul": 0, "add": 0}
    for e in parts:
        v = sp.count_ops(e, visual=True)
        v = v.subs(
            {
                sp.Symbol("NEG"): 0,
                sp.Symbol("SUB"): sp.Symbol("ADD"),
                sp.Symbol("POW"): sp.Symbol("MUL"),
            }
        )
        d = {str(s): int(c) for s, c in (v.as_coefficients_dict().items() if v != 0 else [])}
        counts["mul"] += d.get("MUL", 0)
        counts["add"] += d.get("ADD", 0)
    counts["total"] = counts["mul"] + counts["add"]
    return counts

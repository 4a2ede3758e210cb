r"""The worked example of the first author's C2 paper and its printed numbers.

Y. Pu, Y. Shi, X. Lin, Y. Hu, Z. Li, "C2-Continuous Orientation Planning for Robot End-Effector
with B-Spline Curve Based on Logarithmic Quaternion", *Mathematical Problems in Engineering*
2020, article 2543824, doi:10.1155/2020/2543824 (open access). quatplan's ``log_bspline`` is
its construction; notebook 10 checks it against this example, number by number, as notebook 03
checks the Hopf paper (whose printed numbers are in :mod:`quatplan.app.paper`).

What is here, and where it comes from
-------------------------------------
- **Table 2** (the key knots :math:`P_1..P_4` and the control points :math:`d_0..d_5`),
  **Table 4** (segment 2, :math:`P_2 \to P_3`) and **Table 5** (segment 3, :math:`P_3 \to P_4`),
  from the article's table pages (:data:`SOURCES`), transcribed twice: the stored text as it
  reads (:data:`TABLE2_RAW`, :data:`TABLE4_RAW`, :data:`TABLE5_RAW`: cells run together, as
  ``"20.20.2690.697−0.120..."``), parsed by :func:`parse_row` and :func:`parse_table2`, and
  typed by hand (:data:`PRINTED_KNOTS`, :data:`PRINTED_CONTROL_POINTS`,
  :data:`PRINTED_TABLE4`, :data:`PRINTED_TABLE5`); ``tests/test_c2paper.py`` checks that the
  two readings agree cell by cell, and that every printed row is consistent in itself (its
  point is its angle times its axis, its quaternion is :math:`(\cos\frac\theta2,
  \sin\frac\theta2\,\mathbf{a})`: :func:`row_checks`).
- **Table 1** (the four key orientations) could not be retrieved. :data:`TABLE1_RECONSTRUCTED`
  rebuilds it from what is printed elsewhere: keys 2-4 appear in full (point, angle, axis,
  quaternion) in the first and last rows of Tables 4-5, key 1 only as :math:`P_1` of Table 2.
  :data:`KEY_POSES` are the exact poses these round from (60 deg about z, 45 deg about y,
  90 deg about x, 90 deg about :math:`(2, 4, 5)/\sqrt{45}`): an inference, not print.
- **Table 3** (segment 1) could not be retrieved (:data:`PRINTED_TABLE3` is None); notebook 10
  shows what the construction predicts for it.

Conventions of the print: the "logarithm point" of a key is its rotation vector
:math:`\theta\,\mathbf{a} = 2\ln q` (twice quatplan's :func:`quatplan.log`); a row of
Tables 3-5 is ``SN, u, x, y, z, theta, a, b, c, q0, q1, q2, q3``: the B-spline point, its
length (the rotation angle, rad), its direction (the unit axis) and the unit quaternion
:math:`q_0 + q_1 i + q_2 j + q_3 k`.

What the print shows, found by the functions below (notebook 10 has the evidence): the
example's curve is the uniform cubic B-spline with its **end control points repeated**,
:math:`d_0 = d_1`, :math:`d_5 = d_4` (``Curve(keys, "log_bspline", ends="repeated")``), not the
natural spline; Table 2 prints :math:`d_0` and :math:`d_1` with z = 0.307 for 1.307 and labels
:math:`d_4` "d5"; and the interior rows of Tables 4-5, labelled u = 0.2, 0.5, 0.8, were evaluated
at u - 0.02 (:data:`PRINT_SHIFT`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from .._algebra import _log_vec, keys_from_axis_angles
from ..so3 import rotvec_to_quaternion
from ..validation import as_float_array, check_choice

DOI = "10.1155/2020/2543824"

#: Where each table was read (the article's table pages).
SOURCES = {
    "Table 2": "https://www.hindawi.com/journals/mpe/2020/2543824/tab2",
    "Table 4": "https://www.hindawi.com/journals/mpe/2020/2543824/tab4",
    "Table 5": "https://www.hindawi.com/journals/mpe/2020/2543824/tab5/",
}

#: The columns of Tables 3-5.
COLUMNS = ("SN", "u", "x", "y", "z", "theta", "a", "b", "c", "q0", "q1", "q2", "q3")

#: The groups of the columns x..q3 of Tables 3-5, for :func:`quatplan.app.tables.format_rows`.
ROW_GROUPS = (
    ("point", "x y z"),
    ("angle", "theta"),
    ("axis", "a b c"),
    ("quaternion", "q0 q1 q2 q3"),
)

#: The local parameters of the rows of Tables 3-5, as printed.
PRINTED_U = np.array([0.0, 0.2, 0.5, 0.8, 1.0])

#: What the interior rows (u = 0.2, 0.5, 0.8) were evaluated at is u - PRINT_SHIFT
#: (:func:`shift_scan`, :func:`fit_shift`); the end rows (the keys) are at their u.
PRINT_SHIFT = 0.02

#: Half a unit of the print's third decimal.
PRINT_HALF_ULP = 0.0005

# ---- the stored text, verbatim (U+2212 is the print's minus sign) -----------------------------

#: Table 2, "Control points founded by the key knots.", line by line as stored.
TABLE2_RAW = """\
P1 (0, 0, 1.047)d0 (0.132, \u22120.283, 0.307)
d1 (0.132, \u22120.283, 0.307)
P2 (0, 0.785, 0)d2 (\u22120.659, 1.416, \u22120.251)
P3 (1.571, 0, 0)d3 (2.506, \u22120.668, \u22120.304)
P4 (0.468, 0.937, 1.171)d5 (0.061, 1.258, 1.466)
d5 (0.061, 1.258, 1.466)"""

#: Table 4, "The second B-spline curve is mapped to unit quaternions (data partly)."
TABLE4_RAW = (
    "1000.78500.7850100.92400.3830",
    "20.20.2690.697\u22120.1200.7570.3550.921\u22120.1590.9290.1310.340\u22120.059",
    "30.50.8490.401\u22120.2070.9620.8830.417\u22120.2160.8870.4090.193\u22120.100",
    "40.81.3730.101\u22120.1451.3840.9920.073\u22120.1050.7700.6330.046\u22120.067",
    "511.571001.5711000.7070.70700",
)

#: Table 5, "The third B-spline curve is mapped to unit quaternions (data partly)."
TABLE5_RAW = (
    "101.571001.5711000.7070.70700",
    "20.21.5530.0450.1811.5640.9930.0290.1150.7100.7000.0200.081",
    "30.51.2460.3150.5561.4000.8900.2250.3970.7650.5730.1450.256",
    "40.80.7820.6890.9401.4030.5570.4910.6700.7640.3600.3170.432",
    "510.4680.9371.1711.5710.2980.5960.7450.7070.2110.4220.527",
)

# ---- the same, typed by hand -------------------------------------------------------------------

#: Table 2's key knots P1..P4, the keys' logarithm points (rotation vectors).
PRINTED_KNOTS = np.array(
    [
        [0.000, 0.000, 1.047],
        [0.000, 0.785, 0.000],
        [1.571, 0.000, 0.000],
        [0.468, 0.937, 1.171],
    ]
)

#: Table 2's control points, in printed order, with their printed labels: the fifth is
#: labelled "d5" but is d4 (six control points d0..d5 define three segments).
PRINTED_CONTROL_LABELS = ("d0", "d1", "d2", "d3", "d5", "d5")
PRINTED_CONTROL_POINTS = np.array(
    [
        [0.132, -0.283, 0.307],  # d0 (z: a misprint of 1.307, see notebook 10)
        [0.132, -0.283, 0.307],  # d1 (the same misprint)
        [-0.659, 1.416, -0.251],  # d2
        [2.506, -0.668, -0.304],  # d3
        [0.061, 1.258, 1.466],  # printed "d5": d4
        [0.061, 1.258, 1.466],  # d5
    ]
)

#: Table 3 (segment 1, P1 -> P2): not retrieved.
PRINTED_TABLE3 = None

#: Table 4 (segment 2, P2 -> P3), columns :data:`COLUMNS`.
PRINTED_TABLE4 = np.array(
    [
        # SN u    x      y       z      theta  a      b      c       q0     q1     q2     q3
        [1, 0.0, 0.000, 0.785, 0.000, 0.785, 0.000, 1.000, 0.000, 0.924, 0.000, 0.383, 0.000],
        [2, 0.2, 0.269, 0.697, -0.120, 0.757, 0.355, 0.921, -0.159, 0.929, 0.131, 0.340, -0.059],
        [3, 0.5, 0.849, 0.401, -0.207, 0.962, 0.883, 0.417, -0.216, 0.887, 0.409, 0.193, -0.100],
        [4, 0.8, 1.373, 0.101, -0.145, 1.384, 0.992, 0.073, -0.105, 0.770, 0.633, 0.046, -0.067],
        [5, 1.0, 1.571, 0.000, 0.000, 1.571, 1.000, 0.000, 0.000, 0.707, 0.707, 0.000, 0.000],
    ]
)

#: Table 5 (segment 3, P3 -> P4), columns :data:`COLUMNS`.
PRINTED_TABLE5 = np.array(
    [
        # SN u    x      y      z      theta  a      b      c      q0     q1     q2     q3
        [1, 0.0, 1.571, 0.000, 0.000, 1.571, 1.000, 0.000, 0.000, 0.707, 0.707, 0.000, 0.000],
        [2, 0.2, 1.553, 0.045, 0.181, 1.564, 0.993, 0.029, 0.115, 0.710, 0.700, 0.020, 0.081],
        [3, 0.5, 1.246, 0.315, 0.556, 1.400, 0.890, 0.225, 0.397, 0.765, 0.573, 0.145, 0.256],
        [4, 0.8, 0.782, 0.689, 0.940, 1.403, 0.557, 0.491, 0.670, 0.764, 0.360, 0.317, 0.432],
        [5, 1.0, 0.468, 0.937, 1.171, 1.571, 0.298, 0.596, 0.745, 0.707, 0.211, 0.422, 0.527],
    ]
)

#: The printed segment tables by segment (0-based: segment 1 is P2 -> P3).
PRINTED_SEGMENTS = {1: PRINTED_TABLE4, 2: PRINTED_TABLE5}

#: The key poses the print rounds from, (axis, angle in degrees): an inference from Tables 2,
#: 4 and 5 (Table 1 was not retrieved).
KEY_POSES = (
    ((0.0, 0.0, 1.0), 60.0),
    ((0.0, 1.0, 0.0), 45.0),
    ((1.0, 0.0, 0.0), 90.0),
    ((2.0, 4.0, 5.0), 90.0),
)

#: Table 1 rebuilt from the other tables' print: angle (rad), unit axis, quaternion, and where
#: each row is printed. Key 1's quaternion is in no retrieved table: it is computed from P1.
TABLE1_RECONSTRUCTED = {
    "angle": np.array([1.047, 0.785, 1.571, 1.571]),
    "axis": np.array([[0, 0, 1], [0, 1, 0], [1, 0, 0], [0.298, 0.596, 0.745]], dtype=float),
    "quaternion": np.array(
        [
            [0.866, 0.000, 0.000, 0.500],
            [0.924, 0.000, 0.383, 0.000],
            [0.707, 0.707, 0.000, 0.000],
            [0.707, 0.211, 0.422, 0.527],
        ]
    ),
    "source": (
        "computed from Table 2's P1 (not printed)",
        "Table 4, row 1",
        "Table 4, row 5 = Table 5, row 1",
        "Table 5, row 5",
    ),
}

#: The names of :func:`row_checks`' columns.
ROW_CHECKS = (
    "|point| = theta",
    "|axis| = 1",
    "point = theta axis",
    "q0 = cos(theta/2)",
    "q1..q3 = sin(theta/2) axis",
    "|q| = 1",
)

#: The most rounding can make a row check deviate: each combines several cells rounded to 3
#: decimals (an angle and an axis component, say: 0.0005 each and their product's).
ROW_CHECK_BOUND = 0.0015

_CELL = re.compile(r"-?\d\.\d{3}|-?\d")  # a 3-decimal number, else a bare digit
_U = re.compile(r"0\.[0-9](?=-?\d)|[01]")  # u: one decimal, or a bare 0 or 1


def parse_row(raw: str) -> np.ndarray:
    """One stored row of Tables 3-5 split into its 13 cells (:data:`COLUMNS`).

    The stored text runs the cells together; the print's format splits them: SN is one digit,
    u is 0, 1 or one decimal, every other cell a bare digit (0 or 1) or a signed number with
    three decimals.
    """
    s = raw.replace("\u2212", "-")
    sn, rest = s[:1], s[1:]
    m = _U.match(rest)
    if not sn.isdigit() or m is None:
        raise ValueError(f"Expected a row starting with SN and u, got {raw!r}")
    u, rest = m.group(0), rest[m.end() :]
    cells, pos = [], 0
    while pos < len(rest):
        c = _CELL.match(rest, pos)
        if c is None:
            raise ValueError(f"Cannot split {rest[pos:]!r} of the row {raw!r} into cells")
        cells.append(c.group(0))
        pos = c.end()
    if len(cells) != 11:
        raise ValueError(f"Expected 11 cells after SN and u in {raw!r}, got {len(cells)}")
    return np.array([float(sn), float(u)] + [float(c) for c in cells])


def parse_table2(raw: str = TABLE2_RAW):
    """Table 2's stored text as ``(knots (4, 3), labels, control points (6, 3))``, in print
    order."""
    s = raw.replace("\u2212", "-")
    num = r"(-?\d+(?:\.\d+)?)"
    triple = rf"\(\s*{num},\s*{num},\s*{num}\)"
    knots = [tuple(map(float, m.groups()[1:])) for m in re.finditer(rf"P(\d)\s*{triple}", s)]
    ctrl = [
        (m.group(1), tuple(map(float, m.groups()[1:])))
        for m in re.finditer(rf"(d\d)\s*{triple}", s)
    ]
    return np.array(knots), tuple(c[0] for c in ctrl), np.array([c[1] for c in ctrl])


def row_checks(table) -> np.ndarray:
    """Each printed row against itself, shape (rows, 6) in the order of :data:`ROW_CHECKS`:
    ``abs(|point| - theta)``, ``abs(|axis| - 1)``, ``max abs(point - theta axis)``,
    ``abs(q0 - cos(theta/2))``, ``max abs(q1..q3 - sin(theta/2) axis)``, ``abs(|q| - 1)``.
    Rounding alone keeps each within :data:`ROW_CHECK_BOUND`."""
    t = as_float_array(table, "table")
    if t.ndim != 2 or t.shape[1] != len(COLUMNS):
        raise ValueError(
            f"Expected a table with {len(COLUMNS)} columns ({', '.join(COLUMNS)}),"
            f" got shape {t.shape}"
        )
    p, th, ax, q = t[:, 2:5], t[:, 5], t[:, 6:9], t[:, 9:13]
    return np.column_stack(
        (
            np.abs(np.linalg.norm(p, axis=1) - th),
            np.abs(np.linalg.norm(ax, axis=1) - 1.0),
            np.abs(p - th[:, None] * ax).max(axis=1),
            np.abs(q[:, 0] - np.cos(th / 2)),
            np.abs(q[:, 1:] - np.sin(th / 2)[:, None] * ax).max(axis=1),
            np.abs(np.linalg.norm(q, axis=1) - 1.0),
        )
    )


def key_poses() -> np.ndarray:
    """The example's four key quaternions, from :data:`KEY_POSES` (inferred; see above)."""
    return keys_from_axis_angles(KEY_POSES)


def logarithm_points(keys) -> np.ndarray:
    r"""The paper's logarithm points of unit quaternions: rotation vectors
    :math:`\theta\,\mathbf{a} = 2\ln q`, shape (n, 3)."""
    from ..validation import check_keys

    return 2.0 * _log_vec(check_keys(keys, "keys"))


def rows_of_points(points) -> np.ndarray:
    r"""The columns x..q3 of Tables 3-5 for points of the spline: the point, its length
    :math:`\theta`, its direction (the axis; 0 at the origin), and
    :math:`q = (\cos\frac\theta2, \sin\frac\theta2\,\mathbf{a})`, shape (m, 11)."""
    p = np.atleast_2d(as_float_array(points, "points"))
    if p.shape[-1] != 3:
        raise ValueError(f"Expected points with 3 components, got shape {p.shape}")
    theta = np.linalg.norm(p, axis=-1)
    axis = p / np.where(theta > 0, theta, 1.0)[..., None]
    return np.concatenate((p, theta[..., None], axis, rotvec_to_quaternion(p)), axis=-1)


#: The uniform cubic B-spline basis: a segment's point is ``[1, u, u^2, u^3] @ BASIS @ d[j:j+4]``.
BASIS = (
    np.array(
        [[1.0, 4.0, 1.0, 0.0], [-3.0, 0.0, 3.0, 0.0], [3.0, -6.0, 3.0, 0.0], [-1.0, 3.0, -3.0, 1.0]]
    )
    / 6.0
)

#: The end rows of :func:`control_points`: ``(c0, c1, c2)`` with ``c0 d0 + c1 d1 + c2 d2 = 0``
#: (mirrored at the end).
END_ROWS = {"repeated": (1.0, -1.0, 0.0), "natural": (1.0, -2.0, 1.0)}


def control_points(knots, ends: str = "repeated", end_rows=None) -> np.ndarray:
    r"""The control points :math:`d_0..d_{n+1}` of the uniform cubic B-spline through the key
    knots :math:`P_1..P_n` at ``u = 0, 1, ..., n - 1``: the rows
    :math:`d_{i-1} + 4d_i + d_{i+1} = 6P_i` and two end rows.

    Parameters
    ----------
    knots : array-like, shape (n, 3), n >= 2
    ends : {"repeated", "natural"}
        ``"repeated"``: :math:`d_0 = d_1`, :math:`d_{n+1} = d_n` (the paper's Table 2);
        ``"natural"``: :math:`d_0 = 2d_1 - d_2` (zero second derivative at the ends).
    end_rows : ((c0, c1, c2), (c0, c1, c2)), optional
        Other end rows instead of ``ends``' (see :data:`END_ROWS`), for the inverse fit.

    Returns
    -------
    ndarray, shape (n + 2, 3)
    """
    p = as_float_array(knots, "knots")
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 2:
        raise ValueError(f"Expected knots with shape (n, 3), n >= 2, got shape {p.shape}")
    if end_rows is None:
        check_choice(ends, "ends", END_ROWS)
        end_rows = (END_ROWS[ends], END_ROWS[ends])
    n = len(p)
    a = np.zeros((n + 2, n + 2))
    j = np.arange(n)
    a[j + 1, j], a[j + 1, j + 1], a[j + 1, j + 2] = 1.0, 4.0, 1.0
    a[0, :3] = end_rows[0]
    a[-1, -3:] = end_rows[1][::-1]
    rhs = np.zeros((n + 2, 3))
    rhs[1:-1] = 6.0 * p
    return np.linalg.solve(a, rhs)


def bspline_points(d, segment: int, u, order: int = 0) -> np.ndarray:
    """Segment ``segment`` (0-based: it uses ``d[segment:segment + 4]``) of the uniform cubic
    B-spline with control points ``d`` at local ``u``, or its ``order``-th derivative in ``u``;
    shape (m, 3)."""
    d = as_float_array(d, "d")
    if not 0 <= segment <= len(d) - 4:
        raise ValueError(
            f"Expected segment in 0..{len(d) - 4} for {len(d)} control points, got {segment!r}"
        )
    u = np.atleast_1d(as_float_array(u, "u"))
    powers = np.stack([u**k for k in range(4)], axis=-1)  # (m, 4): 1, u, u^2, u^3
    deriv = {0: np.eye(4), 1: np.diag([1.0, 2.0, 3.0], 1), 2: np.diag([2.0, 6.0], 2)}
    if order not in deriv:
        raise ValueError(f"Expected order to be 0, 1 or 2, got {order!r}")
    return powers @ deriv[order] @ BASIS @ d[segment : segment + 4]


def segment_parameters(shift: float = PRINT_SHIFT, u=PRINTED_U) -> np.ndarray:
    """The local parameters of a printed segment table's rows as evaluated: the interior rows
    at ``u - shift``, the first and last (the keys) at their own u."""
    u = np.array(u, dtype=float)
    u[1:-1] -= shift
    return u


def segment_rows(curve, segment: int, u) -> np.ndarray:
    """The columns x..q3 of a segment table recomputed from a ``log_bspline`` curve: segment
    ``segment`` (0-based) at local parameters ``u``, shape (m, 11)."""
    u = np.atleast_1d(as_float_array(u, "u"))
    return rows_of_points(curve.rotation_vectors(segment + u))  # continuous at the knots


def printed_differences(curve, shift: float = PRINT_SHIFT) -> np.ndarray:
    """``ours - printed`` for the 110 cells x..q3 of Tables 4 and 5, shape (2, 5, 11), with the
    interior rows recomputed at u - ``shift``."""
    u = segment_parameters(shift)
    return np.stack([segment_rows(curve, s, u) - t[:, 2:] for s, t in PRINTED_SEGMENTS.items()])


def within_rounding(diff) -> np.ndarray:
    """Which differences are within the print's rounding (:data:`PRINT_HALF_ULP`)."""
    return np.abs(diff) <= PRINT_HALF_ULP + 1e-12


def shift_scan(curve, shifts) -> np.ndarray:
    """For each shift, how many of the 110 cells of Tables 4-5 are within rounding when the
    interior rows are recomputed at u - shift."""
    return np.array(
        [
            int(within_rounding(printed_differences(curve, s)).sum())
            for s in np.atleast_1d(as_float_array(shifts, "shifts"))
        ]
    )


def cubic_fit_residuals(table, u) -> float:
    """The largest residual of a least-squares cubic in ``u`` through a printed table's five
    points (x, y, z): near rounding if the points lie on one cubic segment at those u. It needs
    no control points, no keys and no end condition: the print alone."""
    t = as_float_array(table, "table")
    u = as_float_array(u, "u")
    v = np.vander(u, 4)
    coef, *_ = np.linalg.lstsq(v, t[:, 2:5], rcond=None)
    return float(np.abs(v @ coef - t[:, 2:5]).max())


@dataclass(frozen=True)
class Fit:
    """A least-squares fit to the printed points of Tables 4-5 (x, y, z of the 10 rows)."""

    x: np.ndarray  # the fitted parameters
    residual_max: float  # largest |fitted - printed| over the 30 point cells
    cells: int  # 30


def _points_residual(d, u):
    return np.concatenate(
        [(bspline_points(d, s, u) - t[:, 2:5]).ravel() for s, t in PRINTED_SEGMENTS.items()]
    )


def fit_shift(knots, ends: str = "repeated") -> Fit:
    """The one shift of the interior rows' parameter that best fits the printed points, for the
    uniform B-spline through ``knots`` with ``ends``: ``x`` = (shift,)."""
    from scipy.optimize import least_squares

    d = control_points(knots, ends)
    sol = least_squares(
        lambda x: _points_residual(d, segment_parameters(x[0])),
        [0.0],
        xtol=1e-14,
        ftol=1e-14,
        gtol=1e-14,
    )
    res = np.abs(_points_residual(d, segment_parameters(sol.x[0])))
    return Fit(x=sol.x, residual_max=float(res.max()), cells=res.size)


def fit_end_rows(knots, shift: float = PRINT_SHIFT) -> Fit:
    r"""Which end condition fits the printed points: the family
    :math:`d_0 = d_1 + \lambda_s (d_1 - d_2)`, :math:`d_5 = d_4 + \lambda_e (d_4 - d_3)`
    (0 repeated end control points, 1 natural), fitted by least squares with the interior rows
    at u - ``shift``: ``x`` = (lambda_s, lambda_e)."""
    from scipy.optimize import least_squares

    u = segment_parameters(shift)

    def residual(lam):
        rows = ((1.0, -(1.0 + lam[0]), lam[0]), (1.0, -(1.0 + lam[1]), lam[1]))
        return _points_residual(control_points(knots, end_rows=rows), u)

    sol = least_squares(residual, [0.5, 0.5], xtol=1e-14, ftol=1e-14, gtol=1e-14)
    res = np.abs(residual(sol.x))
    return Fit(x=sol.x, residual_max=float(res.max()), cells=res.size)


def curvature(dp, ddp) -> np.ndarray:
    r"""Curvature :math:`|\dot p \times \ddot p| / |\dot p|^3` of a curve in
    :math:`\mathbb{R}^3` from its first two derivatives, shape (m,)."""
    dp, ddp = np.atleast_2d(dp), np.atleast_2d(ddp)
    return np.linalg.norm(np.cross(dp, ddp), axis=-1) / np.linalg.norm(dp, axis=-1) ** 3

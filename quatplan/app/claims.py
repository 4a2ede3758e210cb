"""The paper's claims and numbers, each with our verdict and where the evidence is.

This is the table on the front page of the HTML report (``python -m quatplan report``). Each
record names the notebook and the section heading (as written in the notebook's markdown)
that hold the evidence; the report links there, and ``tests/test_claims.py`` checks that every
notebook and heading exists and every verdict is one of :data:`VERDICTS`.

The text fields are markdown (``$...$`` is typeset by MathJax). The rows of each paper of
:data:`PAPERS` stand together, in its order; the front page gives each paper a heading of its
own.
"""

from __future__ import annotations

from typing import NamedTuple

#: The papers whose claims are on the table: key -> (heading on the front page, anchor id, a
#: sentence that cites it, or "" where the page's opening paragraph already does).
PAPERS = {
    "hopf": ("The paper's claims and what we find", "claims", ""),
    "c2": (
        "The first author's C2 paper: its claims and what we find",
        "claims-c2",
        "Pu, Shi, Lin, Hu, Li, &ldquo;C2-Continuous Orientation Planning for Robot "
        "End-Effector with B-Spline Curve Based on Logarithmic Quaternion&rdquo;, "
        "<i>Mathematical Problems in Engineering</i> 2020, article 2543824 (DOI "
        "10.1155/2020/2543824): the seed paper's first author's own C2 method, quatplan's "
        "<code>log_bspline</code>, checked against its own worked example (notebook 10).",
    ),
}

#: The verdicts, in this order of strength.
VERDICTS = ("reproduced", "reproduced with errata", "not reproduced", "refuted in general")


class Claim(NamedTuple):
    """One claim or number of the paper.

    Attributes
    ----------
    claim : str
        What it is about (an equation, a table, a sentence of the paper).
    paper_says : str
    we_find : str
    verdict : str
        One of :data:`VERDICTS`.
    notebook : str
        The notebook with the evidence, without ``.ipynb`` (``"03-paper-example"``).
    section : str
        The heading of that notebook's section with the evidence, as written (without ``#``).
    also : tuple of (notebook, section)
        Further sections whose outputs hold numbers the row quotes.
    paper : str
        Whose claim: a key of :data:`PAPERS` (the Hopf paper by default).

    Every number the row quotes in ``we_find`` is shown, as computed, in the outputs of its
    sections (``tests/test_claims.py`` checks each, to the digits quoted).
    """

    claim: str
    paper_says: str
    we_find: str
    verdict: str
    notebook: str
    section: str
    also: tuple = ()
    paper: str = "hopf"


CLAIMS: tuple[Claim, ...] = (
    Claim(
        "Eq. (10), the Hopf map",
        "$X = 2(q_0 q_1 + q_3 q_4)$, $Y = 2(q_0 q_4 - q_2 q_3)$, "
        "$Z = q_0^2 - q_1^2 + q_3^2 - q_4^2$",
        "Index slips: it names both $q_0$ and $q_4$. Of the 1024 readings of its five symbols "
        "as $w, x, y, z$, exactly one reproduces Table 1: $X = 2(wx + yz)$, "
        "$Y = 2(wz - xy)$, $Z = w^2 - x^2 + y^2 - z^2$, the body $y$ axis in a rotated frame.",
        "reproduced with errata",
        "01-quaternions-and-hopf-map",
        "Eq. (10): the printed form, and the reading that reproduces Table 1",
    ),
    Claim(
        "Key quaternions $Q_1$-$Q_3$ (eq. 6)",
        "$Q_1 = (0.924, 0.383, 0, 0)$, $Q_2 = (0.866, 0, 0, 0.5)$, "
        "$Q_3 = (0.991, 0.035, 0.07, 0.105)$: 45 deg about X, 60 deg about Z, 15 deg about "
        "(1, 2, 3)",
        "The same within rounding (0.0005).",
        "reproduced",
        "03-paper-example",
        "Key quaternions (eq. 6) and auxiliary quaternions (eq. 9)",
    ),
    Claim(
        "Auxiliary quaternions $S_1$ and $S_3$ (eq. 9)",
        "$S_1 = Q_1$ and $S_3 = Q_3$ (the end keys), to 3 decimals",
        "The same within rounding.",
        "reproduced",
        "03-paper-example",
        "Key quaternions (eq. 6) and auxiliary quaternions (eq. 9)",
    ),
    Claim(
        "Auxiliary quaternion $S_2$ (eq. 9)",
        "$S_2 = (0.724, -0.108, -0.008, 0.681)$",
        "Eq. (9) gives $(0.7252, -0.1104, -0.0178, 0.6794)$: $y$ is off by 0.0098, where "
        "rounding allows 0.0005. None of twelve plausible slips explains the print, and with "
        "the printed "
        "$S_2$ the angular velocity jumps by 21% at K, which SQUAD exists to prevent.",
        "not reproduced",
        "03-paper-example",
        "Table 2: SQUAD (eq. 9) and its Hopf points",
    ),
    Claim(
        "Table 1: SLERP (eq. 8) and its Hopf points",
        "48 quaternions and 36 Hopf values, to 3 decimals",
        "48/48 quaternions and 33/36 Hopf values reproduce. One misprint: $X$ printed 0.147 "
        "for 0.149 (the paper's own quaternion of that row gives 0.149). Two cells are 1e-5 "
        "and 4e-5 beyond rounding. Probable cause, not proven: they are the two values of "
        "segment 2 that rounding to 4 decimals and then to 3 prints otherwise than rounding "
        "once, and the paper prints both the double-rounded way; with that rule segment 2 is as "
        "printed, but segment 1's one such value (0.592487) is rounded once. Tried and ruled "
        "out: keys rounded, $\\pi$ or degrees approximated, single precision, other forms of "
        "SLERP, shifted or resampled $t$; none explains both cells without moving another.",
        "reproduced with errata",
        "03-paper-example",
        "Table 1: SLERP (eq. 8) and its Hopf points",
    ),
    Claim(
        "Table 2: SQUAD (eq. 9) and its Hopf points",
        "48 quaternions and 36 Hopf values, to 3 decimals",
        "The interior rows are up to 0.0048 off: they were computed from the printed $S_2$ "
        "(with it they match within 0.0022). The least-squares $S_2$ behind the printed table "
        "is $(0.7250, -0.1079, -0.0065, 0.6803)$, 0.0015 from the printed one and 0.011 from "
        "eq. (9)'s; two cells fit no $S_2$. One printed row, (0.934, 0.348, 0, 0.058), is not "
        "a unit quaternion (norm 0.9984).",
        "not reproduced",
        "03-paper-example",
        "Table 2: SQUAD (eq. 9) and its Hopf points",
    ),
    Claim(
        "Section 2.2: when the construction curve is a 3-D vector",
        "$W$ must be 0, so $s_0$ cannot be taken freely: it must be orthogonal to the axis "
        "$n_t$ of $Q(t)$, on the circle $H$ where the plane through the centre orthogonal to "
        "$n_t$ meets the sphere",
        "$W = -\\mathbf{e}\\cdot s_0$ with $\\mathbf{e}$ the vector part of $Q(t)$: zero exactly "
        "when $s_0 \\perp n_t$ (or $Q(t) = 1$). On the example's first segment an orthogonal "
        "$s_0$ keeps max $|W|$ below 1e-15; one at 45 deg to $n_t$ gives 0.4242.",
        "reproduced",
        "02-construction-curve",
        "When is the construction curve a 3-D vector?",
        (("02-construction-curve", "Numeric cases on the example"),),
    ),
    Claim(
        "Section 2.2: the construction curve suits two poses",
        "The method is better suited to drawing the curve between two poses",
        "On one SLERP segment from $P_0$ the axis of $Q(t)$ is fixed, and one $s_0$ keeps "
        "$W = 0$. On the example's second segment the axis turns with $t$: the same $s_0$ gives "
        "max $|W| = 0.0831$, and no single $s_0$ serves a path through more than two poses.",
        "reproduced",
        "02-construction-curve",
        "Numeric cases on the example",
    ),
    Claim(
        "Eq. (13), the construction curve",
        "The expansion of $s(t) = P_0^{-1} P(t)\\, s_0$ in four brackets",
        "Equal, term by term, to sympy's derivation from eq. (12).",
        "reproduced",
        "02-construction-curve",
        "The printed eq. (13), term by term",
    ),
    Claim(
        "The Hopf map against the construction curve",
        "The Hopf map is simpler and cheaper than the construction curve",
        "15 against 48 arithmetic operations per point; vectorised, the construction curve "
        "takes about 2 times as long (2.15 in the benchmark).",
        "reproduced",
        "02-construction-curve",
        '"Simpler and cheaper"? Operation counts and timing',
    ),
    Claim(
        "Fig. 2 on the example",
        "SLERP's image has a sharp point at the joint K, SQUAD's is smooth",
        "So it is: SLERP's image reverses direction by 153.5 deg at K, SQUAD's is "
        "tangent-continuous there.",
        "reproduced",
        "04-sphere-curves",
        "Putting a number on what the eye judges",
    ),
    Claim(
        "Fig. 2: smoothness read by eye",
        "The Hopf image shows whether an orientation plan is smooth",
        "Not in general: the map forgets the rotation about the body $y$ axis. A motion can map "
        "to a single point, a 0.9 rad/u kink can have a tangent-continuous image, and a smooth "
        "motion can show a 180 deg cusp.",
        "refuted in general",
        "06-hopf-blind-spots",
        "(b) A real kink the eye cannot see",
        (
            (
                "06-hopf-blind-spots",
                "(a) A motion along the fibre: the whole trajectory is one point",
            ),
            ("06-hopf-blind-spots", "(c) A smooth motion whose picture has a cusp: a false alarm"),
        ),
    ),
    Claim(
        "Fig. 3, angular velocity",
        "SLERP's angular velocity jumps at K, SQUAD's is continuous",
        "SLERP jumps by 2.038 rad per unit of $u$ at K, in either frame; SQUAD is continuous "
        "to rounding, with eq. (9)'s $S_2$. With the printed $S_2$, SQUAD's angular velocity "
        "jumps by 21% at K.",
        "reproduced",
        "05-angular-velocity",
        "The one-sided values at K and the size of the jump",
        (("03-paper-example", "Table 2: SQUAD (eq. 9) and its Hopf points"),),
    ),
    Claim(
        "SQUAD against SLERP",
        "SQUAD is more suitable than SLERP for orientation planning",
        "For continuity of angular velocity (C1) at K, yes, with eq. (9)'s $S_2$ (with the "
        "printed $S_2$ its angular velocity jumps by 21% at K). But SQUAD is not C2: its "
        "angular acceleration jumps by 5.6% at K, and by up to 103% on a 7-pose weld seam, "
        "where its peak acceleration is 1.209 times a C2 spline's (notebook 07).",
        "reproduced",
        "05-angular-velocity",
        "The one-sided values at K and the size of the jump",
        (
            ("03-paper-example", "Table 2: SQUAD (eq. 9) and its Hopf points"),
            (
                "07-interpolators-compared",
                "A weld seam that turns a corner (7 poses), or your poses",
            ),
        ),
    ),
    Claim(
        "C2 continuity",
        "The orientation curve (a cubic B-spline of the keys' logarithms, mapped back by the "
        "exponential) is C2-continuous",
        "On its example it is: the knot table finds the angular velocity and acceleration "
        "continuous at both interior keys to rounding, with the print's end condition and with "
        "the natural one.",
        "reproduced",
        "10-c2-paper-example",
        "C2 continuity",
        paper="c2",
    ),
    Claim(
        "The end condition",
        'The control points are found "with zero curvature at endpoints"',
        "The print repeats the end control points ($d_0 = d_1$, $d_5 = d_4$): $p'' = 2p'$ at the "
        "start and $p'' = -2p'$ at the end, so the curvature there is 0 but $p''$ is not "
        "($|p''|$ = 2.4371 and 3.5803), and the angular acceleration is 2.3786 and 3.3633 "
        "rad/u². The natural spline ($p''$ zero at the ends, `log_bspline`'s default) misses "
        "Tables 4-5 by up to 0.1058 (44 of 110 cells within rounding): the print is "
        '`ends="repeated"`.',
        "reproduced",
        "10-c2-paper-example",
        "The end condition: zero curvature, not zero second derivative",
        (("10-c2-paper-example", "Which end condition: an inverse fit"),),
        paper="c2",
    ),
    Claim(
        "Smoother than SLERP and SQUAD",
        "The method has higher smoothness than SLERP and SQUAD",
        "On its example, yes: SLERP's angular velocity jumps by up to 3.1572 rad/u at a key, "
        "SQUAD's angular acceleration by up to 61.1%, the log spline is C2; its peak angular "
        "acceleration is 0.856 and its peak jerk 0.738 times SQUAD's. Timed rest to rest within "
        "1 rad/s and 2 rad/s², its path is the fastest, 5.8224 s: SQUAD's takes 0.58% longer, "
        "SLERP's 7.06% (with natural ends the log spline's takes 1.24% longer).",
        "reproduced",
        "10-c2-paper-example",
        "Higher smoothness than SLERP and SQUAD?",
        paper="c2",
    ),
    Claim(
        "Table 2: the control points",
        "$d_0 = d_1 = (0.132, -0.283, 0.307)$, $d_2$, $d_3$, and two points labelled "
        '"d5", both $(0.061, 1.258, 1.466)$',
        "16 of 18 cells reproduce with repeated end control points, none with natural ends. "
        "The z of $d_0$ and $d_1$ is printed 0.307 for 1.3068, a misprint: with 0.307 the "
        "spline starts at z = 0.214 instead of key 1's 1.0472, and the printed Table 4 is "
        "reproduced only with 1.307 (max |d| 0.0006, against 0.2078). The first of the two "
        '"d5" is $d_4$.',
        "reproduced with errata",
        "10-c2-paper-example",
        "Table 2: the logarithm points of the keys and the control points",
        paper="c2",
    ),
    Claim(
        "Tables 4-5: the second and third segments",
        "At u = 0, 0.2, 0.5, 0.8, 1: the point, angle, axis and quaternion, to 3 decimals",
        "At the printed u the interior rows do not reproduce (46 of 110 cells). They were "
        "evaluated at u - 0.02: a cubic in u fits each table's printed points with residuals "
        "0.0034 and 0.0040 at the printed u, 0.0003 and 0.0001 at u - 0.02; the shift scan peaks "
        "at 0.02 (108 of 110 cells) and the least-squares shift is 0.0199. Then 108 of 110 "
        "cells are within 0.0005 and the other two within 0.0006 (0.00055 and 0.00057; not "
        "counted as misprints).",
        "reproduced with errata",
        "10-c2-paper-example",
        "The interior rows were evaluated at u - 0.02",
        (("10-c2-paper-example", "Tables 4 and 5 at the printed u"),),
        paper="c2",
    ),
)

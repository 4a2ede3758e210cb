r"""Curves in the rotation-vector chart: :class:`ChartCurve`, the base of ``"spline"``, ``"c2"``
and ``"log_bspline"`` (and of any method written the same way).

A chart curve is, on each segment, :math:`q = K\,\exp(\varphi/2)`: a base quaternion :math:`K`
(the segment's first key, or the identity) times the exponential of a rotation vector
:math:`\varphi` whose value and first two derivatives the method has in closed form. Its angular
velocity and acceleration then follow from the SO(3) right Jacobian (:mod:`quatplan.so3`),

.. math::
    \omega_b = J_r(\varphi)\,\varphi', \qquad
    \alpha_b = J_r(\varphi)\,\varphi'' + \dot J_r(\varphi)\,\varphi',

in the body frame, and :math:`\omega_w = R(q)\,\omega_b`, :math:`\alpha_w = R(q)\,\alpha_b` in
the world frame. :class:`ChartCurve` computes all of that once for every such method; a method
gives the chart only.

What a subclass implements
--------------------------
- ``method``, ``options`` and ``_setup(**options)``, as for any :class:`quatplan.Curve`;
- ``_chart(i, h, derivatives)``: on segments ``i`` (1-D int) at local ``h`` (1-D, in
  ``[0, 1]``), the tuple ``(base, phi, dphi, ddphi, inv)``:

  - ``base``: the quaternions :math:`K` (N, 4) the chart is about, or ``None`` for the
    identity (:math:`q = \exp(\varphi/2)`, as ``"log_bspline"``);
  - ``phi``: :math:`\varphi` (N, 3);
  - ``dphi``, ``ddphi``: its first and second derivatives (N, 3) in the chart's own parameter,
    as far as ``derivatives`` (0, 1 or 2) asks; the others may be ``None``;
  - ``inv``: how many units of the chart's parameter one unit of the curve's is, (N, 1), or
    ``None`` when the chart's parameter is the curve's own (``"spline"`` and
    ``"log_bspline"`` use the time since the segment's first key; ``"c2"`` uses ``h``, so its
    ``inv`` is :math:`1/\Delta t_i`).

  No validation: the base class asks only for segments and ``h`` it has checked.

Then :meth:`~quatplan.Curve.__call__`, :meth:`~quatplan.Curve.on_segments` and
:meth:`~quatplan.Curve.rates_on_segments` give the values, the rates in either frame and both
rates from one evaluation of the chart, all in closed form (``analytic_acceleration``).

Example: SLERP written as a chart curve, :math:`\varphi(h) = h\,r_i` with :math:`r_i` the
rotation vector from key ``i`` to key ``i + 1`` (a parameter ``h`` per segment, so ``inv`` is
:math:`1/\Delta t_i`). Without a ``method`` name the class is not registered and is built
directly; with one (``method = "my_method"``) it is a method like the others
(``CONTRIBUTING.md``).

>>> import numpy as np, quatplan as qp
>>> from quatplan.so3 import quaternion_to_rotvec
>>> class ChartSlerp(qp.ChartCurve):
...     def _setup(self):
...         k = self.keys
...         self.r = quaternion_to_rotvec(qp.multiply(qp.conjugate(k[:-1]), k[1:]))
...     def _chart(self, i, h, derivatives):
...         r = self.r[i]
...         return self.keys[i], h[:, None] * r, r, np.zeros_like(r), 1.0 / self.dt[i, None]
>>> keys = qp.keys_from_axis_angles([([1, 0, 0], 45), ([0, 0, 1], 60), ([1, 2, 3], 15)])
>>> mine, slerp = ChartSlerp(keys, times=[0.0, 1.0, 3.0]), qp.Curve(keys, "slerp", [0.0, 1.0, 3.0])
>>> t = np.linspace(0.0, 3.0, 13)
>>> [bool(np.allclose(mine(t, k), slerp(t, k), atol=1e-12)) for k in (0, 1, 2)]
[True, True, True]
"""

from __future__ import annotations

import numpy as np

from ._algebra import _multiply, _rotate
from ._curve import Curve
from .so3 import body_rates, rotvec_to_quaternion


class ChartCurve(Curve):
    r"""A curve :math:`q = K\,\exp(\varphi/2)` in the rotation-vector chart, with
    :math:`\varphi` and its first two derivatives in closed form: the values and the rates
    (:func:`quatplan.so3.body_rates`, rotated to the world by ``q`` where asked) come from the
    chart, which a subclass gives in :meth:`_chart` (see :mod:`quatplan._chart`).

    An abstract base: it names no ``method`` and is not registered in
    :data:`quatplan.METHODS`.
    """

    analytic_acceleration = True

    def _chart(self, i: np.ndarray, h: np.ndarray, derivatives: int):
        """``(base, phi, dphi, ddphi, inv)`` on segments ``i`` at local ``h``: ``base`` the
        quaternions (N, 4) the chart is about (``None``: the identity), the derivatives up to
        ``derivatives`` (the others ``None``) per unit of a parameter that is ``1 / inv`` units
        of the curve's (``inv`` (N, 1), or ``None``: the curve's own). No validation."""
        raise NotImplementedError

    def _values(self, i, h):
        base, phi, _, _, _ = self._chart(i, h, 0)
        q = rotvec_to_quaternion(phi)
        return q if base is None else _multiply(base, q)

    def _rates(self, i, h, frame, acceleration=True):
        """``(omega, alpha)`` from one evaluation of the chart (``alpha`` None without
        ``acceleration``), per unit of the curve's parameter, in ``frame``."""
        base, phi, dphi, ddphi, inv = self._chart(i, h, 2 if acceleration else 1)
        w, a = body_rates(phi, dphi, ddphi if acceleration else None)
        if inv is not None:
            w = w * inv
            a = a * inv**2 if acceleration else None
        if frame == "world":
            q = rotvec_to_quaternion(phi)
            if base is not None:
                q = _multiply(base, q)
            w = _rotate(q, w)
            a = _rotate(q, a) if acceleration else None
        return w, a

    def _omega(self, i, h, frame):
        return self._rates(i, h, frame, False)[0]

    def _alpha(self, i, h, frame):
        return self._rates(i, h, frame)[1]

    def _omega_alpha(self, i, h, frame):
        return self._rates(i, h, frame)

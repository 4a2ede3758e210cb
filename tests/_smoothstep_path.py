"""Stand-ins with the interface of ``quatplan.Curve`` for the timing tests.

``SmoothstepSlerp`` is a path that starts and ends at rest: the SLERP between two keys
re-parametrised by ``sigma(u) = 3u^2 - 2u^3``, so ``w_s(0) = w_s(1) = 0``.
"""

from __future__ import annotations

import numpy as np

import quatplan as qp


class SmoothstepSlerp:
    """SLERP from ``q0`` to ``q1`` at ``sigma(u) = 3u^2 - 2u^3``, u in [0, 1]: at rest at both
    ends (``w_s = w_slerp sigma'``, ``a_s = w_slerp sigma''``, world frame; the SLERP rate
    ``w_slerp`` is constant and its axis fixed)."""

    def __init__(self, q0, q1):
        self.keys = np.array([q0, q1], float)
        self.knots = np.array([0.0, 1.0])
        self.domain = (0.0, 1.0)
        self.w_slerp = qp.angular_velocity(self.keys, 0.5, "slerp")

    def __call__(self, u, order=0, frame="world", side="right"):
        u = np.asarray(u, float)
        if order == 0:
            return qp.interpolate(self.keys, 3 * u**2 - 2 * u**3, "slerp")
        if order == 1:
            return (6 * u * (1 - u))[..., None] * self.w_slerp
        if order == 2:
            return (6 - 12 * u)[..., None] * self.w_slerp
        raise ValueError(f"order must be 0, 1 or 2, got {order!r}")


class ConePath:
    """A path of constant speed and constant geodesic curvature: ``q(s) = R_z(W s) R_x(V s)``
    for s in [0, 1] (a precession). Its world angular velocity is ``W z + V R_z(W s) x``:
    |w_s| = sqrt(W^2 + V^2) and |a_s| = W V, orthogonal, so the curvature of its path (the
    angular acceleration per squared unit of rotation angle, |a_s| / |w_s|^2 for an |a_s|
    orthogonal to w_s) is kappa = W V / (W^2 + V^2)."""

    def __init__(self, W=2.0, V=3.0):
        self.W, self.V = float(W), float(V)
        self.knots = np.array([0.0, 1.0])
        self.domain = (0.0, 1.0)

    @property
    def length(self):
        return float(np.hypot(self.W, self.V))

    @property
    def curvature(self):
        return self.W * self.V / (self.W**2 + self.V**2)

    def __call__(self, u, order=0, frame="world", side="right"):
        u = np.asarray(u, float)
        c, s = np.cos(self.W * u), np.sin(self.W * u)
        if order == 0:
            return qp.multiply(
                qp.from_axis_angle([0, 0, 1], self.W * u), qp.from_axis_angle([1, 0, 0], self.V * u)
            )
        zero = np.zeros_like(u)
        if order == 1:
            return np.stack([self.V * c, self.V * s, zero + self.W], axis=-1)
        if order == 2:
            return np.stack([-self.V * self.W * s, self.V * self.W * c, zero], axis=-1)
        raise ValueError(f"order must be 0, 1 or 2, got {order!r}")


class TurnBack:
    """A rotation about z by ``theta(u) = phi sin(pi u)`` for u in [0, 3/2]: out by ``phi`` and
    back through the start to ``-phi``. Its direction of travel reverses at u = 1/2 (a cusp
    inside its one segment), so a motion along it must stop there: the optimum is a rotation
    by ``phi`` from rest to rest, then one by ``2 phi``."""

    def __init__(self, phi=1.0):
        self.phi = float(phi)
        self.knots = np.array([0.0, 1.5])
        self.domain = (0.0, 1.5)

    def __call__(self, u, order=0, frame="world", side="right"):
        u = np.asarray(u, float)
        z = np.array([0.0, 0.0, 1.0])
        if order == 0:
            return qp.from_axis_angle(z, self.phi * np.sin(np.pi * u))
        if order == 1:
            return (self.phi * np.pi * np.cos(np.pi * u))[..., None] * z
        if order == 2:
            return (-self.phi * np.pi**2 * np.sin(np.pi * u))[..., None] * z
        raise ValueError(f"order must be 0, 1 or 2, got {order!r}")

"""Peer libraries behind one calling convention: (N, 4) ``w, x, y, z`` quaternions and (N, 3)
angular velocities, so that the benchmark and notebook 07 can set them beside quatplan.

InterpolatePy (``pip install interpolatepy==3.3.2``; a binary wheel with a C++ core, no compiler
needed, no dependency beyond numpy and scipy):

- :func:`interpolatepy_squad_c2` wraps ``interpolatepy.SquadC2(time_points, quaternions)``
  (Wittmann et al., ICRA 2023): SQUAD through the keys with time-weighted controls, each segment
  run through the quintic time law ``u = 10s^3 - 15s^4 + 6s^5``. Since ``du/dt = d2u/dt2 = 0`` at
  both ends of every segment, the motion **stops at every key** (angular velocity and
  acceleration zero there): that is what makes it C2, and it is not a curve that passes through
  the keys in motion. Its angular velocity is its own ``evaluate_velocity``: a central
  difference of its quaternions, ``2 q' q*`` (world frame).
- :func:`interpolatepy_log_quaternion` wraps ``interpolatepy.LogQuaternionInterpolation``
  (Parker et al. 2023): a cubic B-spline through the keys' rotation vectors ``theta * axis``
  with natural end conditions (zero second derivative of the rotation vector at the first and
  last key, the end velocity free), exponentiated. It passes through the keys without stopping
  and is the same curve as quatplan's ``"log_bspline"`` on keys that turn less than a full turn.
  Its C++ ``evaluate_velocity`` is the derivative of the rotation vector, **not** the angular
  velocity; the angular velocity is ``get_physical_kinematics`` (world frame, left Jacobian),
  which exists only in the pure-Python implementation (~0.2 ms per sample).

Both classes take a list of times and a list of ``interpolatepy.Quaternion`` and evaluate one
scalar time per call (there is no batch evaluation), so the wrappers loop over the samples in
Python: the per-sample cost below is InterpolatePy's C++ call plus that loop. The wrappers make
the keys hemisphere-consistent first (``quatplan.hemisphere_consistent``), as quatplan does.

Examples
--------
>>> import numpy as np, quatplan as qp
>>> from quatplan.app import examples
>>> from quatplan.app.paper import paper_key_poses
>>> from quatplan.app.peers import interpolatepy_squad_c2, interpolatepy_log_quaternion
>>> keys = paper_key_poses()                                   # 3 keys at u = 0, 1, 2
>>> u = np.linspace(0.0, 2.0, 201)
>>> q = interpolatepy_squad_c2(keys).quaternions(u)               # (201, 4) w, x, y, z
>>> w = interpolatepy_squad_c2(keys).angular_velocity(u)         # (201, 3) world frame
>>> seam = qp.keys_from_axis_angles(examples.WELD_SEAM_POSES)
>>> t = np.linspace(0.0, 7.2, 721)
>>> q = interpolatepy_log_quaternion(seam, examples.WELD_SEAM_TIMES).quaternions(t)
"""

from __future__ import annotations

import functools
import operator

import numpy as np

import quatplan as qp
from quatplan.validation import check_keys, check_times

try:
    import interpolatepy as _ip
except ImportError:  # pragma: no cover - a benchmark peer, optional
    _ip = None

HAS_INTERPOLATEPY = _ip is not None
INTERPOLATEPY_VERSION = getattr(_ip, "__version__", None)

_WXYZ = operator.attrgetter("w", "x", "y", "z")


def _require():
    if _ip is None:
        raise ImportError("InterpolatePy is not installed: pip install -r requirements.txt")


def _keys_and_times(keys, times):
    """The keys (normalised, hemisphere-consistent) and their times (default ``0 .. n-1``),
    checked as quatplan's own curves check them (:mod:`quatplan.validation`)."""
    k = qp.hemisphere_consistent(check_keys(keys, "keys", normalize=True))
    t = np.arange(len(k), dtype=float) if times is None else check_times(times, len(k))
    return k, t


class InterpolatePyCurve:
    """One InterpolatePy quaternion curve, evaluated sample by sample into numpy arrays.

    Parameters
    ----------
    kind : {"squad_c2", "log_quaternion"}
    keys : array-like, shape (n, 4)
        Key quaternions ``(w, x, y, z)``.
    times : array-like, shape (n,), optional
        Strictly increasing key times; default ``0, 1, ..., n - 1`` (quatplan's ``u``).
    """

    def __init__(self, kind, keys, times=None):
        _require()
        self.kind = kind
        self.keys, self.times = _keys_and_times(keys, times)
        quats = [_ip.Quaternion(*map(float, q)) for q in self.keys]
        tl = [float(x) for x in self.times]
        if kind == "squad_c2":
            self.curve = _ip.SquadC2(tl, quats)
        elif kind == "log_quaternion":
            self.curve = _ip.LogQuaternionInterpolation(tl, quats)
        else:
            raise ValueError(f"Expected kind 'squad_c2' or 'log_quaternion', got {kind!r}")
        # Call the compiled methods directly where the C++ core is there: the Python adapter
        # of ``evaluate`` only converts each C++ quaternion into a Python one (several times
        # slower). Both return objects with w, x, y, z.
        base = type(self.curve).__mro__[1] if _ip.HAS_CPP else type(self.curve)
        self._evaluate = functools.partial(base.evaluate, self.curve)
        self._velocity = None
        if kind == "squad_c2":
            self._velocity = functools.partial(base.evaluate_velocity, self.curve)
        self.domain = (float(self.times[0]), float(self.times[-1]))

    def _samples(self, t):
        t = np.asarray(t, dtype=float).ravel()
        if t.size and (t.min() < self.domain[0] or t.max() > self.domain[1]):
            raise ValueError(f"Expected t in [{self.domain[0]:g}, {self.domain[1]:g}]")
        return t

    def quaternions(self, t):
        """Quaternions ``(N, 4)`` ``w, x, y, z`` at the times ``t`` (1-D)."""
        t = self._samples(t)
        return np.fromiter(
            map(_WXYZ, map(self._evaluate, t.tolist())), dtype=np.dtype((float, 4)), count=t.size
        )

    def angular_velocity(self, t, frame="world"):
        """Angular velocity ``(N, 3)`` in rad per unit of ``t``, ``frame`` "world" or "body".

        SquadC2: its own ``evaluate_velocity`` (central difference, world frame).
        LogQuaternionInterpolation: ``get_physical_kinematics`` of InterpolatePy's
        pure-Python class (world frame; slow, ~0.2 ms per sample).
        The body frame is the world value rotated by the conjugate of the curve's quaternion.
        """
        t = self._samples(t)
        if self._velocity is not None:
            w = np.fromiter(
                map(self._velocity, t.tolist()), dtype=np.dtype((float, 3)), count=t.size
            )
        else:
            py = self._python_log_quaternion()
            w = np.array([py.get_physical_kinematics(x)[0] for x in t.tolist()]).reshape(-1, 3)
        if frame == "world":
            return w
        if frame == "body":
            return qp.rotate(qp.conjugate(self.quaternions(t)), w)
        raise ValueError(f"Expected frame 'world' or 'body', got {frame!r}")

    def _python_log_quaternion(self):
        if getattr(self, "_py", None) is None:
            from interpolatepy.quaternion.core import Quaternion
            from interpolatepy.quaternion.logarithmic import LogQuaternionInterpolation

            self._py = LogQuaternionInterpolation(
                self.times, [Quaternion(*map(float, q)) for q in self.keys]
            )
        return self._py


def interpolatepy_squad_c2(keys, times=None) -> InterpolatePyCurve:
    """InterpolatePy's ``SquadC2`` through ``keys`` at ``times`` (default ``0 .. n-1``)."""
    return InterpolatePyCurve("squad_c2", keys, times)


def interpolatepy_log_quaternion(keys, times=None) -> InterpolatePyCurve:
    """InterpolatePy's ``LogQuaternionInterpolation`` (cubic, natural ends)."""
    return InterpolatePyCurve("log_quaternion", keys, times)


# ---- scipy and numpy-quaternion ---------------------------------------------------------------


def scipy_rotation_spline(keys, times=None, max_iter=100):
    """scipy's ``RotationSpline`` through ``keys``, its solver allowed ``max_iter`` iterations.

    scipy's own default is 10 (``RotationSpline.MAX_ITER``); quatplan's ``"spline"`` method runs
    the same construction with 100 (``quatplan._spline.SPLINE_MAX_ITER``), so a subclass with
    ``MAX_ITER = 100`` builds the very curve quatplan evaluates. Returns the spline; call it as
    ``spline(t)`` (a ``Rotation``) or ``spline(t, 1)`` (body-frame angular rate, (N, 3)).
    """
    from scipy.spatial.transform import Rotation, RotationSpline

    k, t = _keys_and_times(keys, times)
    cls = type("RotationSplineIter", (RotationSpline,), {"MAX_ITER": int(max_iter)})
    return cls(t, Rotation.from_quat(np.roll(k, -1, axis=1)))


def scipy_quaternions(rotation):
    """A scipy ``Rotation`` as (N, 4) ``w, x, y, z`` (scipy stores ``x, y, z, w``)."""
    return np.roll(rotation.as_quat(), 1, axis=-1)


def peer_metrics(curve, per_segment: int = 201) -> dict:
    """What notebook 07 reports of a peer's curve, from samples: path length (trapezoidal
    integral of |w|), peak |w|, |w| at the first, interior and last keys.

    Parameters
    ----------
    curve : InterpolatePyCurve
    per_segment : int

    Returns
    -------
    dict
        ``path_length``, ``peak_speed``, ``end_speeds`` (first, last), ``key_speeds`` (interior).
    """
    t = curve.times
    h = np.linspace(0.0, 1.0, int(per_segment))
    samples = np.unique(
        np.concatenate([a + h * (b - a) for a, b in zip(t[:-1], t[1:], strict=True)])
    )
    speed = np.linalg.norm(curve.angular_velocity(samples), axis=1)
    length = float(np.sum(0.5 * (speed[1:] + speed[:-1]) * np.diff(samples)))
    at_keys = np.linalg.norm(curve.angular_velocity(t), axis=1)
    return {
        "path_length": length,
        "peak_speed": float(speed.max()),
        "end_speeds": (float(at_keys[0]), float(at_keys[-1])),
        "key_speeds": at_keys[1:-1],
    }

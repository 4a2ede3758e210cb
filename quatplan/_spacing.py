r"""Key times from the geometry of the keys: uniform, chord length, centripetal.

An interpolating curve through keys placed at times far from their geometry (a 10 ms interval
beside 1 s ones for similar turns) must speed up and overshoot to meet them: notebook 08 shows
``c2`` through the seam's keys at badly chosen times travelling several times SLERP's path.
Times proportional to the turn of each segment (chord length) or to its square root
(centripetal, the usual choice for splines through points) keep the curve close to the
shortest path; :func:`quatplan.time_optimal` then gives that path the fastest timing within an
arm's limits, so the key times need only shape the path.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ._algebra import HOLD_TOL, _rotation_angle
from .validation import check_keys, check_parameter, check_positive

#: No interval of :func:`centripetal_times` is shorter than this share of the whole duration
#: (far above the 1e-12 at which :class:`quatplan.Curve` takes two times for one).
MIN_SHARE = 1e-9


#: The spacings of ``python -m quatplan check --spacing``, and their exponents.
def centripetal_times(keys: ArrayLike, duration: float = 1.0, exponent: float = 0.5) -> np.ndarray:
    r"""Key times from the geometry: intervals proportional to each segment's turn to a power.

    ``t_0 = 0`` and :math:`t_{k+1} - t_k \propto \theta_k^{e}`, where :math:`\theta_k` is the
    rotation angle between keys ``k`` and ``k + 1`` and ``e`` the ``exponent``, scaled so that
    the last time is ``duration``. ``exponent=1`` is chord-length spacing, ``0.5`` centripetal
    (the default) and ``0`` uniform (``duration * arange(n) / (n - 1)``).

    The angle is the shortest one, :math:`\theta_k = 2 \arccos |\langle q_k, q_{k+1}\rangle|`
    (computed without ``arccos``, accurate near 0): ``q`` and ``-q`` are one pose, so the sign
    each key is given with does not change the times.

    Holds: consecutive keys within :data:`quatplan.HOLD_TOL` (0.001 deg, a pose repeated to a
    robot export's rounding; the tolerance of ``c2``'s holds and of the hold warnings) have no
    turn, and a zero interval is not a time (:class:`quatplan.Curve` refuses
    equal times). A hold is a dwell, so it gets the mean interval of the moving segments (for
    ``exponent=0`` every interval is the same anyway); when every key is the same pose the
    times are uniform. Keys that differ by more than that, however little, get their geometric
    share (with ``exponent=0.5`` a turn of 1e-4 rad beside one of 1 rad gets 1/100 of its
    time), so a near-hold is passed quickly rather than swung through; only no interval is
    shorter than :data:`MIN_SHARE` (1e-9) of the whole duration, so that a curve can take the
    times (a turn of 2e-5 rad beside 20,000 half turns with ``exponent=1``).

    Parameters
    ----------
    keys : array-like, shape (n, 4)
        Unit key quaternions ``(w, x, y, z)``, ``n >= 2``.
    duration : float, default 1.0
        The last time (finite, > 0); the first is 0. Add ``t0`` to start elsewhere.
    exponent : float in [0, 1], default 0.5

    Returns
    -------
    times : ndarray, shape (n,)
        Strictly increasing, ``times[0] == 0`` and ``times[-1] == duration``.

    Raises
    ------
    ValueError
        Naming the argument: keys not unit quaternions or fewer than 2, ``duration`` not a
        finite number > 0, ``exponent`` outside [0, 1].

    Examples
    --------
    >>> import quatplan as qp
    >>> keys = qp.from_axis_angle([0, 0, 1], [0, 10, 50, 140], degrees=True)
    >>> qp.centripetal_times(keys, duration=3.0, exponent=1.0).round(6)
    array([0.      , 0.214286, 1.071429, 3.      ])
    """
    k = check_keys(keys, "keys")
    d = check_positive(duration, "duration")
    if np.ndim(exponent) != 0:
        raise ValueError(f"Expected exponent to be a number, got shape {np.shape(exponent)}")
    e = float(check_parameter(exponent, "exponent", 0.0, 1.0))
    angle = _rotation_angle(k[:-1], k[1:])
    moving = angle > HOLD_TOL
    step = np.where(moving, angle, 1.0) ** e
    step = np.where(moving, step, step[moving].mean()) if moving.any() else np.ones_like(angle)
    step = np.maximum(step, MIN_SHARE * step.sum())
    times = np.concatenate(([0.0], np.cumsum(step)))
    times *= d / times[-1]
    times[-1] = d
    return times

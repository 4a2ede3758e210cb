"""The functional face of the curves: each function builds one :class:`~quatplan.Curve` (or takes
the one given) and asks it one question, ``interpolate(keys, u, method)`` being
``quatplan.Curve(keys, method)(u)``. Build the curve once to ask it several."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from ._curve import Curve

from ._curve import as_curve
from .validation import check_choice


def interpolate(
    keys: ArrayLike | Curve,
    u: ArrayLike,
    method: str | None = None,
    *,
    times: ArrayLike | None = None,
    **options,
) -> np.ndarray:
    r"""The curve through ``n`` key poses at parameters ``u`` (paper eqs. 8-9 and more).

    ``interpolate(keys, u, method, ...)`` is ``quatplan.Curve(keys, method, ...)(u)``; build the
    :class:`Curve` once to ask it several questions.

    Parameters
    ----------
    keys : array-like, shape (n, 4), or Curve
        Unit key quaternions, ``n >= 2``.
    u : float or array-like
        Parameters in ``[0, n - 1]`` (segment ``i`` at local ``h`` is ``u = i + h``); with
        ``times``, times in ``[times[0], times[-1]]``.
    method : str, optional
        A name in :data:`quatplan.METHODS` (default ``"squad"``, or the method of a given
        :class:`Curve`): ``"slerp"``, ``"squad"`` (the paper's eqs. 8-9),
        ``"squad_timed"``, ``"spline"`` (scipy's RotationSpline), ``"c2"``, ``"log_bspline"``.
    times : array-like, shape (n,), optional
        Strictly increasing key times.
    **options
        ``shortest_path`` (default True), ``normalize`` (default False), and the method's own
        options (``controls`` for ``"squad"``, ``ends`` for ``"c2"``); see :class:`Curve`.

    Returns
    -------
    q : ndarray, shape u.shape + (4,)

    Notes
    -----
    Samples are evaluated in blocks of :data:`~quatplan._curve.BLOCK`, so the memory used
    beyond the output is bounded whatever the number of samples.

    Examples
    --------
    >>> import numpy as np, quatplan as qp
    >>> keys = qp.keys_from_axis_angles([([1, 0, 0], 45), ([0, 0, 1], 60), ([1, 2, 3], 15)])
    >>> qp.interpolate(keys, [0.5, 1.5], method="squad").round(3)
    array([[ 0.931,  0.177, -0.005,  0.321],
           [ 0.931, -0.011,  0.032,  0.363]])
    """
    return as_curve(keys, method, times, **options)(u)


def angular_velocity(
    keys: ArrayLike | Curve,
    u: ArrayLike,
    method: str | None = None,
    frame: str = "world",
    side: str = "right",
    *,
    times: ArrayLike | None = None,
    **options,
) -> np.ndarray:
    r"""Angular velocity of the curve of :func:`interpolate`, in closed form.

    .. math:: \omega_\mathrm{world} = 2\,\dot q\, q^*, \qquad \omega_\mathrm{body} = 2\, q^* \dot q

    Parameters
    ----------
    keys, u, method, times, **options
        As in :func:`interpolate`.
    frame : {"world", "body"}
        ``"world"``: components in the fixed frame; ``"body"``: in the frame that moves with the
        end effector. Both have the same magnitude.
    side : {"right", "left"}
        Which one-sided derivative to return at an interior knot: ``"right"`` (the segment that
        starts there, the same rule as :func:`interpolate`) or ``"left"`` (the segment that
        ends there). Away from knots both agree.

    Returns
    -------
    omega : ndarray, shape u.shape + (3,)
        In radians per unit of ``u`` (per unit of time with ``times``).

    Notes
    -----
    The difference ``side="right"`` minus ``side="left"`` at an interior knot is the jump of
    angular velocity that the paper's Fig. 3 shows for SLERP; for SQUAD it is zero to rounding.

    Examples
    --------
    >>> import quatplan as qp
    >>> keys = qp.keys_from_axis_angles([([1, 0, 0], 45), ([0, 0, 1], 60), ([1, 2, 3], 15)])
    >>> jump = (qp.angular_velocity(keys, 1.0, "slerp", side="right")
    ...         - qp.angular_velocity(keys, 1.0, "slerp", side="left"))
    >>> round(float((jump ** 2).sum() ** 0.5), 3)
    2.038
    """
    return as_curve(keys, method, times, **options)(u, 1, frame, side)


def angular_acceleration(
    keys: ArrayLike | Curve,
    u: ArrayLike,
    method: str | None = None,
    frame: str = "world",
    side: str = "right",
    *,
    times: ArrayLike | None = None,
    **options,
) -> np.ndarray:
    r"""Angular acceleration :math:`d\omega/du` (per unit of time squared with ``times``).

    Closed form for every method in :data:`quatplan.METHODS` (a method registered without one
    gets a one-sided 5-point difference of its closed-form angular velocity inside the segment
    that ``side`` selects, step :data:`~quatplan._curve.ALPHA_STEP`, so that no stencil
    straddles a knot).

    Parameters
    ----------
    keys, u, method, frame, side, times, **options
        As in :func:`angular_velocity`.

    Returns
    -------
    alpha : ndarray, shape u.shape + (3,)
    """
    return as_curve(keys, method, times, **options)(u, 2, frame, side)


def angular_velocity_segments(
    keys: ArrayLike | Curve,
    per_segment: int = 201,
    method: str | None = None,
    frame: str = "world",
    quantity: str = "omega",
    *,
    times: ArrayLike | None = None,
    **options,
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Angular velocity (or acceleration) sampled segment by segment, with one-sided ends.

    See :meth:`Curve.segment_samples`; ``quantity`` is ``"omega"`` or ``"alpha"``.

    Returns
    -------
    list of (u, values)
    """
    check_choice(quantity, "quantity", ("omega", "alpha"))
    curve = as_curve(keys, method, times, **options)
    return curve.segment_samples(per_segment, 1 if quantity == "omega" else 2, frame)

r"""One object per planned curve: :class:`Curve`, built once, asked everything.

``Curve(keys, method="squad", times=None, **options)`` validates the keys once, builds what the
method needs once (SQUAD's controls, a spline's coefficients) and answers every question from
that: ``curve(u)`` the quaternions, ``curve(u, 1)`` the angular velocity, ``curve(u, 2)`` the
angular acceleration, in the world or the body frame, one-sided at a knot. Each method is a
subclass registered under its name in :data:`quatplan.METHODS`; ``Curve(keys, "slerp")``
returns an instance of that subclass.

The curve parameter
-------------------
Without ``times`` key ``i`` sits at ``u = i``: the parameter is ``u`` in ``[0, n - 1]``, one unit
per segment (the paper's local ``t`` of segment ``i`` is ``u = i + t``). With ``times`` the
parameter is time. Segment ``i`` covers ``[knots[i], knots[i + 1]]``; a sample at an interior
knot belongs to the segment that starts there (``side="right"``, the default) or to the one that
ends there (``side="left"``); the last knot belongs to the last segment.

Rates
-----
``order=1``: angular velocity :math:`\omega_w = 2\dot q q^*` (``frame="world"``, components in the
fixed frame) or :math:`\omega_b = 2 q^*\dot q` (``frame="body"``, the frame moving with the end
effector), in radians per unit of the parameter. ``order=2``: :math:`d\omega/du` in the same
frame (the two are related by :math:`R(q)` because :math:`\omega\times\omega = 0`).
"""

from __future__ import annotations

from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike

from ._algebra import _hemisphere_consistent
from .validation import (
    check_bool,
    check_choice,
    check_keys,
    check_parameter,
    check_positive,
    check_times,
)

#: Samples processed per block by the evaluators: large enough to amortise numpy's per-call
#: overhead, small enough that the temporaries stay in cache and peak memory stays close to
#: the size of the output.
BLOCK = 1 << 15
#: The block of the rates (``order`` 1 and 2): their evaluators hold about four times as many
#: temporaries per sample as the values', so a quarter of :data:`BLOCK` keeps their peak memory
#: within 1.2 times the output from 1e6 samples on (1.3-1.7 times with :data:`BLOCK`), and at
#: no cost in time (the temporaries stay in the L2 cache).
RATE_BLOCK = 1 << 13

FRAMES = ("world", "body")
SIDES = ("right", "left")
ORDERS = (0, 1, 2)

#: Step in the local parameter of the one-sided finite differences used for the angular
#: acceleration of methods that have no closed form for it.
ALPHA_STEP = 1e-3
_FD5 = np.array([-25.0, 48.0, -36.0, 16.0, -3.0]) / 12.0  # one-sided first derivative, O(h^4)


def blocks(n: int, size: int | None = None):
    """Slices of ``range(n)`` of at most ``size`` samples (default :data:`BLOCK`)."""
    size = BLOCK if size is None else size
    for start in range(0, n, size):
        yield slice(start, min(start + size, n))


_REGISTRY: dict[str, type[Curve]] = {}
#: The continuities a method can declare (:attr:`Curve.continuity`).
CONTINUITIES = ("C0", "C1", "C2")
#: Names no method can take: ``check --method all`` means every method.
RESERVED_NAMES = ("all",)
#: Every curve method by name, mapped to its :class:`Curve` subclass, in the order the methods
#: were registered (the built-in ones in the order reports list them: see
#: ``quatplan/__init__.py``). A subclass registers itself when it is defined
#: (:meth:`Curve.__init_subclass__`); this mapping is a read-only view of the registry.
METHODS = MappingProxyType(_REGISTRY)


def method_class(method):
    """The registered class of ``method``; an unknown name is refused with the list."""
    check_choice(method, "method", METHODS)
    return METHODS[method]


class Curve:
    r"""A curve through key orientations, built once; call it for values and rates.

    Parameters
    ----------
    keys : array-like, shape (n, 4)
        Unit key quaternions ``(w, x, y, z)``, ``n >= 2``.
    method : str, default "squad"
        A name in :data:`quatplan.METHODS`; ``Curve(keys, method)`` returns an instance of that
        method's class.
    times : array-like, shape (n,), optional
        Strictly increasing times of the keys. Without them key ``i`` sits at ``u = i``.
    shortest_path : bool, default True
        Make the keys hemisphere-consistent first (:func:`quatplan.hemisphere_consistent`): the
        curve passes through ``+key`` or ``-key`` (the same pose) and every segment turns the
        short way. With ``False`` the keys are used as given.
    normalize : bool, default False
        Normalise the keys instead of requiring unit norm (for values rounded in print).
    **options
        Options of the method (see its class); an unknown option is refused.

    Attributes
    ----------
    method : str
    keys : ndarray, shape (n, 4)
        The keys the curve passes through (sign-corrected, unit).
    times : ndarray, shape (n,), or None
    knots : ndarray, shape (n,)
        The parameter of each key: ``0, 1, ..., n - 1`` or ``times``.
    param : {"u", "t"}
    domain : (float, float)

    Examples
    --------
    >>> import numpy as np, quatplan as qp
    >>> keys = qp.keys_from_axis_angles([([1, 0, 0], 45), ([0, 0, 1], 60), ([1, 2, 3], 15)])
    >>> curve = qp.Curve(keys, "squad")
    >>> type(curve).__name__, curve.domain
    ('SquadCurve', (0.0, 2.0))
    >>> curve([0.5, 1.5]).round(3)
    array([[ 0.931,  0.177, -0.005,  0.321],
           [ 0.931, -0.011,  0.032,  0.363]])
    """

    #: The registry name; set by each subclass.
    method = ""
    #: Names of the keyword options the method accepts beyond the common ones.
    options: tuple[str, ...] = ()
    #: Whether ``order=2`` is in closed form (else a one-sided finite difference in ``h``).
    analytic_acceleration = False
    #: The continuity the method guarantees at every interior knot at any key times: "C0",
    #: "C1" or "C2" (:func:`quatplan.testing.check_method` checks it on every family).
    continuity = "C0"
    #: The continuity without key times (one unit of ``u`` per segment), where it is more.
    continuity_without_times: str | None = None

    def __init_subclass__(cls, **kwargs):
        """Register a subclass that names its own ``method`` (one that inherits its parent's
        name, or names none, as an abstract base does, is not registered)."""
        super().__init_subclass__(**kwargs)
        for attr, allowed in (
            ("continuity", CONTINUITIES),
            ("continuity_without_times", (None, *CONTINUITIES)),
        ):
            if getattr(cls, attr) not in allowed:
                raise TypeError(
                    f"{cls.__qualname__}.{attr} must be one of {allowed}, "
                    f"got {getattr(cls, attr)!r}"
                )
        name = cls.__dict__.get("method")
        if not name:
            return
        if not isinstance(name, str) or not name.isidentifier() or name in RESERVED_NAMES:
            raise TypeError(
                f"{cls.__qualname__}.method must be a name like 'my_method' (not one of "
                f"{', '.join(RESERVED_NAMES)}), got {name!r}"
            )
        other = _REGISTRY.get(name)
        # the same class defined again (a module reloaded) replaces itself; any other is refused
        same = other is not None and (other.__module__, other.__qualname__) == (
            cls.__module__,
            cls.__qualname__,
        )
        if other is not None and not same:
            raise TypeError(
                f"method {name!r} is already registered by {other.__module__}."
                f"{other.__qualname__}; {cls.__module__}.{cls.__qualname__} needs another name"
            )
        _REGISTRY[name] = cls

    def __new__(cls, keys=None, method=None, times=None, **kwargs):
        if cls is Curve:
            cls = method_class("squad" if method is None else method)
        return super().__new__(cls)

    def __init__(
        self,
        keys: ArrayLike,
        method: str | None = None,
        times: ArrayLike | None = None,
        *,
        shortest_path: bool = True,
        normalize: bool = False,
        **options,
    ) -> None:
        if method is not None:
            check_choice(method, "method", METHODS)
            if method != self.method:
                raise ValueError(
                    f"{type(self).__name__} is method {self.method!r}, "
                    f"not {method!r}: use quatplan.Curve(keys, {method!r})"
                )
        unknown = sorted(set(options) - set(self.options))
        if unknown:
            accepted = ", ".join(self.options) if self.options else "none"
            raise ValueError(
                f"Unknown option(s) {', '.join(unknown)} for method "
                f"{self.method!r} (its options: {accepted})"
            )
        check_bool(shortest_path, "shortest_path")
        self.normalize = check_bool(normalize, "normalize")
        self.shortest_path = bool(shortest_path)
        k = self._prepare_keys(check_keys(keys, "keys", normalize=normalize), shortest_path)
        self.keys = k
        self.n_keys = len(k)
        self.times = None if times is None else check_times(times, len(k))
        if self.times is None:
            self.knots = np.arange(len(k), dtype=float)
            self.param = "u"
        else:
            self.knots = self.times.copy()
            self.param = "t"
        self.dt = self.knots[1:] - self.knots[:-1]  # np.diff's subtraction
        self._inv_dt = 1.0 / self.dt
        self.domain = (float(self.knots[0]), float(self.knots[-1]))
        self._setup(**options)

    # ---- what a method implements -------------------------------------------------------

    def _prepare_keys(self, keys: np.ndarray, shortest_path: bool) -> np.ndarray:
        """The keys the curve passes through (:attr:`keys`), from the validated unit keys
        (n, 4), before :meth:`_setup`: hemisphere-consistent with ``shortest_path``
        (:func:`quatplan.hemisphere_consistent`), else as given. A method whose keys need
        more (a choice of sign of its own) overrides it."""
        return _hemisphere_consistent(keys) if shortest_path else keys

    def _setup(self, **options):
        """Build what the method needs from ``self.keys`` and ``self.knots``."""

    def _values(self, i: np.ndarray, h: np.ndarray) -> np.ndarray:
        """Quaternions (N, 4) on segments ``i`` at local ``h`` in [0, 1]. No validation."""
        raise NotImplementedError

    def _omega(self, i: np.ndarray, h: np.ndarray, frame: str) -> np.ndarray:
        """Angular velocity (N, 3) per unit of the curve parameter. No validation."""
        raise NotImplementedError

    def _alpha(self, i: np.ndarray, h: np.ndarray, frame: str) -> np.ndarray:
        """Angular acceleration (N, 3) per unit of the parameter squared. No validation.

        Default: a one-sided 5-point difference of :meth:`_omega` in ``h`` with step
        :data:`ALPHA_STEP`, taken inside segment ``i`` (towards its middle), so that a value at
        a knot is the one-sided value and no stencil straddles a knot; truncation error
        O(step^4).
        """
        direction = np.where(h <= 0.5, 1.0, -1.0)
        # the five stencil points of every sample in one call of _omega
        steps = np.arange(len(_FD5))[:, None] * ALPHA_STEP
        hs = np.clip(h[None, :] + direction[None, :] * steps, 0.0, 1.0)
        w = self._omega(np.tile(i, len(_FD5)), hs.ravel(), frame).reshape(len(_FD5), -1, 3)
        acc = np.zeros(h.shape + (3,))
        for j, coef in enumerate(_FD5):
            acc += coef * w[j]
        return acc * (direction * np.take(self._inv_dt, i) / ALPHA_STEP)[:, None]

    # ---- the public face ------------------------------------------------------------------

    def locate(self, u: np.ndarray, side: str = "right") -> tuple[np.ndarray, np.ndarray]:
        """Segment index and local parameter ``h`` in [0, 1] of 1-D samples. No validation."""
        knots = self.knots
        if side == "right":
            i = np.searchsorted(knots, u, side="right") - 1
        else:
            i = np.searchsorted(knots, u, side="left") - 1
        np.clip(i, 0, self.n_keys - 2, out=i)
        # with times, a true division: at u = knots[i + 1] it gives h = 1 exactly (u - t_i and
        # dt_i are the same subtraction), so a curve ends a segment exactly on its key
        h = u - i if self.times is None else (u - np.take(knots, i)) / np.take(self.dt, i)
        np.clip(h, 0.0, 1.0, out=h)
        return i, h

    def check_parameter(self, u: ArrayLike, name: str = "u") -> np.ndarray:
        """Validate curve parameters: finite and inside :attr:`domain`."""
        what = "the key times" if self.times is not None else "one unit of u per segment"
        low, high = self.domain
        return check_parameter(u, name, low, high, what=what)

    def __call__(
        self, u: ArrayLike, order: int = 0, frame: str = "world", side: str = "right"
    ) -> np.ndarray:
        """Evaluate the curve.

        Parameters
        ----------
        u : float or array-like
            Curve parameters in :attr:`domain`.
        order : {0, 1, 2}
            0: quaternions ``(..., 4)``; 1: angular velocity ``(..., 3)``; 2: angular
            acceleration ``(..., 3)``.
        frame : {"world", "body"}
            Frame of the components of a rate (ignored for ``order=0``).
        side : {"right", "left"}
            At an interior knot: the segment that starts there (``"right"``) or ends there
            (``"left"``); away from knots both agree.

        Returns
        -------
        ndarray, shape u.shape + (4,) or u.shape + (3,)
        """
        if order not in ORDERS or isinstance(order, bool):
            raise ValueError(f"Expected order to be 0, 1 or 2, got {order!r}")
        check_choice(frame, "frame", FRAMES)
        check_choice(side, "side", SIDES)
        u = self.check_parameter(u)
        return self._evaluate(u, int(order), frame, side)

    def _evaluate(self, u: np.ndarray, order: int, frame: str, side: str) -> np.ndarray:
        flat = u.ravel()
        width = 4 if order == 0 else 3
        out = np.empty(flat.shape + (width,))
        for sl in blocks(flat.size, BLOCK if order == 0 else RATE_BLOCK):
            i, h = self.locate(flat[sl], side)
            out[sl] = self.on_segments(i, h, order, frame)
        return out.reshape(u.shape + (width,))

    def on_segments(
        self, i: np.ndarray, h: np.ndarray, order: int = 0, frame: str = "world"
    ) -> np.ndarray:
        """Values or rates on given segments ``i`` (1-D int) at local ``h`` (1-D, in [0, 1]).

        Unlike :meth:`__call__`, the segment is explicit, so ``h = 1`` on segment ``k - 1`` is
        the left-sided value at knot ``k``. No validation of ``i`` and ``h``.
        """
        if order == 0:
            return self._values(i, h)
        if order == 1:
            return self._omega(i, h, frame)
        return self._alpha(i, h, frame)

    def rates_on_segments(
        self, i: np.ndarray, h: np.ndarray, frame: str = "world"
    ) -> tuple[np.ndarray, np.ndarray]:
        """Angular velocity and acceleration together, ``(omega, alpha)``, each as
        :meth:`on_segments` gives it (one evaluation where the method computes both at once).
        No validation of ``i`` and ``h``."""
        return self._omega_alpha(i, h, frame)

    def _omega_alpha(self, i: np.ndarray, h: np.ndarray, frame: str):
        """``(_omega, _alpha)``; a method whose acceleration computes its velocity on the way
        returns both from one pass."""
        return self._omega(i, h, frame), self._alpha(i, h, frame)

    def segment_samples(
        self, per_segment: int = 201, order: int = 1, frame: str = "world"
    ) -> list[tuple[np.ndarray, np.ndarray]]:
        """Values or rates sampled segment by segment, each segment with its own ends.

        Returns
        -------
        list of (u, values)
            One pair per segment: ``u`` shape (per_segment,), ``values`` (per_segment, 3 or 4).
            The ends of a segment are its one-sided values, so a jump at a knot shows as two
            different values, not as a steep line (the layout of the paper's Fig. 3).
        """
        per = check_positive(per_segment, "per_segment", integer=True, minimum=2)
        if order not in ORDERS:
            raise ValueError(f"Expected order to be 0, 1 or 2, got {order!r}")
        check_choice(frame, "frame", FRAMES)
        h = np.linspace(0.0, 1.0, per)
        nseg = self.n_keys - 1
        i = np.repeat(np.arange(nseg), per)
        hh = np.tile(h, nseg)
        values = np.concatenate(
            [self.on_segments(i[sl], hh[sl], order, frame) for sl in blocks(i.size)]
        )
        u = self.knots[i] + hh * self.dt[i]
        u[per - 1 :: per] = self.knots[1:]
        return [(u[k * per : (k + 1) * per], values[k * per : (k + 1) * per]) for k in range(nseg)]

    def __repr__(self) -> str:
        lo, hi = self.domain
        return (
            f"{type(self).__name__}(method={self.method!r}, {self.n_keys} keys, "
            f"{self.param} in [{lo:g}, {hi:g}])"
        )


# ---- a Curve from keys, or the Curve given --------------------------------------------------


def as_curve(keys, method=None, times=None, **options) -> Curve:
    """``keys`` if it is already a :class:`Curve` (then no method, times or options may be
    given), else ``Curve(keys, method or "squad", times, **options)``."""
    if isinstance(keys, Curve):
        extra = ["method"] if method is not None and method != keys.method else []
        extra += ["times"] if times is not None else []
        extra += sorted(options)
        if extra:
            raise ValueError(
                f"A Curve was given: {', '.join(extra)} cannot be changed here "
                f"(build a new quatplan.Curve instead)"
            )
        return keys
    return Curve(keys, "squad" if method is None else method, times, **options)

"""What the check found: :class:`CheckAnalysis`, one :class:`MethodCheck` per method (made by
:func:`quatplan.app.check_page.analyse_poses`)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class MethodCheck:
    """One method's results in :class:`CheckAnalysis` (see
    :func:`~quatplan.app.check_page.analyse_poses`).

    Attributes
    ----------
    method : str
    curve : quatplan.Curve or None
    refused : str or None
        The ``ValueError`` message when the method cannot be used for these keys (then
        ``curve``, ``smoothness``, ``metrics`` are None).
    smoothness : quatplan.SmoothnessReport
    swings : list of quatplan.HoldExcursion
        The segments along which the curve goes farther from both its keys than they are
        apart (:func:`quatplan.smoothness.segment_swings`).
    metrics : quatplan.PathMetrics
    timing : quatplan.metrics.TimedPath or None
        With limits: the time-optimal motion and its facts.
    timing_error : str or None
        The message when the path could not be timed.
    tool : quatplan.app.check_page.tool.ToolCheck or None
        With linear limits: the tool path (positions and orientations) timed within all four.
    tool_error : str or None
        The message when the tool path could not be timed.
    warnings : list of str
    drawing : dict
        Decimated samples for the page: ``hopf`` (N, 3), ``axes`` (N, 3, 3), ``omega`` and
        ``alpha`` (lists of (x, values) pieces), ``rates_note``.
    """

    method: str
    curve: object = None
    refused: str | None = None
    smoothness: object = None  # SmoothnessReport
    swings: list = field(default_factory=list)
    metrics: object = None  # PathMetrics
    timing: object = None  # metrics.TimedPath
    timing_error: str | None = None
    warnings: list = field(default_factory=list)
    drawing: dict = field(default_factory=dict)
    tool: object = None  # tool.ToolCheck
    tool_error: str | None = None


@dataclass
class CheckAnalysis:
    """What :func:`~quatplan.app.check_page.analyse_poses` found;
    :func:`~quatplan.app.check_page.format_check_text` and
    :func:`~quatplan.app.check_page.build_check_page` show it.

    Attributes
    ----------
    keys : ndarray, shape (n, 4)
        The keys as the curves use them (unit, hemisphere-consistent).
    times : ndarray, shape (n,), or None
        Key times (s); None: the parameter is u.
    lines : ndarray of int, shape (n,), or None
        The file line of each key.
    methods : dict of str -> MethodCheck
    slerp_length : float
        SLERP's path length (rad), the shortest path through the keys.
    per_segment : int
        Samples per segment of the path metrics.
    limits : (float, float) or None
        ``(omega_max, alpha_max)`` (rad/s, rad/s^2) when the paths were timed.
    spacing : str
        Where the key times come from: "keys" (the file's own, or none), "uniform", "chord" or
        "centripetal" (``check --spacing``).
    positions : ndarray, shape (n, 3), or None
        The key positions (:attr:`quatplan.Poses.positions`, read-only) in ``length_unit``, or
        None without them. They are carried, not timed: the timing is the orientation's.
    length_unit : str or None
        ``"mm"`` or ``"m"`` with positions, else None.
    angle_unit : str
        The unit the text and the page show angular rates in: ``"rad"`` or ``"deg"``
        (``check --angle-unit``); every rate and limit here stays in radians.
    linear_limits : (float, float) or None
        ``(v_max, a_max)`` (``length_unit`` per second, per second squared) when the tool
        paths were timed (:mod:`quatplan.app.check_page.tool`).
    """

    keys: np.ndarray
    times: np.ndarray | None
    lines: np.ndarray | None
    methods: dict
    slerp_length: float
    per_segment: int
    limits: tuple | None = None
    spacing: str = "keys"
    positions: np.ndarray | None = None
    length_unit: str | None = None
    angle_unit: str = "rad"
    linear_limits: tuple | None = None

    @property
    def param(self) -> str:
        return "u" if self.times is None else "t"

    @property
    def n_keys(self) -> int:
        return len(self.keys)

    @property
    def usable(self) -> dict:
        """The methods that were not refused."""
        return {m: c for m, c in self.methods.items() if c.refused is None}


def time_unit(param: str) -> str:
    """The unit of time of a curve parameter: "s" for key times, else "u"."""
    return "s" if param == "t" else "u"

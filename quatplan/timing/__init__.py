r"""Time-optimal timing of a path under limits on its velocity and acceleration.

:func:`time_optimal` times a curve's path from rest to rest under limits on the norms (or the
world components) of its angular velocity and acceleration. The path is timed along its arc
length, where the limits have a simple structure: with :math:`x` the squared speed along the
path and :math:`u` its rate of change, a velocity limit bounds :math:`x`, an acceleration limit
is an interval of :math:`u` for each :math:`x`, and the classic forward and backward passes
have closed forms. One module per idea:

- :mod:`~quatplan.timing.channels`: what is timed (an orientation, a tool's position);
- :mod:`~quatplan.timing.path`: the path's geometry by arc length, its stops, its grid;
- :mod:`~quatplan.timing.grid`: a grid on the path, its refinement and coarsening;
- :mod:`~quatplan.timing.constraints`: limits as bounds of the phase plane;
- :mod:`~quatplan.timing.passes`: the backward and forward passes;
- :mod:`~quatplan.timing.laws`: the laws of one grid interval (speed, time, parameter);
- :mod:`~quatplan.timing.motion`: the timed path, :class:`Motion`;
- :mod:`~quatplan.timing.stages`: the problem on one grid, its solution and the check of its
  motion;
- :mod:`~quatplan.timing.local`: the local rounds, a grid halved until the motion is within
  the limits;
- :mod:`~quatplan.timing.solve`: :func:`time_optimal` (the arguments, the refinement).
"""

from ..validation import LIMIT_RANGE
from .constraints import AccelerationLimit, VelocityLimit
from .motion import Motion
from .path import KINK_ANGLE, Channel, PathGeometry
from .solve import time_optimal, uniform_scaling_duration

__all__ = [
    "KINK_ANGLE",
    "LIMIT_RANGE",
    "AccelerationLimit",
    "Channel",
    "Motion",
    "PathGeometry",
    "VelocityLimit",
    "time_optimal",
    "uniform_scaling_duration",
]

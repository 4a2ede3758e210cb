"""quatplan: quaternion orientation planning, from the paper's SLERP and SQUAD to C2 motions
timed within an arm's limits, and the Hopf picture of it.

Reproduces and checks PU Ya-song et al., "Application of Hopf mapping in quaternion orientation
planning of manipulator", Journal of Mechanical & Electrical Engineering 37(11), 2020.
Equation numbers in the docstrings are the paper's.

Conventions
-----------
- Quaternions are scalar-first ``(w, x, y, z)`` float64 arrays of shape ``(..., 4)``; the
  paper's ``q0`` is ``w``. Every function is batched over the leading axes.
- Hamilton product (``i j = k``); a unit quaternion ``q`` rotates a vector as ``q v q*``
  (eq. 7) in the fixed frame.
- Angles are in radians unless a function takes ``degrees=True``.
- ``q`` and ``-q`` are the same rotation (double cover). SLERP takes the short way by default
  (``shortest_path=True``), and key sequences are made hemisphere-consistent before any curve
  is built.
- Unit quaternions are required within :data:`UNIT_NORM_TOL` (1e-6); pass ``normalize=True``
  or call :func:`normalize` for values rounded in print.
- Angular velocity is ``2 q' q*`` in the fixed (world) frame or ``2 q* q'`` in the body frame,
  in radians per unit of the curve parameter ``u`` (one unit per segment), or per second with
  key ``times``.
- Bad input raises ``ValueError`` naming the argument, the index and what was wrong.

One object per curve: ``quatplan.Curve(keys, method, times=None, **options)``, with the methods
of :data:`METHODS`; the functions (:func:`interpolate`, :func:`angular_velocity`,
:func:`knot_smoothness`, ...) build one curve and ask it.
"""

# The curve methods, in the order reports list them. Defining a Curve subclass registers it
# under its name (Curve.__init_subclass__), so importing a method's module here is all that
# makes it a method: a new method is one more line in this block (see CONTRIBUTING.md).
# isort: off
from ._slerp import SlerpCurve as SlerpCurve
from ._squad import SquadCurve as SquadCurve, SquadTimedCurve as SquadTimedCurve
from ._spline import SplineCurve as SplineCurve
from ._c2 import C2Curve as C2Curve
from ._log_bspline import LogBSplineCurve as LogBSplineCurve

# isort: on
from ._algebra import (
    HOLD_TOL,
    conjugate,
    exp,
    from_axis_angle,
    hemisphere_consistent,
    inverse,
    keys_from_axis_angles,
    log,
    multiply,
    norm,
    normalize,
    rotate,
    rotation_angle,
)
from ._chart import ChartCurve
from ._curve import METHODS, Curve
from ._functional import (
    angular_acceleration,
    angular_velocity,
    angular_velocity_segments,
    interpolate,
)
from ._geometry import axis_tangent_angles, axis_velocities, body_axes, turning_angle
from ._hopf import construction_curve, hopf, hopf_curve, hopf_fibre, hopf_velocity
from ._slerp import slerp
from ._spacing import centripetal_times
from ._squad import squad_controls, squad_segment, squad_timed_controls
from .kinks import knot_kinds
from .metrics import (
    MethodComparison,
    PathMetrics,
    build_curves,
    compare_methods,
    path_metrics,
    sample_rates,
)
from .poses_io import (
    POSE_FORMATS,
    Poses,
    PosesError,
    format_from_keys,
    from_scipy,
    keys_from_format,
    read_poses,
    to_scipy,
)
from .smoothness import (
    SMOOTH_RTOL,
    HoldExcursion,
    KnotSmoothness,
    SmoothnessReport,
    hold_excursions,
    knot_smoothness,
    segment_swings,
)
from .timing import Motion, time_optimal, uniform_scaling_duration
from .toolpath import ToolPath
from .validation import UNIT_NORM_TOL

__version__ = "0.2.0"

__all__ = [
    "HOLD_TOL",
    "METHODS",
    "POSE_FORMATS",
    "SMOOTH_RTOL",
    "UNIT_NORM_TOL",
    "C2Curve",
    "ChartCurve",
    "Curve",
    "HoldExcursion",
    "KnotSmoothness",
    "LogBSplineCurve",
    "MethodComparison",
    "Motion",
    "PathMetrics",
    "Poses",
    "PosesError",
    "SlerpCurve",
    "SmoothnessReport",
    "SplineCurve",
    "SquadCurve",
    "SquadTimedCurve",
    "ToolPath",
    "angular_acceleration",
    "angular_velocity",
    "angular_velocity_segments",
    "axis_tangent_angles",
    "axis_velocities",
    "body_axes",
    "build_curves",
    "centripetal_times",
    "compare_methods",
    "conjugate",
    "construction_curve",
    "exp",
    "from_axis_angle",
    "format_from_keys",
    "from_scipy",
    "hemisphere_consistent",
    "hold_excursions",
    "segment_swings",
    "hopf",
    "hopf_curve",
    "hopf_fibre",
    "hopf_velocity",
    "interpolate",
    "inverse",
    "keys_from_axis_angles",
    "keys_from_format",
    "knot_kinds",
    "knot_smoothness",
    "log",
    "multiply",
    "norm",
    "normalize",
    "path_metrics",
    "read_poses",
    "rotate",
    "rotation_angle",
    "sample_rates",
    "slerp",
    "squad_controls",
    "squad_segment",
    "squad_timed_controls",
    "time_optimal",
    "to_scipy",
    "turning_angle",
    "uniform_scaling_duration",
]

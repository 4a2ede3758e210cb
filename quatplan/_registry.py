"""The registry of curve methods: one line per method.

``METHODS`` maps each method's name to its :class:`quatplan.Curve` subclass, in the order the
report lists them. Adding a method is one class (a subclass of :class:`quatplan.Curve` with
``method = "name"``), one line here, and its tests (see CONTRIBUTING.md).
"""

from types import MappingProxyType

from ._c2 import C2Curve
from ._log_bspline import LogBSplineCurve
from ._slerp import SlerpCurve
from ._spline import SplineCurve
from ._squad import SquadCurve, SquadTimedCurve

METHODS = MappingProxyType(
    {
        cls.method: cls
        for cls in (
            SlerpCurve,
            SquadCurve,
            SquadTimedCurve,
            SplineCurve,
            C2Curve,
            LogBSplineCurve,
        )
    }
)

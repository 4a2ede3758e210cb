"""Plotting helpers for the report: curves on the unit sphere and angular-velocity plots.

Interactive figures use plotly, static ones matplotlib; :func:`show_figure` shows one of each
as a single notebook output (plotly's JSON for JupyterLab, a PNG for GitHub and nbviewer). The
maths lives elsewhere in quatplan; these functions only draw arrays they are given.
:func:`save_figure` writes every static figure of the report, under a deterministic name.

The modules, by job:

- :mod:`~quatplan.app.plotting.style`: the report's colours, resolutions and drawing settings;
- :mod:`~quatplan.app.plotting.grid`: values and axis limits that are the same on any CPU;
- :mod:`~quatplan.app.plotting.sphere`, :mod:`~quatplan.app.plotting.sphere_interactive`,
  :mod:`~quatplan.app.plotting.sphere_static`: the Hopf pictures on the unit sphere;
- :mod:`~quatplan.app.plotting.coinciding`, :mod:`~quatplan.app.plotting.rates_static`,
  :mod:`~quatplan.app.plotting.rates_interactive`: angular velocity and acceleration;
- :mod:`~quatplan.app.plotting.timed`: timed motions, one method a row;
- :mod:`~quatplan.app.plotting.renderer`, :mod:`~quatplan.app.plotting.show`,
  :mod:`~quatplan.app.plotting.palette`: plotly's JSON and HTML, showing and saving figures,
  and the PNGs' fixed palette.
"""

from ..sameness import GRID_BITS, PLOTLY_MIME
from .coinciding import COINCIDE, COINCIDING_DASH, NEAR, NEAR_SHARE, coinciding, coinciding_label
from .grid import on_grid, settle_limits
from .palette import compact_png, palette_indices
from .rates_interactive import rates_figure
from .rates_static import angular_velocity_axes, magnitude_axes, speed_acceleration_figure
from .renderer import figure_html, plotly_json, use_report_renderer
from .show import figure_bundle, save_figure, show_figure
from .sphere import (
    POINT_EXTENT,
    as_points,
    camera_eye_towards,
    sphere_mesh,
    stays_at_one_point,
    view_towards,
    viewpoint,
)
from .sphere_interactive import sphere_figure
from .sphere_static import hopf_and_axes_figure, sphere_axes
from .style import (
    COLOURS,
    DRAWING,
    FIGURE_DPI,
    INLINE_DPI,
    LIMIT_LINE,
    exactly,
    legend_outside,
    use_report_style,
)
from .timed import motion_figure, timed_rates_figure

__all__ = [
    "COINCIDE",
    "COINCIDING_DASH",
    "COLOURS",
    "DRAWING",
    "FIGURE_DPI",
    "GRID_BITS",
    "INLINE_DPI",
    "LIMIT_LINE",
    "NEAR",
    "NEAR_SHARE",
    "PLOTLY_MIME",
    "POINT_EXTENT",
    "angular_velocity_axes",
    "as_points",
    "camera_eye_towards",
    "coinciding",
    "coinciding_label",
    "compact_png",
    "exactly",
    "figure_bundle",
    "figure_html",
    "hopf_and_axes_figure",
    "legend_outside",
    "magnitude_axes",
    "motion_figure",
    "on_grid",
    "palette_indices",
    "plotly_json",
    "rates_figure",
    "save_figure",
    "settle_limits",
    "show_figure",
    "speed_acceleration_figure",
    "sphere_axes",
    "sphere_figure",
    "sphere_mesh",
    "stays_at_one_point",
    "timed_rates_figure",
    "use_report_renderer",
    "use_report_style",
    "view_towards",
    "viewpoint",
]

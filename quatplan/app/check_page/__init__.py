r"""What ``python -m quatplan check`` finds for one's own key poses: the analysis, its text on
stdout, the offline page, and the sampled trajectory. One module per job:

- :mod:`~quatplan.app.check_page.analysis`: :func:`analyse_poses`, what the check measures for
  each method (its results in :mod:`~quatplan.app.check_page.results`:
  :class:`CheckAnalysis`, :class:`MethodCheck`);
- :mod:`~quatplan.app.check_page.warnings`: each method's warnings
  (corners and speed jumps at the knots);
- :mod:`~quatplan.app.check_page.tool`: the tool path, positions and orientations timed
  together (its text and its section of the page);
- :mod:`~quatplan.app.check_page.text`: what the command prints (:func:`format_check_text`),
  the verdict (:func:`recommendation`), the knot tables as text;
- :mod:`~quatplan.app.check_page.page`: the standalone page (:func:`build_check_page`), with
  its tables (:mod:`~quatplan.app.check_page.page_tables`), figures
  (:mod:`~quatplan.app.check_page.figures`) and what they draw
  (:mod:`~quatplan.app.check_page.drawing`);
- :mod:`~quatplan.app.check_page.samples`: the sampled trajectory (:func:`write_samples`), its
  columns and cells in :mod:`~quatplan.app.check_page.sample_format`;
- :mod:`~quatplan.app.check_page.bounds`: how much of a large file is computed, printed and
  drawn. The constants are re-exported here for reading; the modules read them from
  :mod:`~quatplan.app.check_page.bounds`, where a change takes effect.
"""

from .analysis import analyse_poses
from .bounds import (
    DRAW_POINTS,
    FULL_TABLE_KNOTS,
    KNOT_LINES,
    LABELLED_KEYS,
    LISTED,
    MAX_CHECK_POSES,
    MAX_SAMPLE_ROWS,
    METRIC_SAMPLES,
    TIMED_SAMPLES,
    WORST_KNOTS,
    metric_samples_per_segment,
)
from .figures import LAZY_SCRIPT
from .page import CHECK_CSS, build_check_page, write_atomically
from .page_tables import knot_table_html
from .results import CheckAnalysis, MethodCheck
from .sample_format import (
    RATES,
    SAMPLE_COLUMNS,
    sample_columns,
    sample_formats,
    sample_values,
)
from .samples import (
    SampleSource,
    TimeBase,
    sample_row_count,
    sample_source,
    sample_times,
    time_base,
    write_samples,
)
from .text import (
    format_check_text,
    knot_summary,
    knot_table_text,
    recommendation,
    short_verdict,
    timing_grid_note,
)
from .warnings import HOLD_WARN_DEG, LONG_PATH_RATIO, ROUNDING

__all__ = [
    "CHECK_CSS",
    "DRAW_POINTS",
    "FULL_TABLE_KNOTS",
    "HOLD_WARN_DEG",
    "KNOT_LINES",
    "LABELLED_KEYS",
    "LAZY_SCRIPT",
    "LISTED",
    "LONG_PATH_RATIO",
    "MAX_CHECK_POSES",
    "MAX_SAMPLE_ROWS",
    "METRIC_SAMPLES",
    "RATES",
    "ROUNDING",
    "SAMPLE_COLUMNS",
    "TIMED_SAMPLES",
    "WORST_KNOTS",
    "CheckAnalysis",
    "MethodCheck",
    "SampleSource",
    "TimeBase",
    "analyse_poses",
    "build_check_page",
    "format_check_text",
    "knot_summary",
    "knot_table_html",
    "knot_table_text",
    "metric_samples_per_segment",
    "recommendation",
    "sample_columns",
    "sample_formats",
    "sample_row_count",
    "sample_source",
    "sample_times",
    "sample_values",
    "short_verdict",
    "time_base",
    "timing_grid_note",
    "write_atomically",
    "write_samples",
]

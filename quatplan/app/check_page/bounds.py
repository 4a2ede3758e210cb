"""How much of a large file ``python -m quatplan check`` computes, prints and draws.

The modules of the check read these through this module (``bounds.DRAW_POINTS``), so that one
assignment here changes them all (the tests shrink them).

- Drawing: at most :data:`DRAW_POINTS` points per curve, evenly in the parameter; the keys are
  labelled up to :data:`LABELLED_KEYS`, drawn up to :data:`DRAW_POINTS` (else every k-th).
- Knot tables: in full up to :data:`FULL_TABLE_KNOTS` interior knots; beyond, stdout and the
  page show a summary and the :data:`WORST_KNOTS` knots with the largest relative jumps, and the
  page holds the full table as text in a collapsed section.
- Path metrics: :data:`METRIC_SAMPLES` samples per method in all (between 3 and 201 per
  segment, :func:`metric_samples_per_segment`).
- Timing: :func:`quatplan.time_optimal` as it is (its grid follows the path's length and
  turning and is refined until the duration settles to its ``rtol``, 0.04%; every key is a
  grid point); the timed motion's peaks from at most :data:`TIMED_SAMPLES` samples.
"""

#: At most this many points per curve drawn (on the sphere and in the rate plots).
DRAW_POINTS = 3000
#: Keys labelled on the sphere (by their index, the knot numbers of the tables) up to this many.
LABELLED_KEYS = 30
#: Interior knots marked as lines in the rate plots up to this many.
KNOT_LINES = 100
#: Knot tables in full (stdout and page) up to this many interior knots.
FULL_TABLE_KNOTS = 200
#: Beyond :data:`FULL_TABLE_KNOTS`, the knots with the largest relative jumps shown.
WORST_KNOTS = 20
#: Samples of :func:`quatplan.path_metrics` per method, in all.
METRIC_SAMPLES = 60_000
#: Samples of each timed motion for its peaks (at least 4001, about 4 per segment, at most this).
TIMED_SAMPLES = 60_000
#: A sampled trajectory has at most this many rows unless asked for more (``check
#: --max-samples``): about 170 bytes a row on disk (340 MB), and 21 bytes a row in memory
#: (the times) beyond the analysis; measured for issue 15.
MAX_SAMPLE_ROWS = 2_000_000
#: ``check`` and ``report --poses`` read at most this many poses unless asked for more
#: (``--max-poses``): all methods took 630 MB on 20,000 poses and 1.39 GB on 50,000 (peak
#: RSS, issue 15), about 25 MB per 1,000 poses, so 1.15 GB here, within 1.5 GB.
MAX_CHECK_POSES = 40_000
#: Listed items (knots, holds) in one warning, at most.
LISTED = 10


def metric_samples_per_segment(n_keys: int) -> int:
    """Samples per segment for :func:`quatplan.path_metrics`: 201, fewer for many keys so that a
    method costs about :data:`METRIC_SAMPLES` samples, at least 3."""
    return int(min(201, max(3, METRIC_SAMPLES // max(n_keys - 1, 1))))


def listed(items) -> str:
    """``items`` separated by commas: at most :data:`LISTED` of them, then how many more."""
    items = [str(i) for i in items]
    if len(items) <= LISTED:
        return ", ".join(items)
    return ", ".join(items[:LISTED]) + f" and {len(items) - LISTED:,} more"

"""The report's example motions: one source for the notebooks' parameter cells, the example
CSV files in ``examples/`` and the tests.

Poses are ``(axis in the fixed frame, angle in degrees)`` pairs, as the paper states its keys;
turn them into quaternions with :func:`quatplan.keys_from_axis_angles`.
"""

from .paper import PAPER_POSES

#: The paper's welding example (Section 3): 45 deg about X, 60 deg about Z, 15 deg about (1, 2, 3).
PAPER = PAPER_POSES

#: A weld seam that turns a corner: the torch, tilted 45 deg towards the seam, turns from the X
#: side to the Y side as the seam goes round (notebooks 07 to 09; examples/weld-seam.csv).
WELD_SEAM_POSES = (
    ((1.0, 0.0, 0.0), 45.0),
    ((1.0, 0.0, 0.1), 46.0),
    ((1.0, 0.2, 0.3), 50.0),
    ((0.6, 0.6, 0.5), 60.0),
    ((0.2, 1.0, 0.3), 50.0),
    ((0.0, 1.0, 0.1), 46.0),
    ((0.0, 1.0, 0.0), 45.0),
)

#: Times of the seam's keys in seconds: the torch slows down round the corner (notebook 08).
WELD_SEAM_TIMES = (0.0, 1.0, 1.6, 3.6, 5.6, 6.2, 7.2)

#: Where the torch's tip is at each of the seam's keys (mm, in the robot's base frame): 200 mm
#: along x, round a corner of about 130 mm radius in four steps of 73 to 80 mm while it climbs
#: 50 mm, and 200 mm along y (notebook 11; examples/weld-seam-tool.csv).
WELD_SEAM_POSITIONS = (
    (0.0, 0.0, 0.0),
    (200.0, 0.0, 0.0),
    (270.0, 20.0, 10.0),
    (330.0, 70.0, 25.0),
    (380.0, 130.0, 40.0),
    (400.0, 200.0, 50.0),
    (400.0, 400.0, 50.0),
)


def keys(poses=None, keys=None, normalize: bool = False):
    """The key quaternions of a notebook's parameters: ``keys`` (rows ``w, x, y, z``) when given,
    else ``poses`` as ``(axis, angle in degrees)`` pairs (:func:`quatplan.keys_from_axis_angles`).

    Returns
    -------
    ndarray, shape (n, 4)
        As given (validated: unit norm, or normalised with ``normalize=True``), not yet
        sign-corrected; a :class:`quatplan.Curve` makes them hemisphere-consistent.
    """
    import numpy as np

    from .._algebra import keys_from_axis_angles
    from ..validation import check_keys

    if keys is not None:
        return check_keys(np.asarray(keys, dtype=float), "KEYS", normalize=normalize)
    if poses is None:
        raise ValueError("Expected POSES ((axis, angle) pairs) or KEYS (quaternions), got neither")
    return check_keys(keys_from_axis_angles(poses), "POSES")


def is_weld_seam(poses, times=None) -> bool:
    """Whether ``poses`` (``(axis, angle)`` pairs or quaternion rows) are :data:`WELD_SEAM_POSES`
    (and ``times``, when given, :data:`WELD_SEAM_TIMES`): claims about the seam apply then."""
    import numpy as np

    from .._algebra import keys_from_axis_angles

    try:
        arr = np.asarray(poses, dtype=object)
        k = (
            np.asarray(poses, dtype=float)
            if arr.ndim == 2 and arr.shape[1] == 4
            else keys_from_axis_angles(poses)
        )
        ref = keys_from_axis_angles(WELD_SEAM_POSES)
        if k.shape != ref.shape:
            return False
        k = k / np.linalg.norm(k, axis=1, keepdims=True)
        if not np.allclose(np.abs(np.einsum("ij,ij->i", k, ref)), 1.0, atol=1e-9, rtol=0):
            return False
        if times is not None:
            t = np.asarray(times, dtype=float)
            return t.shape == (len(ref),) and np.allclose(t, WELD_SEAM_TIMES, atol=1e-12)
        return True
    except (TypeError, ValueError):
        return False

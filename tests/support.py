"""What the tests share beyond fixtures (tests/conftest.py holds those): the checkout, a
hypothesis strategy of unit quaternions and hard sets of keys. The checks a method's author
also needs (assert_same_rotation, random_unit_quaternions, the families of keys) are public, in
quatplan.testing."""

from pathlib import Path

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import quatplan as qp
from quatplan.poses_io import _EULER
from quatplan.testing import random_unit_quaternions

ROOT = Path(__file__).resolve().parent.parent

# A unit quaternion drawn by hypothesis: a 4-vector away from zero, normalised.
_raw4 = hnp.arrays(np.float64, 4, elements=st.floats(-1, 1, allow_nan=False, width=64))
unit_quaternions = _raw4.filter(lambda v: np.linalg.norm(v) > 0.1).map(
    lambda v: v / np.linalg.norm(v)
)


def diverse_keys(rng):
    """Random orientations, near-identity, 180-degree turns, and rotations at and near the
    gimbal lock of every Euler format (middle angle +-90 deg, and 1e-7 deg off it)."""
    sets = [
        random_unit_quaternions(rng, 200),
        qp.keys_from_format(
            np.column_stack(
                [rng.normal(size=(20, 3)), rng.choice([1e-9, 1e-5, 179.9999, 180.0], 20)]
            ),
            "axis-angle",
        ),
    ]
    for fmt, (_, deg) in _EULER.items():
        mid = 90.0 if deg else np.pi / 2
        tiny = 1e-7 if deg else np.radians(1e-7)
        angles = rng.uniform(-1, 1, size=(24, 3)) * (180.0 if deg else np.pi)
        angles[:, 1] = np.repeat([mid, -mid, mid - tiny, -mid + tiny, mid + tiny, 0.0], 4)
        sets.append(qp.keys_from_format(angles, fmt))
    return np.concatenate(sets)

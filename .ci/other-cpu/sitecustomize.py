"""Another CPU, simulated: with this folder on PYTHONPATH, every Python process (the report
build and each notebook kernel) perturbs the last bit of about half of the float64 results of
numpy's transcendental functions.

That is what another CPU's SIMD code does to them (numpy's AVX-512 sines, exponentials and
logarithms differ from its AVX2 and baseline ones in the last bit of some results), only more
often. Which results move, and which way, is decided by their bits and by QUATPLAN_CPU_SEED, so
one seed is one simulated CPU, the same on every run. CI builds the report under a few seeds
and requires the committed notebooks and figures to come out as they were (.ci/run).
"""

import os

import numpy as _np

_NAMES = (
    "sin",
    "cos",
    "tan",
    "arcsin",
    "arccos",
    "arctan",
    "arctan2",
    "sinh",
    "cosh",
    "tanh",
    "arcsinh",
    "arccosh",
    "arctanh",
    "exp",
    "exp2",
    "expm1",
    "log",
    "log2",
    "log10",
    "log1p",
    "power",
    "cbrt",
    "hypot",
)
_MULT = _np.uint64(
    (0x9E3779B97F4A7C15 * (1 + 2 * int(os.environ.get("QUATPLAN_CPU_SEED", "0")))) % 2**64
)


def _perturb(r):
    if isinstance(r, _np.ndarray) and r.dtype == _np.float64 and r.size:
        h = (r.view(_np.uint64) * _MULT) >> _np.uint64(62)
        movable = _np.isfinite(r) & (r != 0)
        up, down = (h == 0) & movable, (h == 1) & movable
        r[up] = _np.nextafter(r[up], _np.inf)
        r[down] = _np.nextafter(r[down], -_np.inf)
        return r
    if isinstance(r, _np.float64):
        return _perturb(_np.array([r]))[0]
    return r


class _Perturbed:
    """A numpy ufunc whose float64 results are perturbed; anything else is the ufunc's own."""

    def __init__(self, ufunc):
        self._ufunc = ufunc
        self.__name__ = ufunc.__name__

    def __call__(self, *args, **kwargs):
        return _perturb(self._ufunc(*args, **kwargs))

    def __getattr__(self, name):
        return getattr(self._ufunc, name)


for _name in _NAMES:
    setattr(_np, _name, _Perturbed(getattr(_np, _name)))

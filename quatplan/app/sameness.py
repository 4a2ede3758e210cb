"""When two renderings of one figure are the same picture: the report's tolerance for other CPUs.

numpy computes sines, exponentials and the like with the widest SIMD the CPU has, and the last
bits of the results differ between CPUs (AVX-512 against AVX2 or the x86-64 baseline). The
package keeps those bits out of its pictures where it can: plotted values are snapped to a grid
far below a pixel (:func:`quatplan.app.plotting.on_grid`), and PNGs are compacted to a fixed
palette, so a pixel drawn differently changes only itself (:func:`quatplan.app.plotting.
compact_png`). What can remain is a rare pixel whose antialiasing lands on the other side of a
level, or a sample on the other side of a jump.

So the report compares figures as pictures, not bytes, with a tolerance that admits that and
nothing a reader could see:

- :func:`same_png`: the same size, and the pixels that differ are few and isolated: at most
  :data:`FAINT_PIXELS` faint ones (no channel off by more than :data:`FAINT` levels of 255),
  and at most :data:`STRONG_PIXELS` others, in specks no larger than :data:`SPECK` by
  :data:`SPECK` pixels. A moved or rescaled curve, a changed colour or a changed character of
  a label changes hundreds of pixels or a connected patch, and fails (``tests/test_sameness.py``
  shows each).
- :func:`same_plotly`: the same figure JSON, except that numbers may differ by
  :data:`PLOTLY_STEPS` steps of :func:`~quatplan.app.plotting.on_grid`'s grid of their array.

``python -m quatplan report`` keeps the committed bytes of every figure and notebook output
that is the same picture as the one it has drawn (:func:`keep_committed`), so that a build on
another CPU leaves the committed files as they are; the test suite lets nbval compare PNGs and
plotly figures this way (``tests/conftest.py``) and everything else strictly.
"""

from __future__ import annotations

import base64
import copy
import io
import math
from dataclasses import dataclass

import numpy as np

#: A pixel is faint when no channel differs by more than this many levels (of 255).
FAINT = 16
#: At most this many faint pixels may differ.
FAINT_PIXELS = 256
#: At most this many pixels may differ by more than :data:`FAINT`...
STRONG_PIXELS = 16
#: ...each in a speck (an 8-connected patch) that fits in SPECK x SPECK pixels.
SPECK = 3
#: Numbers of a plotly figure may differ by this many steps of their array's grid.
PLOTLY_STEPS = 2
#: Plotted values are snapped to a grid of ``2**-GRID_BITS`` of their scale
#: (:func:`quatplan.app.plotting.on_grid`); a picture compares within that grid.
GRID_BITS = 20
PLOTLY_MIME = "application/vnd.plotly.v1+json"


@dataclass(frozen=True)
class PictureDifference:
    """How two pictures of the same size differ (see :func:`picture_difference`)."""

    changed: int  #: pixels that differ at all
    faint: int  #: of which no channel is off by more than FAINT
    strong: int  #: the others
    largest_speck: int  #: side of the largest patch of strong pixels (0: none)

    @property
    def same(self) -> bool:
        return (
            self.faint <= FAINT_PIXELS
            and self.strong <= STRONG_PIXELS
            and self.largest_speck <= SPECK
        )

    def __str__(self) -> str:
        return (
            f"{self.changed} pixels differ: {self.faint} faint (at most {FAINT_PIXELS}), "
            f"{self.strong} strong (at most {STRONG_PIXELS}), largest patch "
            f"{self.largest_speck} px (at most {SPECK})"
        )


def _rgb(png: bytes) -> np.ndarray:
    from PIL import Image

    with Image.open(io.BytesIO(png)) as im:
        if im.mode in ("RGBA", "LA", "PA") or "transparency" in im.info:
            rgba = im.convert("RGBA")
            white = Image.new("RGBA", rgba.size, (255, 255, 255, 255))
            return np.asarray(Image.alpha_composite(white, rgba).convert("RGB"), dtype=np.int16)
        return np.asarray(im.convert("RGB"), dtype=np.int16)


def picture_difference(a: bytes, b: bytes) -> PictureDifference | None:
    """How the pictures of PNGs ``a`` and ``b`` differ (transparency on white); ``None`` if
    their sizes differ."""
    from scipy import ndimage

    pa, pb = _rgb(a), _rgb(b)
    if pa.shape != pb.shape:
        return None
    d = np.abs(pa - pb).max(axis=2)
    changed = d > 0
    strong = d > FAINT
    largest = 0
    if strong.any():
        labels, _ = ndimage.label(strong, structure=np.ones((3, 3), bool))
        largest = max(
            max(s[0].stop - s[0].start, s[1].stop - s[1].start)
            for s in ndimage.find_objects(labels)
        )
    n_strong = int(strong.sum())
    return PictureDifference(int(changed.sum()), int(changed.sum()) - n_strong, n_strong, largest)


def same_png(a: bytes, b: bytes) -> bool:
    """Whether PNGs ``a`` and ``b`` show the same picture, to another CPU's last bits (see the
    module's docstring); equal bytes are the same picture."""
    if a == b:
        return True
    diff = picture_difference(a, b)
    return diff is not None and diff.same


def _typed_array(v):
    """A plotly typed array (``{"dtype", "bdata"}``) as a flat numpy array, else None."""
    if isinstance(v, dict) and set(v) >= {"dtype", "bdata"} and isinstance(v["bdata"], str):
        return np.frombuffer(base64.b64decode(v["bdata"]), dtype=v["dtype"])
    return None


def _grid_step(arrays) -> float:
    top = max((float(np.abs(a[np.isfinite(a)]).max(initial=0.0)) for a in arrays), default=0.0)
    if top == 0.0:
        return 0.0
    return math.ldexp(1.0, math.frexp(1.37 * top)[1] - GRID_BITS)


def _same_json(a, b) -> bool:
    if isinstance(a, dict) and isinstance(b, dict):
        ta, tb = _typed_array(a), _typed_array(b)
        if ta is not None or tb is not None:
            if ta is None or tb is None or a.get("dtype") != b.get("dtype") or ta.shape != tb.shape:
                return False
            if a.get("shape") != b.get("shape"):
                return False
            if ta.dtype.kind != "f":
                return bool(np.array_equal(ta, tb))
            fa, fb = ta.astype(float), tb.astype(float)
            if not np.array_equal(np.isnan(fa), np.isnan(fb)):
                return False
            ok = ~np.isnan(fa)
            step = _grid_step((fa[ok], fb[ok]))
            return bool(np.all(np.abs(fa[ok] - fb[ok]) <= PLOTLY_STEPS * step))
        return a.keys() == b.keys() and all(_same_json(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same_json(x, y) for x, y in zip(a, b, strict=True))
    if (
        (isinstance(a, float) or isinstance(b, float))
        and not isinstance(a, bool)
        and not isinstance(b, bool)
        and isinstance(a, int | float)
        and isinstance(b, int | float)
    ):
        step = _grid_step((np.array([float(a)]), np.array([float(b)])))
        return abs(float(a) - float(b)) <= PLOTLY_STEPS * step
    return a == b


def same_plotly(a: dict, b: dict) -> bool:
    """Whether two plotly figure JSONs (``application/vnd.plotly.v1+json``) are the same
    figure: the same structure and text, numbers within :data:`PLOTLY_STEPS` steps of their
    array's grid (:func:`quatplan.app.plotting.on_grid`)."""
    return a == b or _same_json(a, b)


def _png_of(data) -> bytes | None:
    v = data.get("image/png")
    if v is None:
        return None
    return base64.b64decode("".join(v) if isinstance(v, list) else v)


def same_data(new: dict, old: dict, mime: str) -> bool:
    """Whether the ``mime`` entries of two output bundles are the same (pictures and plotly
    figures by the tolerance above, anything else by equality)."""
    if mime not in new or mime not in old:
        return False
    if mime == "image/png":
        return same_png(_png_of(new), _png_of(old))
    if mime == PLOTLY_MIME:
        return same_plotly(new[mime], old[mime])
    return new[mime] == old[mime]


TOLERANT = ("image/png", PLOTLY_MIME)


def keep_committed(new_nb, old_nb) -> int:
    """Put back into ``new_nb`` (an executed notebook) the committed PNGs and plotly figures of
    ``old_nb`` that show the same as the new ones, so that writing ``new_nb`` leaves them byte
    for byte as committed. Cells are matched by position and source, outputs by position.
    Returns how many outputs were kept."""
    kept = 0
    if len(new_nb.cells) != len(old_nb.cells):
        return 0
    for new_cell, old_cell in zip(new_nb.cells, old_nb.cells, strict=True):
        if new_cell.get("source") != old_cell.get("source"):
            continue
        for new_out, old_out in zip(
            new_cell.get("outputs", []), old_cell.get("outputs", []), strict=False
        ):
            new_data, old_data = new_out.get("data"), old_out.get("data")
            if not new_data or not old_data or new_data.keys() != old_data.keys():
                continue
            for mime in TOLERANT:
                if (
                    mime in new_data
                    and new_data[mime] != old_data[mime]
                    and same_data(new_data, old_data, mime)
                ):
                    new_data[mime] = copy.deepcopy(old_data[mime])
                    kept += 1
    return kept

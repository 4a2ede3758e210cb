"""PNG compaction: a figure's PNG as a palette PNG of the report's fixed 256 colours, about 2.2
times smaller, each pixel's colour its own."""

from __future__ import annotations

import numpy as np

from .style import COLOURS


def _report_palette() -> np.ndarray:
    """The fixed 256-colour palette of :func:`compact_png`, shape (256, 3), uint8.

    Greys from black to white (text, axes, the knot and limit lines), and for each colour of
    :data:`COLOURS` a ramp from white to it and one from the light grey of the sphere's mesh to
    it (a line's antialiased edge over the background or over the mesh), and every two
    colours' mean (where curves cross). On the report's figures the nearest colour of this
    palette is within 0.1-0.6 levels of the drawn one on average (measured on figures/).
    """

    def rgb(h):
        return np.array([int(h[i : i + 2], 16) for i in (1, 3, 5)], float)

    cols = [rgb(c) for c in COLOURS if c != "#000000"]
    white, light = np.full(3, 255.0), np.full(3, 204.0)
    pal = [np.full(3, v) for v in np.linspace(0.0, 255.0, 48)]
    for c in cols:
        pal += [white + f * (c - white) for f in np.linspace(0.0, 1.0, 23)[1:]]
        pal += [light + f * (c - light) for f in np.linspace(0.0, 1.0, 10)[1:-1]]
    pal += [(a + b) / 2 for j, a in enumerate(cols) for b in cols[j + 1 :]]
    pal = np.unique(np.round(np.array(pal)).clip(0, 255).astype(np.uint8), axis=0)
    out = np.full((256, 3), 255, np.uint8)  # unused entries: white
    out[: len(pal)] = pal
    return out


_PALETTE = None


def palette_indices(rgb: np.ndarray) -> np.ndarray:
    """Index of the nearest colour of the report's fixed palette for each pixel of ``rgb``
    (shape (H, W, 3), uint8): shape (H, W), uint8. Exact integer distances, first of equals:
    each pixel's colour decides its own index, so a pixel drawn differently changes only
    itself (an adaptive palette, such as median cut, can move every pixel's colour)."""
    global _PALETTE
    if _PALETTE is None:
        _PALETTE = _report_palette()
    flat = rgb.reshape(-1, 3).astype(np.int32)
    key = (flat[:, 0] << 16) | (flat[:, 1] << 8) | flat[:, 2]
    colours, where = np.unique(key, return_inverse=True)
    unique = np.stack((colours >> 16, (colours >> 8) & 255, colours & 255), axis=1)
    distance = ((unique[:, None, :] - _PALETTE[None, :, :].astype(np.int32)) ** 2).sum(axis=2)
    return distance.argmin(axis=1).astype(np.uint8)[where].reshape(rgb.shape[:2])


def compact_png(png: bytes) -> bytes:
    """The PNG as a palette PNG of the report's fixed 256 colours where that is smaller (about
    2.2 times for a figure), else ``png`` itself.

    Only opaque RGB(A) images are converted (matplotlib's on a white figure), to the nearest
    colour of a fixed palette (:func:`palette_indices`), without dithering, which keeps lines
    and text crisp, and keeps every pixel's colour its own: two drawings that differ in a few
    pixels (another CPU's last bits) give PNGs that differ in those pixels only, so that
    :mod:`quatplan.app.sameness` can tell them apart from a real change. A palette PNG is
    returned as it is, so compacting twice changes nothing. The PNGs the notebooks show go
    through this in the kernel (the report build applies it to any other).
    """
    import io

    from PIL import Image

    img = Image.open(io.BytesIO(png))
    if img.mode not in ("RGB", "RGBA"):
        return png
    if img.mode == "RGBA":
        if img.getchannel("A").getextrema() != (255, 255):
            return png
        img = img.convert("RGB")
    indices = palette_indices(np.asarray(img))
    used, indices = np.unique(indices, return_inverse=True)  # the colours used, in order
    indices = indices.reshape(img.size[1], img.size[0]).astype(np.uint8)
    out = Image.frombytes("P", img.size, indices.tobytes())
    out.putpalette(_PALETTE[used].ravel().tolist(), rawmode="RGB")
    buf = io.BytesIO()
    out.save(buf, format="PNG", optimize=True)
    return buf.getvalue() if buf.tell() < len(png) else png

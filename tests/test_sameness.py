"""The report's tolerance for another CPU (quatplan.app.sameness): last bits pass, a real change of
one curve or one label fails."""

import base64
import copy
import io

import matplotlib
import nbformat
import numpy as np
import pytest
from nbformat.v4 import new_code_cell, new_notebook, new_output

from quatplan.app import plotting, sameness

matplotlib.use("Agg")


def figure_png(curves, title="paper example: angular speed (4.28 s)", colours=None, dpi=80):
    """A figure of the report's kind (plotting.magnitude_axes, one curve per method), as the
    notebooks show it: drawn at ``dpi`` and compacted to the fixed palette."""
    import matplotlib.pyplot as plt

    series = {f"m{j}": [(u, np.column_stack([y, 0 * y, 0 * y]))] for j, (u, y) in enumerate(curves)}
    drawing = plotting.rates_static  # the module whose COLOURS magnitude_axes draws in
    old = drawing.COLOURS
    drawing.COLOURS = tuple(colours or old)
    try:
        fig = plotting.magnitude_axes(series, title, knots=[1.0])
    finally:
        drawing.COLOURS = old
    buf = io.BytesIO()
    with matplotlib.rc_context(plotting.DRAWING):
        fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    plt.close(fig)
    return plotting.compact_png(buf.getvalue())


U = np.linspace(0.0, 2.0, 403)
CURVES = [
    (U, 1.3 + 0.4 * np.sin(3 * U)),
    (U, 0.8 + 0.6 * np.cos(2 * U) ** 2),
    (U, 2.0 * np.abs(np.sin(U))),
]


@pytest.fixture(scope="module")
def reference():
    return figure_png(CURVES)


def test_last_bits_are_the_same_picture(reference):
    # another CPU: every value off by up to a few units in the last place is the same bytes
    rng = np.random.default_rng(7)
    noisy = [(u, y * (1 + rng.integers(-4, 5, y.size) * 2.0**-52)) for u, y in CURVES]
    assert figure_png(noisy) == reference


def flipped(seed, share=0.03):
    """CURVES with ``share`` of the values a grid step away (quatplan.app.plotting.on_grid): what
    another CPU gives where a value's rounding error is larger than usual (a finite difference
    of a rate, an iterative solver) and its grid point flips."""
    rng = np.random.default_rng(seed)
    out = []
    for u, y in CURVES:
        step = 2.0 ** (np.frexp(1.37 * np.abs(y).max())[1] - plotting.GRID_BITS)
        flip = rng.random(y.size) < share
        out.append((u, plotting.on_grid(y) + step * flip * rng.choice([-1, 1], y.size)))
    return out


@pytest.mark.parametrize("seed", range(5))
def test_flipped_grid_points_are_the_same_picture(reference, seed):
    # bytes may differ, the picture does not
    png = figure_png(flipped(seed))
    assert sameness.same_png(png, reference), sameness.picture_difference(png, reference)


@pytest.mark.parametrize(
    "change", ["scaled 1%", "shifted 0.25 px", "removed", "colour", "label digit", "one kink"]
)
def test_a_one_curve_change_is_not_the_same_picture(reference, change):
    curves = [list(c) for c in CURVES]
    colours, title = None, "paper example: angular speed (4.28 s)"
    u, y = curves[1]
    if change == "scaled 1%":
        curves[1][1] = 1.01 * y
    elif change == "shifted 0.25 px":  # the axes are about 200 px for 2.6 units
        curves[1][1] = y + 0.25 * 2.6 / 200
    elif change == "removed":
        del curves[2]
    elif change == "colour":
        colours = list(plotting.COLOURS)
        colours[1] = plotting.COLOURS[4]
    elif change == "label digit":
        title = "paper example: angular speed (4.27 s)"
    elif change == "one kink":  # one sample of 403 moved by 2% of the range
        curves[1][1] = y.copy()
        curves[1][1][200] += 0.05
    png = figure_png([tuple(c) for c in curves], title=title, colours=colours)
    diff = sameness.picture_difference(png, reference)
    assert not diff.same, diff


def png_of(array):
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.asarray(array, np.uint8)).save(buf, format="png")
    return buf.getvalue()


def test_picture_rules():
    base = np.full((60, 80, 3), 255, np.uint8)
    base[20:40, 10:70] = (0, 114, 178)
    ref = png_of(base)
    speck = base.copy()
    speck[5, 5] = (0, 0, 0)  # one strong pixel
    speck[50, 70:72] = (200, 200, 200)  # a 1 x 2 strong speck
    assert sameness.same_png(png_of(speck), ref)
    patch = base.copy()
    patch[5:9, 5:9] = (0, 0, 0)  # 4 x 4: larger than a speck
    diff = sameness.picture_difference(png_of(patch), ref)
    assert not diff.same and diff.largest_speck == 4
    many = base.copy()
    many[::4, ::4][:5, :5] = (0, 0, 0)  # 25 isolated strong pixels: too many
    assert not sameness.same_png(png_of(many), ref)
    faint = base.copy()
    faint[:, :] -= np.array([3, 3, 3], np.uint8) * (np.indices(faint.shape[:2]).sum(0) % 7 == 0)[
        ..., None
    ].astype(np.uint8)
    assert (np.abs(faint.astype(int) - base).max(axis=2) > 0).sum() > sameness.FAINT_PIXELS
    assert not sameness.same_png(png_of(faint), ref)  # faint, but everywhere
    assert sameness.picture_difference(png_of(base[:59]), ref) is None  # another size
    assert not sameness.same_png(png_of(base[:59]), ref)


def plotly_figure(y, title="t"):
    return plotting.plotly_json(plotting.sphere_figure({"c": y}, title=title))


def test_plotly_figures():
    t = np.linspace(0, 1, 50)
    p = np.column_stack([np.cos(t), np.sin(t), 0 * t])
    ref = plotly_figure(p)
    assert sameness.same_plotly(plotly_figure(p * (1 + 2.0**-50)), ref)
    # beyond the grid by a step: the same figure
    step = 2.0 ** (np.frexp(1.37)[1] - plotting.GRID_BITS)
    assert sameness.same_plotly(plotly_figure(p + [step, 0, 0]), ref)
    assert not sameness.same_plotly(plotly_figure(p + [1e-3, 0, 0]), ref)  # a moved curve
    assert not sameness.same_plotly(plotly_figure(p, title="u"), ref)  # a changed text
    assert not sameness.same_plotly(plotly_figure(p[:-1]), ref)  # a shorter curve


def test_minus_zero_is_drawn_as_zero():
    assert np.signbit(plotting.on_grid([-1e-17, 1.0])).tolist() == [False, False]
    assert plotting.on_grid([-0.0, 2.0]).tobytes() == np.array([0.0, 2.0]).tobytes()


def notebook_with(png, plotly=None):
    data = {"image/png": base64.b64encode(png).decode("ascii"), "text/plain": "<Figure>"}
    if plotly is not None:
        data[sameness.PLOTLY_MIME] = plotly
    cell = new_code_cell("draw()", outputs=[new_output("display_data", data=data)], id="c1")
    return new_notebook(cells=[cell])


def test_keep_committed_puts_back_the_same_pictures_only(reference):
    same = figure_png(flipped(9))
    changed = figure_png([(u, 1.01 * y) for u, y in CURVES])
    old = notebook_with(reference)
    new = notebook_with(same)
    assert sameness.keep_committed(new, old) == (0 if same == reference else 1)
    assert new.cells[0].outputs[0].data["image/png"] == old.cells[0].outputs[0].data["image/png"]
    new = notebook_with(changed)
    assert sameness.keep_committed(new, old) == 0
    assert new.cells[0].outputs[0].data["image/png"] != old.cells[0].outputs[0].data["image/png"]
    # a cell whose source changed is not matched
    new = notebook_with(same)
    new.cells[0].source = "draw(again=True)"
    before = copy.deepcopy(new)
    assert sameness.keep_committed(new, old) == 0 and new == before


def test_write_back_keeps_committed_bytes_of_the_same_picture(tmp_path, reference):
    from quatplan.app.html_report import write_back_to_project

    same = figure_png(flipped(10))
    changed = figure_png([(u, 1.01 * y) for u, y in CURVES])
    root = tmp_path / "project"
    (root / "notebooks").mkdir(parents=True)
    (root / "figures").mkdir()
    path = root / "notebooks" / "01-x.ipynb"
    nbformat.write(notebook_with(reference), path)
    (root / "figures" / "fig1a-x.png").write_bytes(reference)
    committed = path.read_bytes()
    made = tmp_path / "made"
    made.mkdir()
    (made / "fig1a-x.png").write_bytes(same)
    write_back_to_project(root, [path], [notebook_with(same)], made)
    assert path.read_bytes() == committed
    assert (root / "figures" / "fig1a-x.png").read_bytes() == reference
    (made / "fig1a-x.png").write_bytes(changed)
    write_back_to_project(root, [path], [notebook_with(changed)], made)
    assert path.read_bytes() != committed
    assert (root / "figures" / "fig1a-x.png").read_bytes() == changed

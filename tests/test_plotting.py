"""Plotting helpers draw what they are given and write deterministic files."""

import hashlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import quatplan as qp  # noqa: E402
from quatplan.app import plotting  # noqa: E402
from quatplan.app.paper import paper_key_poses


@pytest.fixture
def curves(paper_keys):
    u = np.linspace(0, 2, 201)
    return {
        "SLERP": qp.hopf_curve(paper_keys, u, "slerp"),
        "SQUAD": qp.hopf_curve(paper_keys, u, "squad"),
    }


def test_sphere_figure_traces(curves, paper_keys):
    pts = {f"Q{i + 1}": p for i, p in enumerate(qp.hopf(paper_keys))}
    fig = plotting.sphere_figure(
        curves, pts, title="t", camera_eye=plotting.camera_eye_towards(pts["Q2"])
    )
    types = [t.type for t in fig.data]
    assert types == ["surface", "scatter3d", "scatter3d", "scatter3d"]
    assert [t.name for t in fig.data[1:3]] == ["SLERP", "SQUAD"]
    assert list(fig.data[3].text) == ["Q1", "Q2", "Q3"]
    # on the grid of plotting.on_grid: 2**-20 of 2 (the power of two above 1.37 times the
    # largest coordinate), so within half of 2**-19 of the computed value
    np.testing.assert_allclose(fig.data[1].x, curves["SLERP"][:, 0], rtol=0, atol=2.0**-20)
    assert not np.array_equal(fig.data[1].x, curves["SLERP"][:, 0].astype(np.float32))
    assert fig.layout.scene.camera.eye.x == pytest.approx(0.0, abs=1e-12)


def test_sphere_figure_rejects_bad_curve():
    with pytest.raises(ValueError, match=r"curves\['a'\] with shape \(\.\.\., 3\)"):
        plotting.sphere_figure({"a": np.zeros((5, 2))})


def test_camera_eye_towards():
    eye = plotting.camera_eye_towards([0, 2, 0], distance=2, lift=0)
    assert eye == {"x": 0.0, "y": 2.0, "z": 0.0}
    with pytest.raises(ValueError, match="origin"):
        plotting.camera_eye_towards([0, 0, 0])


def test_view_towards():
    assert plotting.view_towards([0, 0, 3]) == (90.0, 0.0)
    elev, azim = plotting.view_towards([0, 1, 0])
    assert (elev, azim) == (0.0, 90.0)
    with pytest.raises(ValueError, match="origin"):
        plotting.view_towards([0, 0, 0])


def test_static_figures_are_deterministic(tmp_path, curves, paper_keys):
    digests = []
    for _ in range(2):
        fig = plotting.sphere_axes(curves, {"K": qp.hopf(paper_keys[1])}, title="x")
        path = plotting.save_figure(fig, "fig2a-test-sphere", tmp_path)
        plt.close(fig)
        digests.append(hashlib.sha256(path.read_bytes()).hexdigest())
    assert digests[0] == digests[1]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig2a-test-sphere.png"]


def test_sphere_axes_close_up(curves, paper_keys):
    k = qp.hopf(paper_keys[1])
    fig = plotting.sphere_axes(curves, {"K": k}, center=k, half_width=0.2)
    ax = fig.axes[0]
    np.testing.assert_allclose(ax.get_xlim(), (k[0] - 0.2, k[0] + 0.2))
    assert len(ax.get_legend().get_texts()) == 2
    plt.close(fig)
    with pytest.raises(ValueError, match="half_width > 0"):
        plotting.sphere_axes(curves, half_width=0)


def test_angular_velocity_axes(tmp_path, paper_keys):
    u = np.linspace(0, 2, 101)
    fig = plotting.angular_velocity_axes(u, qp.angular_velocity(paper_keys, u), knots=[1.0])
    ax = fig.axes[0]
    assert len(ax.lines) == 5  # 3 components, magnitude, one knot line
    plt.close(fig)
    with pytest.raises(ValueError, match=r"Expected u \(N,\) and omega \(N, 3\)"):
        plotting.angular_velocity_axes(u, np.zeros((5, 3)))


def test_save_figure_name_rule(tmp_path):
    fig = plt.figure()
    with pytest.raises(ValueError, match="must look like 'fig2a-slerp-sphere'"):
        plotting.save_figure(fig, "My Figure", tmp_path)
    assert not any(tmp_path.iterdir())
    plt.close(fig)


def test_magnitude_axes(paper_keys):
    series = {m: qp.angular_velocity_segments(paper_keys, 11, m) for m in ("slerp", "squad")}
    fig = plotting.magnitude_axes(series, knots=[1.0])
    ax = fig.axes[0]
    assert len(ax.lines) == 5  # 2 methods x 2 segments + 1 knot line
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["slerp", "squad"]
    plt.close(fig)


def test_hopf_and_axes_figure(paper_keys):
    u = np.linspace(0, 2, 21)
    q = qp.interpolate(paper_keys, u)
    fig = plotting.hopf_and_axes_figure(qp.hopf(q), qp.body_axes(q), marks={"K": 10})
    assert len(fig.axes) == 2
    assert [t.get_text() for t in fig.axes[0].get_legend().get_texts()] == ["Hopf image"]
    assert [t.get_text() for t in fig.axes[1].get_legend().get_texts()] == [
        "body x",
        "body y",
        "body z",
    ]
    plt.close(fig)
    with pytest.raises(ValueError, match=r"axes_traces with shape \(21, 3, 3\)"):
        plotting.hopf_and_axes_figure(qp.hopf(q), np.zeros((20, 3, 3)))


def test_sphere_figure_is_compact_float32(paper_keys):
    fig = plotting.sphere_figure(
        {"a": qp.hopf(qp.interpolate(paper_keys, np.linspace(0, 2, 11)))},
        {"K": qp.hopf(paper_keys[1])},
    )
    data = plotting.plotly_json(fig)["data"]
    assert [t["type"] for t in data] == ["surface", "scatter3d", "scatter3d"]
    assert all(t[k]["dtype"] == "f4" for t in data for k in "xyz")  # 4 bytes a number
    assert data[0]["z"]["shape"] == "25, 49"  # the coarser mesh
    template = plotting.plotly_json(fig)["layout"]["template"]["data"]
    assert set(template) <= {"surface", "scatter3d"}  # unused defaults gone


def test_figure_bundle_is_deterministic_with_a_static_png(paper_keys):
    import base64
    import io

    from PIL import Image

    curves = {"a": qp.hopf(qp.interpolate(paper_keys, np.linspace(0, 2, 21)))}
    bundles = []
    for _ in range(2):
        fig = plotting.sphere_figure(curves, title="Fig. X")
        static = plotting.sphere_axes(curves, title="Fig. X")
        bundles.append(plotting.figure_bundle(fig, static, dpi=50))
        plt.close(static)
    first, second = bundles
    assert set(first) == {plotting.PLOTLY_MIME, "image/png", "text/plain"}
    assert first[plotting.PLOTLY_MIME] == second[plotting.PLOTLY_MIME]
    assert first["text/plain"] == "<interactive figure: Fig. X>"
    png = Image.open(io.BytesIO(base64.b64decode(first["image/png"])))
    assert png.format == "PNG" and png.size[0] > 100
    assert set(plotting.figure_bundle(fig)) == {plotting.PLOTLY_MIME, "text/plain"}


def test_show_figure_displays_one_bundle_and_closes_the_static(monkeypatch, paper_keys):
    import IPython.display

    shown = []
    monkeypatch.setattr(IPython.display, "display", lambda obj, raw=False: shown.append((obj, raw)))
    fig = plotting.sphere_figure({"a": qp.hopf(paper_keys)})
    static = plotting.sphere_axes({"a": qp.hopf(paper_keys)})
    plotting.show_figure(fig, static, dpi=40)
    assert len(shown) == 1 and shown[0][1] is True
    assert set(shown[0][0]) == {plotting.PLOTLY_MIME, "image/png", "text/plain"}
    assert not plt.fignum_exists(static.number)  # not shown a second time


def test_figure_html_draws_with_a_page_wide_plotly_js(paper_keys):
    fig = plotting.sphere_figure({"a": qp.hopf(paper_keys)})
    html = plotting.figure_html(plotting.plotly_json(fig), "figure-7")
    assert 'id="figure-7"' in html and "Plotly.newPlot(" in html
    assert "<script src=" not in html and "mathjax" not in html.lower()
    assert len(html) < 100_000  # no plotly.js inside
    assert html == plotting.figure_html(plotting.plotly_json(fig), "figure-7")


def test_report_renderer_is_plotly_json():
    import plotly.io as pio

    assert plotting.use_report_renderer() == "plotly_mimetype"
    assert pio.renderers.default == "plotly_mimetype"


def test_save_figure_shows_the_file_it_wrote(monkeypatch, tmp_path, paper_keys):
    """show=True: the notebook shows the written picture at the inline size (80 of 120 dpi),
    and the figure is closed, so the inline backend does not draw it a second time."""
    import io

    import IPython.display
    from PIL import Image

    shown = []
    monkeypatch.setattr(IPython.display, "display", shown.append)
    fig = plotting.angular_velocity_axes(qp.angular_velocity_segments(paper_keys, 11, "squad"))
    path = plotting.save_figure(fig, "fig3b-test-shown", tmp_path, show=True)
    assert not plt.fignum_exists(fig.number)
    assert len(shown) == 1 and shown[0].format == "png"
    written = Image.open(path)
    inline = Image.open(io.BytesIO(shown[0].data))
    assert written.size == (768, 432)  # 6.4 x 3.6 in at 120 dpi
    assert inline.size == (512, 288) and inline.mode == "P"  # at plotting.INLINE_DPI, compact
    # the same picture: the file, averaged down and compacted, is what is shown
    assert shown[0].data == _averaged_down(path, inline.size)


@pytest.mark.parametrize("make", ["angular_velocity_axes", "speed_acceleration_figure"])
def test_legends_are_outside_the_curves(make, paper_keys):
    """One legend per figure, right of the (last) axes: it never hides a curve, and it is not
    placed by loc="best" (a search that cost a quarter of each drawing)."""
    from quatplan.metrics import sample_rates

    if make == "angular_velocity_axes":
        fig = plotting.angular_velocity_axes(qp.angular_velocity_segments(paper_keys, 11, "squad"))
    elif make == "speed_acceleration_figure":
        fig = plotting.speed_acceleration_figure(
            sample_rates(paper_keys, ["slerp", "squad"], per_segment=11), "x", knots=[1.0]
        )
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    assert len(legends) == 1
    fig.canvas.draw()
    box = legends[0].get_window_extent()
    for ax in fig.axes:
        assert not box.overlaps(ax.get_window_extent()), make
    assert box.x0 >= fig.axes[-1].get_window_extent().x1
    assert box.x1 <= fig.bbox.x1 + 1  # and inside the figure
    plt.close(fig)


def test_show_figure_can_write_the_static_rendering_drawn_once(monkeypatch, tmp_path, paper_keys):
    import base64
    import io

    import IPython.display
    from PIL import Image

    shown = []
    monkeypatch.setattr(IPython.display, "display", lambda obj, raw=False: shown.append(obj))
    fig = plotting.sphere_figure({"a": qp.hopf(paper_keys)})
    static = plotting.sphere_axes({"a": qp.hopf(paper_keys)})
    path = plotting.show_figure(fig, static, save_as="fig2a-test-sphere", folder=tmp_path)
    assert path == tmp_path / "fig2a-test-sphere.png" and not plt.fignum_exists(static.number)
    written = Image.open(path)
    bundled = Image.open(io.BytesIO(base64.b64decode(shown[0]["image/png"])))
    assert written.size == (660, 660)  # 5.5 in at 120 dpi
    assert bundled.size == (495, 495)  # resampled to 90 dpi
    # the file, averaged down and compacted, is the bundle's picture: one drawing for both
    assert base64.b64decode(shown[0]["image/png"]) == _averaged_down(path, bundled.size)
    with pytest.raises(ValueError, match="save_as needs the static rendering"):
        plotting.show_figure(fig, save_as="fig2a-test-sphere", folder=tmp_path)


def _averaged_down(path, size) -> bytes:
    """What the notebook shows of a written figure: area-averaged to ``size``, compacted."""
    import io

    from PIL import Image

    buf = io.BytesIO()
    Image.open(path).convert("RGB").resize(size, Image.Resampling.BOX).save(buf, format="png")
    return plotting.compact_png(buf.getvalue())


def test_compact_png():
    """A figure's PNG becomes a smaller palette PNG; a palette PNG is returned as the same
    object, and a transparent one or one that would grow comes back unchanged."""
    import io

    from PIL import Image

    fig = plotting.angular_velocity_axes(qp.angular_velocity_segments(paper_key_poses(), 11))
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=60)
    plt.close(fig)
    raw = buf.getvalue()
    small = plotting.compact_png(raw)
    assert Image.open(io.BytesIO(small)).mode == "P" and len(small) < len(raw)
    assert plotting.compact_png(small) is small
    clear = io.BytesIO()
    Image.new("RGBA", (8, 8), (0, 0, 0, 0)).save(clear, format="png")
    assert plotting.compact_png(clear.getvalue()) == clear.getvalue()
    tiny = io.BytesIO()
    Image.new("RGB", (1, 1), (1, 2, 3)).save(tiny, format="png")
    assert plotting.compact_png(tiny.getvalue()) == tiny.getvalue()


def test_resampling_shrinks_only_and_puts_transparency_on_white():
    import io

    from PIL import Image

    from quatplan.app.plotting.show import _resampled as resampled

    buf = io.BytesIO()
    Image.new("RGBA", (40, 20), (0, 0, 0, 0)).save(buf, format="png")
    small = Image.open(io.BytesIO(resampled(buf.getvalue(), 0.5)))
    assert small.size == (20, 10)
    assert small.convert("RGB").getextrema() == ((255, 255),) * 3  # white, not black
    for scale in (0, 1.5):
        with pytest.raises(ValueError, match=r"scale in \(0, 1\]"):
            resampled(buf.getvalue(), scale)


def test_the_notebooks_show_figures_through_the_package_only():
    """A figure shown with plt.show() would be compacted by the build only, so a run would
    differ from the committed bytes and nbval would fail: the notebooks show figures through
    save_figure(..., show=True) and show_figure, which compact them in the kernel."""
    import nbformat
    from support import ROOT

    for path in sorted((ROOT / "notebooks").glob("[0-9][0-9]-*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        code = "\n".join(c.source for c in nb.cells if c.cell_type == "code")
        assert "plt.show(" not in code and "display(fig" not in code, path.name


def test_a_figure_saved_below_the_inline_resolution_is_shown_as_drawn(
    monkeypatch, tmp_path, paper_keys
):
    import io

    import IPython.display
    from PIL import Image

    shown = []
    monkeypatch.setattr(IPython.display, "display", shown.append)
    fig = plotting.angular_velocity_axes(qp.angular_velocity_segments(paper_keys, 11, "squad"))
    path = plotting.save_figure(fig, "fig3b-test-low", tmp_path, dpi=40, show=True)
    assert Image.open(io.BytesIO(shown[0].data)).size == Image.open(path).size == (256, 144)


@pytest.mark.slow
def test_timed_motions_are_small_multiples_on_one_time_axis(paper_keys):
    """Time-optimal motions ride their limits: overlaid, they would hide one another. One row
    per method, the rows on one time axis (the longest motion's), each column on one value
    axis; a motion the same as an earlier one's says so."""
    from quatplan.metrics import compare_timings

    timings = compare_timings(paper_keys, ["slerp", "squad", "squad_timed"], 1.0, 2.0)
    fig = plotting.motion_figure(timings, "x", samples=51)
    axes = np.array(fig.axes).reshape(3, 2)
    longest = max(x.duration for x in timings.values())
    for ax in axes.ravel():
        assert ax.get_xlim()[0] <= 0.0 and ax.get_xlim()[1] >= longest
        assert ax.get_legend() is None
    for col, limit in ((0, 1.0), (1, 2.0)):
        assert all(ax.get_ylim() == axes[0, col].get_ylim() for ax in axes[:, col])
        assert axes[0, col].get_ylim()[1] >= limit
    titles = [ax.get_title(loc="left") for ax in axes[:, 0]]
    assert titles[0].startswith("slerp: 3.137 s")
    assert titles[1] == f"squad: {timings['squad'].duration:.3f} s"
    assert titles[2].endswith("(the same path as squad)")
    fig = plotting.timed_rates_figure(timings, samples=51)
    # the same samples as the static figure's rows (both one-sided values at every grid time)
    assert len(fig.data) == 6
    for line, trace in zip(axes.ravel(), fig.data, strict=True):
        np.testing.assert_array_equal(np.float32(line.lines[0].get_xdata()), trace.x)
    assert [a.text for a in fig.layout.annotations][::2] == [
        f"{title}, |\u03c9| (rad/s)" for title in titles
    ]
    axes = [fig.layout[f"xaxis{k if k > 1 else ''}"] for k in range(1, 7)]
    anchors = {a.matches for a in axes} - {None}  # one time axis for every panel
    assert len(anchors) == 1 and sum(a.matches is None for a in axes) <= 1
    plt.close("all")

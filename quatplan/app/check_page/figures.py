"""The check page's figures: the spheres of Hopf images and body axes (:func:`sphere`), and
the numbered plotly figures of one page (:class:`Figures`), each drawn when it comes into view
(:data:`LAZY_SCRIPT`)."""

from __future__ import annotations

import numpy as np

from . import bounds

#: Draws each figure of the page when it comes near the viewport (3-D scenes cost a WebGL
#: context and, in software rendering, about 2 s each: a page of 19 figures would take 30 s
#: to open). Without IntersectionObserver every figure is drawn at once.
LAZY_SCRIPT = """<script>
(function () {
  function draw(div) {
    if (div.dataset.drawn) return;
    div.dataset.drawn = "1";
    var fig = JSON.parse(document.getElementById(div.id + "-json").textContent);
    // narrower than the figure (a small window): drawn at the column's width
    var room = div.parentElement.clientWidth;
    if (fig.layout.width && room && fig.layout.width > room) {
      fig.layout.width = room;
      div.style.width = room + "px";
    }
    Plotly.newPlot(div, fig.data, fig.layout, {displaylogo: false});
  }
  var divs = document.querySelectorAll("div.qp-figure");
  if (!("IntersectionObserver" in window)) { divs.forEach(draw); return; }
  var near = new IntersectionObserver(function (entries) {
    entries.forEach(function (e) {
      if (e.isIntersecting) { near.unobserve(e.target); draw(e.target); }
    });
  }, {rootMargin: "400px 0px"});
  divs.forEach(function (d) { near.observe(d); });
})();
</script>"""


def _key_markers(points: np.ndarray, name: str):
    """A marker trace for many key points (every k-th, at most DRAW_POINTS), no labels."""
    import plotly.graph_objects as go

    idx = np.unique(
        np.linspace(0, len(points) - 1, min(len(points), bounds.DRAW_POINTS)).round().astype(int)
    )
    p = points[idx].astype(np.float32)
    return go.Scatter3d(
        x=p[:, 0],
        y=p[:, 1],
        z=p[:, 2],
        mode="markers",
        name=name,
        marker={"size": 2.5, "color": "#000000"},
        hoverinfo="skip",
    )


def sphere(
    curves: dict,
    key_points: np.ndarray,
    title: str,
    size=(700, 600),
    labels: bool = True,
    marker_name: str = "keys",
):
    """plotting.sphere_figure with the camera on the key points (plotting.viewpoint), the keys
    labelled by their index (the knot numbers of the tables) if few and ``labels``, else drawn
    as unlabelled markers (every k-th of many)."""
    from ..plotting import camera_eye_towards, sphere_figure, viewpoint

    n = len(key_points)
    labelled = (
        {str(i): p for i, p in enumerate(key_points)}
        if labels and n <= bounds.LABELLED_KEYS
        else None
    )
    fig = sphere_figure(
        curves, labelled, title=title, camera_eye=camera_eye_towards(viewpoint(key_points))
    )
    if labelled is None:
        fig.add_trace(_key_markers(key_points, marker_name))
    fig.update_layout(width=size[0], height=size[1])
    return fig


class Figures:
    """Numbered plotly figures of one page (ids in order, the same on every run), each a
    ``<div class="qp-figure">`` of the figure's size and its JSON (:func:`plotly_json`) in a
    ``<script type="application/json">``, drawn by :data:`LAZY_SCRIPT`."""

    def __init__(self):
        self.count = 0

    def html(self, fig) -> str:
        import json

        from ..plotting import plotly_json

        self.count += 1
        data = plotly_json(fig)
        layout = data.get("layout", {})
        name = f"quatplan-check-{self.count}"
        # no "<" in a script element's data: nothing in it can close it (or open a comment)
        text = json.dumps(data, separators=(",", ":")).replace("<", "\\u003c")
        return (
            f'<div id="{name}" class="qp-figure" style="width:{int(layout["width"])}px;'
            f'max-width:100%;height:{int(layout["height"])}px"></div>\n'
            f'<script type="application/json" id="{name}-json">{text}</script>'
        )

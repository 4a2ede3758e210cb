"""The built report and the check page in a real browser (headless Debian Chromium).

Every plotly figure must render with WebGL through the report's one shared plotly.js, the maths
must be typeset by the report's own MathJax (with its own fonts), every image must load, and no
page may make a network request or miss a file. Screenshots go to build/screenshots/.
"""

import shutil

import pytest
from support import ROOT

import quatplan as qp
from quatplan.app import cli, html_page

pytestmark = pytest.mark.slow

SHOTS = ROOT / "build" / "screenshots"

PROBE = """() => {
  const plots = [...document.querySelectorAll('.js-plotly-plot')];
  const canvases = [...document.querySelectorAll('.js-plotly-plot canvas')];
  return {
    plots: plots.length,
    types: plots.map(p => (p.data || []).map(t => t.type)),
    webgl: canvases.filter(c => !!(c.getContext('webgl2') || c.getContext('webgl'))).length,
    unsupported: [...document.querySelectorAll('.js-plotly-plot p, .js-plotly-plot div')]
        .filter(e => e.children.length === 0
                     && e.textContent.includes('WebGL is not supported')).length,
    maths: document.querySelectorAll('mjx-container').length,
    raw_tex: document.body.innerText.includes('\\\\displaystyle') ||
             [...document.querySelectorAll(
                 '.jp-RenderedMarkdown, .qp-claims, .qp-notebooks, .qp-contents')]
               .some(e => /\\$[^$\\n]*\\\\[a-zA-Z]+[^$\\n]*\\$/.test(e.innerText)),
    images: document.images.length,
    broken_images: [...document.images].filter(i => !i.complete || !i.naturalWidth).length,
  };
}"""


def open_page(browser, url, failed=None):
    page = browser.new_page(viewport={"width": 1200, "height": 900})
    requests = []
    page.on("request", lambda r: requests.append(r.url))
    if failed is not None:
        page.on("requestfailed", lambda r: failed.append(r.url))
    page.goto(url, wait_until="load")
    page.wait_for_function(
        "() => !window.MathJax || !window.MathJax.startup || window.MathJax.startup.promise",
        timeout=30000,
    )
    page.evaluate(
        "() => window.MathJax && window.MathJax.startup ? window.MathJax.startup.promise : null"
    )
    page.evaluate("() => document.fonts.ready.then(() => true)")  # MathJax's web fonts
    if page.evaluate("() => document.querySelectorAll('.plotly-graph-div').length"):
        page.wait_for_function(
            "() => [...document.querySelectorAll('.plotly-graph-div')]"
            ".every(d => d._fullLayout && d.querySelector('canvas'))",
            timeout=30000,
        )
        page.wait_for_timeout(500)  # the WebGL scenes draw their first frame
    info = page.evaluate(PROBE)
    remote = [r for r in requests if not r.startswith(("file:", "data:", "blob:", "about:"))]
    return page, info, remote


# notebook page -> expected trace types of its plotly figures, in order
EXPECTED = {
    "04-sphere-curves.html": [
        ["surface", "scatter3d", "scatter3d"],
        ["surface", "scatter3d", "scatter3d"],
        ["surface", "scatter3d", "scatter3d", "scatter3d"],
    ],
    # the six methods' TCP paths and the keys
    "11-tool-path.html": [["scatter3d"] * 7],
}


def test_every_report_page(built_report, browser):
    out, _ = built_report
    SHOTS.mkdir(parents=True, exist_ok=True)
    for html in sorted(out.glob("*.html")):
        failed = []
        page, info, remote = open_page(browser, html.as_uri(), failed)
        assert remote == [], f"{html.name} made network requests: {remote}"
        assert failed == [], f"{html.name}: files that did not load: {failed}"
        expected = EXPECTED.get(html.name, [])
        assert info["types"] == expected, html.name
        assert info["webgl"] == len(expected), html.name
        assert info["unsupported"] == 0, html.name
        assert info["maths"] > 0 and not info["raw_tex"], f"{html.name}: maths not typeset"
        assert info["broken_images"] == 0, html.name
        page.screenshot(path=str(SHOTS / f"report-{html.stem}.png"), full_page=False)
        page.close()
    assert (SHOTS / "report-04-sphere-curves.png").stat().st_size > 10_000


def test_maths_of_notebook_01_is_typeset_with_the_report_fonts(built_report, browser):
    out, _ = built_report
    page, info, remote = open_page(browser, (out / "01-quaternions-and-hopf-map.html").as_uri())
    assert info["maths"] >= 40 and remote == []
    state = page.evaluate("""() => ({
      chtml: [...document.querySelectorAll('mjx-container')]
          .every(c => c.querySelector('mjx-math')),
      fonts: [...document.fonts]
          .filter(f => f.family.startsWith('MJXTEX') && f.status === 'loaded').length,
      errors: document.querySelectorAll('mjx-merror').length})""")
    assert state["chtml"] and state["fonts"] >= 2 and state["errors"] == 0
    page.close()


def test_the_pruned_notebook_style_looks_like_the_whole_one(built_report, browser, tmp_path):
    """static/jupyterlab.css keeps only the rules the pages can use: the pages must look the
    same, pixel for pixel, as with JupyterLab's whole style."""
    out, _ = built_report
    whole = tmp_path / "report"
    shutil.copytree(out, whole)
    (whole / "static" / "jupyterlab.css").write_text(html_page.jupyterlab_css(), encoding="utf-8")
    assert (out / "static" / "jupyterlab.css").stat().st_size < 50_000
    for name in ("03-paper-example.html", "05-angular-velocity.html"):
        shots = []
        for folder in (out, whole):
            page, _, _ = open_page(browser, (folder / name).as_uri())
            shots.append(page.screenshot(full_page=True))
            page.close()
        assert shots[0] == shots[1], name


HELD_SEAM = (
    "axis_x,axis_y,axis_z,angle_deg\n1,0,0,45\n1,0,0.1,46\n1,0.2,0.3,50\n"
    "0.6,0.6,0.5,60\n0.6,0.6,0.5,60\n0.2,1,0.3,50\n0,1,0.1,46\n0,1,0,45\n"
)

CHECK_PROBE = """() => {
  const plots = [...document.querySelectorAll('div.qp-figure')];
  return {
    drawn: plots.map((p, j) => p._fullLayout ? j : -1).filter(j => j >= 0),
    types: plots.map(p => (p.data || []).map(t => t.type)),
    webgl: plots.map(p => [...p.querySelectorAll('canvas')]
                          .filter(c => !!(c.getContext('webgl2') || c.getContext('webgl'))).length),
    // per SVG trace, its drawn pieces: plotly draws each piece between gaps as a path
    lines: plots.map(p => [...p.querySelectorAll('.scatterlayer .trace')]
                          .map(t => [...t.querySelectorAll('path.js-line')]
                                    .filter(l => (l.getAttribute('d') || '').length > 1).length)),
    unsupported: document.body.innerText.includes('WebGL is not supported'),
    tables: document.querySelectorAll('table.qp-table').length,
    timed: document.querySelectorAll('table.qp-table td strong').length,   // durations
    warnings: [...document.querySelectorAll('ul.qp-warnings li')].map(li => li.innerText),
    contents: [...document.querySelectorAll('nav.qp-contents a')].map(a => a.getAttribute('href')),
  };
}"""


def test_check_page(tmp_path, browser):
    """The check page of a seam with a held pose, timed: every figure renders (3-D with WebGL,
    2-D as SVG lines with a gap at each knot), the tables and the warnings are there, and the
    page makes no request and logs no error."""
    poses = tmp_path / "held-seam.csv"
    poses.write_text(HELD_SEAM, encoding="utf-8")
    out = tmp_path / "check.html"
    assert (
        cli.main(["check", str(poses), "--out", str(out), "--omega-max", "1", "--alpha-max", "2"])
        == 0
    )
    page = browser.new_page(viewport={"width": 1200, "height": 900})
    requests, problems = [], []
    page.on("request", lambda r: requests.append(r.url))
    page.on("requestfailed", lambda r: problems.append(f"failed: {r.url}"))
    page.on(
        "console",
        lambda m: (
            problems.append(f"{m.type}: {m.text}")
            if m.type == "error" or "WebGL contexts" in m.text
            else None
        ),
    )
    page.on("pageerror", lambda e: problems.append(f"page error: {e}"))
    page.goto(out.as_uri(), wait_until="load")
    figures = page.locator("div.qp-figure")
    count = figures.count()
    # drawn when they come into view: the last one is not drawn yet
    assert page.evaluate(
        f"() => !document.querySelectorAll('div.qp-figure')[{count - 1}]._fullLayout"
    )
    # What every figure would draw, from its stored JSON; then draw the 2-D ones and the first
    # method's 3-D ones (a WebGL scene takes ~2 s in software: all 13 took 30 s and prove no
    # more than three, since they are the same code with other data)
    specs = page.evaluate("""() => [...document.querySelectorAll('div.qp-figure')].map(d =>
        JSON.parse(document.getElementById(d.id + '-json').textContent).data.map(t => t.type))""")
    n = len(qp.METHODS)
    drawn = [j for j, types in enumerate(specs) if "surface" not in types or j < 5]
    for j in drawn:
        if j < 5:  # the page's own lazy drawing, as a reader scrolls
            figures.nth(j).scroll_into_view_if_needed()
        else:  # the later 2-D figures drawn in place, without scrolling past 3-D ones
            page.evaluate(f"""() => {{ const d = document.querySelectorAll('div.qp-figure')[{j}];
                const f = JSON.parse(document.getElementById(d.id + '-json').textContent);
                d.dataset.drawn = '1'; Plotly.newPlot(d, f.data, f.layout); }}""")
        page.wait_for_function(
            f"() => {{ const d = document.querySelectorAll('div.qp-figure')"
            f"[{j}]; return d._fullLayout && (!d._fullLayout._has('gl3d') "
            f"|| d.querySelector('canvas')) }}",
            timeout=60000,
        )
    page.wait_for_timeout(1000)  # the WebGL scenes draw their first frame
    info = page.evaluate(CHECK_PROBE)
    assert [r for r in requests if not r.startswith(("file:", "data:", "blob:", "about:"))] == []
    assert problems == []
    rates = ["scatter", "scatter", "scatter", "scatter"]  # speed, acceleration, knots x 2
    assert 1 <= info["timed"] <= n
    expected = [
        ["scatter"] * (2 * info["timed"]),  # timed motions, 2 panels
        ["surface"] + ["scatter3d"] * (n + 1),
    ]  # all Hopf images, the keys
    expected += [
        ["surface", "scatter3d", "scatter3d"],  # Hopf, labelled keys
        ["surface", "scatter3d", "scatter3d", "scatter3d", "scatter3d"],  # axes, keys
        rates,
    ] * n
    assert specs == expected
    assert set(drawn) <= set(info["drawn"])  # drawn (with neighbours that came into view)
    for j in info["drawn"]:
        types, webgl, lines = info["types"][j], info["webgl"][j], info["lines"][j]
        assert types == specs[j]  # drawn as stored
        if "surface" in types:
            assert webgl == 1, types  # one WebGL scene each
        else:
            assert webgl == 0 and all(m >= 1 for m in lines), (types, lines)
    # per method: its speed line is drawn in one piece per segment (7 segments, the hold
    # included), so a jump at a knot shows as a gap, not as a steep line; the 6 knot lines
    # follow it, then the same for the acceleration
    pieces = [info["lines"][j] for j in info["drawn"] if info["types"][j] == rates]
    assert pieces == [[7, 6, 7, 6]] * n
    assert not info["unsupported"]
    assert info["tables"] == 2 + n  # every method, timing, knot tables
    text = " ".join(info["warnings"])
    assert "kinks (angular velocity jumps) at 6 knot(s)" in text
    assert "the hold on segment 3 (keys 3 and 4, lines 5 and 6, u 3 to 4) moves" in text
    assert info["contents"][:4] == ["#warnings", "#summary", "#timing", "#hopf"]
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SHOTS / "check-held-seam.png"), full_page=True)
    page.close()


def test_claims_links_land_on_their_sections(built_report, browser):
    """The browser resolves each evidence link of the index (percent-encoded ids included) to
    the heading it names."""
    import re

    from quatplan.app.claims import CLAIMS

    out, _ = built_report
    index = (out / "index.html").read_text(encoding="utf-8")
    links = re.findall(r'<td><a href="([^"#]+#[^"]+)">', index)
    assert len(links) == len(CLAIMS)
    page, current = browser.new_page(), None
    # only the anchors matter here: skip plotly.js, whose WebGL scenes take seconds in software
    page.route("**/plotly.min.js", lambda route: route.abort())
    for link, claim in zip(links, CLAIMS, strict=True):
        name, fragment = link.split("#", 1)
        if name != current:  # a new page: load it with the fragment
            page.goto((out / name).as_uri() + "#" + fragment, wait_until="domcontentloaded")
            current = name
        else:  # the same page: follow the fragment
            page.evaluate("f => { location.hash = f }", fragment)
        target = page.evaluate(
            "() => { const t = document.querySelector(':target');"
            " return t ? [t.tagName, t.textContent] : null }"
        )
        assert target is not None and target[0] in ("H2", "H3"), link
        assert " ".join(target[1].replace("\u00b6", "").split()) == claim.section, link
    page.close()


def test_the_check_page_fits_a_narrow_window(tmp_path, browser):
    """At 800 px the page does not scroll sideways: a figure wider than its column is drawn at
    the column's width (wide tables scroll inside their own box)."""
    out = tmp_path / "check.html"
    assert (
        cli.main(
            [
                "check",
                str(ROOT / "examples" / "weld-seam.csv"),
                "--out",
                str(out),
                "--omega-max",
                "1",
                "--alpha-max",
                "2",
                "--method",
                "c2",
            ]
        )
        == 0
    )
    page = browser.new_page(viewport={"width": 800, "height": 900})
    page.goto(out.as_uri(), wait_until="load")
    figure = page.locator("#timing ~ div.qp-figure").first
    figure.scroll_into_view_if_needed()
    page.wait_for_function(
        "() => document.querySelector('#timing ~ div.qp-figure')._fullLayout", timeout=60000
    )
    sizes = page.evaluate("""() => { const d = document.querySelector('#timing ~ div.qp-figure');
        return [d._fullLayout.width, d.parentElement.clientWidth,
                document.documentElement.scrollWidth]; }""")
    assert sizes[0] <= sizes[1] < 800 and sizes[2] <= 800, sizes
    page.close()


def test_the_report_index_fits_a_narrow_window(built_report, browser):
    """At 800 px the front page does not scroll sideways: the claims table, whose formulas
    cannot break, scrolls inside its own box."""
    out, _ = built_report
    page = browser.new_page(viewport={"width": 800, "height": 900})
    page.goto((out / "index.html").as_uri(), wait_until="load")
    sizes = page.evaluate("""() => { const t = document.querySelector('table.qp-claims');
        return [document.documentElement.scrollWidth, t.parentElement.className,
                t.parentElement.clientWidth]; }""")
    assert sizes[0] <= 800 and sizes[1] == "qp-wide" and sizes[2] < 800, sizes
    page.close()

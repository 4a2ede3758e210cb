"""python -m quatplan report: every notebook, an offline HTML report, no half-writes, quiet."""

import base64
import io
import json
import re
import subprocess
import sys
from html.parser import HTMLParser
from urllib.parse import unquote, urlsplit

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook
from support import ROOT

from quatplan.app import cli, html_page
from quatplan.app._files import is_temporary
from quatplan.app.claims import CLAIMS
from quatplan.app.html_report import (
    ReportError,
    build_report,
    compact_images,
    notebook_paths,
    page_headings,
    plotly_to_html,
    strip_remote_scripts,
)

MiB = 1024 * 1024


class Tags(HTMLParser):
    """Every start tag of a page with its attributes; its links (href, src) and ids."""

    def __init__(self):
        super().__init__()
        self.tags, self.links, self.ids = [], [], set()

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        self.tags.append((tag, attrs))
        if "id" in attrs:
            self.ids.add(attrs["id"])
        for key in ("href", "src"):
            if attrs.get(key):
                self.links.append((tag, attrs[key]))

    def find(self, tag, **want):
        """Attributes of the ``tag`` elements whose attributes include ``want``
        (``class_`` matches one class)."""
        cls = want.pop("class_", None)
        return [
            a
            for t, a in self.tags
            if t == tag
            and all(a.get(k) == v for k, v in want.items())
            and (cls is None or cls in (a.get("class") or "").split())
        ]


def parse(path_or_text):
    p = Tags()
    p.feed(
        path_or_text if isinstance(path_or_text, str) else path_or_text.read_text(encoding="utf-8")
    )
    return p


# ---- the report exported from the committed notebooks ------------------------------------


def test_report_pages_files_and_progress(built_report):
    out, lines = built_report
    names = [p.stem for p in notebook_paths(ROOT)]
    assert sorted(p.stem for p in out.glob("*.html")) == sorted(names + ["index"])
    assert sorted(p.stem for p in out.glob("*.ipynb")) == sorted(names)
    for name in names:  # the download is the committed notebook
        assert nbformat.read(out / f"{name}.ipynb", as_version=4) == nbformat.read(
            ROOT / "notebooks" / f"{name}.ipynb", as_version=4
        )
    static = out / "static"
    assert (static / "plotly.min.js").stat().st_size > 3_000_000
    assert (static / "mathjax" / html_page.MATHJAX_BUNDLE).stat().st_size > 1_000_000
    fonts = static / "mathjax" / "output" / "chtml" / "fonts" / "woff-v2"
    assert len(list(fonts.glob("*.woff"))) > 10
    assert len(lines) == 1 and "committed outputs, not executed" in lines[0]


def test_report_pages_load_nothing_remote(built_report):
    # No tag loads a remote script, style or image (plotly.js mentions URLs in strings; the
    # browser test checks the requests that are really made).
    out, _ = built_report
    remote = re.compile(r"<(script|link|img)[^>]*\b(src|href)=\"https?://", re.I)
    for page in out.glob("*.html"):
        text = page.read_text(encoding="utf-8")
        assert not remote.search(text), page.name
        assert f'src="static/mathjax/{html_page.MATHJAX_BUNDLE}"' in text, page.name


def test_every_link_of_every_page_resolves(built_report):
    """A dead link fails: files must exist, and #fragments must be ids of the target page."""
    out, _ = built_report
    pages = {p.name: parse(p) for p in out.glob("*.html")}
    checked = 0
    for name, page in pages.items():
        for tag, link in page.links:
            parts = urlsplit(link)
            assert not parts.scheme, f"{name}: {link}"
            target = name if not parts.path else unquote(parts.path)
            assert (out / target).is_file(), f"{name}: {tag} {link} -> missing {target}"
            if parts.fragment:
                ids = pages[target].ids
                assert parts.fragment in ids or unquote(parts.fragment) in ids, (
                    f"{name}: {link} -> no id {parts.fragment!r} in {target}"
                )
            checked += 1
    assert checked > 100


def test_index_holds_the_claims_table(built_report):
    out, _ = built_report
    text = (out / "index.html").read_text(encoding="utf-8")
    rows = re.findall(r"<tr><td>.*?</tr>", text, re.S)
    assert len(rows) == len(CLAIMS)
    for claim, row in zip(CLAIMS, rows, strict=True):
        verdict = re.search(r'<span class="qp-verdict[^"]*">([^<]*)</span>', row).group(1)
        assert verdict == claim.verdict
        href = re.search(r'<a href="([^"]*)">', row).group(1)
        page, fragment = href.split("#", 1)
        assert page == claim.notebook + ".html"
        headings = {h[1]: h[3] for h in page_headings((out / page).read_text(encoding="utf-8"))}
        assert fragment.replace("&amp;", "&") in headings
    # every notebook listed, with its summary rendered from markdown (no raw markdown left)
    hrefs = [a["href"] for a in parse(text).find("a")]
    for p in notebook_paths(ROOT):
        assert f"{p.stem}.html" in hrefs and p.name in hrefs
    notebooks = text[text.index('id="notebooks"') :]
    assert notebooks.count("<p>") >= len(notebook_paths(ROOT))
    assert "**" not in notebooks and "`" not in notebooks


def test_notebook_pages_have_navigation_contents_and_download(built_report):
    out, _ = built_report
    names = [p.stem for p in notebook_paths(ROOT)]
    for j, name in enumerate(names):
        text = (out / f"{name}.html").read_text(encoding="utf-8")
        tags = parse(text)
        prev = "index" if j == 0 else names[j - 1]
        assert [a["href"] for a in tags.find("a", rel="prev")] == [f"{prev}.html"] * 2, name
        nxt = [a["href"] for a in tags.find("a", rel="next")]
        assert nxt == ([f"{names[j + 1]}.html"] * 2 if j + 1 < len(names) else []), name
        assert [a["href"] for a in tags.find("a", class_="qp-download")] == [f"{name}.ipynb"]
        sections = [h for h in page_headings(text) if h[0] in (2, 3)]
        contents = re.search(r'<nav[^>]*class="qp-contents"[^>]*>.*?</nav>', text, re.S)
        if sections:
            listed = [a["href"] for a in parse(contents.group(0)).find("a")]
            assert listed == ["#" + h[1] for h in sections], name
            # after the first cell (the title and its summary), not above the title
            assert text.index("qp-contents") > text.index("<h1")
        else:
            assert contents is None, name


def test_figures_use_the_shared_plotly_js(built_report):
    out, _ = built_report
    for page in out.glob("*.html"):
        text = page.read_text(encoding="utf-8")
        tags = parse(text)
        divs = [a["id"] for a in tags.find("div", class_="plotly-graph-div")]
        loads = [a for a in tags.find("script") if a.get("src") == "static/plotly.min.js"]
        if page.name == "04-sphere-curves.html":
            assert divs == ["figure-1", "figure-2", "figure-3"]
            assert len(loads) == 1 and text.count("Plotly.newPlot(") == 3
            assert tags.find("img") == []  # the interactive div, not the PNG
            assert len(text) < 400_000  # no plotly.js inside
        elif page.name == "11-tool-path.html":
            # the TCP paths interactive (not their static twin); the limits figure a PNG
            assert divs == ["figure-1"]
            assert len(loads) == 1 and text.count("Plotly.newPlot(") == 1
            assert len(tags.find("img")) == 1
        else:
            assert divs == [] and loads == [], page.name


def test_size_budgets(built_report):
    out, _ = built_report
    sizes = {p.name: p.stat().st_size for p in (ROOT / "notebooks").glob("*.ipynb")}
    assert max(sizes.values()) <= 1 * MiB, sizes
    assert sum(sizes.values()) <= 3 * MiB, sizes
    report = sum(p.stat().st_size for p in out.rglob("*") if p.is_file())
    # 6.2 MiB of it is the shared plotly.js and MathJax; each notebook adds its page and its
    # download (notebook 11, the latest: 0.21 MiB, 8.1 MiB in all with it)
    assert report <= 8.5 * MiB, f"build/report is {report / MiB:.2f} MiB"


def test_committed_png_outputs_are_compact():
    # the build stores PNG outputs as palette PNGs; a notebook saved from JupyterLab would not
    from PIL import Image

    modes = []
    for path in notebook_paths(ROOT):
        nb = nbformat.read(path, as_version=4)
        for cell in nb.cells:
            for o in cell.get("outputs", []):
                if "image/png" in o.get("data", {}):
                    png = base64.b64decode(o["data"]["image/png"])
                    modes.append((path.name, Image.open(io.BytesIO(png)).mode))
    assert len(modes) >= 14 and all(m == "P" for _, m in modes), modes


def test_committed_figures_show_as_png_without_plotly():
    """What GitHub and nbviewer show: nbconvert's stock HTML export picks each figure's PNG."""
    from nbconvert import HTMLExporter

    nb = nbformat.read(ROOT / "notebooks" / "04-sphere-curves.ipynb", as_version=4)
    figures = [
        o
        for c in nb.cells
        for o in c.get("outputs", [])
        if "application/vnd.plotly.v1+json" in o.get("data", {})
    ]
    assert len(figures) == 3
    assert all(
        set(o["data"]) == {"application/vnd.plotly.v1+json", "image/png", "text/plain"}
        for o in figures
    )
    body, _ = HTMLExporter(template_name="lab").from_notebook_node(nb)
    images = [a["src"] for a in parse(body).find("img")]
    assert len(images) == 3 and all(i.startswith("data:image/png;base64,") for i in images)
    assert "plotly-graph-div" not in body and '"bdata"' not in body


# ---- the pieces --------------------------------------------------------------------------


def test_strip_remote_scripts():
    nb = new_notebook(cells=[new_code_cell("x")])
    nb.cells[0].outputs = [
        nbformat.v4.new_output(
            "display_data",
            data={
                "text/html": '<div><script src="https://cdn.example/m.js"></script>'
                "<script>local()</script></div>"
            },
        )
    ]
    assert strip_remote_scripts(nb) == 1
    assert nb.cells[0].outputs[0]["data"]["text/html"] == "<div><script>local()</script></div>"


def _png(mode, size=(40, 30), alpha=255):
    from PIL import Image, ImageDraw

    img = Image.new(mode, size, (255, 255, 255, alpha) if mode == "RGBA" else (255, 255, 255))
    d = ImageDraw.Draw(img)
    for k in range(0, 40, 3):  # antialiased-looking lines: a few hundred colours
        d.line([(0, k), (39, 29 - k % 30)], fill=(k * 6, 90, 255 - k * 6), width=1)
    buf = io.BytesIO()
    img.save(buf, format="PNG")
    return base64.b64encode(buf.getvalue()).decode("ascii")


def test_compact_images_palette_once_and_keeps_transparency():
    from PIL import Image

    opaque, clear = _png("RGBA"), _png("RGBA", alpha=0)
    nb = new_notebook(cells=[new_code_cell("x")])
    nb.cells[0].outputs = [
        nbformat.v4.new_output("display_data", data={"image/png": d}) for d in (opaque, clear)
    ]
    assert compact_images(nb) == 1
    first = nb.cells[0].outputs[0]["data"]["image/png"]
    img = Image.open(io.BytesIO(base64.b64decode(first)))
    assert img.mode == "P" and img.size == (40, 30) and len(first) < len(opaque)
    assert nb.cells[0].outputs[1]["data"]["image/png"] == clear  # transparent: left alone
    assert compact_images(nb) == 0 and nb.cells[0].outputs[0]["data"]["image/png"] == first


def test_plotly_outputs_become_divs_in_page_order():
    fig = {"data": [{"type": "scatter", "x": [0, 1], "y": [1, 0]}], "layout": {}}
    nb = new_notebook(cells=[new_code_cell("a"), new_code_cell("b")])
    for cell in nb.cells:
        cell.outputs = [
            nbformat.v4.new_output(
                "display_data",
                data={
                    "application/vnd.plotly.v1+json": fig,
                    "image/png": "AAAA",
                    "text/plain": "<fig>",
                },
            )
        ]
    assert plotly_to_html(nb) == 2
    for j, cell in enumerate(nb.cells, 1):
        data = cell.outputs[0]["data"]
        assert set(data) == {"text/html", "text/plain"}
        assert f'<div id="figure-{j}" class="plotly-graph-div"' in data["text/html"]
        assert "<script src=" not in data["text/html"]


@pytest.mark.slow
def test_streams_are_merged_so_committed_notebooks_do_not_churn(tmp_path):
    from quatplan.app.html_report import execute_notebook

    nb = new_notebook(
        cells=[
            new_code_cell(
                "import sys, time\nprint('a'); sys.stdout.flush(); time.sleep(0.2)\nprint('b')"
            )
        ]
    )
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3",
        "language": "python",
    }
    path = tmp_path / "n.ipynb"
    nbformat.write(nb, path)
    out = execute_notebook(path, tmp_path)
    streams = [o for o in out.cells[0].outputs if o.output_type == "stream"]
    assert len(streams) == 1 and streams[0].text == "a\nb\n"


# ---- end to end on a small fake project ------------------------------------------------------


def make_project(tmp_path, bad_source, extra=()):
    root = tmp_path / "project"
    (root / "notebooks").mkdir(parents=True)
    (root / "figures").mkdir()
    good = new_notebook(
        cells=[
            new_markdown_cell("# 01 fine\n\nSays **hello**, $x^2$."),
            new_code_cell("print(1 + 1)"),
        ]
    )
    bad = new_notebook(
        cells=[
            new_markdown_cell("# 02 broken\n\n## A section"),
            new_code_cell("x = 1"),
            new_code_cell(bad_source),
        ]
    )
    nbs = [("01-fine", good), ("02-broken", bad)]
    for j, source in enumerate(extra, 3):
        nbs.append(
            (
                f"{j:02d}-extra",
                new_notebook(cells=[new_markdown_cell(f"# {j:02d} extra"), new_code_cell(source)]),
            )
        )
    for name, nb in nbs:
        nb.metadata["kernelspec"] = {
            "name": "python3",
            "display_name": "Python 3",
            "language": "python",
        }
        nbformat.write(nb, root / "notebooks" / f"{name}.ipynb")
    (root / "figures" / "fig1a-old-figure.png").write_bytes(b"old")
    return root


def snapshot(root):
    return {p.relative_to(root): p.read_bytes() for p in root.rglob("*") if p.is_file()}


@pytest.mark.slow
def test_failing_cell_is_named_and_nothing_is_written(tmp_path):
    root = make_project(tmp_path, "raise ValueError('bad pose')")
    before = snapshot(root)
    out = tmp_path / "report"
    with pytest.raises(ReportError) as exc:
        build_report(root, out, progress=lambda line: None)
    assert exc.value.notebook == "02-broken.ipynb" and exc.value.cell == 2
    assert "ValueError: bad pose" in str(exc.value)
    assert not out.exists()
    assert snapshot(root) == before


@pytest.mark.slow
def test_cli_report_exit_status_and_message(tmp_path, capsys):
    root = make_project(tmp_path, "1 / 0")
    before = snapshot(root)
    code = cli.main(["report", "--root", str(root), "--out", str(tmp_path / "r")])
    err = capsys.readouterr().err
    assert code == 1
    assert "02-broken.ipynb, cell 2" in err and "ZeroDivisionError" in err
    assert "nothing was written" in err
    assert snapshot(root) == before


@pytest.mark.slow
def test_report_command_is_quiet_and_writes_back(tmp_path):
    """The real command in a subprocess: progress lines on stdout, nothing at all on stderr
    (no "Kernel is running over TCP without encryption", nor what a kernel process writes to
    its own stderr, as ipykernel can as it shuts down), and the executed notebooks back."""
    root = make_project(
        tmp_path,
        "import sys\nsys.__stderr__.write('kernel process noise\\n')\n"
        "sys.__stderr__.flush()\nprint('fixed')",
    )
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "quatplan",
            "report",
            "--root",
            str(root),
            "--out",
            str(tmp_path / "r"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    lines = proc.stdout.splitlines()
    assert sorted(ln.split()[1] for ln in lines[:2]) == ["01-fine.ipynb", "02-broken.ipynb"]
    assert [ln.split()[0] for ln in lines[:2]] == ["[1/2]", "[2/2]"]
    assert all(re.fullmatch(r"\[\d/2\] \S+ ran in \d+\.\d s", ln) for ln in lines[:2])
    assert lines[2].startswith("report: 2 notebooks (3 at a time) in ") and len(lines) == 4
    nb = json.loads((root / "notebooks" / "02-broken.ipynb").read_text())
    assert "".join(nb["cells"][2]["outputs"][0]["text"]) == "fixed\n"
    assert "execution" not in nb["cells"][2]["metadata"]  # no timestamps in committed files
    assert not (root / "figures" / "fig1a-old-figure.png").exists()  # figures/ = what ran
    index = (tmp_path / "r" / "index.html").read_text()
    assert "<strong>hello</strong>" in index and "$x^2$" in index  # summary as HTML
    assert "claims" not in index  # no claim names a notebook of this project
    assert not (tmp_path / "r" / "static" / "plotly.min.js").exists()  # no figure, no plotly
    page = (tmp_path / "r" / "02-broken.html").read_text()
    assert [a["href"] for a in parse(page).find("a") if a["href"].startswith("#A")] == [
        "#A-section",
        "#A-section",
    ]  # the contents list, and the heading's anchor


@pytest.mark.slow
def test_a_kernel_that_dies_is_named_with_its_last_words(tmp_path):
    root = make_project(
        tmp_path,
        "import os, sys\nsys.__stderr__.write('out of memory\\n')\n"
        "sys.__stderr__.flush()\nos._exit(3)",
    )
    with pytest.raises(ReportError) as exc:
        build_report(root, tmp_path / "report", progress=lambda line: None)
    assert exc.value.notebook == "02-broken.ipynb"
    assert "DeadKernelError" in str(exc.value)
    assert "the kernel's last output: out of memory" in str(exc.value)


@pytest.mark.slow
def test_notebooks_run_at_the_same_time(tmp_path):
    # two notebooks that each hold their kernel for 2 s: run side by side, they overlap
    stamp = (
        "import time, pathlib\nt0 = time.time(); time.sleep(2)\n"
        "pathlib.Path('{0}').write_text(f'{{t0}} {{time.time()}}')"
    )
    root = make_project(
        tmp_path, stamp.format(tmp_path / "a.txt"), extra=[stamp.format(tmp_path / "b.txt")]
    )
    lines = []
    build_report(root, tmp_path / "r", write_back=False, progress=lines.append, jobs=3)
    a0, a1 = map(float, (tmp_path / "a.txt").read_text().split())
    b0, b1 = map(float, (tmp_path / "b.txt").read_text().split())
    assert a0 < b1 and b0 < a1  # the two intervals overlap
    assert len(lines) == 4


@pytest.mark.slow
def test_export_failure_leaves_nothing_behind(tmp_path, monkeypatch):
    from quatplan.app.html_report import pages

    root = make_project(tmp_path, "print('fine')")
    before = snapshot(root)

    def broken_export(nb, title, **kwargs):
        raise ReportError(title, None, "the HTML page still loads something remote")

    monkeypatch.setattr(pages, "export_html", broken_export)
    out = tmp_path / "report"
    with pytest.raises(ReportError, match="remote"):
        build_report(root, out, progress=lambda line: None)
    assert not out.exists()
    assert not [p for p in tmp_path.iterdir() if is_temporary(p)]  # nor its staging folder
    assert snapshot(root) == before


def test_export_without_execution_refuses_unexecuted_notebooks(tmp_path):
    root = make_project(tmp_path, "print('never run')")
    with pytest.raises(ReportError) as exc:
        build_report(
            root, tmp_path / "r", write_back=False, execute=False, progress=lambda line: None
        )
    assert exc.value.notebook == "01-fine.ipynb" and exc.value.cell == 1
    assert "not executed" in str(exc.value) and not (tmp_path / "r").exists()

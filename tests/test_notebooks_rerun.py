"""A reader who puts other poses into a notebook's parameter cell gets a clean run.

Every parameterised notebook (03, 04, 05, 07, 08, 09) is run on each pose list of
:data:`CASES`: two poses, a 179 deg step and a 360 deg pose, twelve poses, a held pose, poses
all about the body y axis, half turns (given as quaternions, one of them negated),
near-identical poses, key times whose neighbouring intervals differ 1000 times, and the paper's
own poses given as quaternions (which must still be recognised as the paper's example), a
half turn there and back (a method refuses the keys: it is named, the others compare), and
distinct poses closer than the hold tolerance.
The parameters are injected by papermill (a cell tagged ``injected-parameters`` after the
``parameters`` cell), with few samples so that the battery is fast. A run fails on

- an error output (papermill raises, naming the cell), or any output on stderr;
- a printed "nan" anywhere in the outputs (a number that is not one must be "undefined");
- an empty figure: a plotly figure without a curve of finite points, a blank PNG, a line plot
  with no coloured pixels beyond a legend's worth, or a figure file that was not written;

and each notebook is checked for a few things it must print for the poses it was given (the
number of keys and knots, whether the paper's example was recognised, which methods ran).

The runs share one warm kernel per test process (tests/_warm_kernel.py, a papermill engine)
that is reset between runs; ``test_warm_kernel_does_not_leak`` checks that a warm run gives the same
outputs as a fresh kernel. The classes, one per notebook, are the unit that pytest-xdist hands
to a worker (``--dist loadscope``). nbval separately checks that the committed outputs are
reproduced exactly with the notebooks' own parameters.
"""

from __future__ import annotations

import base64
import copy
import io
import re
from pathlib import Path

import nbformat
import numpy as np
import papermill
import pytest
from _warm_kernel import ENGINE, WarmKernel
from nbconvert.preprocessors import CoalesceStreamsPreprocessor

import quatplan as qp
from quatplan.app.paper import paper_key_poses
from quatplan.app.sameness import PLOTLY_MIME

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = ROOT / "notebooks"

pytestmark = pytest.mark.slow  # every test here executes notebooks


def _aa(*pairs):
    """(axis, degrees) pairs as lists: papermill writes lists literally, tuples as strings."""
    return [[[float(c) for c in axis], float(angle)] for axis, angle in pairs]


# ---- the pose lists --------------------------------------------------------------------------

#: name -> parameters: POSES ((axis, degrees) pairs) or KEYS (quaternions w, x, y, z), and TIMES
#: for the notebooks that take key times (08; None there: one second per segment). Notebooks
#: without TIMES get the same keys without times; 08 gets :func:`_uneven_times` where a case
#: names no times.
CASES = {
    "two poses": {"POSES": _aa(((1, 0, 0), 30), ((0, 1, 0), 50))},
    "179 deg step and 360 deg pose": {
        "POSES": _aa(
            ((0, 0, 1), 0), ((0, 0, 1), 179), ((1, 0, 0), 40), ((0, 1, 0), 360), ((1, 1, 1), 60)
        )
    },
    # the axis turns by 103 deg from one pose to the next; TIMES None for 08: 1 s per segment
    "twelve poses": {
        "POSES": [
            [[float(np.cos(1.8 * k)), float(np.sin(1.8 * k)), 0.4], 20.0 + 13.0 * k]
            for k in range(12)
        ],
        "TIMES": None,
    },
    "held pose": {"POSES": _aa(((1, 0, 0), 30), ((0, 1, 0), 50), ((0, 1, 0), 50), ((0, 0, 1), 40))},
    "all about body y": {
        "POSES": _aa(((0, 1, 0), 0), ((0, 1, 0), 40), ((0, 1, 0), 100), ((0, 1, 0), 170))
    },
    # given as quaternions, one of them negated (the same pose)
    "half turns as quaternions": {
        "KEYS": [
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, -1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
            [0.0, 0.5**0.5, 0.5**0.5, 0.0],
        ]
    },
    # equal intervals for 08: plain SQUAD's jumps are then zero, to the rounding of tiny rates
    "near-identical poses": {
        "POSES": _aa(
            ((1, 0, 0), 30), ((1, 0, 0), 30 + 1e-6), ((1, 1e-7, 0), 30), ((1, 0, 1e-7), 30 - 1e-6)
        ),
        "TIMES": [0.0, 1.0, 2.0, 3.0],
    },
    "intervals 1000 times apart": {
        "POSES": _aa(
            ((1, 0, 0), 0), ((1, 0, 0), 40), ((0, 1, 0), 40), ((0, 0, 1), 50), ((1, 1, 0), 70)
        ),
        "TIMES": [0.0, 1.0, 1.001, 2.001, 3.0],
    },
    # to 10 decimals, as a reader would paste them (and as examples/formats/kuka.csv gives them)
    "paper's keys as quaternions": {"KEYS": np.round(paper_key_poses(), 10).tolist()},
    # a half turn about x and back (either way round is as short: at that tie the log spline
    # takes the sign of the key that has a logarithm), then a full turn about z in 120 deg
    # steps, which reaches -1: the log-quaternion B-spline refuses the keys, the others compare
    "a half turn there and back": {
        "KEYS": [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0],
            [0.5, 0.0, 0.0, 0.75**0.5],
            [-0.5, 0.0, 0.0, 0.75**0.5],
            [-1.0, 0.0, 0.0, 0.0],
        ]
    },
    # distinct keys closer than smoothness.HOLD_TOL (1e-9 rad): every segment counts as a hold
    "poses 1e-9 deg apart": {
        "POSES": _aa(((1, 2, 3), 0), ((1, 2, 3), 1e-9), ((1, 2, 3), 2e-9), ((1, 2, 3), 3e-9))
    },
}


def _uneven_times(n):
    """Key times for 08 where a case has none: intervals 1, 0.6, 2, 2, 0.6, 1, 1, 0.6, ..."""
    pattern = (1.0, 0.6, 2.0, 2.0, 0.6, 1.0)
    return np.concatenate(([0.0], np.cumsum([pattern[j % 6] for j in range(n - 1)]))).tolist()


def case_keys(case):
    """The keys of a case as the notebooks read them (not yet sign-corrected)."""
    c = CASES[case]
    return (
        np.asarray(c["KEYS"], float)
        if "KEYS" in c
        else qp.keys_from_axis_angles([(tuple(a), d) for a, d in c["POSES"]])
    )


# ---- running and checking one notebook -------------------------------------------------------

#: Fewer samples than the notebooks' defaults, for speed.
FAST = {"SAMPLES_PER_SEGMENT": 16}
#: 09: time_optimal's grid, 60 intervals instead of at least 400 (the eleven runs take 16 s,
#: 21 s at 120). The limits that 09 checks (0.5% on |omega|, 5% on |alpha|, by dense
#: sampling) hold on every case with grids of 60 to 120 intervals as with the default: the
#: battery checks them at 60.
FAST_09 = {"GRID": 60}


def tool_positions(n):
    """Key positions (mm) for notebook 11: n points on a helix of radius 150 mm that climbs
    20 mm a key, 40 deg apart."""
    k = np.arange(n)
    return np.column_stack([150 * np.cos(0.7 * k), 150 * np.sin(0.7 * k), 20.0 * k]).tolist()


def parameters(notebook: str, case: str, figures: Path) -> dict:
    """The parameters injected into ``notebook`` for ``case``; every name must be one of the
    notebook's parameters (papermill only warns about an unknown one)."""
    c = CASES[case]
    known = papermill.inspect_notebook(str(NOTEBOOKS / notebook))
    p = {k: v for k, v in c.items() if k != "TIMES"}
    if "TIMES" in known:
        p["TIMES"] = c["TIMES"] if "TIMES" in c else _uneven_times(len(case_keys(case)))
    if "POSES" in p or "KEYS" in p:  # one of the two, the other None
        p.setdefault("POSES", None)
        p.setdefault("KEYS", None)
    if "POSITIONS" in known:  # 11: the TCP on a climbing helix
        p["POSITIONS"] = tool_positions(len(case_keys(case)))
    p.update({k: v for k, v in {**FAST, **FAST_09}.items() if k in known})
    if "FIGURES" in known:
        p["FIGURES"] = str(figures)
    unknown = set(p) - set(known)
    assert not unknown, f"{notebook} has no parameter(s) {sorted(unknown)}"
    return p


def run(notebook: str, params: dict, warm: WarmKernel | None = None):
    """Execute ``notebook`` with ``params`` injected by papermill; fail naming the cell."""
    nb = nbformat.read(NOTEBOOKS / notebook, as_version=4)
    engine = {"engine_name": ENGINE, "warm": warm} if warm is not None else {"cwd": str(NOTEBOOKS)}
    try:
        out = papermill.execute_notebook(
            nb,
            None,
            parameters=params,
            kernel_name="python3",
            progress_bar=False,
            execution_timeout=120,
            **engine,
        )
    except papermill.PapermillExecutionError as exc:
        pytest.fail(f"{notebook}, cell {exc.cell_index}: {exc.ename}: {exc.evalue}", pytrace=False)
    # How printed text is split into stream outputs depends on when the kernel flushed it
    # ("...values:" and " False" can come as two): merge consecutive streams, as the report
    # build and nbval do, so that a line is judged whole
    CoalesceStreamsPreprocessor().preprocess(out, {})
    return out


def _text(out) -> str:
    if out.output_type == "stream":
        return out.text
    if out.output_type == "error":
        return f"{out.ename}: {out.evalue}"
    parts = [
        v if isinstance(v, str) else "".join(v)
        for k, v in out.get("data", {}).items()
        if k.startswith("text/")
    ]
    return "\n".join(parts)


def printed(nb) -> str:
    """Everything the notebook printed or displayed as text."""
    return "\n".join(
        _text(o) for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
    )


def _finite(v) -> int:
    """How many finite numbers a plotly JSON array holds (a list, or a base64 typed array)."""
    if isinstance(v, dict) and "bdata" in v:
        a = np.frombuffer(base64.b64decode(v["bdata"]), dtype=np.dtype(v["dtype"]))
    else:
        a = np.array([np.nan if x is None else x for x in np.ravel(v)], dtype=float)
    return int(np.isfinite(a.astype(float)).sum())


def plotly_is_empty(fig) -> bool:
    """A plotly figure is empty when it draws no curve: no trace drawn with lines, or one that
    holds fewer than two finite points (a sphere surface alone, curves of NaN). A curve that
    stays at one point is drawn as a marker named so (quatplan.app.plotting.sphere_figure): one
    finite point."""
    traces = fig.get("data", [])
    curves = [t for t in traces if "lines" in t.get("mode", "")]
    points = [
        t
        for t in traces
        if t.get("mode") == "markers" and t.get("name", "").endswith("(stays at one point)")
    ]
    return (
        (not curves and not points)
        or any(_finite(t.get("x", [])) < 2 for t in curves)
        or any(_finite(t.get("x", [])) != 1 for t in points)
    )


#: The share of strongly coloured pixels below which a line plot counts as empty. Its data
#: give 1.4-5% here; a figure whose curves are all missing keeps only its legend's handles,
#: about 0.1%. The sphere pictures of 04 are mostly grey (0.02-0.3%, and a single point when
#: the Hopf image stands still): they are judged by the plotly figure shown with them.
MIN_COLOURED = 0.002
#: The share of pixels other than the background below which a PNG counts as blank.
MIN_INK = 0.01


def _ink_and_colour(png: bytes) -> tuple[float, float]:
    """The shares of pixels that differ from the background (the top-left pixel) by more than
    30 in some channel, and of strongly coloured pixels (channels more than 60 apart). Counted
    with PIL's C image operations: the same numbers as numpy on the pixel array, six times
    faster (the battery checks some 400 PNGs)."""
    from PIL import Image, ImageChops

    im = Image.open(io.BytesIO(png)).convert("RGB")
    n = im.size[0] * im.size[1]

    def channel_max(img):
        r, g, b = img.split()
        return ImageChops.lighter(ImageChops.lighter(r, g), b)

    diff = ImageChops.difference(im, Image.new("RGB", im.size, im.getpixel((0, 0))))
    r, g, b = im.split()
    spread = ImageChops.subtract(channel_max(im), ImageChops.darker(ImageChops.darker(r, g), b))
    return (sum(channel_max(diff).histogram()[31:]) / n, sum(spread.histogram()[61:]) / n)


def png_problem(png: bytes, line_plot: bool) -> str | None:
    """A blank PNG (little but background), or a line plot without coloured pixels."""
    ink, share = _ink_and_colour(png)
    if ink < MIN_INK:
        return f"a blank PNG ({100 * ink:.2f}% ink)"
    if line_plot and share < MIN_COLOURED:
        return f"an empty-looking PNG ({100 * share:.3f}% coloured)"
    return None


def problems(nb, figures: Path | None = None, expected_files=(), plotly_twins=False) -> list:
    """What is wrong with an executed notebook's outputs (empty: nothing). ``plotly_twins``:
    the figure files are the static twins of plotly figures (judged as blank or not only)."""
    found = []
    for j, cell in enumerate(nb.cells):
        for out in cell.get("outputs", []):
            where = f"cell {j}"
            if out.output_type == "error":
                found.append(f"{where}: error output {out.ename}: {out.evalue}")
            if out.output_type == "stream" and out.name == "stderr":
                found.append(f"{where}: stderr: {out.text[:200]!r}")
            text = _text(out)
            for m in re.finditer(r"\bnan\b", text, re.I):
                found.append(
                    f"{where}: prints nan: {text[max(0, m.start() - 60) : m.end() + 20]!r}"
                )
            data = out.get("data", {})
            if PLOTLY_MIME in data and plotly_is_empty(data[PLOTLY_MIME]):
                found.append(f"{where}: a plotly figure without a curve")
            if "image/png" in data:
                bad = png_problem(
                    base64.b64decode(data["image/png"]), line_plot=PLOTLY_MIME not in data
                )
                if bad:
                    found.append(f"{where}: {bad}")
    if figures is not None:
        written = {p.name for p in figures.iterdir()}
        if written != set(expected_files):
            found.append(f"figures written: {sorted(written)}, expected {sorted(expected_files)}")
        for name in sorted(written):
            bad = png_problem((figures / name).read_bytes(), line_plot=not plotly_twins)
            if bad:
                found.append(f"{name}: {bad}")
    return found


# ---- the battery: one class per notebook -----------------------------------------------------


@pytest.fixture(scope="session")
def warm():
    """One warm kernel per test process, reset before each run: the classes (notebooks) that
    pytest-xdist hands to a worker share it, so the kernel starts and the libraries are imported
    once per worker, not once per notebook."""
    with WarmKernel(NOTEBOOKS) as kernel:
        yield kernel


class Battery:
    """Runs :attr:`notebook` on every case in one warm kernel; :meth:`expect` checks what it
    printed."""

    notebook: str = ""
    figures: tuple = ()
    plotly_twins = False  # the figure files are static twins of plotly figures (04)

    def expected_figures(self, case):
        return self.figures

    @pytest.mark.parametrize("case", list(CASES))
    def test_case(self, case, warm, tmp_path):
        params = parameters(self.notebook, case, tmp_path)
        nb = run(self.notebook, params, warm)
        assert nb.cells[2].metadata.get("tags") == ["injected-parameters"]
        found = problems(
            nb,
            tmp_path if "FIGURES" in params else None,
            self.expected_figures(case),
            self.plotly_twins,
        )
        assert not found, "\n".join(found)
        keys = case_keys(case)
        self.expect(printed(nb), case, keys, nb)

    def expect(self, text, case, keys, nb):
        raise NotImplementedError


def knots_of(keys):
    return list(range(1, len(keys) - 1))


class TestPaperExample(Battery):
    notebook = "03-paper-example.ipynb"

    def expect(self, text, case, keys, nb):
        is_paper = case == "paper's keys as quaternions"
        assert f"comparing with the paper's printed values: {is_paper}" in text
        n = len(keys)
        # the rows of Tables 1 and 2 ("  seg  t ..."): segments 1 .. n - 1, each at every t
        segments = {int(s) for s in re.findall(r"^  (\d+)\s+\d\.\d\d\s", text, re.M)}
        assert segments == set(range(1, n)), segments
        assert ("paper (printed)" in text) == is_paper
        if is_paper:
            assert "12 slips (and 2 rewritings of eq. (9) itself)" in text


class TestSphereCurves(Battery):
    notebook = "04-sphere-curves.ipynb"
    figures = ("fig2a-slerp-sphere.png", "fig2b-squad-sphere.png", "fig2c-both-near-k.png")
    plotly_twins = True

    def expect(self, text, case, keys, nb):
        for m in ("SLERP", "SQUAD"):
            lines = re.findall(rf"^{m}\s+knot (\d+): Hopf tangent angle", text, re.M)
            assert lines == [str(k) for k in knots_of(keys)], (m, lines)
        if len(keys) == 2:
            assert "SQUAD: no interior knot (two keys)" in text
        one_point = "The Hopf image of the whole motion is one point: "
        if case == "all about body y":
            # the Hopf map forgets rotation about the body y axis: the image stands still
            assert text.count("Hopf tangent angle undefined") == 2 * len(knots_of(keys))
            assert one_point + "the motion turns by 2.97 rad, about the body y axis only" in text
        elif case in ("near-identical poses", "poses 1e-9 deg apart"):
            assert one_point + "the poses are the same to within" in text
        else:
            assert one_point not in text
        labels = [
            t.get("text")
            for c in nb.cells
            for o in c.get("outputs", [])
            for t in o.get("data", {}).get(PLOTLY_MIME, {}).get("data", [])
            if t.get("name") == "key points"
        ]
        assert len(labels) == 3
        if case == "all about body y":  # one label for the keys' one image
            assert all(x == ["Q1, Q2 = K1, Q3 = K2, Q4"] for x in labels), labels
        elif case == "held pose":
            assert all(x == ["Q1", "Q2 = K1, Q3 = K2", "Q4"] for x in labels), labels
        # every key is named once, in order; keys with one image share a label
        images = qp.hopf(qp.Curve(keys, "squad").keys)
        distinct = sum(
            1
            for j, p in enumerate(images)
            if not any(np.linalg.norm(p - q) < 1e-6 for q in images[:j])
        )
        for x in labels:
            named = [int(n) for n in re.findall(r"Q(\d+)", ", ".join(x))]
            assert sorted(named) == list(range(1, len(keys) + 1)) and len(x) == distinct, x


class TestAngularVelocity(Battery):
    notebook = "05-angular-velocity.ipynb"
    figures = (
        "fig3a-slerp-angular-velocity-world.png",
        "fig3b-squad-angular-velocity-world.png",
        "fig3c-slerp-angular-velocity-body.png",
        "fig3d-squad-angular-velocity-body.png",
    )

    def expect(self, text, case, keys, nb):
        knots = knots_of(keys)
        assert f"{len(keys)} key poses, interior knots at u = {knots or 'none (two keys)'}" in text
        for method in ("SLERP", "SQUAD"):
            for frame in ("world", "body"):
                found = re.findall(rf"^{method} {frame:5s} knot (\d+):", text, re.M)
                assert found == [str(k) for k in knots]


class TestInterpolatorsCompared(Battery):
    notebook = "07-interpolators-compared.ipynb"
    figures = ("fig7a-paper-speed-acceleration.png", "fig7b-seam-speed-acceleration.png")

    def expect(self, text, case, keys, nb):
        assert "paper example: 3 keys" in text
        second = (
            "paper example (as given)" if case == "paper's keys as quaternions" else "your poses"
        )
        assert f"{second}: {len(keys)} keys" in text
        # a method refused for the second motion (and so for it with the hold) is named
        refused = ["log_bspline"] if case == "a half turn there and back" else []
        if refused:  # at the full turn's end, not at the half turn's tie (keys[2])
            assert "your poses: log_bspline is refused for these keys: keys[5] is" in text
        found = re.findall(
            r"^(your poses|with the hold): (\w+) is refused for these keys", text, re.M
        )
        assert found == [
            (motion, m) for motion in ("your poses", "with the hold") for m in refused
        ], found
        for m in qp.METHODS:
            # in the tables of the paper, the second motion and the hold
            assert len(re.findall(rf"^{m}\s", text, re.M)) >= (1 if m in refused else 3), m
        # the frame-invariance claim is withheld where consecutive keys are a half turn apart
        assert ("turn by half a turn" in text) == (
            case in ("half turns as quaternions", "a half turn there and back")
        )


class TestTimeAwareKeys(Battery):
    notebook = "08-time-aware-keys.ipynb"
    figures = ("fig8a-timed-keys-speed-acceleration.png",)

    def expect(self, text, case, keys, nb):
        n_knots = len(keys) - 2
        built = re.findall(r"^Knot smoothness of (\w+) ", text, re.M)
        refused = re.findall(r"^(\w+): cannot be built for these key times", text, re.M)
        assert sorted(built + refused) == sorted(["squad", "squad_timed", "spline", "c2"])
        # scipy's RotationSpline cannot be built at an interval ratio of 1000
        assert refused == (["spline"] if case == "intervals 1000 times apart" else [])
        for m in built:
            table = text.split(f"Knot smoothness of {m} ")[1].split("\n\n")[0]
            assert len(re.findall(r"^\s+\d+\s", table, re.M)) == n_knots, m
        assert ("plain SQUAD in real time" in text) == ("squad" in built)
        assert ("no key times given: one second per segment" in text) == (case == "twelve poses")


#: Poses that do not turn, for notebook 09: nothing to time.
STILL = ("near-identical poses", "poses 1e-9 deg apart")


class TestPathToMotion(Battery):
    notebook = "09-from-path-to-motion.ipynb"
    figures = ("fig9a-paper-timed-motions.png", "fig9b-seam-timed-motions.png")

    def expected_figures(self, case):
        # poses that do not turn: nothing to time, no figure of the second motion
        return self.figures[:1] if case in STILL else self.figures

    def expect(self, text, case, keys, nb):
        assert "limits: |omega| <= 1 rad/s, |alpha| <= 2 rad/s^2" in text
        second = (
            "paper example (as given)" if case == "paper's keys as quaternions" else "your poses"
        )
        assert f"paper example: 3 keys; {second}: {len(keys)} keys" in text
        methods = list(qp.METHODS)
        rows = re.findall(rf"^({'|'.join(methods)})\s+\d", text, re.M)
        not_timed = re.findall(rf"^({'|'.join(methods)}): not timed: (.*)$", text, re.M)
        if case in STILL:
            assert rows == methods  # the paper's example only
            assert [m for m, _ in not_timed] == methods
            assert all("does not turn" in why for _, why in not_timed)
        elif case == "a half turn there and back":  # the log spline refuses the keys
            assert rows == methods + methods[:-1]
            assert not_timed == [("log_bspline", not_timed[0][1])] and "-1" in not_timed[0][1]
        else:
            assert rows == methods + methods and not not_timed, not_timed
        # the paper's ranking is the same whatever the second motion; the second's names a
        # method that was timed, and those it cannot be told from within their accuracies
        assert "paper example, fastest path to execute: c2 (ties: none)" in text
        ranked = re.findall(
            rf"^{re.escape(second)}, fastest path to execute: (\w+) "
            r"\(ties: (.*)\)$",
            text,
            re.M,
        )
        if case in STILL:
            assert not ranked
        else:
            timed = [m for m in methods if m not in {n for n, _ in not_timed}]
            assert len(ranked) == 1 and ranked[0][0] in timed
            ties = [] if ranked[0][1] == "none" else ranked[0][1].split(", ")
            assert set(ties) <= set(timed) - {ranked[0][0]}


class TestToolPath(Battery):
    notebook = "11-tool-path.ipynb"
    figures = ("fig11a-tcp-paths.png", "fig11b-binding-limits.png")

    def expect(self, text, case, keys, nb):
        assert f"your tool path: {len(keys)} keys with positions in mm" in text
        methods = list(qp.METHODS)
        # a method that refuses the keys says so (scipy's spline on intervals 1000 times
        # apart, the log spline where the keys reach -1)
        refused = re.findall(rf"^({'|'.join(methods)}): not built: ", text, re.M)
        if case == "a half turn there and back":
            assert "log_bspline" in refused
        built = [m for m in methods if m not in refused]
        # the durations table: every method built is timed (the TCP always moves here), and
        # where the orientation does not turn its columns say so
        # (both, within: "< 0.01%" or "0.013%", then the orientation alone)
        rows = re.findall(
            rf"^({'|'.join(methods)})\s+\d+\.\d{{3}}\s+(?:< )?\S+%\s+(\S+)", text, re.M
        )
        assert [m for m, _ in rows][: len(built)] == built, rows
        if case in STILL:
            assert all(alone == "-" for _, alone in rows[: len(built)])
        assert "not timed" not in text
        assert "angular velocity      binds" in text


# ---- the warm kernel -------------------------------------------------------------------------

_PROBE = r"""
print("names:", sorted(k for k in globals() if not k.startswith("_") and k not in
                       ("In", "Out", "exit", "quit", "get_ipython", "open")))
import os, random, warnings
import matplotlib, matplotlib.pyplot as plt, numpy as np, plotly.io as pio
print("cwd:", os.path.basename(os.getcwd()))
print("print options:", np.get_printoptions()["precision"], np.array([1 / 3]))
print("random:", np.random.random(), random.random())
print("rc:", matplotlib.rcParams["lines.linewidth"], matplotlib.rcParams["figure.dpi"])
print("plotly:", pio.renderers.default, pio.templates.default)
print("figures open:", len(plt.get_fignums()))
print("warning filters:", len(warnings.filters))
warnings.warn("shown once per location")
print("execution count:", get_ipython().execution_count)
"""

_MUTATE = r"""
import os, warnings
import matplotlib, matplotlib.pyplot as plt, numpy as np, plotly.io as pio
LEFT_BEHIND = 1
os.chdir("..")
np.set_printoptions(precision=2)
np.random.seed(7); __import__("random").seed(7)
matplotlib.rcParams["lines.linewidth"] = 9.0
pio.renderers.default = "json"
plt.figure()
warnings.simplefilter("ignore")
"""


def _probe_notebook(tmp_path, *sources):
    from nbformat.v4 import new_code_cell, new_notebook

    nb = new_notebook(cells=[new_code_cell(s) for s in sources])
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3",
        "language": "python",
    }
    return nb


def _outputs(nb):
    """The outputs of each code cell, comparable between kernels: streams merged (their split
    depends on flush timing), the kernel's process id out of warning locations, the line of
    unseeded random numbers (a fresh kernel seeds from the OS) out."""
    nb, _ = CoalesceStreamsPreprocessor().preprocess(copy.deepcopy(nb), {})
    cells = []
    for c in nb.cells:
        if c.cell_type != "code":
            continue
        outs = []
        for o in c.get("outputs", []):
            o = {k: v for k, v in o.items() if k != "execution_count"}
            if "text" in o:
                text = re.sub(r"/tmp/ipykernel_\d+/", "/tmp/ipykernel_PID/", o["text"])
                o["text"] = re.sub(r"^random: .*\n", "", text, flags=re.M)
            outs.append(o)
        cells.append(outs)
    return cells


def test_warm_kernel_replaces_a_kernel_that_died(tmp_path):
    """A run that kills the kernel fails, named; the next run gets a new kernel (snapshot
    taken) instead of failing on the dead one, as every later run of the worker would."""

    def warm_run(nb, warm):
        return papermill.execute_notebook(
            copy.deepcopy(nb),
            None,
            engine_name=ENGINE,
            warm=warm,
            kernel_name="python3",
            progress_bar=False,
        )

    alive = _probe_notebook(
        tmp_path, "import numpy\nprint('alive', numpy.get_printoptions()['precision'])"
    )
    with WarmKernel(NOTEBOOKS) as warm:
        assert "alive 8" in printed(warm_run(alive, warm))
        with pytest.raises(Exception, match="(?i)dead|died"):
            warm_run(_probe_notebook(tmp_path, "import os\nos._exit(3)"), warm)
        assert "alive 8" in printed(warm_run(alive, warm))
        assert warm.starts == 2 and warm.runs == 3


def test_warm_kernel_does_not_leak(tmp_path):
    """A run in a warm kernel after others gives what a fresh kernel gives: first a probe of
    the state a notebook could leave behind (names, working directory, numpy's print options and
    random state, rcParams, plotly's renderer, open figures, warning filters and the record of
    warnings shown, the execution counter) after a notebook that changes all of it; then, in the
    same kernel (the battery's notebooks share one), notebook 04 on twelve poses, notebook 05 on
    a pose the package refuses (the failure names the notebook and the cell) and on the paper's
    keys, which must equal a fresh kernel's run output by output and figure file by figure
    file."""
    probe = _probe_notebook(tmp_path, _PROBE)
    mutate = _probe_notebook(tmp_path, _PROBE, _MUTATE)
    fresh = papermill.execute_notebook(
        copy.deepcopy(probe), None, kernel_name="python3", progress_bar=False, cwd=str(NOTEBOOKS)
    )
    nb05 = "05-angular-velocity.ipynb"
    a, b = "twelve poses", "paper's keys as quaternions"
    bad = parameters(nb05, "two poses", tmp_path / "bad")
    bad["POSES"] = _aa(((0, 0, 0), 30), ((0, 1, 0), 50))
    with WarmKernel(NOTEBOOKS) as warm:
        first = papermill.execute_notebook(
            copy.deepcopy(mutate),
            None,
            engine_name=ENGINE,
            warm=warm,
            kernel_name="python3",
            progress_bar=False,
        )
        again = papermill.execute_notebook(
            copy.deepcopy(probe),
            None,
            engine_name=ENGINE,
            warm=warm,
            kernel_name="python3",
            progress_bar=False,
        )
        nb04 = "04-sphere-curves.ipynb"
        run(nb04, parameters(nb04, a, tmp_path / "a"), warm)
        with pytest.raises(pytest.fail.Exception) as exc:
            run(nb05, bad, warm)
        warm_b = run(nb05, parameters(nb05, b, tmp_path / "b"), warm)
        assert warm.starts == 1 and warm.runs == 5
    assert _outputs(first)[0] == _outputs(fresh)[0]
    assert _outputs(again) == _outputs(fresh)
    text = printed(again)
    assert "names: []" in text and "cwd: notebooks" in text
    assert "shown once per location" in text  # the warning is shown again
    np.random.seed(7)  # the random state was reset, not seeded
    assert f"random: {np.random.random()}" not in text

    assert re.match(r"05-angular-velocity\.ipynb, cell 3: ValueError: .*axis", str(exc.value))
    fresh_b = run(nb05, parameters(nb05, b, tmp_path / "c"))
    assert [c.get("execution_count") for c in warm_b.cells] == [
        c.get("execution_count") for c in fresh_b.cells
    ]
    assert _outputs(warm_b) == _outputs(fresh_b)
    files = sorted(p.name for p in (tmp_path / "c").iterdir())
    assert files == sorted(p.name for p in (tmp_path / "b").iterdir()) and len(files) == 4
    for name in files:
        assert (tmp_path / "b" / name).read_bytes() == (tmp_path / "c" / name).read_bytes()


def test_the_checks_can_fail():
    """``problems`` finds a printed nan (not "nans" or "financial"), an error, stderr output,
    an empty line plot (a legend alone), a blank PNG and plotly figures without a curve; a
    grey PNG shown with a plotly figure that has a curve passes."""
    import matplotlib
    from nbformat.v4 import new_code_cell, new_output

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def png(draw):
        fig, ax = plt.subplots()
        draw(ax)
        buf = io.BytesIO()
        fig.savefig(buf, format="png")
        plt.close(fig)
        return base64.b64encode(buf.getvalue()).decode()

    line = png(lambda ax: ax.plot([0, 1, 2], [0, 1, 0], label="a"))
    legend_only = png(
        lambda ax: (ax.plot([], [], label="a"), ax.plot([], [], label="b"), ax.legend())
    )
    blank = png(lambda ax: ax.set_axis_off())
    sphere = {"type": "surface", "x": [[0.0, 1.0]], "y": [[0.0, 1.0]], "z": [[0.0, 1.0]]}
    curve = {
        "type": "scatter3d",
        "mode": "lines",
        "x": {
            "dtype": "f4",
            "bdata": base64.b64encode(np.array([0.5, 1.0], "f4").tobytes()).decode(),
        },
    }
    nan_curve = {"type": "scatter3d", "mode": "lines", "x": [None, None]}
    cell = new_code_cell("")
    cell.outputs = [
        new_output("stream", name="stdout", text="peak 1.0, jump NaN rad\n"),
        new_output("stream", name="stdout", text="no nans here, financial\n"),
        new_output("stream", name="stderr", text="RuntimeWarning: invalid value\n"),
        new_output("error", ename="ValueError", evalue="bad", traceback=[]),
        new_output("display_data", data={"image/png": line}),
        new_output("display_data", data={"image/png": legend_only}),
        new_output("display_data", data={"image/png": blank}),
        new_output(
            "display_data", data={PLOTLY_MIME: {"data": [sphere, curve]}, "image/png": legend_only}
        ),  # judged by the plotly
        new_output("display_data", data={PLOTLY_MIME: {"data": [sphere]}}),
        new_output("display_data", data={PLOTLY_MIME: {"data": [sphere, curve, nan_curve]}}),
    ]
    nb = nbformat.v4.new_notebook(cells=[cell])
    found = [f.split(": ", 1)[1] for f in problems(nb)]
    assert len(found) == 7, found
    assert found[0].startswith("prints nan") and "jump NaN" in found[0]
    assert found[1].startswith("stderr") and found[2].startswith("error output")
    assert found[3].startswith("an empty-looking PNG") and found[4].startswith("a blank PNG")
    assert found[5:] == ["a plotly figure without a curve"] * 2


def test_pixel_shares_equal_numpys():
    """The C-side counts of the PNG check are exactly the shares numpy gives on the pixel
    array, on every committed figure (line plots and sphere pictures)."""
    from PIL import Image

    pngs = sorted((ROOT / "figures").glob("*.png"))
    assert len(pngs) >= 10
    for path in pngs:
        data = path.read_bytes()
        a = np.asarray(Image.open(io.BytesIO(data)).convert("RGB")).astype(int)
        ink = float((np.abs(a - a[0, 0]).max(axis=-1) > 30).mean())
        colour = float(((a.max(axis=-1) - a.min(axis=-1)) > 60).mean())
        assert _ink_and_colour(data) == (ink, colour), path.name

"""The benchmark runs end to end on a small size, and its peer adapters compute what they say.

The benchmark's peers (numpy-quaternion, pytransform3d, InterpolatePy) are optional
(benchmarks/requirements.txt); the script runs without them, and the adapter tests below need
InterpolatePy.
"""

import doctest
import importlib
import sys
from pathlib import Path

import numpy as np
import pytest

import quatplan as qp
from quatplan.app import examples
from quatplan.app.paper import paper_key_poses

BENCH = Path(__file__).resolve().parents[1] / "benchmarks"
sys.path.insert(0, str(BENCH))
bench = importlib.import_module("bench_interpolation")
from quatplan.app import peers  # noqa: E402

SEAM = (qp.keys_from_axis_angles(examples.WELD_SEAM_POSES), examples.WELD_SEAM_TIMES)
EXAMPLES = {"paper": (paper_key_poses(), None), "seam": SEAM}


@pytest.mark.slow
def test_benchmark_runs_and_writes_every_quatplan_row(tmp_path, capsys):
    out = tmp_path / "interpolation.md"
    bench.main(
        [
            "--sizes",
            "2000",
            "--repeat",
            "1",
            "--no-trace-calls",
            "--build-keys",
            "50",
            "60",
            "--out",
            str(out),
        ]
    )
    text = out.read_text()
    assert text == capsys.readouterr().out
    lines = text.splitlines()
    assert lines[0].startswith("# python ") and f"quatplan {qp.__version__}" in lines[0]
    rows = [line.split(" | ") for line in lines if line.startswith("| ") and "---" not in line]
    assert rows[0][0] == "| row"
    quatplan_rows = {r[0][2:] for r in rows[1:] if r[2].startswith("quatplan")}
    for name in (
        "slerp, 2 keys",
        "interpolate squad, 50 keys",
        "angular velocity (body), spline, 50 keys",
        "angular velocity (world), squad, 50 keys",
        "values, c2, 50 keys",
        "angular velocity (body), c2, 50 keys",
        "build c2, 50 keys",
        "build spline, 60 keys",
        *(f"build {m}, 50 keys" for m in qp.METHODS),
    ):
        assert name in quatplan_rows
    assert any(name.startswith("time_optimal, c2 curve, 50 keys") for name in quatplan_rows)
    for r in rows[1:]:
        assert float(r[3]) > 0 and r[-1].endswith(" |")
        if r[2] == "quatplan":
            assert r[-1] == "1.00 |"
    assert "Targets (issue 20):" in lines
    assert any(line.startswith("- construction at 50, 60 keys") for line in lines)


@pytest.mark.slow
def test_timing_benchmark_runs_and_writes_every_method_beside_toppra(tmp_path, capsys):
    bench_timing = importlib.import_module("bench_timing")
    out = tmp_path / "timing.md"
    bench_timing.main(["--repeat", "1", "--quick", "--out", str(out)])
    text = out.read_text()
    assert text + "\n" == capsys.readouterr().out  # printed, and written
    rows = [line.split(" | ") for line in text.splitlines()[3:]]
    assert [r[1] for r in rows] == [*qp.METHODS, "toppra's own call at 401 and 1000 grid points"]
    for r in rows[:-1]:
        ours, points, peer, ratio = float(r[2]), int(r[3].replace(",", "")), float(r[6]), r[7]
        assert ours > 0 and points > 2 and peer > 0
        assert abs(float(ratio.rstrip(" |")) - ours / peer) <= 0.01 + 0.06 * ours / peer


def test_rotation_gap_resolves_small_angles():
    a = qp.from_axis_angle([0.0, 0.0, 1.0], np.array([0.3, 1.0]))
    b = qp.multiply(a, qp.from_axis_angle([1.0, 0.0, 0.0], np.array([1e-9, 2e-9])))
    assert bench.rotation_gap(a, -b) == pytest.approx(2e-9, rel=1e-6)


def test_scipy_reference_is_quatplans_spline():
    keys = bench.make_keys(50)
    u = np.linspace(0.0, 49.0, 5001)
    sp = peers.scipy_rotation_spline(keys, max_iter=100)
    curve = qp.Curve(keys, "spline")
    assert bench.rotation_gap(peers.scipy_quaternions(sp(u)), curve(u)) < 1e-12
    np.testing.assert_allclose(sp(u, 1), curve(u, 1, frame="body"), atol=1e-11)


# ---- InterpolatePy ---------------------------------------------------------------------------

needs_interpolatepy = pytest.mark.skipif(
    not peers.HAS_INTERPOLATEPY,
    reason="InterpolatePy is a benchmark peer (pip install -r benchmarks/requirements.txt)",
)


@needs_interpolatepy
@pytest.mark.parametrize("example", sorted(EXAMPLES))
def test_squad_c2_passes_through_and_stops_at_every_key(example):
    keys, times = EXAMPLES[example]
    curve = peers.interpolatepy_squad_c2(keys, times)
    at_keys = curve.quaternions(curve.times)
    assert at_keys.shape == (len(keys), 4)
    assert bench.rotation_gap(at_keys, qp.hemisphere_consistent(keys)) < 1e-12
    speed_at_keys = np.linalg.norm(curve.angular_velocity(curve.times), axis=1)
    mid = 0.5 * (curve.times[1:] + curve.times[:-1])
    speed_mid = np.linalg.norm(curve.angular_velocity(mid), axis=1)
    assert np.all(speed_at_keys < 1e-8 * speed_mid.max())
    assert np.all(speed_mid > 0.05 * speed_mid.max())


@needs_interpolatepy
@pytest.mark.parametrize("example", sorted(EXAMPLES))
def test_squad_c2_velocity_is_world_frame(example):
    keys, times = EXAMPLES[example]
    curve = peers.interpolatepy_squad_c2(keys, times)
    lo, hi = curve.domain
    t = np.linspace(lo + 0.01, hi - 0.01, 401)
    step = 1e-5
    dq = (curve.quaternions(t + step) - curve.quaternions(t - step)) / (2 * step)
    q = curve.quaternions(t)
    world = 2.0 * qp.multiply(dq, qp.conjugate(q))[:, 1:]
    body = 2.0 * qp.multiply(qp.conjugate(q), dq)[:, 1:]
    np.testing.assert_allclose(curve.angular_velocity(t), world, atol=1e-5)
    np.testing.assert_allclose(curve.angular_velocity(t, frame="body"), body, atol=1e-5)


@needs_interpolatepy
@pytest.mark.parametrize("example", sorted(EXAMPLES))
def test_log_quaternion_is_quatplans_log_bspline(example):
    keys, times = EXAMPLES[example]
    curve = peers.interpolatepy_log_quaternion(keys, times)
    ours = qp.Curve(keys, "log_bspline", times=times)
    t = np.linspace(*curve.domain, 301)
    assert curve.quaternions(t).shape == (301, 4)
    assert bench.rotation_gap(curve.quaternions(t), ours(t)) < 1e-12
    # it passes through the keys without stopping (natural ends: the end velocity is free)
    assert bench.rotation_gap(curve.quaternions(curve.times), ours.keys) < 1e-12
    w = curve.angular_velocity(curve.times[::3])
    np.testing.assert_allclose(w, ours(curve.times[::3], 1), atol=1e-10)
    assert np.all(np.linalg.norm(w, axis=1) > 1e-3)


@needs_interpolatepy
def test_peers_docstring_examples_run():
    result = doctest.testmod(peers, raise_on_error=False)
    assert result.attempted >= 5 and result.failed == 0


def test_peer_inputs_are_refused_by_name():
    with pytest.raises(ValueError, match="keys"):
        peers.scipy_rotation_spline(np.ones((3, 3)))
    with pytest.raises(ValueError, match="times"):
        peers.scipy_rotation_spline(paper_key_poses(), [0.0, 2.0, 1.0])

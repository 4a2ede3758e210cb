"""``check --samples`` in the input's own pose format (issue 18): every format is written and
read back by quatplan.read_poses (and once by ``python -m quatplan check``) to the same poses,
positions and times."""

import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from support import ROOT, diverse_keys

import quatplan as qp
from quatplan.app import check_page as cp
from quatplan.poses_io import POSE_FORMATS

AMBIGUOUS = ("rotvec", "staubli")  # rx,ry,rz: read back with format=
RATE = 8.0


def stub_analysis(n_rows):
    """An analysis whose time base is the key times 0 to (n_rows - 1) / RATE s: the samples
    are then n_rows rows, one at each k / RATE."""
    keys = qp.keys_from_format([[0, 0, 0], [0, 0, 30]], "kuka")
    return cp.analyse_poses(keys, ["slerp"], times=[0.0, (n_rows - 1) / RATE])


def stub_source(q, p=None):
    """A known trajectory: at the sample time k / RATE the pose q[k] (and position p[k])."""

    def at(table):
        return lambda t, order: table[np.rint(np.asarray(t) * RATE).astype(int)]

    return cp.SampleSource(at(q), None if p is None else at(p))


def positions_for(rng, n):
    """Positions over many magnitudes, signs and exact zeros."""
    p = rng.normal(size=(n, 3)) * 10.0 ** rng.integers(-4, 5, size=(n, 3))
    p[::7, 1] = 0.0
    return p


def write_and_read(tmp_path, fmt, q, p=None, block=65536, length_unit="mm"):
    a = stub_analysis(len(q))
    if p is not None:
        a = cp.CheckAnalysis(
            **{**a.__dict__, "positions": np.zeros((2, 3)), "length_unit": length_unit}
        )
    path = tmp_path / f"{fmt}.csv"
    rows = cp.write_samples(
        path, a, "slerp", RATE, format=fmt, source=stub_source(q, p), block=block
    )
    assert rows == len(q)
    header = path.read_text(encoding="utf-8").splitlines()[0]
    assert header == ",".join(cp.sample_columns(fmt, p is not None))
    return qp.read_poses(path, format=fmt if fmt in AMBIGUOUS else None, length_unit=length_unit)


def assert_same_poses(read, q, p, fmt):
    assert read.format == fmt
    assert qp.rotation_angle(read.keys, q).max() < 1e-9
    np.testing.assert_array_equal(read.times, np.arange(len(q)) / RATE)
    assert read.time_column == "t_s" and read.time_unit == "s"
    if p is None:
        assert read.positions is None
    else:
        np.testing.assert_allclose(read.positions, p, rtol=1e-9, atol=0)


@pytest.mark.parametrize("fmt", list(POSE_FORMATS))
def test_every_format_reads_back_to_the_same_poses_and_times(tmp_path, rng, fmt):
    # random orientations, near-identity, 180-degree turns, at and near every gimbal lock
    q = diverse_keys(rng)
    read = write_and_read(tmp_path, fmt, q, block=97)  # several blocks
    assert_same_poses(read, q, None, fmt)


@pytest.mark.parametrize("fmt", list(POSE_FORMATS))
def test_every_format_with_positions_reads_back(tmp_path, rng, fmt):
    q = diverse_keys(rng)
    p = positions_for(rng, len(q))
    read = write_and_read(tmp_path, fmt, q, p)
    assert_same_poses(read, q, p, fmt)
    assert read.length_unit == "mm"


def test_the_headers_are_the_formats_documented_columns():
    assert cp.sample_columns("kuka", True) == ("t_s", "X", "Y", "Z", "A", "B", "C")
    assert cp.sample_columns("kuka") == ("t_s", "A", "B", "C")
    assert cp.sample_columns("abb", True) == ("t_s", "x", "y", "z", "q1", "q2", "q3", "q4")
    assert cp.sample_columns("rotvec", True) == ("t_s", "x", "y", "z", "rx", "ry", "rz")
    assert cp.sample_columns("fanuc", True) == ("t_s", "X", "Y", "Z", "W", "P", "R")
    # w,x,y,z cannot sit beside a position: qw,qx,qy,qz does
    assert cp.sample_columns("quaternion") == ("t_s", "w", "x", "y", "z")
    assert cp.sample_columns("quaternion", True) == ("t_s", "x", "y", "z", "qw", "qx", "qy", "qz")
    assert cp.sample_columns("rates") == cp.SAMPLE_COLUMNS
    assert cp.sample_columns("rates", True, "deg", "m") == (
        "t_s",
        "w",
        "x",
        "y",
        "z",
        "wx_deg_s",
        "wy_deg_s",
        "wz_deg_s",
        "ax_deg_s2",
        "ay_deg_s2",
        "az_deg_s2",
        "x_m",
        "y_m",
        "z_m",
        "vx_m_s",
        "vy_m_s",
        "vz_m_s",
        "ax_m_s2",
        "ay_m_s2",
        "az_m_s2",
    )


_quaternion = hnp.arrays(np.float64, 4, elements=st.floats(-1, 1, allow_nan=False)).filter(
    lambda v: np.linalg.norm(v) > 1e-3
)


@settings(max_examples=25)
@given(
    st.sampled_from(list(POSE_FORMATS)),
    st.lists(_quaternion, min_size=2, max_size=12),
    st.lists(st.floats(-1e5, 1e5, allow_nan=False, allow_infinity=False), min_size=36, max_size=36),
)
def test_hypothesis_orientations_and_positions_read_back(tmp_path_factory, fmt, raw, xyz):
    q = np.array(raw) / np.linalg.norm(raw, axis=1, keepdims=True)
    p = np.array(xyz).reshape(12, 3)[: len(q)]
    read = write_and_read(tmp_path_factory.mktemp("h"), fmt, q, p, length_unit="m")
    assert_same_poses(read, q, p, fmt)


SEAM = qp.read_poses(ROOT / "examples" / "weld-seam.csv")


@pytest.mark.parametrize("fmt", ["quaternion", "abb"])
def test_quaternion_samples_keep_the_motions_continuous_sign(tmp_path, fmt):
    a = cp.analyse_poses(SEAM.keys, ["c2"], times=SEAM.times)
    path = tmp_path / "s.csv"
    cp.write_samples(path, a, "c2", 50.0, format=fmt, block=7)  # across block boundaries
    read = qp.read_poses(path)
    curve = a.methods["c2"].curve
    # as the motion gives them, not made canonical: the same signs as the curve
    np.testing.assert_allclose(read.keys, curve(read.times), rtol=0, atol=1e-11)
    assert np.all(np.einsum("ij,ij->i", read.keys[:-1], read.keys[1:]) > 0)


def test_rates_with_positions_put_them_last(tmp_path, rng):
    q = diverse_keys(rng)[:40]
    p = positions_for(rng, 40)
    a = stub_analysis(40)
    a = cp.CheckAnalysis(**{**a.__dict__, "positions": np.zeros((2, 3)), "length_unit": "m"})
    w = rng.normal(size=(40, 3))
    table = {0: q, 1: w, 2: 2 * w}
    linear = {0: p, 1: 3 * p, 2: 5 * p}
    src = cp.SampleSource(
        lambda t, order: table[order][np.rint(t * RATE).astype(int)],
        lambda t, order: linear[order][np.rint(t * RATE).astype(int)],
    )
    path = tmp_path / "r.csv"
    cp.write_samples(path, a, "slerp", RATE, format="rates", angle_unit="deg", source=src)
    lines = path.read_text().splitlines()
    assert lines[0].split(",") == list(cp.sample_columns("rates", True, "deg", "m"))
    data = np.loadtxt(lines[1:], delimiter=",")
    np.testing.assert_allclose(data[:, 1:5], q, rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(data[:, 5:8], np.degrees(w), rtol=1e-11)
    np.testing.assert_allclose(data[:, 8:11], np.degrees(2 * w), rtol=1e-11)
    np.testing.assert_allclose(data[:, 11:14], p, rtol=1e-11)
    # then the linear velocity and acceleration, in the positions' unit (not converted)
    np.testing.assert_allclose(data[:, 14:17], 3 * p, rtol=1e-11)
    np.testing.assert_allclose(data[:, 17:], 5 * p, rtol=1e-11)


def test_a_bad_samples_format_is_refused_and_nothing_written(tmp_path):
    a = stub_analysis(3)
    with pytest.raises(ValueError, match="format"):
        cp.write_samples(tmp_path / "s.csv", a, "slerp", RATE, format="euler")
    with pytest.raises(ValueError, match="angle_unit"):
        cp.write_samples(tmp_path / "s.csv", a, "slerp", RATE, angle_unit="grad")
    assert list(tmp_path.iterdir()) == []


def test_a_failing_source_leaves_no_file(tmp_path):
    def broken(t, order):
        raise RuntimeError("the motion failed mid-way")

    a = stub_analysis(300)
    with pytest.raises(RuntimeError, match="mid-way"):
        cp.write_samples(
            tmp_path / "s.csv",
            a,
            "slerp",
            RATE,
            format="kuka",
            block=10,
            source=cp.SampleSource(broken),
        )
    assert list(tmp_path.iterdir()) == []


def run_check(*argv, cwd):
    proc = subprocess.run(
        [sys.executable, "-m", "quatplan", "check", *map(str, argv)],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


@pytest.mark.parametrize("fmt", ["kuka", "staubli"])
def test_samples_read_back_by_check_itself(tmp_path, fmt):
    # python -m quatplan check on the file's own samples: SLERP through the sampled poses,
    # sampled on the same times, gives the same poses again (to 12 digits)
    src = ROOT / "examples" / "formats" / f"{fmt}.csv"
    first, again = tmp_path / "first.csv", tmp_path / "again.csv"
    out = run_check(
        src,
        "--method",
        "c2",
        "--seconds-per-segment",
        "1",
        "--out",
        tmp_path / "a.html",
        "--samples",
        first,
        "--rate",
        "20",
        *(["--format", fmt] if fmt in AMBIGUOUS else []),
        cwd=tmp_path,
    )
    assert f"wrote {first}: 41 samples of c2 at 20 Hz" in out and f"format {fmt}" in out
    assert "; positions in mm)" in out
    poses = qp.read_poses(first, format=fmt if fmt in AMBIGUOUS else None)
    assert poses.format == fmt and len(poses) == 41 and poses.length_unit == "mm"
    original = qp.read_poses(src, format=fmt if fmt in AMBIGUOUS else None)
    # the c2 tool path through the file's poses, on 1 s per segment
    path = qp.ToolPath(original.positions, original.keys, "c2", np.arange(3.0))
    assert qp.rotation_angle(poses.keys, path.orientation(poses.times)).max() < 1e-9
    np.testing.assert_allclose(poses.positions, path.position(poses.times), rtol=1e-9)
    np.testing.assert_array_equal(poses.positions[::20], original.positions)  # the keys
    out = run_check(
        first,
        "--method",
        "slerp",
        "--out",
        tmp_path / "b.html",
        "--samples",
        again,
        "--rate",
        "20",
        *(["--format", fmt] if fmt in AMBIGUOUS else []),
        cwd=tmp_path,
    )
    assert f"41 key poses ({fmt}) from {first}, at times 0 to 2 s (column t_s)" in out
    back = qp.read_poses(again, format=fmt if fmt in AMBIGUOUS else None)
    np.testing.assert_array_equal(back.times, poses.times)
    assert qp.rotation_angle(back.keys, poses.keys).max() < 1e-9
    np.testing.assert_allclose(back.positions, poses.positions, rtol=1e-9)


KUKA = qp.read_poses(ROOT / "examples" / "formats" / "kuka.csv")


@pytest.mark.parametrize("method", list(qp.METHODS))
def test_positions_between_the_keys_are_the_methods_tool_path(tmp_path, method):
    a = cp.analyse_poses(
        KUKA.keys, [method], times=[0.0, 1.0, 2.5], positions=KUKA.positions, length_unit="mm"
    )
    source = cp.sample_source(a, method)
    assert source.position is not None and source.note == ""
    path = qp.ToolPath(KUKA.positions, KUKA.keys, method, [0.0, 1.0, 2.5])
    t = np.linspace(0, 2.5, 51)
    q, p = source(t)
    np.testing.assert_allclose(p, path.position(t), rtol=0, atol=1e-12)
    np.testing.assert_allclose(q, a.methods[method].curve(t), rtol=0, atol=0)
    np.testing.assert_array_equal(source([0.0, 1.0, 2.5])[1], KUKA.positions)
    path_csv = tmp_path / "s.csv"
    cp.write_samples(path_csv, a, method, 10.0, format="kuka")
    read = qp.read_poses(path_csv)
    np.testing.assert_allclose(read.positions, path.position(read.times), rtol=1e-9)


def test_a_timed_motion_without_positions_says_so(tmp_path):
    a = cp.analyse_poses(
        KUKA.keys, ["c2"], omega_max=1.0, alpha_max=2.0, positions=KUKA.positions, length_unit="mm"
    )
    source = cp.sample_source(a, "c2")
    assert source.position is None
    assert source.note == (
        "the time-optimal motion times the orientation alone (no --v-max "
        "and --a-max), so it has no positions"
    )
    cp.write_samples(tmp_path / "s.csv", a, "c2", 10.0, format="kuka", source=source)
    read = qp.read_poses(tmp_path / "s.csv")
    assert read.positions is None and read.times[-1] == pytest.approx(
        a.methods["c2"].timing.duration, abs=0.1
    )

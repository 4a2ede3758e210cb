"""Pose file formats (quatplan.poses_io): conversions, header detection, refusals, fuzzing."""

import codecs
import math
import os
import tempfile
import tracemalloc

import numpy as np
import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation
from support import ROOT, diverse_keys

import quatplan as qp
from quatplan import poses_io
from quatplan.app.paper import paper_key_poses
from quatplan.testing import assert_same_rotation, random_unit_quaternions

FORMATS_DIR = ROOT / "examples" / "formats"
ALL_FORMATS = ("quaternion", "abb", "axis-angle", "rotvec", "kuka", "fanuc", "staubli", "rpy")


def write(tmp_path, text, name="poses.csv"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def csv_text(header, rows):
    return (
        ",".join(header) + "\n" + "".join(",".join(repr(float(v)) for v in r) + "\n" for r in rows)
    )


# ---- independent constructions: hand-written matrices acting on column vectors --------------


def Rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def Ry(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def Rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def matrix_of(q):
    """R with R v = q v q*, column by column, from quatplan's own eq. (7) (not scipy)."""
    return np.stack([qp.rotate(q, e) for e in np.eye(3)], axis=-1)


def independent_matrix(fmt, row):
    """The documented convention of each format, written out as a matrix product."""
    d = np.radians
    if fmt == "kuka":
        a, b, c = d(row)
        return Rz(a) @ Ry(b) @ Rx(c)
    if fmt == "fanuc":
        w, p, r = d(row)
        return Rz(r) @ Ry(p) @ Rx(w)
    if fmt == "staubli":
        rx, ry, rz = d(row)
        return Rx(rx) @ Ry(ry) @ Rz(rz)
    if fmt == "rpy":
        roll, pitch, yaw = row
        return Rz(yaw) @ Ry(pitch) @ Rx(roll)
    if fmt == "rotvec":
        v = np.asarray(row, float)
        angle = np.linalg.norm(v)
        k = v / angle
        K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
        return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K  # Rodrigues
    if fmt == "axis-angle":
        axis = np.asarray(row[:3], float)
        return independent_matrix("rotvec", axis / np.linalg.norm(axis) * d(row[3]))
    raise AssertionError(fmt)


def scipy_single_axis(fmt, row):
    """The same convention as a composition of scipy single-axis rotations (p * q: q first)."""

    def rot(axis, angle, degrees):
        v = np.zeros(3)
        v["xyz".index(axis)] = np.radians(angle) if degrees else angle
        return Rotation.from_rotvec(v)

    if fmt == "kuka":
        return rot("z", row[0], True) * rot("y", row[1], True) * rot("x", row[2], True)
    if fmt == "fanuc":
        return rot("z", row[2], True) * rot("y", row[1], True) * rot("x", row[0], True)
    if fmt == "staubli":
        return rot("x", row[0], True) * rot("y", row[1], True) * rot("z", row[2], True)
    if fmt == "rpy":
        return rot("z", row[2], False) * rot("y", row[1], False) * rot("x", row[0], False)
    raise AssertionError(fmt)


EULER = {
    "kuka": ("ZYX", True),
    "fanuc": ("xyz", True),
    "staubli": ("XYZ", True),
    "rpy": ("xyz", False),
}


def random_rows(rng, fmt, n):
    """Random rows of a format's columns; for the Euler formats a fifth of them at gimbal lock
    (middle angle exactly +-90 deg) and a fifth within 1e-7 of it."""
    if fmt in EULER:
        half = 180.0 if EULER[fmt][1] else np.pi
        rows = rng.uniform(-half, half, size=(n, 3))
        rows[:, 1] /= 2
        kind = rng.integers(0, 5, n)
        sign = np.where(rng.random(n) < 0.5, -1.0, 1.0)
        rows[kind == 0, 1] = sign[kind == 0] * half / 2
        near = kind == 1
        rows[near, 1] = sign[near] * half / 2 + rng.normal(scale=1e-7, size=near.sum())
        return rows
    if fmt == "rotvec":
        return rng.normal(size=(n, 3)) * rng.uniform(0.1, 3, size=(n, 1))
    if fmt == "axis-angle":
        return np.column_stack([rng.normal(size=(n, 3)) * 5, rng.uniform(-720, 720, n)])
    return random_unit_quaternions(rng, n)  # quaternion and abb: w, x, y, z


@pytest.mark.parametrize("fmt", ["kuka", "fanuc", "staubli", "rpy", "rotvec", "axis-angle"])
def test_each_format_matches_its_written_out_convention(rng, fmt):
    rows = random_rows(rng, fmt, 200)
    keys = qp.keys_from_format(rows, fmt)
    np.testing.assert_allclose(np.linalg.norm(keys, axis=1), 1, atol=1e-14)
    got = matrix_of(keys)
    for row, m in zip(rows, got, strict=True):
        np.testing.assert_allclose(m, independent_matrix(fmt, row), atol=1e-12)


@pytest.mark.parametrize("fmt", ["kuka", "fanuc", "staubli", "rpy"])
def test_euler_formats_equal_compositions_of_scipy_single_axis_rotations(rng, fmt):
    rows = random_rows(rng, fmt, 100)
    keys = qp.keys_from_format(rows, fmt)
    for row, q in zip(rows, keys, strict=True):
        expected = scipy_single_axis(fmt, row).as_quat(scalar_first=True)
        assert_same_rotation(q, expected, atol=1e-12)


@pytest.mark.parametrize("fmt", ALL_FORMATS)
def test_round_trip_with_scipy_through_a_file(tmp_path, rng, fmt):
    """Random rotations -> scipy's representation in the format -> CSV -> read_poses."""
    rot = Rotation.random(300, rng=rng)
    q = rot.as_quat(scalar_first=True)
    if fmt in EULER:
        seq, deg = EULER[fmt]
        values = rot.as_euler(seq, degrees=deg)
        # the first 60 at (30) and within 1e-6 of (30) gimbal lock, middle angle +-90 deg
        half = 90.0 if deg else np.pi / 2
        values[:60, 1] = np.where(np.arange(60) % 2, half, -half)
        values[30:60, 1] += rng.normal(scale=1e-6, size=30)
        q[:60] = Rotation.from_euler(seq, values[:60], degrees=deg).as_quat(scalar_first=True)
    elif fmt == "rotvec":
        values = rot.as_rotvec()
    elif fmt == "axis-angle":
        rv = rot.as_rotvec()
        ang = np.linalg.norm(rv, axis=1)
        values = np.column_stack(
            [rv / ang[:, None] * rng.uniform(0.5, 9, (300, 1)), np.degrees(ang)]
        )
    else:
        values = q
    header = poses_io._FORMATS[fmt].columns
    p = tmp_path / f"{fmt}.csv"
    p.write_text(csv_text(header, values), encoding="utf-8")
    poses = qp.read_poses(p, format=fmt)
    assert poses.format == fmt and poses.keys.shape == (300, 4)
    assert_same_rotation(poses.keys, q, atol=1e-12)
    np.testing.assert_array_equal(poses.lines, np.arange(2, 302))


KNOWN = [
    # KUKA A = 90, B = 0, C = 0 is 90 deg about z (brief); C alone is about x, B about y.
    ("kuka", [90, 0, 0], [np.sqrt(0.5), 0, 0, np.sqrt(0.5)]),
    ("kuka", [0, 0, 90], [np.sqrt(0.5), np.sqrt(0.5), 0, 0]),
    ("kuka", [0, 90, 0], [np.sqrt(0.5), 0, np.sqrt(0.5), 0]),
    ("fanuc", [90, 0, 0], [np.sqrt(0.5), np.sqrt(0.5), 0, 0]),  # W about x
    ("fanuc", [0, 0, 90], [np.sqrt(0.5), 0, 0, np.sqrt(0.5)]),  # R about z
    ("staubli", [0, 0, 90], [np.sqrt(0.5), 0, 0, np.sqrt(0.5)]),
    # ROS tf2: setRPY(0, 0, pi/2) is (x, y, z, w) = (0, 0, 0.7071, 0.7071)
    ("rpy", [0, 0, np.pi / 2], [np.sqrt(0.5), 0, 0, np.sqrt(0.5)]),
    # Universal Robots: p[..., 0, 3.1416, 0] is 180 deg about y
    ("rotvec", [0, np.pi, 0], [0, 0, 1, 0]),
    ("abb", [0.70711, 0, 0, 0.70711], [np.sqrt(0.5), 0, 0, np.sqrt(0.5)]),
    ("axis-angle", [0, 0, 7, 90], [np.sqrt(0.5), 0, 0, np.sqrt(0.5)]),
]


@pytest.mark.parametrize("fmt, row, expected", KNOWN)
def test_known_values(fmt, row, expected):
    assert_same_rotation(qp.keys_from_format(row, fmt, normalize=True), expected, atol=1e-5)


def test_staubli_order_is_x_then_rotated_y():
    # Rx(90) Ry(90): the second rotation is about the rotated y axis (intrinsic X-Y'-Z'').
    q = qp.keys_from_format([90, 90, 0], "staubli")
    np.testing.assert_allclose(matrix_of(q), Rx(np.pi / 2) @ Ry(np.pi / 2), atol=1e-15)
    # ... which is not Ry(90) Rx(90), the other order
    assert not np.allclose(matrix_of(q), Ry(np.pi / 2) @ Rx(np.pi / 2), atol=1e-3)


def documented_zyx_quaternion(a, b, c):
    """Roboception's documented KUKA-ABC (and, with R, P, W, FANUC-WPR) to quaternion formulas
    (doc.rc-visard.com, pose_format_kuka / pose_format_fanuc), returned as (w, x, y, z)."""
    a, b, c = np.radians([a, b, c]) / 2
    x = np.cos(a) * np.cos(b) * np.sin(c) - np.sin(a) * np.sin(b) * np.cos(c)
    y = np.cos(a) * np.sin(b) * np.cos(c) + np.sin(a) * np.cos(b) * np.sin(c)
    z = np.sin(a) * np.cos(b) * np.cos(c) - np.cos(a) * np.sin(b) * np.sin(c)
    w = np.cos(a) * np.cos(b) * np.cos(c) + np.sin(a) * np.sin(b) * np.sin(c)
    return np.array([w, x, y, z])


def test_kuka_and_fanuc_match_the_documented_closed_form(rng):
    for _ in range(50):
        a, b, c = rng.uniform(-180, 180, 3)
        assert_same_rotation(
            qp.keys_from_format([a, b, c], "kuka"), documented_zyx_quaternion(a, b, c), atol=1e-14
        )
        # FANUC W, P, R: the same formula with (R, P, W) in the roles of (A, B, C)
        assert_same_rotation(
            qp.keys_from_format([c, b, a], "fanuc"), documented_zyx_quaternion(a, b, c), atol=1e-14
        )


@pytest.mark.parametrize("fmt", ALL_FORMATS)
def test_example_file_of_each_format_gives_the_paper_keys(fmt):
    path = FORMATS_DIR / f"{fmt}.csv"
    ambiguous = fmt in ("rotvec", "staubli")  # rx,ry,rz: the file must name its format
    poses = qp.read_poses(path, format=fmt if ambiguous else None)
    assert poses.format == fmt and len(poses) == 3
    assert_same_rotation(poses.keys, paper_key_poses(), atol=1e-9)
    if ambiguous:
        with pytest.raises(qp.PosesError, match=r"fits 2 formats: rotvec .* and staubli"):
            qp.read_poses(path)


# ---- header detection ---------------------------------------------------------------------


def test_every_canonical_header_is_detected(tmp_path, rng):
    for fmt in ALL_FORMATS:
        if fmt in ("rotvec", "staubli"):
            continue
        spec = poses_io._FORMATS[fmt]
        for cols in [c for c, _ in spec.variants()]:
            rows = random_rows(rng, fmt, 3)
            p = write(tmp_path, csv_text(cols, rows))
            poses = qp.read_poses(p)
            assert poses.format == fmt, cols
            assert_same_rotation(poses.keys, qp.keys_from_format(rows, fmt), atol=1e-15)


@pytest.mark.parametrize("fmt", ALL_FORMATS)
def test_shuffled_upper_case_spaced_headers_with_time_and_position(tmp_path, rng, fmt):
    cols = list(poses_io._FORMATS[fmt].columns)
    rows = random_rows(rng, fmt, 4)
    extra_names = ["time"] + (["x", "y", "z"] if fmt != "quaternion" else [])
    names = cols + extra_names
    extra = np.column_stack(
        [np.arange(4.0) * 0.5] + ([rng.normal(size=(4, 3)) * 100] if fmt != "quaternion" else [])
    )
    table = np.column_stack([rows, extra])
    order = rng.permutation(len(names))
    header = [f"  {names[j].upper()} " for j in order]
    p = write(tmp_path, csv_text(header, table[:, order]))
    given_format = fmt if fmt in ("rotvec", "staubli") else None
    poses = qp.read_poses(p, format=given_format)
    assert poses.format == fmt
    assert_same_rotation(poses.keys, qp.keys_from_format(rows, fmt), atol=1e-15)
    np.testing.assert_array_equal(poses.times, np.arange(4.0) * 0.5)


def test_ros_order_x_y_z_w_is_a_quaternion(tmp_path):
    p = write(tmp_path, "x,y,z,w\n0,0,0.7071067811865476,0.7071067811865476\n0,0,0,1\n")
    poses = qp.read_poses(p)
    assert poses.format == "quaternion"
    np.testing.assert_allclose(poses.keys[0], [np.sqrt(0.5), 0, 0, np.sqrt(0.5)])


@pytest.mark.parametrize(
    "header, fmt",
    [
        ("w,x,y,z", "quaternion"),
        ("w,p,r", "fanuc"),
        ("x,y,z,w,p,r", "fanuc"),
        ("W,P,R,time", "fanuc"),
        ("x,y,z,a,b,c", "kuka"),
        ("a,b,c,x", "kuka"),
        ("x,y,z,qw,qx,qy,qz", "quaternion"),
        ("time,x,y,z,w", "quaternion"),
        ("x,y,z,q1,q2,q3,q4", "abb"),
        ("roll,pitch,yaw,x,y,z", "rpy"),
    ],
)
def test_w_is_fanuc_or_quaternion_by_its_neighbours(tmp_path, header, fmt):
    n = len(header.split(","))
    rows = ",".join(["1"] * n) + "\n" + ",".join(str(v) for v in range(2, n + 2))
    p = write(tmp_path, header + "\n" + rows + "\n")
    assert qp.read_poses(p, normalize=True).format == fmt


@pytest.mark.parametrize(
    "header, message",
    [
        (
            "rx,ry,rz",
            r"line 1: the header rx,ry,rz fits 2 formats: rotvec \(rx,ry,rz in radians"
            r".*\) and staubli \(rx,ry,rz in degrees.*pass --format rotvec or --format "
            r"staubli",
        ),
        ("x,y,z,rx,ry,rz,time", r"line 1: the header x,y,z,rx,ry,rz,time fits 2 formats"),
        (
            "w,x,y",
            r"line 1: the header w,x,y fits no pose format\. Closest: quaternion \(missing "
            r"column\(s\) z\)",
        ),
        ("axis_x,axis_y,angle_deg", r"Closest: axis-angle \(missing column\(s\) axis_z\)"),
        (
            "w,x,y,z,label",
            r"Closest: quaternion \(column\(s\) label not in it \(pass --format "
            r"quaternion to ignore them\)\)",
        ),
        (
            "foo,bar",
            r"line 1: the header foo,bar fits no pose format\. The formats \(columns in "
            r"any order.*\n  quaternion: w,x,y,z \(or qw,qx,qy,qz\).*\n  abb: q1,q2,q3,q4",
        ),
        ("w;x;y;z", r"single cell: cells must be separated by commas"),
        ("x,y,z", r"fits no pose format\. Closest: quaternion \(missing column\(s\) w\)"),
    ],
)
def test_ambiguous_and_unknown_headers_list_candidates(tmp_path, header, message):
    n = len(header.split(","))
    p = write(tmp_path, header + "\n" + ",".join(["1"] * n) + "\n" + ",".join(["2"] * n) + "\n")
    with pytest.raises(qp.PosesError, match=message):
        qp.read_poses(p)


def test_no_fit_lists_every_format_with_its_columns(tmp_path):
    p = write(tmp_path, "foo,bar\n1,2\n3,4\n")
    with pytest.raises(qp.PosesError) as info:
        qp.read_poses(p)
    for name, text in qp.POSE_FORMATS.items():
        assert f"\n  {name}: {text}" in str(info.value)


def test_named_format_needs_its_columns_and_ignores_others(tmp_path):
    p = write(tmp_path, "a,b,label\n1,2,P1\n3,4,P2\n")
    with pytest.raises(
        qp.PosesError,
        match=r"line 1: format kuka needs the column\(s\) a,b,c; "
        r"missing c \(the header has a,b,label\)",
    ):
        qp.read_poses(p, format="kuka")
    p = write(tmp_path, "a,b,c,label,e1\n0,0,90,P1,\n90,0,0,P2,x\n")
    poses = qp.read_poses(p, format="kuka")
    assert_same_rotation(
        poses.keys,
        [[np.sqrt(0.5), np.sqrt(0.5), 0, 0], [np.sqrt(0.5), 0, 0, np.sqrt(0.5)]],
        atol=1e-15,
    )
    # w,x,y,z,p,r named as fanuc reads w, p, r
    p = write(tmp_path, "w,x,y,z,p,r\n90,0,0,0,0,0\n0,0,0,0,0,90\n")
    assert_same_rotation(
        qp.read_poses(p, format="fanuc").keys[0], [np.sqrt(0.5), np.sqrt(0.5), 0, 0], atol=1e-15
    )
    with pytest.raises(ValueError, match=r"Expected format to be one of quaternion, abb, "):
        qp.read_poses(p, format="euler")


def test_comments_blank_lines_quotes_and_line_endings(tmp_path):
    text = (
        '# exported by the cell controller\n\n  # indented comment\n"w", "x" ,y,z\n'
        '\n"1","0",0,0\n# between\n0.5,0.5,0.5,0.5\n'
    )
    for newline in ("\n", "\r\n", "\r"):
        p = tmp_path / "poses.csv"
        p.write_bytes(text.replace("\n", newline).encode())
        poses = qp.read_poses(p)
        np.testing.assert_array_equal(poses.lines, [6, 8])
        np.testing.assert_allclose(poses.keys, [[1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5]])


# ---- refusals, each with its line -----------------------------------------------------------

REFUSALS = [
    ("", r"poses\.csv: the file is empty: no header row"),
    ("# only a comment\n\n", r"poses\.csv: the file has only comments and blank lines"),
    ("# c\nw,x,y,z\n", r"poses\.csv line 2: only a header, no key poses"),
    ("w,x,y,z\n\n1,0,0,0\n", r"poses\.csv line 3: at least 2 key poses are needed, got 1"),
    (
        "axis_x,axis_y,axis_z,angle_deg\n1,0,0,45\n# c\n0,0,1,45,5\n",
        r"poses\.csv line 4: 5 cells, but the header \(line 1\) has 4; a decimal comma splits a "
        r"number in two cells \(45,5 reads as 45 and 5\): write decimals with a point, 45\.5",
    ),
    (
        "w,x,y,z\n1,0,0,0\n0,1,0,0,\n",
        r"line 3: 5 cells, but the header \(line 1\) has 4; "
        r"remove the trailing comma",
    ),
    ("w,x,y,z\n1,0,0,0\n0,1,0\n", r"line 3: 3 cells, but the header \(line 1\) has 4$"),
    ("w,x,y,z\n1,0,0,0\n\n1,0,,0\n", r"line 4: column y is empty"),
    ("w,x,y,z\n1,0,0,0\n1,0, ,0\n", r"line 3: column y is empty"),
    ("w,x,y,z\n1,0,0,0\n1,abc,0,0\n", r"line 3: column x: 'abc' is not a number$"),
    ("w,x,y,z\n1,0,0,0\n1,0,nan,0\n", r"line 3: column y: 'nan' is not a finite number"),
    ("w,x,y,z\n1,0,0,0\n1,0,-Infinity,0\n", r"line 3: column y: '-Infinity' is not a finite"),
    ("w,x,y,z\n1,0,0,0\n1,0,1e999,0\n", r"line 3: column y: '1e999' is not a finite number"),
    ("w,x,y,z\n1,0,0,0\n1,0,1_0,0\n", r"line 3: column y: '1_0' is not a number"),
    (
        'w,x,y,z\n1,0,0,0\n1,"0,5",0,0\n',
        r"line 3: column x: '0,5' is not a number \(write "
        r"decimals with a point: 0\.5, not 0,5\)",
    ),
    (
        "w,x,y,z\n1,0,0,0\n1,\u22120.5,0,0\n",
        r"line 3: column x: '\u22120\.5' is not a number "
        r"\(it has the character '\u2212', U\+2212\)",
    ),
    (
        "w,x,y,z\n1,0,0,0\n1,0," + "1" * 65 + ",0\n",
        r"line 3: column y: the cell has 65 characters, more than the limit of 64; not read",
    ),
    (
        "w,x,y,z\n1,0,0,0\n1,0," + "1" * 131_073 + ",0\n",
        r"line 3: the line has 131,079 characters, more than the limit of 4,096; not read",
    ),
    (
        'w,x,y,z\n1,0,0,0\n1,"0,0,0\n0,1,0,0\n',
        r"line 3: a double quote is not closed on "
        r"this line",
    ),
    ("axis_x,axis_y,axis_z,angle_deg\n1,0,0,10\n0,0,0,20\n", r"line 3: zero rotation axis"),
    (
        "w,x,y,z\n1,0,0,0\n# ROS default\n0,0,0,0\n",
        r"line 4: zero quaternion \(0, 0, 0, 0\): it has no rotation",
    ),
    ("q1,q2,q3,q4\n0,0,0,0\n1,0,0,0\n", r"line 2: zero quaternion"),
    (
        "w,x,y,z\n0.924,0.383,0,0\n1,0,0,0\n",
        r"line 2: quaternion norm 1\.000232, not 1 \(tolerance 1e-06\); pass --normalize",
    ),
    ("w,x,y,z\n1,0,0,0\n1e200,0,0,0\n", r"line 3: quaternion norm 1e\+200, not 1"),
    ("w,x,y,z\n1,0,0,0\n1e308,1e308,1e308,0\n", r"line 3: quaternion norm 1\.732051e\+308, not 1"),
    ("w,x,y,z\n1,0,0,0\n1.7e308,1.7e308,0,0\n", r"line 3: quaternion norm over 1\.8e308, not 1"),
    (
        "axis_x,axis_y,axis_z,angle_deg,time\n1,0,0,10,0\n0,1,0,20,2\n0,0,1,30,2\n",
        r"line 4: time 2 is not greater than 2 on line 3; times must be strictly increasing",
    ),
    (
        "a,b,c,time\n0,0,0,1\n# gap\n0,0,1,0.5\n",
        r"line 4: time 0\.5 is not greater than 1 on "
        r"line 2",
    ),
    ("a,b,c,time\n0,0,0,0\n0,0,1,inf\n", r"line 3: column time: 'inf' is not a finite number"),
    (
        "a,b,c,time\n0,0,0,-1e308\n0,0,1,1e308\n",
        r"line 3: the times span from -1e\+308 \(line "
        r"2\) to 1e\+308: the span overflows",
    ),
    ("a,b,c,x\n0,0,0,\n1,2,3,4\n", r"line 2: column x is empty"),
    ("w,x,y,z,\n1,0,0,0,\n", r"line 1: column 5 of the header has no name \(a trailing comma\?\)"),
    ("w,x,x,z\n1,0,0,0\n", r"line 1: column x appears twice in the header \(columns 2 and 3\)"),
    ("1,0,0,0\n0,1,0,0\n", r"line 1: the first row holds numbers, not column names"),
]


@pytest.mark.parametrize("text, message", REFUSALS)
def test_refusals_name_the_file_and_the_line(tmp_path, text, message):
    p = write(tmp_path, text)
    with pytest.raises(qp.PosesError, match=message) as info:
        qp.read_poses(p)
    assert str(info.value).startswith(str(p))
    assert isinstance(info.value, ValueError) and info.value.path == str(p)


def test_normalize_accepts_rounded_and_huge_quaternions_without_overflow(tmp_path):
    p = write(
        tmp_path,
        "w,x,y,z\n0.924,0.383,0,0\n1e200,0,0,1e200\n1e308,1e308,1e308,1e308\n1e-11,0,1e-11,0\n",
    )
    poses = qp.read_poses(p, normalize=True)
    np.testing.assert_allclose(
        poses.keys[1:],
        [[np.sqrt(0.5), 0, 0, np.sqrt(0.5)], [0.5] * 4, [np.sqrt(0.5), 0, np.sqrt(0.5), 0]],
        atol=1e-15,
    )
    # a norm below ZERO_NORM_TOL is a zero quaternion even with normalize
    p = write(tmp_path, "w,x,y,z\n1,0,0,0\n1e-13,0,0,0\n")
    with pytest.raises(qp.PosesError, match=r"line 3: zero quaternion: its norm 1e-13"):
        qp.read_poses(p, normalize=True)


def test_huge_rotation_values_do_not_overflow(tmp_path):
    # axis of 1e200: scaled before the norm; rotation vector 1e200 long: angle reduced mod 4 pi
    p = write(tmp_path, "axis_x,axis_y,axis_z,angle_deg\n1e200,0,1e200,90\n0,1e-11,0,90\n")
    poses = qp.read_poses(p)
    np.testing.assert_allclose(
        matrix_of(poses.keys[0]), independent_matrix("axis-angle", [1, 0, 1, 90]), atol=1e-15
    )
    p = write(tmp_path, "rx,ry,rz\n1e200,1e200,0\n1e300,0,0\n")
    poses = qp.read_poses(p, format="rotvec")
    assert np.isfinite(poses.keys).all()
    np.testing.assert_allclose(np.linalg.norm(poses.keys, axis=1), 1, atol=1e-15)
    # exactly: the rotation about (1, 1, 0) by fmod(1e200 * sqrt 2, 4 pi) radians
    angle = math.fmod(1e200 * math.sqrt(2), 4 * math.pi)
    np.testing.assert_allclose(
        matrix_of(poses.keys[0]),
        independent_matrix("rotvec", np.array([1, 1, 0]) / math.sqrt(2) * angle),
        atol=1e-12,
    )
    p = write(tmp_path, "rx,ry,rz\n0,0,0\n1.7e308,1.7e308,0\n")
    with pytest.raises(qp.PosesError, match=r"line 3: the rotation vector is too long"):
        qp.read_poses(p, format="rotvec")
    p = write(tmp_path, "a,b,c\n1e300,-1e300,1.7e308\n0,0,0\n")
    poses = qp.read_poses(p)
    np.testing.assert_allclose(np.linalg.norm(poses.keys, axis=1), 1, atol=1e-15)


def test_scipy_failure_inside_the_reader_becomes_a_poses_error_with_the_line(tmp_path, monkeypatch):
    real = Rotation.from_euler

    def broken(seq, angles, degrees=False):
        if (np.asarray(angles) == 13).any():
            raise RuntimeError("scipy exploded")
        return real(seq, angles, degrees=degrees)

    monkeypatch.setattr(Rotation, "from_euler", staticmethod(broken))
    p = write(tmp_path, "a,b,c\n0,0,0\n1,2,3\n# c\n13,0,0\n")
    with pytest.raises(
        qp.PosesError,
        match=r"line 5: cannot convert the kuka values: scipy "
        r"exploded",
    ):
        qp.read_poses(p)


# ---- files and encodings --------------------------------------------------------------------


def test_unreadable_files(tmp_path):
    with pytest.raises(qp.PosesError, match=r"nope\.csv: cannot read: No such file"):
        qp.read_poses(tmp_path / "nope.csv")
    with pytest.raises(qp.PosesError, match=r"cannot read: Is a directory"):
        qp.read_poses(tmp_path)
    with pytest.raises(ValueError, match=r"Expected path to be a str or path-like"):
        qp.read_poses(3.5)


def test_a_file_over_the_size_limit_is_refused_before_reading(tmp_path):
    p = tmp_path / "huge.csv"
    with open(p, "wb") as f:  # sparse: no disk used, nothing to read
        f.write(b"w,x,y,z\n")
        f.truncate(poses_io.MAX_FILE_BYTES + 1)
    tracemalloc.start()
    with pytest.raises(
        qp.PosesError,
        match=r"huge\.csv: the file has 200,000,001 bytes, more "
        r"than the limit of 200,000,000; not read",
    ):
        qp.read_poses(p)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 1_000_000  # not read: 200 MB would be far more


def test_a_stream_over_the_size_limit_is_refused_while_reading(tmp_path, monkeypatch):
    # (the limit as the reader of the bytes sees it: quatplan.poses_io re-exports it)
    monkeypatch.setattr(poses_io._text, "MAX_FILE_BYTES", 1000)
    r, w = os.pipe()  # a pipe reports size 0
    os.write(w, b"w,x,y,z\n" + b"1,0,0,0\n" * 200)
    os.close(w)
    try:
        with pytest.raises(qp.PosesError, match=r"the file has more than 1,000 bytes"):
            qp.read_poses(f"/dev/fd/{r}")
    finally:
        os.close(r)


TEXT = "# Schwei\u00dfnaht \u00d6ffnung \u2013 Pr\u00fcfung\nw,x,y,z\n1,0,0,0\n0,1,0,0\n"


@pytest.mark.parametrize(
    "data, encoding",
    [
        (TEXT.encode("utf-8"), "utf-8"),
        (codecs.BOM_UTF8 + TEXT.encode("utf-8"), "utf-8-sig"),
        (TEXT.encode("utf-16"), "utf-16"),  # with BOM (native order)
        (codecs.BOM_UTF16_BE + TEXT.encode("utf-16-be"), "utf-16"),
        (TEXT.encode("utf-32"), "utf-32"),
        (TEXT.replace("\u2013", "-").encode("latin-1"), None),  # detected
        (TEXT.encode("cp1252"), None),  # detected
        ("w,x,y,z,Bemerkung\n1,0,0,0,\u00e9\n0,1,0,0,\u20ac\n".encode("cp1252"), None),
    ],
)
def test_encodings_are_read(tmp_path, data, encoding):
    p = tmp_path / "poses.csv"
    p.write_bytes(data)
    poses = qp.read_poses(p, format="quaternion")
    np.testing.assert_allclose(poses.keys, [[1, 0, 0, 0], [0, 1, 0, 0]])
    if encoding is not None:
        assert poses.encoding == encoding
    else:
        assert not poses.encoding.startswith("utf")  # some 8-bit code page


def test_a_non_ascii_cell_in_cp1252_is_refused_with_the_decoded_character(tmp_path):
    p = tmp_path / "poses.csv"
    p.write_bytes("# \u00e9t\u00e9\nw,x,y,z\n1,0,0,0\n0,\u20131,0,0\n".encode("cp1252"))
    with pytest.raises(
        qp.PosesError,
        match=r"line 4: column x: '\u20131' is not a number \(it "
        r"has the character '\u2013', U\+2013, decoding the "
        r"file as cp\d+\)",
    ):
        qp.read_poses(p)


@pytest.mark.parametrize("seed", range(8))
def test_random_binary_bytes_are_refused(tmp_path, seed):
    rng = np.random.default_rng(seed)
    p = tmp_path / "poses.csv"
    p.write_bytes(rng.integers(0, 256, size=int(rng.integers(10, 5000)), dtype=np.uint8).tobytes())
    with pytest.raises(
        qp.PosesError,
        match=r"poses\.csv( line \d+)?: (cannot tell the text "
        r"encoding|control character)",
    ):
        qp.read_poses(p)


def test_bad_bytes_after_a_byte_order_mark_and_nul_bytes(tmp_path):
    p = tmp_path / "poses.csv"
    p.write_bytes(codecs.BOM_UTF8 + b"w,x,y,z\n1,0,0,0\n\xff\xfe,0,0,0\n")
    with pytest.raises(
        qp.PosesError,
        match=r"poses\.csv line 3: starts with a UTF-8 byte-order "
        r"mark but is not valid UTF-8",
    ):
        qp.read_poses(p)
    p.write_bytes(b"w,x,y,z\n1,0,0,0\n0,1,0,0\x00\n")
    with pytest.raises(qp.PosesError, match=r"line 3: control character U\+0000"):
        qp.read_poses(p)


# ---- the Python API ---------------------------------------------------------------------------


def test_poses_is_frozen_and_read_only(tmp_path):
    poses = qp.read_poses(FORMATS_DIR / "rpy.csv")
    assert isinstance(poses, qp.Poses) and poses.source == FORMATS_DIR / "rpy.csv"
    np.testing.assert_array_equal(poses.lines, [4, 5, 6])
    with pytest.raises(AttributeError):
        poses.format = "kuka"
    for arr in (poses.keys, poses.times, poses.lines):
        with pytest.raises(ValueError, match="read-only"):
            arr[0] = 0
    assert qp.read_poses(str(FORMATS_DIR / "kuka.csv")).source == str(FORMATS_DIR / "kuka.csv")


def test_pose_formats_mapping():
    assert tuple(qp.POSE_FORMATS) == ALL_FORMATS
    with pytest.raises(TypeError):
        qp.POSE_FORMATS["euler"] = "no"
    assert "R = Rz(A) Ry(B) Rx(C)" in qp.POSE_FORMATS["kuka"]
    for name in (
        "read_poses",
        "Poses",
        "PosesError",
        "POSE_FORMATS",
        "from_scipy",
        "to_scipy",
        "keys_from_format",
    ):
        assert name in qp.__all__


def test_to_and_from_scipy(rng):
    q = random_unit_quaternions(rng, 20).reshape(4, 5, 4)
    r = qp.to_scipy(q)
    np.testing.assert_allclose(r.as_quat(), np.roll(q, -1, axis=-1), atol=1e-15)  # scalar-last
    np.testing.assert_allclose(qp.from_scipy(r), q, atol=1e-15)
    assert qp.from_scipy(qp.to_scipy(q[0, 0])).shape == (4,)
    with pytest.raises(ValueError, match=r"q\[1\] has norm 2, not 1"):
        qp.to_scipy([[1, 0, 0, 0], [2, 0, 0, 0]])
    np.testing.assert_allclose(
        qp.from_scipy(qp.to_scipy([2, 0, 0, 0], normalize=True)), [1, 0, 0, 0]
    )
    with pytest.raises(ValueError, match=r"q\[0\] is a zero quaternion"):
        qp.to_scipy([[0, 0, 0, 0]], normalize=True)
    with pytest.raises(ValueError, match=r"Expected q with shape \(\.\.\., 4\)"):
        qp.to_scipy([1, 0, 0])
    with pytest.raises(
        ValueError,
        match=r"Expected rotation to be a scipy.spatial.transform."
        r"Rotation, got ndarray",
    ):
        qp.from_scipy(q)


def test_keys_from_format_batches_and_names_the_bad_row():
    rows = np.zeros((2, 3, 3))
    rows[1, 2] = [90, 0, 0]
    keys = qp.keys_from_format(rows, "kuka")
    assert keys.shape == (2, 3, 4)
    np.testing.assert_allclose(keys[1, 2], [np.sqrt(0.5), 0, 0, np.sqrt(0.5)])
    with pytest.raises(
        ValueError,
        match=r"values\[1\] \(axis-angle: axis_x,axis_y,axis_z,"
        r"angle_deg\): zero rotation axis",
    ):
        qp.keys_from_format([[1, 0, 0, 5], [0, 0, 0, 5]], "axis-angle")
    with pytest.raises(
        ValueError,
        match=r"values\[0, 1\] \(abb: q1,q2,q3,q4\): quaternion "
        r"norm 2, not 1",
    ):
        qp.keys_from_format([[[1, 0, 0, 0], [0, 2, 0, 0]]], "abb")
    with pytest.raises(ValueError, match=r"values\[1\] contains NaN or inf"):
        qp.keys_from_format([[0, 0, 0], [np.nan, 0, 0]], "rpy")
    with pytest.raises(ValueError, match=r"Expected values with shape \(\.\.\., 3\)"):
        qp.keys_from_format([[0, 0, 0, 1]], "fanuc")
    with pytest.raises(ValueError, match=r"Expected format to be one of"):
        qp.keys_from_format([[0, 0, 0]], "zyx")
    assert qp.keys_from_format(np.zeros((0, 3)), "rotvec").shape == (0, 4)


@pytest.mark.slow
def test_twenty_thousand_poses_read_in_little_memory(tmp_path, rng):
    n = 20_000
    angles = Rotation.random(n, rng=rng).as_euler("ZYX", degrees=True)
    table = np.column_stack([rng.uniform(-1000, 1000, (n, 3)), angles, np.arange(n) * 0.01])
    p = tmp_path / "big.csv"
    with open(p, "w") as f:
        f.write("x,y,z,a,b,c,time\n")
        np.savetxt(f, table, fmt="%.6f", delimiter=",")
    poses = qp.read_poses(p)  # its time is the benchmark's (the read_poses row)
    tracemalloc.start()
    qp.read_poses(p)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert len(poses) == n and poses.format == "kuka"
    size = p.stat().st_size
    assert peak < 5 * size + 2_000_000, (peak, size)  # about 1.5 MB file: under 9.5 MB


# ---- fuzzing: PosesError or valid unit keys, never another exception ---------------------------


def check_outcome(path, **kwargs):
    try:
        poses = qp.read_poses(path, **kwargs)
    except qp.PosesError as exc:
        assert str(exc).startswith(str(path))
        event("refused: " + (exc.reason.split(":")[0] if exc.line is None else "a line"))
        return "refused"
    keys = poses.keys
    assert keys.ndim == 2 and keys.shape[1] == 4 and len(keys) >= 2
    assert np.isfinite(keys).all()
    np.testing.assert_allclose(np.linalg.norm(keys, axis=1), 1, atol=1e-9)
    assert poses.format in qp.POSE_FORMATS and len(poses.lines) == len(keys)
    assert (np.diff(poses.lines) > 0).all()
    if poses.times is not None:
        assert np.isfinite(poses.times).all() and (np.diff(poses.times) > 0).all()
    event(f"read as {poses.format}")
    return "read"


@pytest.fixture(scope="module")
def fuzz_dir():
    with tempfile.TemporaryDirectory() as d:
        yield d


@pytest.mark.slow
@settings(max_examples=400)
@given(data=st.binary(max_size=600))
def test_fuzz_random_bytes(fuzz_dir, data):
    path = os.path.join(fuzz_dir, "fuzz.csv")
    with open(path, "wb") as f:
        f.write(data)
    check_outcome(path)


NAMES = [
    "w",
    "x",
    "y",
    "z",
    "qw",
    "qx",
    "qy",
    "qz",
    "q1",
    "q2",
    "q3",
    "q4",
    "axis_x",
    "axis_y",
    "axis_z",
    "angle_deg",
    "rx",
    "ry",
    "rz",
    "a",
    "b",
    "c",
    "p",
    "r",
    "roll",
    "pitch",
    "yaw",
    "time",
    "W",
    " X ",
    "label",
    "",
]
CELLS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.floats(-1e3, 1e3).map(lambda v: f"{v:.3f}"),
    st.integers(-2, 2).map(str),
    st.sampled_from(
        [
            "",
            " ",
            "nan",
            "inf",
            "-inf",
            "1e999",
            "1e-400",
            "0",
            "-0",
            "1,5",
            '"1"',
            '"',
            "abc",
            "1_0",
            "\u22121",
            "\uff11",
            "1e200",
            "+.5",
            "5.",
            ".",
            "e5",
            "0x1p3",
            "#",
            "1 2",
            "\t3",
        ]
    ),
    st.text(max_size=8),
)


@pytest.mark.slow
@settings(max_examples=300)
@given(
    header=st.lists(st.sampled_from(NAMES), min_size=1, max_size=8),
    rows=st.lists(st.lists(CELLS, min_size=0, max_size=9), min_size=0, max_size=6),
    format=st.one_of(st.none(), st.sampled_from(ALL_FORMATS)),
    normalize=st.booleans(),
    newline=st.sampled_from(["\n", "\r\n", "\r"]),
    comment=st.booleans(),
)
def test_fuzz_structured_csv(fuzz_dir, header, rows, format, normalize, newline, comment):
    lines = (["# fuzz"] if comment else []) + [",".join(header)] + [",".join(r) for r in rows]
    path = os.path.join(fuzz_dir, "fuzz.csv")
    with open(path, "w", encoding="utf-8", newline="") as f:
        f.write(newline.join(lines) + newline)
    check_outcome(path, format=format, normalize=normalize)


@settings(max_examples=200)
@given(text=st.text(max_size=300), encoding=st.sampled_from(["utf-8", "utf-16", "utf-8-sig"]))
def test_fuzz_random_text(fuzz_dir, text, encoding):
    path = os.path.join(fuzz_dir, "fuzz.csv")
    with open(path, "wb") as f:
        f.write(("w,x,y,z\n" + text).encode(encoding, errors="surrogatepass"))
    check_outcome(path)


NUMBERS = st.one_of(
    st.floats(-400, 400).map(lambda v: f"{v:.6g}"),
    st.integers(-3, 3).map(str),
    st.sampled_from(
        ["0", "1", "-1", "90", "-90", "180", "1e200", "1e-200", "1.5707963267948966", "0.7071068"]
    ),
)


@st.composite
def format_files(draw):
    """Files that mostly fit a format: its columns (shuffled, any case), time and position
    columns sometimes, and cells mostly numbers with now and then a bad one."""
    fmt = draw(st.sampled_from(ALL_FORMATS))
    spec = poses_io._FORMATS[fmt]
    cols, pos = draw(st.sampled_from(spec.variants()))
    names = list(cols) + (["time"] if draw(st.booleans()) else [])
    if pos and draw(st.booleans()):
        names += ["x", "y", "z"]
    names = draw(st.permutations(names))
    names = [n.upper() if draw(st.booleans()) else n for n in names]
    n_rows = draw(st.integers(0, 6))
    rows = []
    for i in range(n_rows):
        row = [draw(NUMBERS) for _ in names]
        if "time" in [n.lower() for n in names]:
            row[[n.lower() for n in names].index("time")] = str(
                i + draw(st.sampled_from([0, 0.5, -2]))
            )
        if draw(st.integers(0, 9)) == 0:
            row[draw(st.integers(0, len(row) - 1))] = draw(CELLS)
        if draw(st.integers(0, 14)) == 0:
            row.append(draw(CELLS))
        rows.append(row)
    given_format = fmt if fmt in ("rotvec", "staubli") or draw(st.booleans()) else None
    return names, rows, given_format


@pytest.mark.slow
@settings(max_examples=300)
@given(case=format_files(), normalize=st.booleans())
def test_fuzz_files_that_nearly_fit_a_format(fuzz_dir, case, normalize):
    names, rows, given_format = case
    path = os.path.join(fuzz_dir, "fuzz.csv")
    with open(path, "w", encoding="utf-8") as f:
        f.write(",".join(names) + "\n" + "".join(",".join(r) + "\n" for r in rows))
    check_outcome(path, format=given_format, normalize=normalize)


def test_max_poses_bounds_the_read_at_the_line_after_it(tmp_path):
    from quatplan.poses_io import MAX_POSES, PosesError, TooManyPosesError, read_poses

    p = tmp_path / "p.csv"
    p.write_text("# a comment\nw,x,y,z\n" + "1,0,0,0\n0,1,0,0\n" * 2)
    assert read_poses(p, max_poses=4).keys.shape == (4, 4)
    with pytest.raises(TooManyPosesError) as exc:
        read_poses(p, max_poses=3)
    assert isinstance(exc.value, PosesError) and exc.value.bound == 3 and exc.value.line == 6
    assert str(exc.value) == f"{p} line 6: more than 3 poses (max_poses); not read"
    for bad in (1, 2.5, True, "4"):
        with pytest.raises(ValueError, match="max_poses to be a whole number >= 2"):
            read_poses(p, max_poses=bad)
    assert read_poses(p).keys.shape == (4, 4) and MAX_POSES == 1_000_000


def test_excels_separator_line_is_skipped_and_others_refused(tmp_path):
    """Issue 15: Excel's ``sep=,`` first line was "column 2 of the header has no name"."""
    from quatplan.poses_io import PosesError, read_poses

    p = tmp_path / "excel.csv"
    for first in ("sep=,", "SEP=,", '"sep=,"'):
        p.write_text(f"{first}\nw,x,y,z\n1,0,0,0\n0,1,0,0\n")
        poses = read_poses(p)
        assert poses.format == "quaternion" and poses.lines.tolist() == [3, 4], first
    p.write_text("sep=;\nw;x;y;z\n1;0;0;0\n")
    with pytest.raises(
        PosesError,
        match=r"line 1: the file declares Excel's separator ';' "
        r"\(sep=;\): cells must be separated by commas",
    ):
        read_poses(p)
    p.write_text("w,x,y,z\nsep=,\n1,0,0,0\n")  # only before the header
    with pytest.raises(PosesError, match=r"line 2: 2 cells, but the header \(line 1\) has 4"):
        read_poses(p)


@pytest.mark.parametrize("first", ["&ACCESS RVP", "DEFDAT  seam", "DECL E6POS XP1={X 500.0}"])
def test_a_kuka_controller_file_is_named_as_one(tmp_path, first):
    """Issue 15: a KUKA .dat was told "cells must be separated by commas"."""
    from quatplan.poses_io import PosesError, read_poses

    p = tmp_path / "seam.dat"
    p.write_text(f"{first}\nDECL E6POS XP2={{X 550.0,Y 0,Z 300,A 0,B 0,C 90}}\nENDDAT\n")
    with pytest.raises(PosesError) as exc:
        read_poses(p)
    assert str(exc.value) == (
        f"{p} line 1: {first[:40]!r} is a line of a KUKA controller file "
        "(KRL .dat/.src: DEFDAT, DECL E6POS ...), not a CSV of poses; "
        "export the poses as CSV with the header X,Y,Z,A,B,C (format "
        "kuka), one pose per row"
    )
    p.write_text("pos,frame,w,x,y,z\n1,2,1,0,0,0\n")  # header words: not KRL
    with pytest.raises(PosesError, match="fits no pose format"):
        read_poses(p)


def test_a_latin1_degree_sign_is_decoded_as_one(tmp_path):
    """Issue 15: a latin-1 ``A\u00b0`` header was decoded as mac_latin2 (``a\u012f``): too little
    text for detection. Bytes that are the same characters in latin-1 and cp1252 are read so."""
    from quatplan.poses_io import PosesError, read_poses

    p = tmp_path / "kuka.csv"
    p.write_bytes(
        "# Winkel in \u00b0, L\u00e4nge in mm\nX,Y,Z,A,B,C\n500,0,300,90,0,0\n"
        "550,0,300,0,0,90\n".encode("latin-1")
    )
    poses = read_poses(p)
    assert poses.encoding == "cp1252" and poses.format == "kuka" and poses.lines.tolist() == [3, 4]
    p.write_bytes("X,Y,Z,A\u00b0,B\u00b0,C\u00b0\n500,0,300,90,0,0\n".encode("latin-1"))
    with pytest.raises(PosesError) as exc:
        read_poses(p)
    assert "the header x,y,z,a\u00b0,b\u00b0,c\u00b0 fits no pose format" in str(exc.value)
    assert "(The file was decoded as cp1252.)" in str(exc.value)


@pytest.mark.parametrize(
    "header, unit, per_second",
    [
        ("time", "s", 1.0),
        ("t", "s", 1.0),
        ("T", "s", 1.0),
        ("t [s]", "s", 1.0),
        ("t_s", "s", 1.0),
        ("time (s)", "s", 1.0),
        ("timestamp", "s", 1.0),
        ("stamp", "s", 1.0),
        ("time [ms]", "ms", 1e3),
        ("t_ms", "ms", 1e3),
        ("Time (us)", "us", 1e6),
        ("t [\u00b5s]", "\u00b5s", 1e6),
        ("time_ns", "ns", 1e9),
        ("%time", "ns", 1e9),
    ],
)
def test_a_time_header_with_its_unit_is_read_as_times_in_seconds(
    tmp_path, header, unit, per_second
):
    # issue 15: a 't [s]' or 'timestamp' header was refused, and --format kuka then dropped
    # the times silently (rates in rad/u)
    path = tmp_path / "timed.csv"
    path.write_text(f"{header},A,B,C\n0,0,0,0\n1500,90,0,0\n4000,90,0,30\n", encoding="utf-8")
    poses = qp.read_poses(path)
    assert poses.format == "kuka" and poses.time_column == header and poses.time_unit == unit
    np.testing.assert_array_equal(poses.times, np.array([0.0, 1500.0, 4000.0]) / per_second)
    assert poses.ignored == ()


def test_two_time_columns_are_refused_and_a_forced_format_names_what_it_ignores(tmp_path):
    path = tmp_path / "two.csv"
    path.write_text("t,timestamp,A,B,C\n0,0,0,0,0\n1,1,90,0,0\n", encoding="utf-8")
    with pytest.raises(
        qp.PosesError,
        match=r"line 1: two time columns: t \(column 1\) and "
        r"timestamp \(column 2\)",
    ):
        qp.read_poses(path)
    path.write_text("t,foo,A,B,C\n0,7,0,0,0\n1,8,90,0,0\n", encoding="utf-8")
    poses = qp.read_poses(path, format="kuka")
    assert poses.ignored == ("foo",) and poses.times is not None


@pytest.mark.parametrize(
    "header, hint",
    [
        (
            "A [deg],B [deg],C [deg]",
            "Without the unit suffixes it reads as kuka: rename the columns a,b,c",
        ),
        ("rx_rad,ry_rad,rz_rad", "Without the unit suffixes it reads as rotvec or staubli"),
        (
            "field.header.stamp,field.pose.orientation.x,field.pose.orientation.y,"
            "field.pose.orientation.z,field.pose.orientation.w",
            "Without the dotted prefixes (a ROS topic export?) it reads as quaternion: rename the "
            "columns time_ns,x,y,z,w",
        ),
    ],
)
def test_a_near_miss_header_gets_a_hint(tmp_path, header, hint):
    path = tmp_path / "near.csv"
    width = header.count(",") + 1
    row = ",".join(["0"] * (width - 1) + ["1"])
    path.write_text(f"{header}\n{row}\n{row}\n", encoding="utf-8")
    with pytest.raises(qp.PosesError) as info:
        qp.read_poses(path)
    assert hint in str(info.value)


# ---- positions (issue 18): read beside the orientation, labelled with their unit ------------


@pytest.mark.parametrize("fmt", ALL_FORMATS)
def test_positions_are_read_in_the_formats_own_unit(tmp_path, rng, fmt):
    rows = random_rows(rng, fmt, 5)
    xyz = rng.normal(size=(5, 3)) * 400
    spelled = (
        ["qw", "qx", "qy", "qz"] if fmt == "quaternion" else list(poses_io._FORMATS[fmt].columns)
    )
    names = ["Z", "x", *spelled, "y"]  # any order, any case
    table = np.column_stack([xyz[:, 2], xyz[:, 0], rows, xyz[:, 1]])
    p = write(tmp_path, csv_text(names, table))
    given_format = fmt if fmt in ("rotvec", "staubli") else None
    poses = qp.read_poses(p, format=given_format)
    assert poses.format == fmt
    np.testing.assert_array_equal(poses.positions, xyz)  # as written, not converted
    assert poses.positions.dtype == np.float64 and not poses.positions.flags.writeable
    expected = {"kuka": "mm", "abb": "mm", "fanuc": "mm", "staubli": "mm"}.get(fmt, "m")
    assert poses.length_unit == expected == qp.poses_io.DEFAULT_LENGTH_UNITS[fmt]
    other = "m" if expected == "mm" else "mm"
    again = qp.read_poses(p, format=given_format, length_unit=other)
    assert again.length_unit == other
    np.testing.assert_array_equal(again.positions, xyz)


def test_no_position_columns_give_none(tmp_path):
    poses = qp.read_poses(write(tmp_path, "a,b,c\n0,0,0\n0,0,90\n"), length_unit="m")
    assert poses.positions is None and poses.length_unit is None
    assert poses.partial_position == ()
    # w,x,y,z: x, y, z are the quaternion, no position
    poses = qp.read_poses(write(tmp_path, "w,x,y,z\n1,0,0,0\n0,1,0,0\n"))
    assert poses.positions is None and poses.partial_position == ()


@pytest.mark.parametrize(
    "header, partial",
    [("a,b,c,x", ("x",)), ("z,a,b,c,X", ("x", "z")), ("q1,q2,q3,q4,y,time", ("y",))],
)
def test_some_position_columns_still_read_without_a_position(tmp_path, header, partial):
    # files read before positions were: they still do, and say which columns are no position
    n = len(header.split(","))
    p = write(
        tmp_path,
        header
        + "\n"
        + ",".join(["1"] + ["0"] * (n - 1))
        + "\n"
        + ",".join(["1"] + ["0"] * (n - 2) + ["2"])
        + "\n",
    )
    poses = qp.read_poses(p, normalize=True)
    assert poses.positions is None and poses.length_unit is None
    assert poses.partial_position == partial


@pytest.mark.parametrize(
    "text, message",
    [
        (
            "x,y,z,a,b,c\n0,0,0,0,0,0\n1,nan,0,0,0,0\n",
            r"poses\.csv line 3: column y: 'nan' is not "
            r"a finite number",
        ),
        (
            "x,y,z,a,b,c\n0,0,0,0,0,0\n1,0,1e999,0,0,0\n",
            r"line 3: column z: '1e999' is not a finite",
        ),
        ("x,y,z,a,b,c\n0,0,0,0,0,0\n1,0,abc,0,0,0\n", r"line 3: column z: 'abc' is not a number$"),
        ("x,y,z,a,b,c\n0,0,0,0,0,0\n,0,0,0,0,0\n", r"line 3: column x is empty"),
        ("a,b,c,x\n0,0,0,0\n0,0,0,inf\n", r"line 3: column x: 'inf' is not a finite number"),
    ],
)
def test_bad_position_cells_are_refused_with_file_and_line(tmp_path, text, message):
    with pytest.raises(qp.PosesError, match=message):
        qp.read_poses(write(tmp_path, text))


@pytest.mark.parametrize("unit", ["cm", "MM", "", 1])
def test_a_bad_length_unit_is_refused(tmp_path, unit):
    p = write(tmp_path, "x,y,z,a,b,c\n0,0,0,0,0,0\n1,0,0,0,0,0\n")
    with pytest.raises(
        ValueError,
        match=r"Expected length_unit to be one of mm, m or None, "
        rf"got {unit!r}",
    ):
        qp.read_poses(p, length_unit=unit)


# ---- format_from_keys: the inverse of keys_from_format --------------------------------------


@pytest.mark.parametrize("fmt", ALL_FORMATS)
def test_format_from_keys_inverts_keys_from_format(rng, fmt):
    keys = diverse_keys(rng)
    values = qp.format_from_keys(keys, fmt)
    assert values.shape == (len(keys), len(poses_io._FORMATS[fmt].columns))
    back = qp.keys_from_format(values, fmt)
    assert qp.rotation_angle(back, keys).max() < 1e-12
    # written to 12 significant digits (check --samples) the rotation is kept to 1e-9 rad
    printed = np.char.mod("%.12g", values).astype(float)
    assert qp.rotation_angle(qp.keys_from_format(printed, fmt, normalize=True), keys).max() < 1e-9


def test_format_from_keys_ranges_and_signs(rng):
    keys = diverse_keys(rng)
    # the sign kept (renormalised to rounding)
    np.testing.assert_allclose(qp.format_from_keys(-keys, "abb"), -keys, rtol=0, atol=1e-15)
    for fmt, (_, deg) in poses_io._EULER.items():
        half = 180.0 if deg else np.pi
        v = qp.format_from_keys(keys, fmt)
        assert np.all(np.abs(v[:, [0, 2]]) <= half) and np.all(np.abs(v[:, 1]) <= half / 2 + 1e-9)
    aa = qp.format_from_keys(keys, "axis-angle")
    np.testing.assert_allclose(np.linalg.norm(aa[:, :3], axis=1), 1.0, atol=1e-15)
    assert np.all((aa[:, 3] >= 0) & (aa[:, 3] <= 180))
    np.testing.assert_array_equal(qp.format_from_keys([1.0, 0, 0, 0], "axis-angle"), [1, 0, 0, 0])
    assert qp.format_from_keys(keys.reshape(-1, 2, 4)[:3], "kuka").shape == (3, 2, 3)


def test_format_from_keys_refuses_bad_input():
    with pytest.raises(ValueError, match="Expected format to be one of quaternion"):
        qp.format_from_keys([1.0, 0, 0, 0], "euler")
    with pytest.raises(ValueError, match="q"):
        qp.format_from_keys([2.0, 0, 0, 0], "kuka")


def test_format_columns_are_the_formats_own_and_positions_go_first():
    for fmt in ALL_FORMATS:
        assert poses_io.format_columns(fmt) == tuple(poses_io._FORMATS[fmt].columns)
        with_positions = poses_io.format_columns(fmt, positions=True)
        assert with_positions[:3] == ("x", "y", "z") and len(with_positions) == 3 + len(
            poses_io._FORMATS[fmt].columns
        )
    # beside x, y, z the quaternion's own x, y, z would be ambiguous: it is spelled qw..qz
    assert poses_io.format_columns("quaternion", True) == ("x", "y", "z", "qw", "qx", "qy", "qz")
    with pytest.raises(ValueError, match="format to be one of quaternion, abb"):
        poses_io.format_columns("ur")

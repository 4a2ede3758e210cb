"""The pose formats: their columns, spellings, default length units and rotation conventions
(the table of :mod:`quatplan.poses_io`'s docstring, as data)."""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

#: The name a time column is read under, whatever its header (:mod:`._units` reads the header).
TIME_COLUMN = "time"
#: The position columns, in the order of :attr:`Poses.positions`.
POSITION_COLUMNS = ("x", "y", "z")


@dataclass(frozen=True)
class _Format:
    name: str
    columns: tuple  # the documented column order (what keys_from_format takes)
    alternatives: tuple  # other spellings of the same columns, in the same order
    position: bool  # x, y, z position columns may sit beside (not for w,x,y,z)
    description: str
    length_unit: str  # the unit of its x, y, z unless read_poses(length_unit=) says

    def variants(self):
        """(columns, position allowed) for each spelling of the columns."""
        out = [(self.columns, self.position)]
        out += [(alt, True) for alt in self.alternatives]
        return out


_FORMATS = {
    f.name: f
    for f in (
        _Format(
            "quaternion",
            ("w", "x", "y", "z"),
            (("qw", "qx", "qy", "qz"),),
            False,
            "w,x,y,z (or qw,qx,qy,qz), any column order: unit quaternion, scalar w "
            "(ROS's x,y,z,w order reads too)",
            "m",
        ),
        _Format(
            "abb",
            ("q1", "q2", "q3", "q4"),
            (),
            True,
            "q1,q2,q3,q4 = w,x,y,z: ABB RAPID orient, unit quaternion",
            "mm",
        ),
        _Format(
            "axis-angle",
            ("axis_x", "axis_y", "axis_z", "angle_deg"),
            (),
            True,
            "axis_x,axis_y,axis_z,angle_deg: rotation axis (not zero) and angle in degrees",
            "m",
        ),
        _Format(
            "rotvec",
            ("rx", "ry", "rz"),
            (),
            True,
            "rx,ry,rz in radians: rotation vector, unit axis times angle (Universal Robots)",
            "m",
        ),
        _Format(
            "kuka",
            ("a", "b", "c"),
            (),
            True,
            "a,b,c in degrees: R = Rz(A) Ry(B) Rx(C), intrinsic Z-Y'-X''",
            "mm",
        ),
        _Format(
            "fanuc",
            ("w", "p", "r"),
            (),
            True,
            "w,p,r in degrees: R = Rz(R) Ry(P) Rx(W), extrinsic x-y-z",
            "mm",
        ),
        _Format(
            "staubli",
            ("rx", "ry", "rz"),
            (),
            True,
            "rx,ry,rz in degrees: R = Rx(rx) Ry(ry) Rz(rz), intrinsic X-Y'-Z''",
            "mm",
        ),
        _Format(
            "rpy",
            ("roll", "pitch", "yaw"),
            (),
            True,
            "roll,pitch,yaw in radians: R = Rz(yaw) Ry(pitch) Rx(roll), extrinsic x-y-z (ROS)",
            "m",
        ),
    )
}


#: The pose formats: name -> description (columns, units, convention). Read-only.
POSE_FORMATS = MappingProxyType({name: f.description for name, f in _FORMATS.items()})


def format_columns(format: str, positions: bool = False) -> tuple[str, ...]:
    """The columns a file of pose format ``format`` (:data:`POSE_FORMATS`) is written with,
    in order: its documented columns (what :func:`keys_from_format` takes), and with
    ``positions`` the x, y, z position columns first (for ``w,x,y,z`` the spelling ``qw,qx,
    qy,qz``, since ``x,y,z`` would be ambiguous beside them)."""
    spec = _check_format_name(format)
    if not positions:
        return tuple(spec.columns)
    # the first spelling a position may sit beside (variants() lists them, the own one first)
    cols = next((c for c, position_allowed in spec.variants() if position_allowed), None)
    if cols is None:
        raise ValueError(f"format {format!r} has no spelling that positions may sit beside")
    return POSITION_COLUMNS + tuple(cols)


# scipy's from_euler: upper case = intrinsic (rotating axes), lower case = extrinsic (fixed).
# "ZYX" with (A, B, C) is Rz(A) Ry(B) Rx(C); "xyz" with (W, P, R) is Rz(R) Ry(P) Rx(W);
# "XYZ" with (rx, ry, rz) is Rx(rx) Ry(ry) Rz(rz).
_EULER = {
    "kuka": ("ZYX", True),
    "fanuc": ("xyz", True),
    "staubli": ("XYZ", True),
    "rpy": ("xyz", False),
}


def _check_format_name(format, argument="format"):
    if not isinstance(format, str) or format not in _FORMATS:
        raise ValueError(f"Expected {argument} to be one of {', '.join(_FORMATS)}, got {format!r}")
    return _FORMATS[format]


def _allowed(cols, position):
    """The columns a header of ``cols`` may have: those, the time and (``position``) x, y, z."""
    return set(cols) | {TIME_COLUMN} | (set(POSITION_COLUMNS) if position else set())


def _describe_formats():
    listed = "\n".join(f"  {name}: {text}" for name, text in POSE_FORMATS.items())
    return (
        "The formats (columns in any order; an optional time column; x,y,z position "
        "columns allowed beside all but w,x,y,z):\n" + listed
    )

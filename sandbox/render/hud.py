"""The side panel: title, time, pose, twist, wheel-speed bars, the live transform matrix.

Everything is written back in the scenario's units, and says which. Labels that never
change (headings, unit names, wheel names) go into the static background once; each frame
writes only the numbers and the bars.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import cv2
import numpy as np

from kinematics.transforms import wrap_angle
from sandbox.config import WHEEL_NAMES, ScenarioConfig, Units
from sandbox.render import draw, style
from sandbox.render.sampling import FrameState
from sandbox.render.style import Sizes


def number(value: float, digits: int = 1) -> str:
    """Compact fixed-point text: '-48', '24', '-3.2'; never '-0'."""
    s = f"{value:.{digits}f}"
    if "." in s:
        s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def fixed(value: float, digits: int, width: int = 0) -> str:
    """Fixed-point text with `digits` decimals, right-aligned in `width` characters; a value
    that rounds to zero reads as 0, never -0."""
    s = f"{value:{width}.{digits}f}"
    return s.replace("-", " " if width else "") if s.lstrip().startswith("-") and float(s) == 0.0 else s


LENGTH_DIGITS: Mapping[str, int] = MappingProxyType({"m": 3, "cm": 1, "mm": 0, "in": 1, "ft": 2})
"""Decimals for a length (and a speed) in each unit: about a millimetre, or a tenth of an inch."""

ANGLE_DIGITS: Mapping[str, int] = MappingProxyType({"deg": 1, "rad": 3})
"""Decimals for an angle (and a rate) in each unit: about a tenth of a degree."""

ROTATION_DIGITS = 3
"""Decimals for the rotation entries cos/sin of a transform matrix (unitless)."""


@dataclass(frozen=True, slots=True)
class Precision:
    """How many decimals the HUD and the labels give each kind of number.

    >>> from sandbox.config import Units
    >>> Precision.for_units(Units("m", "rad"))
    Precision(length=3, angle=3, rotation=3)
    >>> Precision.for_units(Units("in", "deg"))
    Precision(length=1, angle=1, rotation=3)
    """

    length: int
    angle: int
    rotation: int = ROTATION_DIGITS

    @classmethod
    def for_units(cls, units: Units) -> Precision:
        if units.length not in LENGTH_DIGITS:
            raise ValueError(f"no HUD precision for length unit {units.length!r}; "
                             f"expected one of {list(LENGTH_DIGITS)}")
        if units.angle not in ANGLE_DIGITS:
            raise ValueError(f"no HUD precision for angle unit {units.angle!r}; expected one of {list(ANGLE_DIGITS)}")
        return cls(LENGTH_DIGITS[units.length], ANGLE_DIGITS[units.angle])


@dataclass(frozen=True, slots=True)
class Readout:
    """The HUD's numbers for one frame as text, in the scenario's units (no padding: the
    panel right-aligns each in its column).

    Attributes
    ----------
    pose : (x, y, theta)
        Field frame; theta wrapped to (-180, 180] deg or (-pi, pi] rad.
    twist : (vx, vy, omega)
        Robot frame; length/s and angle/s.
    wheels : (lf, lb, rb, rf)
        Wheel speeds, angle/s.
    matrix : 3 rows of 3
        field_from_robot: rotation entries to `Precision.rotation` decimals, the translation
        in lengths, the bottom row 0 0 1.
    """

    pose: tuple[str, str, str]
    twist: tuple[str, str, str]
    wheels: tuple[str, str, str, str]
    matrix: tuple[tuple[str, str, str], ...]


def readout(units: Units, pose, twist, wheel_speeds, field_from_robot) -> Readout:
    """Format one frame's numbers for the HUD.

    Parameters
    ----------
    units : Units
        The scenario's units; they choose the decimals (`Precision.for_units`).
    pose : (3,) array-like
        x, y (m) and theta (rad, may be unwrapped), field frame.
    twist : (3,) array-like
        vx, vy (m/s), omega (rad/s), robot frame.
    wheel_speeds : (4,) array-like
        rad/s, lf lb rb rf.
    field_from_robot : (3, 3) array-like
        The homogeneous transform, translation in metres.

    >>> from sandbox.config import Units
    >>> r = readout(Units("m", "rad"), (-1.9, 0.25, 0.1), (0.5, 0.0, -0.2), (1, 2, 3, 4),
    ...             [[1, 0, -1.9], [0, 1, 0.25], [0, 0, 1]])
    >>> r.pose, r.twist[2], r.matrix[0]
    (('-1.900', '0.250', '0.100'), '-0.200', ('1.000', '0.000', '-1.900'))
    """
    digits = Precision.for_units(units)
    x, y, theta = (float(v) for v in pose)
    vx, vy, omega = (float(v) for v in twist)
    # The trajectory keeps the heading unwrapped; a person reads it in (-180, 180].
    heading = units.angle_from_si(wrap_angle(theta))
    m = np.asarray(field_from_robot, dtype=float)

    def length(v: float) -> str:
        return fixed(units.length_from_si(v), digits.length)

    def angle(v: float) -> str:
        return fixed(units.angle_from_si(v), digits.angle)

    def rot(v: float) -> str:
        return fixed(v, digits.rotation)

    return Readout(
        pose=(length(x), length(y), fixed(heading, digits.angle)),
        twist=(length(vx), length(vy), angle(omega)),
        wheels=tuple(angle(float(u)) for u in wheel_speeds),
        matrix=((rot(m[0, 0]), rot(m[0, 1]), length(m[0, 2])),
                (rot(m[1, 0]), rot(m[1, 1]), length(m[1, 2])),
                ("0", "0", "1")),
    )


def point_lines(name: str, units: Units, p_field, p_robot, in_view: bool | None) -> tuple[str, str]:
    """A tracked point's HUD text: 'p: f_p = (-48, 24)' and 'r_p = (-12, 72)  in view'."""
    digits = Precision.for_units(units).length
    fx, fy = units.length_from_si(np.asarray(p_field, dtype=float))
    rx, ry = units.length_from_si(np.asarray(p_robot, dtype=float))
    seen = "" if in_view is None else ("  in view" if in_view else "  not in view")
    return (f"{name}: f_p = ({number(fx, digits)}, {number(fy, digits)})",
            f"r_p = ({number(rx, digits)}, {number(ry, digits)}){seen}")


@dataclass(frozen=True, slots=True)
class HudLayout:
    """Row positions (pixels) in the panel, worked out once from the image size."""

    x: int
    width: int
    title_y: int
    time_y: int
    pose_head_y: int
    pose_y: int
    twist_head_y: int
    twist_y: int
    wheels_head_y: int
    bar_top: int
    bar_step: int
    bar_height: int
    matrix_head_y: int
    matrix_y: int
    matrix_step: int
    points_head_y: int
    points_y: int
    line_step: int

    @classmethod
    def build(cls, panel_x: int, width: int, height: int, sizes: Sizes) -> HudLayout:
        _, text_h = draw.text_size("Ag", sizes.hud_scale, sizes.text_thickness)
        step = int(round(text_h * 1.9))
        margin = int(round(0.035 * height))
        y = margin + draw.text_size("Ag", sizes.title_scale, sizes.text_thickness + 1)[1]
        title_y = y
        time_y = title_y + step + step // 3
        pose_head_y = time_y + int(step * 1.5)
        pose_y = pose_head_y + step
        twist_head_y = pose_y + int(step * 1.4)
        twist_y = twist_head_y + step
        wheels_head_y = twist_y + int(step * 1.4)
        bar_top = wheels_head_y + step // 2
        bar_step = int(round(step * 0.95))
        bar_height = max(4, int(round(step * 0.6)))
        matrix_head_y = bar_top + 4 * bar_step + int(step * 1.2)
        matrix_y = matrix_head_y + step
        matrix_step = step
        points_head_y = matrix_y + 3 * step + step // 2
        points_y = points_head_y + step
        return cls(panel_x + margin, width - 2 * margin, title_y, time_y, pose_head_y, pose_y, twist_head_y,
                   twist_y, wheels_head_y, bar_top, bar_step, bar_height, matrix_head_y, matrix_y, matrix_step,
                   points_head_y, points_y, step)


class Hud:
    """Draws the panel for one scenario; `static` once into the background, `dynamic` per frame.

    Numbers are right-aligned at fixed pixel columns (the font is proportional, so padding
    with spaces would not line them up), each with the decimals its unit calls for.
    """

    __slots__ = ("_config", "_sizes", "_rows", "_bar_x0", "_bar_x1", "_value_x", "_full_speed", "_height",
                 "precision", "_columns", "_matrix_x", "_legend_top")

    def __init__(self, config: ScenarioConfig, panel_x: int, width: int, height: int, sizes: Sizes) -> None:
        self._config = config
        self._sizes = sizes
        self._height = height
        self.precision = Precision.for_units(config.units)
        self._rows = HudLayout.build(panel_x, width - panel_x, height, sizes)
        rows = self._rows
        units = config.units
        hs, th = sizes.hud_scale, sizes.text_thickness
        # Bars fill at the motor's free speed, the fastest the wheel can turn under power.
        self._full_speed = max(config.robot.motor.free_speed, 1e-9)
        name_w, _ = draw.text_size("lf  ", hs, th)
        widest = fixed(-2.0 * units.angle_from_si(self._full_speed), self.precision.angle)
        value_w, _ = draw.text_size(widest, hs, th)
        self._value_x = rows.x + rows.width  # right edge of the wheel-speed numbers
        self._bar_x0 = rows.x + name_w
        self._bar_x1 = rows.x + rows.width - value_w - name_w
        # Pose and twist share three columns: the name, then the value right-aligned as wide as
        # the widest it gets (a field corner, half a turn, two turns a second).
        third = rows.width // 3
        names_w, _ = draw.text_size("omega ", hs, th)
        samples = (fixed(-units.length_from_si(config.field.size), self.precision.length),
                   fixed(-units.angle_from_si(4.0 * math.pi), self.precision.angle))
        pose_w = max(draw.text_size(v, hs, th)[0] for v in samples)
        self._columns = tuple((rows.x + i * third, rows.x + i * third + min(names_w + pose_w, third - name_w // 2))
                              for i in range(3))
        # Matrix columns: right edges, after a pad inside the bracket; the translation column
        # is as wide as the farthest the robot can be from the origin (the field's corner).
        pad, _ = draw.text_size("0", hs, th)
        gap, _ = draw.text_size("00", hs, th)
        rot_w, _ = draw.text_size(fixed(-1.0, self.precision.rotation), hs, th)
        reach = units.length_from_si(config.field.size)
        trans_w, _ = draw.text_size(fixed(-reach, self.precision.length), hs, th)
        first = rows.x + pad + rot_w
        self._matrix_x = (first, first + gap + rot_w, first + 2 * gap + rot_w + trans_w)
        self._legend_top = height  # until `legend` draws one

    def _units(self) -> tuple[str, str]:
        return self._config.units.length, self._config.units.angle

    def _legend_entries(self, layers: frozenset[str]) -> list[tuple[tuple[int, int, int], str]]:
        entries = []
        if "vectors" in layers and self._config.points:
            entries += [(style.FIELD_VECTOR, "field origin -> robot"), (style.FIELD_POINT_VECTOR, "field origin -> p"),
                        (style.ROBOT_VECTOR, "robot -> p")]
        if "forces" in layers:
            entries += [(style.FORCE, "wheel force (traction dir.)"), (style.SLIP, "wheel slipping")]
        if "trail" in layers:
            entries.append((style.TRAIL, "path so far"))
        if "odometry" in layers:
            entries.append((style.ODOMETRY, "odometry estimate"))
        if "camera" in layers and self._config.robot.camera is not None:
            entries.append((style.CAMERA, "camera field of view"))
        return entries

    def _legend_geometry(self, count: int) -> tuple[int, int, int]:
        """Top row (px), row step (px) and rows per column for a legend of `count` entries."""
        sizes = self._sizes
        _, text_h = draw.text_size("Ag", sizes.small_scale, sizes.text_thickness)
        step = int(round(text_h * 1.8))
        per_column = -(-count // 2)
        top = self._height - int(round(0.03 * self._height)) - per_column * step
        return top, step, per_column

    def legend(self, img: np.ndarray, layers: frozenset[str]) -> None:
        """Colour key for the field drawing, bottom of the panel, for the layers shown."""
        sizes, rows = self._sizes, self._rows
        entries = self._legend_entries(layers)
        if not entries:
            return
        scale, th = sizes.small_scale, sizes.text_thickness
        _, text_h = draw.text_size("Ag", scale, th)
        top, step, per_column = self._legend_geometry(len(entries))
        self._legend_top = top
        column_w = rows.width // 2
        swatch = int(round(18 * sizes.k))
        for i, (colour, text) in enumerate(entries):
            x = rows.x + (i // per_column) * column_w
            y = top + (i % per_column) * step + text_h
            mid = y - text_h // 2
            cv2.line(img, (x, mid), (x + swatch, mid), colour, sizes.line, cv2.LINE_AA)
            draw.text(img, text, (x + swatch + int(6 * sizes.k), y), scale, style.TEXT_DIM, th)

    def static(self, img: np.ndarray) -> None:
        sizes, rows = self._sizes, self._rows
        length, angle = self._units()
        hs, th = sizes.hud_scale, sizes.text_thickness
        title = self._config.name
        max_w = rows.width
        scale = sizes.title_scale
        while draw.text_size(title, scale, th + 1)[0] > max_w and scale > 0.3 * sizes.k:
            scale *= 0.92
        draw.text(img, title, (rows.x, rows.title_y), scale, style.TEXT, th + 1)
        draw.text(img, f"pose q (field frame; {length}, {angle})", (rows.x, rows.pose_head_y), hs, style.TEXT_DIM, th)
        draw.text(img, f"twist xi (robot frame; {length}/s, {angle}/s)", (rows.x, rows.twist_head_y), hs,
                  style.TEXT_DIM, th)
        for (left, _), pose_name, twist_name in zip(self._columns, ("x", "y", "theta"), ("vx", "vy", "omega")):
            draw.text(img, pose_name, (left, rows.pose_y), hs, style.TEXT_DIM, th)
            draw.text(img, twist_name, (left, rows.twist_y), hs, style.TEXT_DIM, th)
        draw.text(img, f"wheel speeds u ({angle}/s)", (rows.x, rows.wheels_head_y), hs, style.TEXT_DIM, th)
        for i, name in enumerate(WHEEL_NAMES):
            top = rows.bar_top + i * rows.bar_step
            draw.text(img, name, (rows.x, top + rows.bar_height), hs, style.TEXT, th)
            cv2.rectangle(img, (self._bar_x0, top), (self._bar_x1, top + rows.bar_height), style.PANEL_RULE, 1)
            mid = (self._bar_x0 + self._bar_x1) // 2
            cv2.line(img, (mid, top - 2), (mid, top + rows.bar_height + 2), style.TEXT_DIM, 1)
        draw.text(img, f"field_from_robot  (T r->f; {length})", (rows.x, rows.matrix_head_y), hs, style.TEXT_DIM, th)
        step = rows.matrix_step
        top = rows.matrix_y - step + step // 3
        bottom = rows.matrix_y + 2 * step - step // 2 + step // 3
        tick = max(3, int(round(6 * sizes.k)))
        right = self._matrix_x[2] + draw.text_size("0", hs, th)[0]
        for bx, sign in ((rows.x, 1), (right, -1)):
            cv2.line(img, (bx, top), (bx, bottom), style.TEXT_DIM, 1)
            cv2.line(img, (bx, top), (bx + tick * sign, top), style.TEXT_DIM, 1)
            cv2.line(img, (bx, bottom), (bx + tick * sign, bottom), style.TEXT_DIM, 1)
        if self._config.points:
            draw.text(img, f"points ({length}): f_p field frame, r_p robot frame", (rows.x, rows.points_head_y),
                      hs, style.TEXT_DIM, th)

    def dynamic(self, img: np.ndarray, state: FrameState, field_from_robot: np.ndarray,
                points_field: np.ndarray, points_robot: np.ndarray) -> None:
        sizes, rows = self._sizes, self._rows
        units = self._config.units
        hs, th = sizes.hud_scale, sizes.text_thickness
        draw.text(img, f"t = {state.t:6.2f} s", (rows.x, rows.time_y), hs * 1.1, style.TEXT, th)
        values = readout(units, state.pose, state.twist, state.wheel_speeds, field_from_robot)

        def right_aligned(s: str, right: int, y: int) -> None:
            draw.text(img, s, (right - draw.text_size(s, hs, th)[0], y), hs, style.TEXT, th)

        for (_, right), pose_value, twist_value in zip(self._columns, values.pose, values.twist):
            right_aligned(pose_value, right, rows.pose_y)
            right_aligned(twist_value, right, rows.twist_y)

        mid = (self._bar_x0 + self._bar_x1) / 2.0
        half = (self._bar_x1 - self._bar_x0) / 2.0 - 1
        for i, (speed, text) in enumerate(zip(state.wheel_speeds, values.wheels)):
            top = rows.bar_top + i * rows.bar_step
            frac = float(np.clip(speed / self._full_speed, -1.0, 1.0))
            end = int(round(mid + frac * half))
            colour = style.BAR if frac >= 0 else style.BAR_NEGATIVE
            if abs(frac * half) >= 1.0:
                cv2.rectangle(img, (min(int(round(mid)), end), top + 1), (max(int(round(mid)), end), top +
                              rows.bar_height - 1), colour, -1)
            right_aligned(text, self._value_x, top + rows.bar_height)

        for r, row in enumerate(values.matrix):
            for right, text in zip(self._matrix_x, row):
                right_aligned(text, right, rows.matrix_y + r * rows.matrix_step)

        # Points go below the matrix and stop above the legend; a line too wide for the
        # panel (long numbers in metres) splits in two.
        y_text, bottom = rows.points_y, self._legend_top - rows.line_step // 2
        scale = sizes.small_scale
        indent = draw.text_size("p: ", scale, th)[0]
        for k, point in enumerate(self._config.points):
            seen = None if state.points_in_view is None else bool(state.points_in_view[k])
            first, second = point_lines(point.name, units, points_field[k], points_robot[k], seen)
            one_line = f"{first}  {second}"
            if draw.text_size(one_line, scale, th)[0] <= rows.width:
                parts = [(one_line, rows.x)]
            else:
                parts = [(first, rows.x), (second, rows.x + indent)]
            if y_text + (len(parts) - 1) * rows.line_step > bottom:
                break
            for text, x in parts:
                draw.text(img, text, (x, y_text), scale, style.TEXT, th)
                y_text += rows.line_step

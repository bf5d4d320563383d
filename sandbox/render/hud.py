"""The side panel: title, time, pose, twist, wheel-speed bars, the live transform matrix.

Everything is written back in the scenario's units, and says which. Labels that never
change (headings, unit names, wheel names) go into the static background once; each frame
writes only the numbers and the bars.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from sandbox.config import WHEEL_NAMES, ScenarioConfig
from sandbox.render import draw, style
from sandbox.render.sampling import FrameState
from sandbox.render.style import Sizes


def number(value: float, digits: int = 1) -> str:
    """Compact fixed-point text: '-48', '24', '-3.2'; never '-0'."""
    s = f"{value:.{digits}f}"
    if "." in s:
        s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def fixed(value: float, digits: int, width: int) -> str:
    """Right-aligned fixed-point text, steady in width so numbers don't jitter frame to frame."""
    s = f"{value:{width}.{digits}f}"
    # A value that rounds to zero reads as 0, not -0.
    return s.replace("-", " ") if s.lstrip().startswith("-") and float(s) == 0.0 else s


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
    """Draws the panel for one scenario; `static` once into the background, `dynamic` per frame."""

    __slots__ = ("_config", "_sizes", "_rows", "_bar_x0", "_bar_x1", "_value_x", "_full_speed", "_height")

    def __init__(self, config: ScenarioConfig, panel_x: int, width: int, height: int, sizes: Sizes) -> None:
        self._config = config
        self._sizes = sizes
        self._height = height
        self._rows = HudLayout.build(panel_x, width - panel_x, height, sizes)
        rows = self._rows
        name_w, _ = draw.text_size("lf  ", sizes.hud_scale, sizes.text_thickness)
        value_w, _ = draw.text_size("-0000.0", sizes.hud_scale, sizes.text_thickness)
        self._bar_x0 = rows.x + name_w
        self._bar_x1 = rows.x + rows.width - value_w - name_w // 2
        self._value_x = rows.x + rows.width - value_w
        # Bars fill at the motor's free speed, the fastest the wheel can turn under power.
        self._full_speed = max(config.robot.motor.free_speed, 1e-9)

    def _units(self) -> tuple[str, str]:
        return self._config.units.length, self._config.units.angle

    def legend(self, img: np.ndarray, layers: frozenset[str]) -> None:
        """Colour key for the field drawing, bottom of the panel, for the layers shown."""
        sizes, rows = self._sizes, self._rows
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
        if not entries:
            return
        scale, th = sizes.small_scale, sizes.text_thickness
        _, text_h = draw.text_size("Ag", scale, th)
        step = int(round(text_h * 1.8))
        columns = 2
        per_column = -(-len(entries) // columns)
        column_w = rows.width // columns
        swatch = int(round(18 * sizes.k))
        top = self._height - int(round(0.03 * self._height)) - per_column * step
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
        draw.text(img, f"wheel speeds u ({angle}/s)", (rows.x, rows.wheels_head_y), hs, style.TEXT_DIM, th)
        for i, name in enumerate(WHEEL_NAMES):
            top = rows.bar_top + i * rows.bar_step
            draw.text(img, name, (rows.x, top + rows.bar_height), hs, style.TEXT, th)
            cv2.rectangle(img, (self._bar_x0, top), (self._bar_x1, top + rows.bar_height), style.PANEL_RULE, 1)
            mid = (self._bar_x0 + self._bar_x1) // 2
            cv2.line(img, (mid, top - 2), (mid, top + rows.bar_height + 2), style.TEXT_DIM, 1)
        draw.text(img, f"field_from_robot  (T r->f; {length})", (rows.x, rows.matrix_head_y), hs, style.TEXT_DIM, th)
        if self._config.points:
            draw.text(img, f"points ({length}): f_p field frame, r_p robot frame", (rows.x, rows.points_head_y),
                      hs, style.TEXT_DIM, th)

    def dynamic(self, img: np.ndarray, state: FrameState, field_from_robot: np.ndarray,
                points_field: np.ndarray, points_robot: np.ndarray) -> None:
        sizes, rows = self._sizes, self._rows
        units = self._config.units
        hs, th = sizes.hud_scale, sizes.text_thickness
        x, y, theta = state.pose
        draw.text(img, f"t = {state.t:6.2f} s", (rows.x, rows.time_y), hs * 1.1, style.TEXT, th)
        lx, ly = units.length_from_si(x), units.length_from_si(y)
        # The trajectory keeps the heading unwrapped; a person reads it in (-180, 180].
        heading = units.angle_from_si(math.remainder(theta, 2.0 * math.pi))
        draw.text(img, f"x {fixed(lx, 1, 7)}   y {fixed(ly, 1, 7)}   theta {fixed(heading, 1, 7)}",
                  (rows.x, rows.pose_y), hs, style.TEXT, th)
        vx, vy, omega = state.twist
        draw.text(img, f"vx {fixed(units.length_from_si(vx), 1, 6)}  vy {fixed(units.length_from_si(vy), 1, 6)}"
                  f"  omega {fixed(units.angle_from_si(omega), 1, 7)}", (rows.x, rows.twist_y), hs, style.TEXT, th)

        mid = (self._bar_x0 + self._bar_x1) / 2.0
        half = (self._bar_x1 - self._bar_x0) / 2.0 - 1
        for i, speed in enumerate(state.wheel_speeds):
            top = rows.bar_top + i * rows.bar_step
            frac = float(np.clip(speed / self._full_speed, -1.0, 1.0))
            end = int(round(mid + frac * half))
            colour = style.BAR if frac >= 0 else style.BAR_NEGATIVE
            if abs(frac * half) >= 1.0:
                cv2.rectangle(img, (min(int(round(mid)), end), top + 1), (max(int(round(mid)), end), top +
                              rows.bar_height - 1), colour, -1)
            draw.text(img, fixed(units.angle_from_si(speed), 1, 7), (self._value_x, top + rows.bar_height), hs,
                      style.TEXT, th)

        m = np.array(field_from_robot, dtype=float, copy=True)
        m[:2, 2] = units.length_from_si(m[:2, 2])
        col_w = draw.text_size("-0000.00", hs, th)[0]
        bracket_x = rows.x
        top = rows.matrix_y - rows.matrix_step + rows.matrix_step // 3
        bottom = rows.matrix_y + 2 * rows.matrix_step - rows.matrix_step // 2 + rows.matrix_step // 3
        right = rows.x + 3 * col_w + col_w // 3
        for bx, sign in ((bracket_x, 1), (right, -1)):
            cv2.line(img, (bx, top), (bx, bottom), style.TEXT_DIM, 1)
            cv2.line(img, (bx, top), (bx + 6 * sign, top), style.TEXT_DIM, 1)
            cv2.line(img, (bx, bottom), (bx + 6 * sign, bottom), style.TEXT_DIM, 1)
        for r in range(3):
            for c in range(3):
                digits = 1 if c == 2 and r < 2 else 2
                draw.text(img, fixed(m[r, c], digits, 7), (rows.x + c * col_w, rows.matrix_y + r * rows.matrix_step),
                          hs, style.TEXT, th)

        y_text = rows.points_y
        for k, point in enumerate(self._config.points):
            if y_text > self._height - rows.line_step // 2:
                break
            fx, fy = units.length_from_si(points_field[k])
            rx, ry = units.length_from_si(points_robot[k])
            seen = ""
            if state.points_in_view is not None:
                seen = "  in view" if state.points_in_view[k] else "  not in view"
            line = f"{point.name}: f_p = ({number(fx)}, {number(fy)})  r_p = ({number(rx)}, {number(ry)}){seen}"
            draw.text(img, line, (rows.x, y_text), sizes.small_scale, style.TEXT, th)
            y_text += rows.line_step

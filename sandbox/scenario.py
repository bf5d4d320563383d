"""Scenario files: TOML in a person's units -> a validated, SI `ScenarioConfig`.

The loader reads the file with the standard library's `tomllib`, applies any
`--set`-style overrides, then walks the document once, converting every length and
angle from the file's `[units]` to SI and collecting *every* problem it finds. Only a
document with no problems becomes a `ScenarioConfig`; otherwise `ScenarioError` lists
them all, one per line, as ``FILE: key.path: what is wrong (got VALUE)``.

    >>> cfg = load_scenario_text('''
    ... [robot]
    ... start = { x = 24, y = 36, heading = 90 }
    ... [[commands]]
    ... wait = 2
    ... ''', source="mini.toml")
    >>> round(cfg.robot.start.x, 4), round(cfg.robot.start.theta, 4), cfg.end_time
    (0.6096, 1.5708, 2.0)
    >>> load_scenario_text('[[commands]]\\npower = [0, 1.5, 0, 0]\\nduration = 1', source="demo.toml")
    Traceback (most recent call last):
    ...
    sandbox.scenario.ScenarioError: demo.toml: commands[0].power[1]: must be within [-1, 1] (got 1.5)

The schema (every length and angle in the file's `[units]`; defaults in brackets)::

    name ["<file stem>"]  description [""]  duration [end of the timeline, s; at least one physics step]
    seed [0]
    [units]   length = "in" | "ft" | "m" | "cm" | "mm" ["in"];  angle = "deg" | "rad" ["deg"]
    [sim]     physics_hz [240]  control_hz [50, or physics_hz if lower]   (control_hz <= physics_hz)
    [field]   size [144 in]  walls [true]
    [[field.obstacles]]  shape = "box" | "circle" | "polygon" ["box"], x, y, heading [0],
              width + height (box) | radius (circle) | points = [[x, y], ...] (convex polygon),
              movable [false], mass [0.5 kg], friction [0.4, floor], name (for <name>_x keys)
    [robot]   preset [none: the strafer's numbers], mass (kg), length, width, wheel_radius,
              half_track, half_wheelbase, friction (mu), zero_power = "brake" | "float",
              battery_voltage [the motor's voltage] (V), encoder_cpr [0: exact] (counts
              per wheel revolution), encoder_noise [0] (angle,
              standard deviation per reading, drawn from `seed`),
              start = { x, y, heading } [origin]
    [robot.motor]   preset [the robot's motor], free_speed_rpm, stall_torque (N m at the wheel shaft),
                    stall_current (A), free_current (A), voltage (V), name ["custom" when numbers
                    are given without a preset]
    [robot.camera]  x, y, heading, fov [70 deg], range [144 in]
    [[points]]      name, x, y
    [[commands]]    exactly one of:
        power = [lf, lb, rb, rf] in [-1, 1], duration
        drive = { forward, strafe, turn } in [-1, 1], duration, frame = "robot" | "field"
        goto = { x, y, heading }, timeout [5 s], tolerance = { position, heading } or a number
               (the position tolerance) [0.5 in, 2 deg]
        wait = SECONDS
    [render]  width [1280 px, even, 160 to 7680]  fps [30]  layers [all]
              snapshots [["end"]; times within the run, 0 to end_time s]  gif [false]
    [[expect]]  at = "end" | SECONDS ["end"], any of x, y, heading, vx, vy, omega,
                odo_x, odo_y, odo_heading, <point>_robot_x, <point>_robot_y,
                <obstacle>_x, <obstacle>_y, <obstacle>_heading;
                tolerance = { position [1 in], heading [2 deg] } or a number (position).
                Speeds use the position tolerance per second, rates the heading one.

The command modifiers ``frame`` (drive), ``timeout`` and ``tolerance`` (goto) and
``duration`` (power, drive) may sit either beside the action on the command or inside
the action's inline table -- not both.

Checks beyond types and ranges: the robot's footprint, turned to its start heading,
must lie inside the field and clear of every obstacle; obstacles must lie inside the
field; goto targets too. These run on every part that read cleanly, so one bad
obstacle does not hide another's overlap. A key that is valid in another table says
where it belongs (``robot.duration: unknown key; 'duration' belongs at the top level
or in [[commands]]``); otherwise a near spelling is suggested.
"""

from __future__ import annotations

import difflib
import json
import math
import os
import re
import tomllib
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from kinematics import Pose, Transform
from sandbox.assets import scenarios_dir
from sandbox.config import (
    ANGLE_UNITS,
    LAYERS,
    LENGTH_UNITS,
    MAX_SECONDS,
    CameraConfig,
    DriveCommand,
    Expectation,
    FieldConfig,
    GotoCommand,
    MotorConfig,
    Obstacle,
    PowerCommand,
    RenderConfig,
    RobotConfig,
    ScenarioConfig,
    SimConfig,
    TrackedPoint,
    Units,
    WaitCommand,
)

__all__ = [
    "DEFAULT_SCENARIO",
    "MAX_SECONDS",
    "Problem",
    "ScenarioError",
    "apply_overrides",
    "bundled_scenarios",
    "expectation_keys",
    "load_scenario",
    "layer_problems",
    "load_scenario_text",
    "parse_scenario",
    "parse_set_option",
    "read_scenario_data",
    "resolve_scenario",
]

SET_SOURCE = "--set"
"""The source named in problems caused by an override rather than the file."""


@dataclass(frozen=True, slots=True)
class Problem:
    """One thing wrong with a scenario: where (file and key path) and what."""

    source: str
    path: str
    message: str

    def __str__(self) -> str:
        if self.source == SET_SOURCE:
            return f"{SET_SOURCE} {self.path}: {self.message}"
        if self.path:
            return f"{self.source}: {self.path}: {self.message}"
        return f"{self.source}: {self.message}"


class ScenarioError(ValueError):
    """A scenario that cannot run; `problems` lists every reason, `str()` one per line."""

    def __init__(self, problems: Sequence[Problem] | Problem):
        if isinstance(problems, Problem):
            problems = [problems]
        self.problems: tuple[Problem, ...] = tuple(problems)
        super().__init__("\n".join(str(p) for p in self.problems))

    def __reduce__(self):  # keep it picklable for ProcessPoolExecutor
        return (ScenarioError, (self.problems,))


# ----------------------------------------------------------------------------- showing values


def show(value: Any, limit: int = 60) -> str:
    """A value as a person would have written it in TOML, shortened to `limit` chars.

    >>> show(1.5), show(True), show("yd"), show([1, 2.5]), show({"x": 1})
    ('1.5', 'true', '"yd"', '[1, 2.5]', '{ x = 1 }')
    """
    text = _show(value, 0)
    if len(text) > limit:
        text = text[: limit - 3] + "..."
    return text


def _show(value: Any, depth: int) -> str:
    if depth > 4:
        return "..."
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        # TOML's basic-string escapes; anything unprintable too, so a message stays on one line.
        text = json.dumps(value, ensure_ascii=False)
        return "".join(c if c.isprintable() else f"\\u{ord(c):04x}" for c in text)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, Mapping):
        inner = ", ".join(f"{_bare_or_quoted(k)} = {_show(v, depth + 1)}" for k, v in list(value.items())[:8])
        return "{ " + inner + " }" if inner else "{}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_show(v, depth + 1) for v in list(value)[:8]) + ("]" if len(value) <= 8 else ", ...]")
    return str(value)


def _bare_or_quoted(key: Any) -> str:
    key = str(key)
    return key if re.fullmatch(r"[A-Za-z0-9_-]+", key) else _show(key, 0)


def _fmt(x: float) -> str:
    """A number for a message: integers without a point, others to 4 significant places."""
    if float(x).is_integer():
        return str(int(x))
    return f"{x:.4g}"


# ----------------------------------------------------------------------------- the walker


_MISSING = object()


_SYNONYMS = MappingProxyType(
    {"theta": "heading", "angle": "heading", "mu": "friction", "powers": "power", "rpm": "free_speed_rpm"}
)
"""Words people reach for that difflib would not match to the key they mean."""


def _homes(key: str, here: str) -> list[str]:
    """The tables other than `here` (a key path without indices) where `key` is valid,
    tables nested in `here` first; empty when it is valid nowhere else."""
    homes = [home for home, keys in _KEY_HOMES.items() if key in keys and home != here]
    nested = [home for home in homes if here and home.startswith(here + ".")]
    return nested or homes


def _home_label(home: str) -> str:
    """Where a table's keys go, as a person writes it: "at the top level", "in [[commands]]"."""
    if not home:
        return "at the top level"
    return f"in [[{home}]]" if home in _ARRAY_TABLES else f"in [{home}]"


def _suggest(key: str, allowed: Iterable[str], here: str | None = None) -> str:
    allowed = sorted(set(allowed))
    # Only for the named tables: inline ones (a goto's { x, y }, a tolerance) take few keys.
    homes = _homes(key, here) if here in _KEY_HOMES else []
    if homes:
        # A right key in the wrong table: say where it goes rather than guess a near spelling.
        labels = [_home_label(h) for h in homes]
        where = labels[0] if len(labels) == 1 else ", ".join(labels[:-1]) + " or " + labels[-1]
        return f"unknown key; '{key}' belongs {where}"
    if _SYNONYMS.get(key) in allowed:
        return f"unknown key; did you mean '{_SYNONYMS[key]}'?"
    close = difflib.get_close_matches(key, allowed, n=1, cutoff=0.6)
    if close:
        return f"unknown key; did you mean '{close[0]}'?"
    return "unknown key; valid keys here: " + ", ".join(allowed) if allowed else "unknown key; nothing is allowed here"


def _join(path: str, key: str | int) -> str:
    if isinstance(key, int):
        return f"{path}[{key}]"
    if not re.fullmatch(r"[A-Za-z0-9_-]+", key):
        key = show(key)
    return f"{path}.{key}" if path else key


class _Ctx:
    """Collects problems while one document is walked."""

    def __init__(self, source: str, set_paths: Iterable[str] = ()):
        self.source = source
        self.set_paths = tuple(set_paths)
        self.problems: list[Problem] = []

    def _from_set(self, path: str) -> bool:
        if not path:
            return False
        for s in self.set_paths:
            # The error is about the overridden key, or about a table the override changed.
            if path == s or path.startswith((s + ".", s + "[")) or s.startswith((path + ".", path + "[")):
                return True
        return False

    def error(self, path: str, message: str) -> None:
        source = SET_SOURCE if self._from_set(path) else self.source
        self.problems.append(Problem(source, path, message))

    # -- structure

    def keys(self, table: Mapping[str, Any], path: str, allowed: Iterable[str]) -> None:
        allowed = tuple(allowed)
        for key, value in table.items():
            if key not in allowed:
                here = re.sub(r"\[\d+\]", "", path)
                self.error(_join(path, key), f"{_suggest(str(key), allowed, here)} (got {show(value)})")

    def table(self, parent: Mapping[str, Any], path: str, key: str) -> dict[str, Any] | None:
        """parent[key] as a table, {} when absent, None (after an error) when not a table."""
        value = parent.get(key, _MISSING)
        if value is _MISSING:
            return {}
        if not isinstance(value, Mapping):
            self.error(_join(path, key), f"must be a table (got {show(value)})")
            return None
        return dict(value)

    def tables(self, parent: Mapping[str, Any], path: str, key: str) -> list[tuple[str, dict[str, Any]]]:
        """parent[key] as an array of tables, each with its own key path."""
        value = parent.get(key, _MISSING)
        if value is _MISSING:
            return []
        if isinstance(value, Mapping) or not isinstance(value, (list, tuple)):
            self.error(_join(path, key), f"must be an array of tables, [[{_join(path, key)}]] (got {show(value)})")
            return []
        out = []
        for i, item in enumerate(value):
            p = _join(_join(path, key), i)
            if not isinstance(item, Mapping):
                self.error(p, f"must be a table (got {show(item)})")
                continue
            out.append((p, dict(item)))
        return out

    # -- scalars

    def number(
        self,
        table: Mapping[str, Any],
        path: str,
        key: str,
        default: Any = _MISSING,
        *,
        gt: float | None = None,
        ge: float | None = None,
        le: float | None = None,
        lt: float | None = None,
        integer: bool = False,
        le_seconds: bool = False,
    ) -> Any:
        value = table.get(key, _MISSING)
        p = _join(path, key)
        if value is _MISSING:
            if default is _MISSING:
                self.error(p, "required key is missing")
                return None
            return default
        return self.check_number(value, p, gt=gt, ge=ge, le=le, lt=lt, integer=integer, le_seconds=le_seconds)

    def check_number(
        self, value: Any, p: str, *, gt=None, ge=None, le=None, lt=None, integer=False, le_seconds=False
    ) -> Any:
        """value as a float (or int), or None after recording what is wrong. `le_seconds`
        caps a time at `MAX_SECONDS`, with its own message."""
        if integer:
            if isinstance(value, bool) or not isinstance(value, int):
                self.error(p, f"must be an integer (got {show(value)})")
                return None
        elif isinstance(value, bool) or not isinstance(value, (int, float)):
            self.error(p, f"must be a number (got {show(value)})")
            return None
        try:
            number = float(value)
        except OverflowError:
            number = math.inf
        if not math.isfinite(number):
            self.error(p, f"must be a finite number (got {show(value)})")
            return None
        if ge is not None and le is not None and not ge <= number <= le:
            self.error(p, f"must be within [{_fmt(ge)}, {_fmt(le)}] (got {show(value)})")
            return None
        if gt is not None and le is not None and not gt < number <= le:
            self.error(p, f"must be within ({_fmt(gt)}, {_fmt(le)}] (got {show(value)})")
            return None
        if gt is not None and lt is not None and not gt < number < lt:
            self.error(p, f"must be within ({_fmt(gt)}, {_fmt(lt)}) (got {show(value)})")
            return None
        if gt is not None and le is None and lt is None and not number > gt:
            self.error(p, f"must be > {_fmt(gt)} (got {show(value)})")
            return None
        if ge is not None and le is None and not number >= ge:
            self.error(p, f"must be >= {_fmt(ge)} (got {show(value)})")
            return None
        if le is not None and ge is None and gt is None and not number <= le:
            self.error(p, f"must be <= {_fmt(le)} (got {show(value)})")
            return None
        if le_seconds and number > MAX_SECONDS:
            self.error(p, f"must be at most {_fmt(MAX_SECONDS)} s (got {show(value)})")
            return None
        return int(value) if integer else number

    def string(self, table: Mapping[str, Any], path: str, key: str, default: Any = _MISSING) -> Any:
        value = table.get(key, _MISSING)
        p = _join(path, key)
        if value is _MISSING:
            if default is _MISSING:
                self.error(p, "required key is missing")
                return None
            return default
        if not isinstance(value, str):
            self.error(p, f"must be a string (got {show(value)})")
            return None
        return value

    def boolean(self, table: Mapping[str, Any], path: str, key: str, default: bool) -> Any:
        value = table.get(key, _MISSING)
        if value is _MISSING:
            return default
        if not isinstance(value, bool):
            self.error(_join(path, key), f"must be true or false (got {show(value)})")
            return None
        return value

    def choice(self, table: Mapping[str, Any], path: str, key: str, choices: Iterable[str], default: Any) -> Any:
        choices = tuple(choices)
        value = table.get(key, _MISSING)
        if value is _MISSING:
            return default
        if not isinstance(value, str) or value not in choices:
            listed = ", ".join(f'"{c}"' for c in choices)
            hint = ""
            if isinstance(value, str):
                close = difflib.get_close_matches(value, choices, n=1, cutoff=0.6)
                if close:
                    hint = f'; did you mean "{close[0]}"?'
            self.error(_join(path, key), f"must be one of {listed}{hint} (got {show(value)})")
            return None
        return value


# ----------------------------------------------------------------------------- geometry checks


def _rect_corners(x: float, y: float, heading: float, length: float, width: float) -> list[tuple[float, float]]:
    """A length x width rectangle's corners, in the field frame, for a body at (x, y, heading)."""
    half = ((0.5, 0.5), (-0.5, 0.5), (-0.5, -0.5), (0.5, -0.5))
    return _placed(x, y, heading, [(ax * length, ay * width) for ax, ay in half])


def _placed(x: float, y: float, heading: float, pts: Iterable[tuple[float, float]]) -> list[tuple[float, float]]:
    """Points given in a body's own frame, in the field frame (field_from_body @ p)."""
    field_from_body = Transform.from_pose(x, y, heading)
    local = np.array(list(pts), dtype=float).reshape(-1, 2)
    return [(float(px), float(py)) for px, py in field_from_body @ local]


def _on_hull(point: tuple[float, float], hull: Sequence[tuple[float, float]]) -> bool:
    """True if `point` is a hull vertex or lies on a hull edge (a collinear vertex)."""
    px, py = point
    scale = max(max(abs(x), abs(y)) for x, y in hull) or 1.0
    for (ax, ay), (bx, by) in zip(hull, [*hull[1:], hull[0]]):
        cross = (bx - ax) * (py - ay) - (by - ay) * (px - ax)
        dot = (px - ax) * (bx - ax) + (py - ay) * (by - ay)
        if abs(cross) <= 1e-9 * scale * scale and -1e-12 <= dot <= (bx - ax) ** 2 + (by - ay) ** 2 + 1e-12:
            return True
    return False


def _convex_hull(pts: Sequence[tuple[float, float]]) -> list[tuple[float, float]]:
    pts = sorted(set(pts))
    if len(pts) <= 2:
        return list(pts)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple[float, float]] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[tuple[float, float]] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def _axes(poly: Sequence[tuple[float, float]]) -> list[tuple[float, float]]:
    out = []
    for i in range(len(poly)):
        (ax, ay), (bx, by) = poly[i], poly[(i + 1) % len(poly)]
        nx, ny = ay - by, bx - ax
        n = math.hypot(nx, ny)
        if n > 0:
            out.append((nx / n, ny / n))
    return out


def _project(poly: Sequence[tuple[float, float]], axis: tuple[float, float]) -> tuple[float, float]:
    d = [px * axis[0] + py * axis[1] for px, py in poly]
    return min(d), max(d)


def _polys_overlap(a: Sequence[tuple[float, float]], b: Sequence[tuple[float, float]]) -> bool:
    """Separating-axis test for two convex polygons (touching does not count)."""
    for axis in _axes(a) + _axes(b):
        amin, amax = _project(a, axis)
        bmin, bmax = _project(b, axis)
        if amax <= bmin + 1e-9 or bmax <= amin + 1e-9:
            return False
    return True


def _poly_circle_overlap(poly: Sequence[tuple[float, float]], cx: float, cy: float, r: float) -> bool:
    # Axes: the polygon's edge normals plus the direction from the nearest vertex to the centre.
    vx, vy = min(poly, key=lambda p: (p[0] - cx) ** 2 + (p[1] - cy) ** 2)
    extra = []
    d = math.hypot(cx - vx, cy - vy)
    if d > 0:
        extra.append(((cx - vx) / d, (cy - vy) / d))
    for axis in _axes(poly) + extra:
        pmin, pmax = _project(poly, axis)
        c = cx * axis[0] + cy * axis[1]
        if pmax <= c - r + 1e-9 or c + r <= pmin + 1e-9:
            return False
    return True


def _obstacle_outline(ob: Obstacle) -> tuple[str, Any]:
    """("poly", vertices) or ("circle", (x, y, r)) in the field frame, SI."""
    if ob.shape == "circle":
        return "circle", (ob.x, ob.y, ob.radius)
    return "poly", _placed(ob.x, ob.y, ob.heading, ob.local_vertices())


# ----------------------------------------------------------------------------- sections

_TOP_KEYS = ("name", "description", "duration", "seed", "units", "sim", "field", "robot", "points", "commands", "render", "expect")
_ROBOT_KEYS = (
    "preset", "name", "mass", "length", "width", "wheel_radius", "half_track", "half_wheelbase",
    "friction", "zero_power", "battery_voltage", "encoder_cpr", "encoder_noise", "start", "motor", "camera",
)  # fmt: skip
_MOTOR_KEYS = ("preset", "name", "free_speed_rpm", "stall_torque", "stall_current", "free_current", "voltage")
_OBSTACLE_KEYS = ("shape", "name", "x", "y", "heading", "width", "height", "radius", "points", "movable", "mass", "friction")
_ACTIONS = ("power", "drive", "goto", "wait")
_MODIFIERS = MappingProxyType(
    {"power": ("duration",), "drive": ("duration", "frame"), "goto": ("timeout", "tolerance"), "wait": ()}
)
_POSE_KEYS = ("x", "y", "heading", "vx", "vy", "omega")
_ODOMETRY_KEYS = ("odo_x", "odo_y", "odo_heading")
_START_KEYS = ("x", "y", "heading")
_CAMERA_KEYS = ("x", "y", "heading", "fov", "range")
_RENDER_KEYS = ("width", "fps", "layers", "snapshots", "gif")

_KEY_HOMES: dict[str, tuple[str, ...]] = {
    "": _TOP_KEYS,
    "units": ("length", "angle"),
    "sim": ("physics_hz", "control_hz"),
    "field": ("size", "walls", "obstacles"),
    "field.obstacles": _OBSTACLE_KEYS,
    "robot": _ROBOT_KEYS,
    "robot.motor": _MOTOR_KEYS,
    "robot.camera": _CAMERA_KEYS,
    "robot.start": _START_KEYS,
    "points": ("name", "x", "y"),
    "commands": _ACTIONS + tuple(sorted({m for mods in _MODIFIERS.values() for m in mods})),
    "render": _RENDER_KEYS,
    "expect": ("at", "tolerance") + _POSE_KEYS + _ODOMETRY_KEYS,
}
"""Each table (key path without indices) and its fixed keys: where a misplaced key belongs."""

_ARRAY_TABLES = frozenset({"field.obstacles", "points", "commands", "expect"})


def expectation_keys(points: Iterable[str] = (), obstacles: Iterable[str] = ()) -> tuple[str, ...]:
    """Every quantity an `[[expect]]` block may name, given the tracked point and named
    movable obstacle names.

    >>> expectation_keys(["p"])[-2:]
    ('p_robot_x', 'p_robot_y')
    """
    keys = list(_POSE_KEYS) + list(_ODOMETRY_KEYS)
    for name in obstacles:
        keys += [f"{name}_x", f"{name}_y", f"{name}_heading"]
    for name in points:
        keys += [f"{name}_robot_x", f"{name}_robot_y"]
    return tuple(keys)


def quantity_kind(key: str) -> str:
    """"length", "angle", "speed" or "rate": how an expectation key converts to SI.

    >>> quantity_kind("p_robot_x"), quantity_kind("omega"), quantity_kind("odo_heading")
    ('length', 'rate', 'angle')
    """
    if key in ("vx", "vy"):
        return "speed"
    if key == "omega":
        return "rate"
    if key == "heading" or key.endswith("_heading"):
        return "angle"
    return "length"


class _Loader:
    def __init__(self, ctx: _Ctx, data: Mapping[str, Any], default_name: str):
        self.ctx = ctx
        self.data = data
        self.default_name = default_name
        self.units = Units()
        # What [field] read cleanly, for the checks that need it even when the rest did not.
        self.field_size: float | None = FieldConfig().size
        self.good_obstacles: list[tuple[str, Obstacle]] = []
        self.good_snapshots: tuple[Any, ...] | None = None
        self.obstacle_names: list[str] = []

    # unit helpers that pass None through (a failed read)
    def L(self, v):  # noqa: N802 - reads like the maths: L(length)
        return None if v is None else self.units.length_to_si(v)

    def A(self, v):  # noqa: N802
        return None if v is None else self.units.angle_to_si(v)

    def show_len(self, si: float) -> str:
        return f"{_fmt(round(self.units.length_from_si(si), 4))} {self.units.length}"

    def build(self) -> ScenarioConfig | None:
        ctx, data = self.ctx, self.data
        ctx.keys(data, "", _TOP_KEYS)
        name = ctx.string(data, "", "name", self.default_name)
        if isinstance(name, str) and not name.strip():
            ctx.error("name", 'must not be empty (got "")')
        description = ctx.string(data, "", "description", "")
        seed = ctx.number(data, "", "seed", 0, ge=0, integer=True)

        self.units = self.read_units()
        sim = self.read_sim()
        field = self.read_field()
        robot = self.read_robot()
        points = self.read_points()
        commands = self.read_commands()
        duration = ctx.number(data, "", "duration", None, gt=0, le_seconds=True)
        render = self.read_render()

        timeline_end = 0.0
        if commands is not None:
            timeline_end = ScenarioConfig(commands=commands).timeline_end
        if duration is None and timeline_end > MAX_SECONDS:
            ctx.error("commands", f"the timeline lasts {_fmt(timeline_end)} s; a run is at most {_fmt(MAX_SECONDS)} s")
        if commands is not None and not commands and "duration" not in data:
            ctx.error("commands", "nothing to run: add at least one [[commands]] entry or a duration")
        end_time = duration if duration is not None else timeline_end
        # The run's length is known only when what sets it read cleanly.
        end_known = ("duration" in data and duration is not None) or ("duration" not in data and commands is not None)
        if duration is not None and sim is not None and duration * sim.physics_hz < 1 - 1e-9:
            ctx.error(
                "duration",
                f"must be at least one physics step, 1/physics_hz = {1 / sim.physics_hz:.3g} s (got {show(data['duration'])})",
            )
        if self.good_snapshots is not None and end_known:
            self.check_snapshots(self.good_snapshots, end_time)

        # The geometry checks run on whatever read cleanly, so one bad obstacle does not
        # hide another's overlap with the robot.
        if self.field_size is not None and robot is not None:
            self.check_start(self.field_size / 2, robot)
            if commands is not None:
                self.check_gotos(self.field_size / 2, commands)
        if robot is not None:
            self.check_start_clear(self.good_obstacles, robot)
        if points is not None:
            self.check_name_clashes(self.good_obstacles, points)
        expect = self.read_expect(points or (), self.obstacle_names, end_time)

        if ctx.problems:
            return None
        return ScenarioConfig(
            name=name,
            description=description,
            source=ctx.source,
            duration=duration,
            seed=seed,
            units=self.units,
            sim=sim,
            field=field,
            robot=robot,
            points=points,
            commands=commands,
            render=render,
            expect=expect,
        )

    # -- [units], [sim]

    def read_units(self) -> Units:
        ctx = self.ctx
        t = ctx.table(self.data, "", "units")
        if t is None:
            return Units()
        ctx.keys(t, "units", ("length", "angle"))
        length = ctx.choice(t, "units", "length", LENGTH_UNITS, "in")
        angle = ctx.choice(t, "units", "angle", ANGLE_UNITS, "deg")
        # On a bad unit keep going in the default so the rest is still checked.
        return Units(length=length or "in", angle=angle or "deg")

    def read_sim(self) -> SimConfig | None:
        ctx = self.ctx
        t = ctx.table(self.data, "", "sim")
        if t is None:
            return None
        ctx.keys(t, "sim", ("physics_hz", "control_hz"))
        d = SimConfig()
        physics = ctx.number(t, "sim", "physics_hz", d.physics_hz, gt=0, le=100_000)
        # Unset, the control rate is 50 Hz, or the physics rate if that is lower.
        default_control = d.control_hz if physics is None else min(d.control_hz, physics)
        control = ctx.number(t, "sim", "control_hz", default_control, gt=0, le=100_000)
        if physics is None or control is None:
            return None
        if control > physics:
            ctx.error("sim.control_hz", f"must not exceed sim.physics_hz = {_fmt(physics)} (got {_fmt(control)})")
            return None
        return SimConfig(physics_hz=physics, control_hz=control)

    # -- [field]

    def read_field(self) -> FieldConfig | None:
        ctx = self.ctx
        t = ctx.table(self.data, "", "field")
        if t is None:
            self.field_size = None
            return None
        ctx.keys(t, "field", ("size", "walls", "obstacles"))
        d = FieldConfig()
        size = self.L(ctx.number(t, "field", "size", self.units.length_from_si(d.size), gt=0))
        self.field_size = size
        walls = ctx.boolean(t, "field", "walls", d.walls)
        ok = size is not None and walls is not None
        seen_names: dict[str, str] = {}
        for p, ob in ctx.tables(t, "field", "obstacles"):
            raw_name = ob.get("name")
            if isinstance(raw_name, str) and re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", raw_name):
                # Known even when the obstacle has another error, so [[expect]] keys naming it still read.
                self.obstacle_names.append(raw_name)
            o = self.read_obstacle(p, ob)
            if o is None:
                ok = False
                continue
            if o.name:
                if o.name in seen_names:
                    ctx.error(_join(p, "name"), f"already used by {seen_names[o.name]} (got {show(o.name)})")
                seen_names[o.name] = p
            if size is not None:
                self.check_inside(p, o, size / 2)
            self.good_obstacles.append((p, o))
        if "obstacles" in t and not isinstance(t["obstacles"], (list, tuple)):
            ok = False
        if not ok:
            return None
        return FieldConfig(size=size, walls=walls, obstacles=tuple(o for _, o in self.good_obstacles))

    def read_obstacle(self, p: str, t: dict[str, Any]) -> Obstacle | None:
        ctx = self.ctx
        ctx.keys(t, p, _OBSTACLE_KEYS)
        d = Obstacle()
        shape = ctx.choice(t, p, "shape", ("box", "circle", "polygon"), "box")
        name = ctx.string(t, p, "name", "")
        if isinstance(name, str) and name and not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name):
            ctx.error(_join(p, "name"), f"must be a plain name (letters, digits, _) (got {show(name)})")
            name = None
        x = self.L(ctx.number(t, p, "x", 0.0))
        y = self.L(ctx.number(t, p, "y", 0.0))
        heading = self.A(ctx.number(t, p, "heading", 0.0))
        movable = ctx.boolean(t, p, "movable", d.movable)
        mass = ctx.number(t, p, "mass", d.mass, gt=0)
        friction = ctx.number(t, p, "friction", d.floor_friction, ge=0, le=10)
        width = height = radius = 0.0
        points: tuple[tuple[float, float], ...] = ()
        good = True
        wanted = {"box": ("width", "height"), "circle": ("radius",), "polygon": ("points",)}.get(shape or "", ())
        for key in ("width", "height", "radius", "points"):
            if key in t and shape is not None and key not in wanted:
                ctx.error(_join(p, key), f'does not apply to shape "{shape}" (it takes {", ".join(wanted)})')
                good = False
        if shape == "box":
            width = self.L(ctx.number(t, p, "width", gt=0))
            height = self.L(ctx.number(t, p, "height", gt=0))
            good = good and width is not None and height is not None
        elif shape == "circle":
            radius = self.L(ctx.number(t, p, "radius", gt=0))
            good = good and radius is not None
        elif shape == "polygon":
            points = self.read_polygon(p, t)
            good = good and points is not None
        if None in (shape, name, x, y, heading, movable, mass, friction) or not good:
            return None
        return Obstacle(
            shape=shape, x=x, y=y, heading=heading, width=width, height=height, radius=radius,
            points=points, movable=movable, mass=mass, floor_friction=friction, name=name,
        )  # fmt: skip

    def read_polygon(self, p: str, t: dict[str, Any]):
        ctx = self.ctx
        pts = t.get("points", _MISSING)
        pp = _join(p, "points")
        if pts is _MISSING:
            ctx.error(pp, "required key is missing")
            return None
        if not isinstance(pts, (list, tuple)) or len(pts) < 3:
            ctx.error(pp, f"must be an array of at least 3 [x, y] vertices (got {show(pts)})")
            return None
        out = []
        for i, v in enumerate(pts):
            vp = _join(pp, i)
            if not isinstance(v, (list, tuple)) or len(v) != 2:
                ctx.error(vp, f"must be an [x, y] pair (got {show(v)})")
                out = None
                continue
            vx = ctx.check_number(v[0], _join(vp, 0))
            vy = ctx.check_number(v[1], _join(vp, 1))
            if out is not None and vx is not None and vy is not None:
                out.append((self.L(vx), self.L(vy)))
            else:
                out = None
        if out is None:
            return None
        hull = _convex_hull(out)
        area = 0.5 * abs(sum(hull[i][0] * hull[i - 1][1] - hull[i - 1][0] * hull[i][1] for i in range(len(hull))))
        if len(hull) < 3 or area <= 1e-12:
            ctx.error(pp, f"vertices must enclose an area (got {show(pts)})")
            return None
        # pymunk collides with the convex hull of the points; a concave outline would be
        # drawn one way and hit another, so say so instead.
        for i, vertex in enumerate(out):
            if not _on_hull(vertex, hull):
                ctx.error(
                    _join(pp, i),
                    "makes the polygon concave; pymunk collides with the convex hull, so split the shape "
                    f"into convex obstacles (got {show(pts[i])})",
                )
                return None
        # Kept in hull order (counter-clockwise, no repeats), so what is drawn is what collides
        # even when the file lists the corners crossing over.
        return tuple(hull)

    def check_inside(self, p: str, ob: Obstacle, half: float) -> None:
        kind, geom = _obstacle_outline(ob)
        if kind == "circle":
            cx, cy, r = geom
            reach = max(abs(cx) + r, abs(cy) + r)
        else:
            reach = max(max(abs(px), abs(py)) for px, py in geom)
        if reach > half + 1e-9:
            where = f"x = {_fmt(round(self.units.length_from_si(ob.x), 4))}, y = {_fmt(round(self.units.length_from_si(ob.y), 4))}"
            self.ctx.error(p, f"obstacle reaches outside the field (walls at ±{self.show_len(half)}) (got {where})")

    # -- [robot]

    def read_robot(self) -> RobotConfig | None:
        ctx = self.ctx
        t = ctx.table(self.data, "", "robot")
        if t is None:
            return None
        ctx.keys(t, "robot", _ROBOT_KEYS)
        base = RobotConfig()
        preset_name = ctx.string(t, "robot", "preset", None)
        if preset_name is not None:
            base = self.preset("robot", preset_name, "robot.preset") or base
        u = self.units
        vals: dict[str, Any] = {}
        vals["name"] = ctx.string(t, "robot", "name", preset_name or base.name)
        vals["mass"] = ctx.number(t, "robot", "mass", base.mass, gt=0)
        for key in ("length", "width", "wheel_radius", "half_track", "half_wheelbase"):
            vals[key] = self.L(ctx.number(t, "robot", key, u.length_from_si(getattr(base, key)), gt=0))
        vals["friction"] = ctx.number(t, "robot", "friction", base.friction, gt=0, le=10)
        vals["zero_power"] = ctx.choice(t, "robot", "zero_power", ("brake", "float"), base.zero_power)
        if "battery_voltage" in t:  # absent means the motor's own rated voltage
            vals["battery_voltage"] = ctx.number(t, "robot", "battery_voltage", gt=0, le=48)
        vals["encoder_cpr"] = ctx.number(t, "robot", "encoder_cpr", base.encoder_cpr, ge=0)
        vals["encoder_noise"] = self.A(ctx.number(t, "robot", "encoder_noise", u.angle_from_si(base.encoder_noise), ge=0))
        vals["motor"] = self.read_motor(t, base.motor)
        vals["camera"] = self.read_camera(t, base.camera)
        vals["start"] = self.read_start(t)
        if any(v is _BAD for v in (vals["camera"],)) or any(
            v is None for k, v in vals.items() if k != "camera"
        ):
            return None
        return replace(base, **vals)

    def preset(self, kind: str, name: str, path: str):
        """The named robot or motor preset, or None after an error."""
        from sandbox import presets  # imported late: it reads the preset files

        table = presets.robot_presets() if kind == "robot" else presets.motor_presets()
        if name not in table:
            close = difflib.get_close_matches(name, list(table), n=1, cutoff=0.5)
            hint = f'; did you mean "{close[0]}"?' if close else ""
            listed = ", ".join(f'"{n}"' for n in table)
            self.ctx.error(path, f"unknown {kind} preset{hint} (known: {listed}) (got {show(name)})")
            return None
        return presets.robot_preset(name) if kind == "robot" else presets.motor_preset(name)

    def read_motor(self, robot: dict[str, Any], base: MotorConfig) -> MotorConfig | None:
        ctx = self.ctx
        t = ctx.table(robot, "robot", "motor")
        if t is None:
            return None
        p = "robot.motor"
        ctx.keys(t, p, _MOTOR_KEYS)
        preset_name = ctx.string(t, p, "preset", None)
        if preset_name is not None:
            base = self.preset("motor", preset_name, "robot.motor.preset") or base
        # Numbers given without a preset make a motor of the file's own: naming it after
        # the default preset would blame that motor in messages about this one.
        own = preset_name is None and any(k in t for k in _MOTOR_KEYS if k not in ("preset", "name"))
        vals = {
            "name": ctx.string(t, p, "name", preset_name or ("custom" if own else base.name)),
            "free_speed_rpm": ctx.number(t, p, "free_speed_rpm", base.free_speed_rpm, gt=0),
            "stall_torque": ctx.number(t, p, "stall_torque", base.stall_torque, gt=0),
            "stall_current": ctx.number(t, p, "stall_current", base.stall_current, gt=0),
            "free_current": ctx.number(t, p, "free_current", base.free_current, ge=0),
            "voltage": ctx.number(t, p, "voltage", base.voltage, gt=0),
        }
        if any(v is None for v in vals.values()):
            return None
        if vals["free_current"] >= vals["stall_current"]:
            ctx.error(
                f"{p}.free_current",
                f"must be below stall_current = {_fmt(vals['stall_current'])} A (got {_fmt(vals['free_current'])})",
            )
            return None
        return replace(base, **vals)

    def read_camera(self, robot: dict[str, Any], base: CameraConfig | None):
        ctx = self.ctx
        if "camera" not in robot:
            return base
        t = ctx.table(robot, "robot", "camera")
        if t is None:
            return _BAD
        p = "robot.camera"
        ctx.keys(t, p, _CAMERA_KEYS)
        d = base or CameraConfig()
        u = self.units
        x = self.L(ctx.number(t, p, "x", u.length_from_si(d.x)))
        y = self.L(ctx.number(t, p, "y", u.length_from_si(d.y)))
        heading = self.A(ctx.number(t, p, "heading", u.angle_from_si(d.heading)))
        fov = self.A(ctx.number(t, p, "fov", u.angle_from_si(d.fov), gt=0, lt=u.angle_from_si(math.pi)))
        rng = self.L(ctx.number(t, p, "range", u.length_from_si(d.range), gt=0))
        if None in (x, y, heading, fov, rng):
            return _BAD
        return CameraConfig(x=x, y=y, heading=heading, fov=fov, range=rng)

    def read_start(self, robot: dict[str, Any]) -> Pose | None:
        ctx = self.ctx
        t = ctx.table(robot, "robot", "start")
        if t is None:
            return None
        ctx.keys(t, "robot.start", _START_KEYS)
        x = self.L(ctx.number(t, "robot.start", "x", 0.0))
        y = self.L(ctx.number(t, "robot.start", "y", 0.0))
        heading = self.A(ctx.number(t, "robot.start", "heading", 0.0))
        if None in (x, y, heading):
            return None
        return Pose(x, y, heading)

    def _start_got(self, start: Pose) -> str:
        u = self.units
        return (
            f"{{ x = {_fmt(round(u.length_from_si(start.x), 4))}, y = {_fmt(round(u.length_from_si(start.y), 4))}, "
            f"heading = {_fmt(round(u.angle_from_si(start.theta), 4))} }}"
        )

    def check_start(self, half: float, robot: RobotConfig) -> None:
        start = robot.start
        corners = _rect_corners(start.x, start.y, start.theta, robot.length, robot.width)
        if max(max(abs(cx), abs(cy)) for cx, cy in corners) > half + 1e-9:
            self.ctx.error(
                "robot.start",
                f"the robot's {self.show_len(robot.length)} x {self.show_len(robot.width)} footprint, turned to its "
                f"heading, reaches outside the field (walls at ±{self.show_len(half)}) (got {self._start_got(start)})",
            )

    def check_start_clear(self, obstacles: Sequence[tuple[str, Obstacle]], robot: RobotConfig) -> None:
        """The start footprint against each obstacle that read cleanly (key path, obstacle)."""
        start = robot.start
        corners = _rect_corners(start.x, start.y, start.theta, robot.length, robot.width)
        for path, ob in obstacles:
            kind, geom = _obstacle_outline(ob)
            hit = _poly_circle_overlap(corners, *geom) if kind == "circle" else _polys_overlap(corners, geom)
            if hit:
                label = f'"{ob.name}"' if ob.name else path
                self.ctx.error(
                    "robot.start",
                    f"the robot's footprint overlaps obstacle {label} at the start (got {self._start_got(start)})",
                )

    def check_name_clashes(self, obstacles: Sequence[tuple[str, Obstacle]], points) -> None:
        """An obstacle's <name>_x must not mean something else already (odo_x, p_robot_x)."""
        taken = set(expectation_keys([p.name for p in points]))
        for path, ob in obstacles:
            if not ob.name:
                continue
            clash = sorted(taken & {f"{ob.name}_x", f"{ob.name}_y", f"{ob.name}_heading"})
            if clash:
                self.ctx.error(
                    _join(path, "name"),
                    f'would make "{clash[0]}" ambiguous in [[expect]] and the CSV; pick another name (got {show(ob.name)})',
                )

    def check_gotos(self, half: float, commands) -> None:
        for i, c in enumerate(commands):
            if isinstance(c, GotoCommand) and max(abs(c.x), abs(c.y)) > half:
                u = self.units
                got = f"x = {_fmt(round(u.length_from_si(c.x), 4))}, y = {_fmt(round(u.length_from_si(c.y), 4))}"
                self.ctx.error(
                    f"commands[{i}].goto", f"target lies outside the field (walls at ±{self.show_len(half)}) (got {got})"
                )

    # -- [[points]]

    def read_points(self) -> tuple[TrackedPoint, ...] | None:
        ctx = self.ctx
        out = []
        ok = True
        seen: dict[str, str] = {}
        for p, t in ctx.tables(self.data, "", "points"):
            ctx.keys(t, p, ("name", "x", "y"))
            name = ctx.string(t, p, "name")
            if isinstance(name, str):
                if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name):
                    ctx.error(_join(p, "name"), f"must be a plain name (letters, digits, _), used in CSV columns (got {show(name)})")
                    name = None
                elif name in seen:
                    ctx.error(_join(p, "name"), f"already used by {seen[name]} (got {show(name)})")
                    name = None
                else:
                    seen[name] = p
            x = self.L(ctx.number(t, p, "x"))
            y = self.L(ctx.number(t, p, "y"))
            if None in (name, x, y):
                ok = False
                continue
            out.append(TrackedPoint(name=name, x=x, y=y))
        if "points" in self.data and not isinstance(self.data["points"], (list, tuple)):
            ok = False
        return tuple(out) if ok else None

    # -- [[commands]]

    def read_commands(self):
        ctx = self.ctx
        if "commands" in self.data and (
            isinstance(self.data["commands"], Mapping) or not isinstance(self.data["commands"], (list, tuple))
        ):
            ctx.tables(self.data, "", "commands")  # records the type error
            return None
        out = []
        ok = True
        for p, t in ctx.tables(self.data, "", "commands"):
            c = self.read_command(p, t)
            if c is None:
                ok = False
            else:
                out.append(c)
        if ok and len(out) != len(self.data.get("commands", ())):
            ok = False
        return tuple(out) if ok else None

    def read_command(self, p: str, t: dict[str, Any]):
        ctx = self.ctx
        actions = [a for a in _ACTIONS if a in t]
        all_mods = sorted({m for mods in _MODIFIERS.values() for m in mods})
        if len(actions) != 1:
            ctx.keys(t, p, _ACTIONS + tuple(all_mods))
            got = ", ".join(actions) if actions else "none"
            ctx.error(p, f"needs exactly one of power, drive, goto, wait (got {got})")
            return None
        action = actions[0]
        mods = _MODIFIERS[action]
        for m in all_mods:
            if m in t and m not in mods:
                takes = f"it takes {', '.join(mods)}" if mods else "it takes only the number of seconds"
                ctx.error(_join(p, m), f"does not apply to a {action} command ({takes}) (got {show(t[m])})")
        ctx.keys(t, p, (action,) + tuple(all_mods))
        value = t[action]
        ap = _join(p, action)

        # Modifiers may sit beside the action or inside its inline table.
        merged: dict[str, Any] = {}
        where: dict[str, str] = {}
        for m in mods:
            if m in t:
                merged[m] = t[m]
                where[m] = p
        if isinstance(value, Mapping):
            for m in mods:
                if m in value:
                    if m in merged:
                        ctx.error(_join(ap, m), f"given twice: here and as {_join(p, m)}; keep one")
                        return None
                    merged[m] = value[m]
                    where[m] = ap

        def mod_number(m, default=_MISSING, **kw):
            return ctx.number(merged, where.get(m, p), m, default, **kw)

        if action == "wait":
            seconds = ctx.check_number(value, ap, gt=0, le_seconds=True)
            return None if seconds is None else WaitCommand(duration=seconds)

        if action == "power":
            if not isinstance(value, (list, tuple)) or len(value) != 4:
                ctx.error(ap, f"must be an array of 4 powers [lf, lb, rb, rf] (got {show(value)})")
                mod_number("duration", gt=0, le_seconds=True)
                return None
            powers = [ctx.check_number(v, _join(ap, i), ge=-1, le=1) for i, v in enumerate(value)]
            duration = mod_number("duration", gt=0, le_seconds=True)
            if None in powers or duration is None:
                return None
            return PowerCommand(powers=tuple(powers), duration=duration)

        if not isinstance(value, Mapping):
            keys = "{ forward, strafe, turn }" if action == "drive" else "{ x, y, heading }"
            ctx.error(ap, f"must be an inline table {keys} (got {show(value)})")
            for m in ("duration", "timeout"):
                if m in mods:
                    mod_number(m, None, gt=0, le_seconds=True)
            return None

        if action == "drive":
            ctx.keys(value, ap, ("forward", "strafe", "turn") + mods)
            fwd = ctx.number(value, ap, "forward", 0.0, ge=-1, le=1)
            strafe = ctx.number(value, ap, "strafe", 0.0, ge=-1, le=1)
            turn = ctx.number(value, ap, "turn", 0.0, ge=-1, le=1)
            frame = ctx.choice(merged, where.get("frame", p), "frame", ("robot", "field"), "robot")
            duration = mod_number("duration", gt=0, le_seconds=True)
            if None in (fwd, strafe, turn, frame, duration):
                return None
            return DriveCommand(forward=fwd, strafe=strafe, turn=turn, frame=frame, duration=duration)

        # goto
        ctx.keys(value, ap, ("x", "y", "heading") + mods)
        d = GotoCommand(0.0, 0.0, 0.0)
        u = self.units
        x = self.L(ctx.number(value, ap, "x"))
        y = self.L(ctx.number(value, ap, "y"))
        heading = self.A(ctx.number(value, ap, "heading"))
        timeout = mod_number("timeout", d.timeout, gt=0, le_seconds=True)
        pos_tol, head_tol = d.position_tolerance, d.heading_tolerance
        if "tolerance" in merged:
            tol = merged["tolerance"]
            tp = _join(where["tolerance"], "tolerance")
            if isinstance(tol, Mapping):
                ctx.keys(tol, tp, ("position", "heading"))
                pos_tol = self.L(ctx.number(tol, tp, "position", u.length_from_si(pos_tol), gt=0))
                head_tol = self.A(ctx.number(tol, tp, "heading", u.angle_from_si(head_tol), gt=0))
            else:
                # A bare number is the position tolerance, the one people mean most often.
                pos_tol = self.L(ctx.check_number(tol, tp, gt=0))
        if None in (x, y, heading, timeout, pos_tol, head_tol):
            return None
        return GotoCommand(
            x=x, y=y, heading=heading, timeout=timeout, position_tolerance=pos_tol, heading_tolerance=head_tol
        )

    # -- [render]

    def read_render(self) -> RenderConfig | None:
        ctx = self.ctx
        t = ctx.table(self.data, "", "render")
        if t is None:
            return None
        ctx.keys(t, "render", _RENDER_KEYS)
        d = RenderConfig()
        width = ctx.number(t, "render", "width", d.width, integer=True)
        # H.264 in yuv420p halves the colour planes, so the MP4 needs even sides; an odd
        # width would be padded there and not in the PNGs.
        if width is not None and (width < 160 or width % 2):
            ctx.error("render.width", f"must be an even number of pixels >= 160 (got {width})")
            width = None
        elif width is not None and width > 7680:
            ctx.error("render.width", f"must be at most 7680 pixels (got {width})")
            width = None
        fps = ctx.number(t, "render", "fps", d.fps, gt=0, le=240)
        gif = ctx.boolean(t, "render", "gif", d.gif)
        layers = read_layers(ctx, t.get("layers", _MISSING), "render.layers", d.layers)
        snapshots = self.read_snapshots(t.get("snapshots", _MISSING), d.snapshots)
        self.good_snapshots = snapshots  # checked against the run's length even if [render] fails
        if None in (width, fps, gif, layers, snapshots):
            return None
        return RenderConfig(width=width, fps=fps, layers=layers, snapshots=snapshots, gif=gif)

    def read_snapshots(self, value: Any, default):
        ctx, p = self.ctx, "render.snapshots"
        if value is _MISSING:
            return default
        if isinstance(value, str):
            value = [value]
        if not isinstance(value, (list, tuple)):
            ctx.error(p, f'must be an array of times in seconds and/or "end" (got {show(value)})')
            return None
        out: list[Any] = []
        for i, v in enumerate(value):
            if v == "end":
                out.append("end")
            elif isinstance(v, str):
                ctx.error(_join(p, i), f'must be a time in seconds or "end" (got {show(v)})')
                out = None  # type: ignore[assignment]
                break
            else:
                s = ctx.check_number(v, _join(p, i), ge=0)
                if s is None:
                    return None
                out.append(s)
        return tuple(out) if out is not None else None

    def check_snapshots(self, snapshots: Sequence[Any], end_time: float) -> None:
        """Snapshot times must fall in the run, 0 to `end_time` s (the longest it can last)."""
        for i, when in enumerate(snapshots):
            if when != "end" and when > end_time + 1e-9:
                self.ctx.error(
                    _join("render.snapshots", i), f"must be within the run, 0 to {_fmt(end_time)} s (got {_fmt(when)})"
                )

    # -- [[expect]]

    def read_expect(self, points, obstacle_names: Sequence[str], end_time: float):
        ctx = self.ctx
        keys = expectation_keys([p.name for p in points], dict.fromkeys(obstacle_names))
        u = self.units
        d = Expectation()
        out = []
        for p, t in ctx.tables(self.data, "", "expect"):
            ctx.keys(t, p, ("at", "tolerance") + keys)
            at: Any = t.get("at", "end")
            if isinstance(at, str):
                if at != "end":
                    ctx.error(_join(p, "at"), f'must be "end" or a time in seconds (got {show(at)})')
                    at = None
            else:
                at = ctx.check_number(at, _join(p, "at"), ge=0)
                if at is not None and end_time > 0 and at > end_time + 1e-9:
                    ctx.error(_join(p, "at"), f"must be within the run, [0, {_fmt(end_time)}] s (got {show(t['at'])})")
                    at = None
            pos_tol, head_tol = d.position, d.heading
            tp = _join(p, "tolerance")
            raw_tol = t.get("tolerance", _MISSING)
            if isinstance(raw_tol, (int, float)) and not isinstance(raw_tol, bool):
                # A bare number is the position tolerance, the one people mean most often.
                pos_tol = self.L(ctx.check_number(raw_tol, tp, gt=0))
            else:
                tol = ctx.table(t, p, "tolerance")
                if tol is None:
                    pos_tol = None
                else:
                    ctx.keys(tol, tp, ("position", "heading"))
                    pos_tol = self.L(ctx.number(tol, tp, "position", u.length_from_si(pos_tol), gt=0))
                    head_tol = self.A(ctx.number(tol, tp, "heading", u.angle_from_si(head_tol), gt=0))
            targets = []
            for key in keys:
                if key not in t:
                    continue
                v = ctx.check_number(t[key], _join(p, key))
                if v is None:
                    continue
                kind = quantity_kind(key)
                targets.append((key, self.L(v) if kind in ("length", "speed") else self.A(v)))
            if not any(k in t for k in keys):
                ctx.error(p, "names nothing to check: add x, y, heading, vx, vy, omega, odo_x, odo_y, odo_heading, "
                    "a point's <name>_robot_x/_y or an obstacle's <name>_x/_y/_heading")
                continue
            if at is None or pos_tol is None or head_tol is None or len(targets) != sum(k in t for k in keys):
                continue
            out.append(Expectation(at=at, targets=tuple(targets), position=pos_tol, heading=head_tol))
        return tuple(out)


_BAD = object()


def read_layers(ctx: _Ctx, value: Any, path: str, default):
    """A `layers` value (array of names, or a comma-separated string) as a tuple in drawing order."""
    if value is _MISSING:
        return default
    if isinstance(value, str):
        value = [v.strip() for v in value.split(",") if v.strip()]
    if not isinstance(value, (list, tuple)):
        ctx.error(path, f"must be an array of layer names from {', '.join(LAYERS)} (got {show(value)})")
        return None
    problems = layer_problems(value)
    for i, message in problems:
        ctx.error(_join(path, i), message)
    if problems:
        return None
    return tuple(layer for layer in LAYERS if layer in value)


def layer_problems(names: Sequence[Any]) -> list[tuple[int, str]]:
    """(index, message) for every name in `names` that is not a render layer; the file's
    `[render] layers` and the CLI's `--layers` report through this one check.

    >>> layer_problems(["field", "robto"])
    [(1, 'unknown layer; did you mean "robot"? known: field, robot, axes, camera, points, vectors, forces, trail, odometry, hud (got "robto")')]
    """
    out = []
    for i, v in enumerate(names):
        if not isinstance(v, str) or v not in LAYERS:
            close = difflib.get_close_matches(v, LAYERS, n=1, cutoff=0.6) if isinstance(v, str) else []
            hint = f'did you mean "{close[0]}"? ' if close else ""
            out.append((i, f"unknown layer; {hint}known: {', '.join(LAYERS)} (got {show(v)})"))
    return out


# ----------------------------------------------------------------------------- overrides

_TOKEN = re.compile(r"([A-Za-z0-9_-]+)|\[(\d+)\]")


def _split_key_path(path: str) -> list[str | int] | None:
    """"commands[2].power[1]" -> ["commands", 2, "power", 1]; None if malformed."""
    parts: list[str | int] = []
    pos = 0
    expect_sep = False
    while pos < len(path):
        if expect_sep:
            if path[pos] == ".":
                pos += 1
                expect_sep = False
                continue
            if path[pos] != "[":
                return None
        m = _TOKEN.match(path, pos)
        if not m:
            return None
        if m.group(2) is not None:
            parts.append(int(m.group(2)))
        elif m.group(1).isdigit():
            parts.append(int(m.group(1)))
        else:
            if expect_sep:
                return None
            parts.append(m.group(1))
        pos = m.end()
        expect_sep = True
    if not parts or not expect_sep or not isinstance(parts[0], str):
        return None
    return parts


def _canonical(parts: Sequence[str | int]) -> str:
    out = ""
    for part in parts:
        out = _join(out, part)
    return out


def parse_set_option(text: str) -> tuple[str, Any]:
    """A `--set key.path=value` argument as (key path, value); the value is read as a TOML
    value, falling back to the plain string.

    >>> parse_set_option("robot.mass=12.5"), parse_set_option("name=my run")
    (('robot.mass', 12.5), ('name', 'my run'))
    >>> parse_set_option("robot.start={ x = 1, y = 2, heading = 0 }")[1]
    {'x': 1, 'y': 2, 'heading': 0}
    """
    key, sep, raw = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise ScenarioError(Problem(SET_SOURCE, text, "must look like key.path=value"))
    raw = raw.strip()
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return key, value


def apply_overrides(data: dict[str, Any], overrides: Mapping[str, Any]) -> tuple[dict[str, Any], tuple[str, ...]]:
    """`data` with each dotted key path set to its value (a deep copy; `data` is left alone).

    Missing tables on the way are created; a list index may point one past the end to
    add an entry. Returns the new document and the canonical key paths set.

    >>> apply_overrides({"robot": {"mass": 10}}, {"robot.mass": 12, "commands[0].wait": 1})[0]
    {'robot': {'mass': 12}, 'commands': [{'wait': 1}]}
    """
    import copy

    doc = copy.deepcopy(data)
    problems = []
    paths = []
    for key, value in overrides.items():
        parts = _split_key_path(str(key))
        if parts is None:
            problems.append(Problem(SET_SOURCE, str(key), "is not a key path like robot.mass or commands[0].duration"))
            continue
        node: Any = doc
        bad = None
        for i, (part, nxt) in enumerate(zip(parts, list(parts[1:]) + [None], strict=True)):
            here = _canonical(parts[: i + 1])
            last = nxt is None
            fresh: Any = value if last else ([] if isinstance(nxt, int) else {})
            if isinstance(part, int):
                if not isinstance(node, list):
                    bad = (here, f"{_canonical(parts[:i]) or 'this'} is not an array")
                    break
                if part > len(node):
                    bad = (here, f"index out of range (the array has {len(node)} entries)")
                    break
                if part == len(node):
                    node.append(fresh)
                elif last:
                    node[part] = value
                node = node[part]
            else:
                if not isinstance(node, dict):
                    bad = (here, f"{_canonical(parts[:i])} is not a table (got {show(node)})")
                    break
                if last or part not in node:
                    node[part] = fresh
                node = node[part]
        if bad:
            problems.append(Problem(SET_SOURCE, *bad))
            continue
        paths.append(_canonical(parts))
    if problems:
        raise ScenarioError(problems)
    return doc, tuple(paths)


# ----------------------------------------------------------------------------- entry points


def parse_scenario(
    data: Mapping[str, Any], source: str = "<memory>", *, set_paths: Iterable[str] = (), default_name: str | None = None
) -> ScenarioConfig:
    """A parsed TOML document (a dict) as a validated `ScenarioConfig`.

    Raises `ScenarioError` listing every problem; nothing else for any input.
    """
    ctx = _Ctx(source, set_paths)
    if not isinstance(data, Mapping):
        raise ScenarioError(Problem(source, "", f"must be a TOML document (got {show(data)})"))
    stem = default_name or (Path(source).stem if source and not source.startswith("<") else "untitled")
    cfg = _Loader(ctx, data, stem).build()
    if ctx.problems or cfg is None:
        if not ctx.problems:  # pragma: no cover - every None path records a problem
            ctx.error("", "invalid scenario")
        raise ScenarioError(ctx.problems)
    return cfg


def _toml_problem(source: str, err: tomllib.TOMLDecodeError) -> Problem:
    msg = str(err)
    m = re.search(r"\s*\(at line (\d+), column (\d+)\)\s*$", msg)
    if m:
        return Problem(source, f"line {m.group(1)}, column {m.group(2)}", f"invalid TOML: {msg[: m.start()]}")
    m = re.search(r"\s*\(at end of document\)\s*$", msg)
    if m:
        return Problem(source, "end of file", f"invalid TOML: {msg[: m.start()]}")
    return Problem(source, "", f"invalid TOML: {msg}")


def load_scenario_text(text: str, source: str = "<memory>", overrides: Mapping[str, Any] | None = None) -> ScenarioConfig:
    """A scenario from TOML text; `source` names it in errors."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ScenarioError(_toml_problem(source, err)) from None
    set_paths: tuple[str, ...] = ()
    if overrides:
        data, set_paths = apply_overrides(data, overrides)
    return parse_scenario(data, source, set_paths=set_paths)


DEFAULT_SCENARIO = "default"
"""The bundled demo `sandbox run` plays with no arguments (`assets/scenarios/default.toml`)."""


def bundled_scenarios() -> dict[str, Path]:
    """Bundled scenario names (file stems) and their paths, sorted by name."""
    folder = scenarios_dir()
    if not folder.is_dir():
        return {}
    return {p.stem: p for p in sorted(folder.glob("*.toml"))}


def resolve_scenario(path_or_name: str | os.PathLike[str]) -> tuple[Path, str]:
    """The file to read and the name to show in errors, for a path or a bundled name."""
    path = Path(path_or_name)
    if path.is_file():
        return path, str(path_or_name)
    bundled = bundled_scenarios()
    name = str(path_or_name)
    stem = name[:-5] if name.endswith(".toml") else name
    if os.sep not in name and "/" not in name and stem in bundled:
        return bundled[stem], bundled[stem].name
    close = difflib.get_close_matches(stem, list(bundled), n=1, cutoff=0.6)
    hint = f'; did you mean the bundled "{close[0]}"?' if close else ""
    if path.is_dir():
        raise ScenarioError(Problem(name, "", "is a folder, not a scenario file"))
    raise ScenarioError(Problem(name, "", f"no such file or bundled scenario{hint} (see `sandbox list`)"))


def read_scenario_data(path_or_name: str | os.PathLike[str]) -> tuple[dict[str, Any], str, Path]:
    """The TOML document of a scenario file or bundled name: (dict, display name, path)."""
    path, source = resolve_scenario(path_or_name)
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as err:
        raise ScenarioError(Problem(source, "", f"is not UTF-8 text ({err.reason} at byte {err.start})")) from None
    except OSError as err:
        raise ScenarioError(Problem(source, "", f"cannot be read ({err.strerror})")) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ScenarioError(_toml_problem(source, err)) from None
    return data, source, path


def load_scenario(path_or_name: str | os.PathLike[str], overrides: Mapping[str, Any] | None = None) -> ScenarioConfig:
    """Read, override and validate a scenario file (a path, or a bundled scenario's name).

    `overrides` maps dotted key paths (``"robot.mass"``, ``"commands[0].duration"``) to
    values, as `--set` does; problems they cause name ``--set`` and the key.
    """
    data, source, path = read_scenario_data(path_or_name)
    set_paths: tuple[str, ...] = ()
    if overrides:
        data, set_paths = apply_overrides(data, overrides)
    return parse_scenario(data, source, set_paths=set_paths, default_name=path.stem)

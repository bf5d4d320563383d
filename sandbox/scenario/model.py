"""The scenario file, declared once: pydantic models in the file's own units.

Lengths are in the file's ``[units] length`` and angles in its ``[units] angle``; a default
shown here is in inches and degrees (and converts as such whatever the file's units).
`sandbox.scenario.convert` turns a validated `Scenario` into the SI `ScenarioConfig`.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Mapping
from typing import Annotated, Any, ClassVar, Literal

from pydantic import BaseModel, ConfigDict, Discriminator, Field, Tag, ValidationError, model_validator
from pydantic_core import core_schema

from sandbox.checks import fmt_number, number_problem
from sandbox.config import ANGLE_UNITS, LAYERS, LENGTH_UNITS, MAX_SECONDS
from sandbox.scenario.problems import LAST, choice_message, issue, issues, show

PLAIN_NAME = r"^[A-Za-z_][A-Za-z0-9_]*$"


class Num:
    """A number field: finite, within bounds, an integer if asked; `cap` is a further upper
    bound with its own words ("must be at most 3600 s"). The one number check of the file."""

    def __init__(self, *, gt=None, ge=None, lt=None, le=None, integer=False, cap=None, unit=""):
        self.bounds = dict(gt=gt, ge=ge, lt=lt, le=le)
        self.integer, self.cap, self.unit = integer, cap, unit

    def __get_pydantic_core_schema__(self, source, handler):
        return core_schema.no_info_plain_validator_function(self.validate)

    def __get_pydantic_json_schema__(self, schema, handler):
        names = dict(gt="exclusiveMinimum", ge="minimum", lt="exclusiveMaximum", le="maximum")
        out = {"type": "integer" if self.integer else "number"}
        out.update({names[k]: v for k, v in self.bounds.items() if v is not None})
        if self.cap is not None:
            out["maximum"] = self.cap
        return out

    def validate(self, value):
        problem = number_problem(value, integer=self.integer, **self.bounds)
        if problem:
            raise issue(f"{problem} (got {show(value)})")
        number = int(value) if self.integer else float(value)
        if self.cap is not None and number > self.cap:
            raise issue(f"must be at most {fmt_number(self.cap)} {self.unit} (got {show(value)})")
        return number


class Check:
    """A field checked by `test(value) -> problem or None` before (or, `after`, once typed;
    or, `soft`, beside) the rest of its validation; `then` maps a value that passed."""

    def __init__(self, test, after=False, schema: Mapping[str, Any] | None = None, then=None, soft=False):
        self.test, self.after, self.schema, self.then, self.soft = test, after, dict(schema or {}), then, soft

    def __get_pydantic_core_schema__(self, source, handler):
        if self.soft:
            return core_schema.no_info_wrap_validator_function(self.beside, handler(source))
        kind = core_schema.no_info_after_validator_function if self.after else core_schema.no_info_before_validator_function
        return kind(self.validate, handler(source))

    def beside(self, value, handler):
        problem = self.test(value)
        try:
            out = handler(value)
        except ValidationError as err:
            raise issues([], also=err) if problem is None else issues([], also=problem, more=err) from None
        if problem is not None:
            raise problem
        return out

    def __get_pydantic_json_schema__(self, schema, handler):
        return {**handler(schema), **self.schema}

    def validate(self, value):
        problem = self.test(value)
        if problem:
            raise problem if isinstance(problem, Exception) else issue(f"{problem} (got {show(value)})")
        return value if self.then is None else self.then(value)


def choice(*values: str, synonyms: Mapping[str, str] | None = None) -> Any:
    def test(v):
        return None if isinstance(v, str) and v in values else issue(choice_message(v, values, synonyms))

    return Annotated[str, Check(test), Field(json_schema_extra={"enum": list(values)})]


def plain_name(message: str, empty: bool = True) -> Any:
    def test(v):
        return None if (empty and not v) or re.fullmatch(PLAIN_NAME, v) else message

    return Annotated[str, Check(test, after=True, schema={"pattern": PLAIN_NAME})]


def shaped(test, message: str) -> Check:
    return Check(lambda v: None if test(v) else message)


def _is_table(v) -> bool:
    return isinstance(v, Mapping)


Number = Annotated[float, Num()]
Positive = Annotated[float, Num(gt=0)]
Seconds = Annotated[float, Num(gt=0, cap=MAX_SECONDS, unit="s")]
Unit = Annotated[float, Num(ge=-1, le=1)]
Rate = Annotated[float, Num(gt=0, le=100_000)]
Friction = Annotated[float, Num(gt=0, le=10)]


class Table(BaseModel):
    """A TOML table: no unknown keys, no type coercion ("1" is not 1)."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)
    _inline: ClassVar[bool] = False


# ----------------------------------------------------------------------------- tables


class Units(Table):
    length: choice(*LENGTH_UNITS, synonyms={"inch": "in", "inches": "in", "feet": "ft", "foot": "ft", "metres": "m", "meters": "m", "millimetres": "mm", "centimetres": "cm"}) = Field("in", description="Length unit of every length in the file")  # type: ignore[valid-type]  # noqa: E501
    angle: choice(*ANGLE_UNITS, synonyms={"degree": "deg", "degrees": "deg", "radian": "rad", "radians": "rad"}) = Field("deg", description="Angle unit of every angle in the file")  # type: ignore[valid-type]  # noqa: E501


class Sim(Table):
    physics_hz: Rate = Field(240, description="Physics steps per second (fixed step)")
    control_hz: Rate = Field(None, description="Control ticks per second; at most physics_hz [50, or physics_hz if lower]")


_OBSTACLE_SHAPES = {"box": ("width", "height"), "circle": ("radius",), "polygon": ("points",)}


class _Obstacle(Table):
    _keys: ClassVar = ("shape", "name", "x", "y", "heading", "movable", "mass", "friction", "width", "height", "radius", "points")
    name: plain_name("must be a plain name (letters, digits, _)") = Field("", description="Name, for <name>_x/_y/_heading in [[expect]] and the CSV")  # type: ignore[valid-type]  # noqa: E501
    x: Number = Field(0, description="Centre x, field frame")
    y: Number = Field(0, description="Centre y, field frame")
    heading: Number = Field(0, description="Turn of the obstacle's own frame")
    movable: bool = Field(False, description="Pushed around by the robot (else fixed)")
    mass: Positive = Field(0.5, description="Mass of a movable obstacle, kg")
    friction: Annotated[float, Num(ge=0, le=10)] = Field(0.4, description="Friction with the floor (mu) of a movable obstacle")

    @classmethod
    def foreign_key(cls, key: str, value: Any) -> str | None:
        shape = cls.model_fields["shape"].default
        takes = _OBSTACLE_SHAPES[shape]
        if key in {k for ks in _OBSTACLE_SHAPES.values() for k in ks}:
            return f'does not apply to shape "{shape}" (it takes {", ".join(takes)})'
        return None


class Box(_Obstacle):
    shape: Literal["box"] = Field("box", description='"box", "circle" or "polygon"')
    width: Positive = Field(description="Side along the obstacle's x axis")
    height: Positive = Field(description="Side along the obstacle's y axis")


class Circle(_Obstacle):
    shape: Literal["circle"] = Field("circle", description='"box", "circle" or "polygon"')
    radius: Positive = Field(description="Radius")


def _polygon_problems(points) -> Exception | None:
    from sandbox.scenario.checks import polygon_problem  # geometry of the hull

    found = polygon_problem(points)
    return None if found is None else issue(found[1], at=found[0])


class Polygon(_Obstacle):
    shape: Literal["polygon"] = Field("polygon", description='"box", "circle" or "polygon"')
    points: Annotated[
        list[Annotated[list[Number], shaped(lambda v: isinstance(v, list) and len(v) == 2, "must be an [x, y] pair")]],
        shaped(lambda v: isinstance(v, list) and len(v) >= 3, "must be an array of at least 3 [x, y] vertices"),
        Check(_polygon_problems, after=True),
    ] = Field(description="Vertices [[x, y], ...] in the obstacle's frame, a convex outline")


def _shape_of(v: Any) -> str | None:
    return f"shape:{v.get('shape', 'box')}" if isinstance(v, Mapping) else None


def _unknown(v: Mapping, keys: tuple[str, ...], here: str) -> list:
    from sandbox.scenario.problems import suggest, table_homes

    return [((k,), f"{suggest(str(k), keys, here, *table_homes(Scenario))} (got {show(x)})") for k, x in v.items() if k not in keys]


def _obstacle_first(v):
    if not isinstance(v, Mapping):
        return "must be a table"
    if not isinstance(v.get("shape", "box"), str) or v.get("shape", "box") not in _OBSTACLE_SHAPES:
        return issues([*_unknown(v, _Obstacle._keys, "field.obstacles"), (("shape",), choice_message(v["shape"], tuple(_OBSTACLE_SHAPES)))])
    return None


Obstacle = Annotated[
    Annotated[Box, Tag("shape:box")] | Annotated[Circle, Tag("shape:circle")] | Annotated[Polygon, Tag("shape:polygon")],
    Discriminator(_shape_of),
    Check(_obstacle_first),
]


class FieldTable(Table):
    size: Positive = Field(144, description="Side of the square field, centred on the origin")
    walls: bool = Field(True, description="Perimeter walls")
    obstacles: list[Obstacle] = Field([], description="Boxes, circles and convex polygons on the field")


def _preset(kind: str):
    def test(name):
        from sandbox import presets  # imported late: it reads the preset files

        table = presets.robot_presets() if kind == "robot" else presets.motor_presets()
        if name in table:
            return None
        close = difflib.get_close_matches(name, list(table), n=1, cutoff=0.5)
        hint = f'; did you mean "{close[0]}"?' if close else ""
        return f"unknown {kind} preset{hint} (known: {', '.join(f'{n!r}'.replace(chr(39), chr(34)) for n in table)})"

    return Annotated[str, Check(test, after=True)]


class Motor(Table):
    preset: _preset("motor") = Field(None, description="A motor from `sandbox list` [the robot preset's motor]")
    name: str = Field(None, description='Name shown in reports ["custom" when numbers are given without a preset]')
    free_speed_rpm: Positive = Field(None, description="Free speed at the wheel shaft, rpm")
    stall_torque: Positive = Field(None, description="Stall torque at the wheel shaft, N m")
    stall_current: Positive = Field(None, description="Stall current, A")
    free_current: Annotated[float, Num(ge=0)] = Field(None, description="Free current, A (below stall_current)")
    voltage: Positive = Field(None, description="Voltage the figures are quoted at, V")


class Camera(Table):
    x: Number = Field(0, description="Mount x, robot frame")
    y: Number = Field(0, description="Mount y, robot frame")
    heading: Number = Field(0, description="Mount yaw, robot frame")
    fov: Annotated[float, Num(gt=0, lt=180)] = Field(70, description="Horizontal field of view (below a half turn)")
    range: Positive = Field(144, description="How far it sees")


class Start(Table):
    x: Number = Field(0, description="Start x, field frame")
    y: Number = Field(0, description="Start y, field frame")
    heading: Number = Field(0, description="Start heading, counter-clockwise from field +x")


class Robot(Table):
    preset: _preset("robot") = Field(None, description="A robot from `sandbox list` [the strafer's numbers]")
    name: str = Field(None, description="Name shown in reports [the preset's]")
    mass: Positive = Field(None, description="Mass, kg")
    length: Positive = Field(None, description="Chassis length along robot x [18 in]")
    width: Positive = Field(None, description="Chassis width along robot y [18 in]")
    wheel_radius: Positive = Field(None, description="Wheel radius r")
    half_track: Positive = Field(None, description="l: half the distance between left and right wheels")
    half_wheelbase: Positive = Field(None, description="b: half the distance between front and back wheels")
    friction: Friction = Field(None, description="Tyre-floor friction coefficient mu")
    zero_power: choice("brake", "float") = Field(None, description='What zero power does: "brake" or "float"')  # type: ignore[valid-type]
    battery_voltage: Annotated[float, Num(gt=0, le=48)] = Field(None, description="Supply voltage, V [the motor's voltage]")
    encoder_cpr: Annotated[float, Num(ge=0)] = Field(0, description="Encoder counts per wheel revolution; 0 reads angles exactly")
    encoder_noise: Annotated[float, Num(ge=0)] = Field(0, description="Encoder reading noise (standard deviation, an angle), drawn from seed")
    motor: Motor = Field(Motor(), description="The drive motors")
    camera: Camera = Field(None, description="A camera fixed to the robot [none]")
    start: Start = Field(Start(), description="Start pose")


class Point(Table):
    name: plain_name("must be a plain name (letters, digits, _), used in CSV columns", empty=False) = Field(description="Name, for <name>_robot_x/_y")  # type: ignore[valid-type]  # noqa: E501
    x: Number = Field(description="x, field frame")
    y: Number = Field(description="y, field frame")


# ----------------------------------------------------------------------------- commands

ACTIONS = ("power", "drive", "goto", "wait")


def _both(action: str, mods: tuple[str, ...]):
    """A command's modifiers may sit beside the action or in its inline table, not both."""

    def test(v):
        inner = v.get(action) if isinstance(v, Mapping) else None
        twice = [m for m in mods if isinstance(inner, Mapping) and m in inner and m in v]
        return issue("given twice: here and as {ref}; keep one", at=(action, twice[0]), refer=(2, (twice[0],))) if twice else None

    return Check(test)


class _Command(Table):
    _keys: ClassVar = ("power", "drive", "goto", "wait", "duration", "frame", "timeout", "tolerance")
    _mods: ClassVar[tuple[str, ...]] = ()

    @classmethod
    def suggest_from(cls) -> tuple[str, ...]:
        return tuple(k for k in cls._keys if k in cls.model_fields or k not in ACTIONS)

    @classmethod
    def foreign_key(cls, key: str, value: Any) -> str | None:
        if key not in cls._keys or key in ACTIONS:
            return None
        action = next(a for a in ACTIONS if a in cls.model_fields)
        takes = f"it takes {', '.join(cls._mods)}" if cls._mods else "it takes only the number of seconds"
        return f"does not apply to a {action} command ({takes}) (got {show(value)})"


class Tolerance(Table):
    _inline = True
    position: Positive = Field(None, description="Position tolerance [goto 0.5 in, expect 1 in]")
    heading: Positive = Field(None, description="Heading tolerance [2 deg]")


def _tolerance(strict_table: bool):
    """A bare number is the position tolerance, the one people mean most often."""

    def bare(v):
        return not isinstance(v, Mapping) and not (strict_table and (isinstance(v, bool) or not isinstance(v, (int, float))))

    return Check(lambda v: bare(v) and number_problem(v, gt=0), then=lambda v: {"position": v} if bare(v) else v,
                 schema={"anyOf": [{"type": "number", "exclusiveMinimum": 0}, {"type": "object"}]})


class PowerCommand(_Command):
    power: Annotated[list[Unit], shaped(lambda v: isinstance(v, list) and len(v) == 4, "must be an array of 4 powers [lf, lb, rb, rf]")] = Field(description="Motor powers [lf, lb, rb, rf], each in [-1, 1]")  # noqa: E501
    duration: Seconds = Field(description="How long, s")
    _mods = ("duration",)


class DriveAction(Table):
    _inline = True
    forward: Unit = Field(0, description="Forward power, in [-1, 1]")
    strafe: Unit = Field(0, description="Leftward power, in [-1, 1]")
    turn: Unit = Field(0, description="Counter-clockwise turning power, in [-1, 1]")
    duration: Seconds = Field(None, description="How long, s (or beside drive)")
    frame: choice("robot", "field") = Field(None, description='"robot" or "field" (or beside drive)')  # type: ignore[valid-type]


class DriveCommand(_Command):
    drive: Annotated[DriveAction, shaped(_is_table, "must be an inline table { forward, strafe, turn }")] = Field(description="Gamepad-style drive")  # noqa: E501
    duration: Seconds = Field(None, description="How long, s")
    frame: choice("robot", "field") = Field(None, description='"robot" (forward is the robot\'s) or "field" (forward is field +x) ["robot"]')  # type: ignore[valid-type]  # noqa: E501
    _mods = ("duration", "frame")


class GotoAction(Table):
    _inline = True
    x: Number = Field(description="Target x, field frame")
    y: Number = Field(description="Target y, field frame")
    heading: Number = Field(description="Target heading")
    timeout: Seconds = Field(None, description="Give up after, s (or beside goto)")
    tolerance: Annotated[Tolerance, _tolerance(False)] = Field(None, description="Done within (or beside goto)")


class GotoCommand(_Command):
    goto: Annotated[GotoAction, shaped(_is_table, "must be an inline table { x, y, heading }")] = Field(description="Drive to a field pose with feedback")  # noqa: E501
    timeout: Seconds = Field(None, description="Give up after, s [5]")
    tolerance: Annotated[Tolerance, _tolerance(False)] = Field(None, description="Done within: { position, heading } or a number (position) [0.5 in, 2 deg]")  # noqa: E501
    _mods = ("timeout", "tolerance")


class WaitCommand(_Command):
    wait: Seconds = Field(description="Zero power for this many seconds")


def _action_of(v: Any) -> str | None:
    found = [a for a in ACTIONS if isinstance(v, Mapping) and a in v]
    return f"action:{found[0]}" if len(found) == 1 else None


def _missing_duration(v):
    inner = v.get("drive") if isinstance(v, Mapping) else None
    if isinstance(inner, Mapping) and "duration" not in inner and "duration" not in v:
        return issue("required key is missing", at=("duration",))
    return None


def _one_action(v):
    if not isinstance(v, Mapping):
        return "must be a table"
    found = [a for a in ACTIONS if a in v]
    if len(found) == 1:
        action = found[0]
        return {"drive": _both("drive", ("duration", "frame")), "goto": _both("goto", ("timeout", "tolerance"))}.get(action, Check(lambda _: None)).test(v)  # noqa: E501
    return issues([*_unknown(v, _Command._keys, "commands"), ((), f"needs exactly one of power, drive, goto, wait (got {', '.join(found) or 'none'})")])


Command = Annotated[
    Annotated[PowerCommand, Tag("action:power")] | Annotated[DriveCommand, Tag("action:drive")]
    | Annotated[GotoCommand, Tag("action:goto")] | Annotated[WaitCommand, Tag("action:wait")],
    Discriminator(_action_of),
    Check(_missing_duration, soft=True),
    Check(_one_action),
]


# ----------------------------------------------------------------------------- render, expect


def _width(v):
    if v < 160 or v % 2:
        return "must be an even number of pixels >= 160"
    return "must be at most 7680 pixels" if v > 7680 else None


def layer_problems(names) -> list[tuple[int, str]]:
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


def _layers(v):
    if not isinstance(v, (str, list)):
        return f"must be an array of layer names from {', '.join(LAYERS)}"
    found = layer_problems([x.strip() for x in v.split(",") if x.strip()] if isinstance(v, str) else v)
    return issues([((i,), m) for i, m in found]) if found else None


def _snapshots(v):
    v = [v] if isinstance(v, str) else v
    if not isinstance(v, list):
        return 'must be an array of times in seconds and/or "end"'
    for i, item in enumerate(v):  # the first bad one only
        problem = 'must be a time in seconds or "end"' if isinstance(item, str) else number_problem(item, ge=0)
        if item != "end" and problem:
            return issue(f"{problem} (got {show(item)})", at=(i,))
    return None


class Render(Table):
    width: Annotated[int, Num(integer=True), Check(_width, after=True, schema={"minimum": 160, "maximum": 7680, "multipleOf": 2})] = Field(1280, description="Image width, px (even, 160 to 7680); the field is a square 9/16 of it tall")  # noqa: E501
    fps: Annotated[float, Num(gt=0, le=240)] = Field(30, description="Video frames per second")
    gif: bool = Field(False, description="Also write video.gif")
    layers: Annotated[Any, Check(_layers, schema={"anyOf": [{"type": "array", "items": {"enum": list(LAYERS)}}, {"type": "string"}]})] = Field(None, description=f"Layers to draw, from {', '.join(LAYERS)} [all]")  # noqa: E501
    snapshots: Annotated[Any, Check(_snapshots, schema={"type": "array", "items": {"anyOf": [{"type": "number", "minimum": 0}, {"const": "end"}]}})] = Field(None, description='PNG snapshots: times in seconds and/or "end" [["end"]]')  # noqa: E501


POSE_KEYS = ("x", "y", "heading", "vx", "vy", "omega")
ODOMETRY_KEYS = ("odo_x", "odo_y", "odo_heading")


def _at(v):
    if isinstance(v, str):
        return None if v == "end" else 'must be "end" or a time in seconds'
    return number_problem(v, ge=0)


class Expect(Table):
    model_config = ConfigDict(extra="allow")
    __pydantic_extra__: dict[str, Number] = Field(init=False)
    at: Annotated[Any, Check(_at, schema={"anyOf": [{"type": "number", "minimum": 0}, {"const": "end"}]})] = Field("end", description='When: "end" or a time in seconds')  # noqa: E501
    tolerance: Annotated[Tolerance, _tolerance(True)] = Field(None, description="{ position [1 in], heading [2 deg] } or a number (position); speeds use it per second")  # noqa: E501
    x: Number = Field(None, description="Robot x, field frame")
    y: Number = Field(None, description="Robot y, field frame")
    heading: Number = Field(None, description="Robot heading")
    vx: Number = Field(None, description="Robot forward speed, per second")
    vy: Number = Field(None, description="Robot leftward speed, per second")
    omega: Number = Field(None, description="Robot turn rate, angle per second")
    odo_x: Number = Field(None, description="Wheel odometry's x estimate")
    odo_y: Number = Field(None, description="Wheel odometry's y estimate")
    odo_heading: Number = Field(None, description="Wheel odometry's heading estimate")

    @model_validator(mode="wrap")
    @classmethod
    def _known_keys(cls, data: Any, handler, info):
        """Which quantities exist depends on the file's points and obstacles (the context)."""
        keys = (info.context or {}).get("expect_keys", expectation_keys())
        if not isinstance(data, Mapping):
            return handler(data)
        unknown = [k for k in data if k not in cls.model_fields and k not in keys]
        found = _unknown({k: data[k] for k in unknown}, ("at", "tolerance", *keys), "expect")
        if not any(k in keys for k in data):
            found.append(((LAST,), "names nothing to check: add x, y, heading, vx, vy, omega, odo_x, odo_y, odo_heading, "
                          "a point's <name>_robot_x/_y or an obstacle's <name>_x/_y/_heading"))  # fmt: skip
        try:
            out = handler({k: v for k, v in data.items() if k not in unknown})
        except ValidationError as err:
            raise issues(found, also=err) from None
        if found:
            raise issues(found)
        return out


def expectation_keys(points=(), obstacles=()) -> tuple[str, ...]:
    """Every quantity an `[[expect]]` block may name, given the tracked point and named
    obstacle names.

    >>> expectation_keys(["p"])[-2:]
    ('p_robot_x', 'p_robot_y')
    """
    keys = list(POSE_KEYS) + list(ODOMETRY_KEYS)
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
    return "angle" if key == "heading" or key.endswith("_heading") else "length"


def _name(v):
    return 'must not be empty (got "")' if not v.strip() else None


class Scenario(Table):
    """One scenario file."""

    name: Annotated[str, Check(lambda v: _name(v) and issue(_name(v)), after=True)] = Field(None, description="Name of the run [the file's stem]")  # noqa: E501
    description: str = Field("", description="What the run shows")
    seed: Annotated[int, Num(integer=True, ge=0)] = Field(0, description="Seed of every random draw (encoder noise)")
    units: Units = Field(Units(), description="Units of the file's lengths and angles")
    sim: Sim = Field(Sim(), description="Fixed step rates")
    field: FieldTable = Field(FieldTable(), description="The field and its obstacles")
    robot: Robot = Field(Robot(), description="The robot")
    points: list[Point] = Field([], description="Field points followed in the robot (and camera) frame")
    commands: list[Command] = Field([], description="The command timeline: each entry one of power, drive, goto, wait")
    duration: Seconds = Field(None, description="Seconds to simulate [end of the timeline]")
    render: Render = Field(Render(), description="What to draw and export")
    expect: list[Expect] = Field([], description="What the run must show: at a time, any of the quantities, within tolerance")

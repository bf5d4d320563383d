"""Run a scenario: fixed-step physics under a fixed-rate controller, recorded per control tick.

>>> from sandbox.config import ScenarioConfig, DriveCommand
>>> sim = Simulation(ScenarioConfig(commands=(DriveCommand(forward=1.0, duration=1.0),)))
>>> trajectory = sim.run()
>>> len(trajectory), round(float(trajectory.t[-1]), 6), sim.done
(51, 1.0, True)

Timing. Physics steps every dt = 1 / physics_hz, control ticks at k / control_hz. A robot
fast enough to move more than 8 mm a step, or a `physics_hz` too low for the wheel model,
gets each physics step split in equal substeps (`Simulation.substeps`,
`sandbox.physics.robot.physics_substeps`); below, physics_hz means the split rate. When
physics_hz is not a multiple of control_hz (the default 240 and 50), tick k fires after
physics step j_k = round(k * physics_hz / control_hz), the step nearest its nominal time,
and row k of the trajectory is the state there, stamped with the physics time
j_k / physics_hz. The powers chosen at a tick hold until the next. With a `duration`
the run ends after exactly round(duration * physics_hz) steps (zero power once the
timeline is over), with a last row there if that is between ticks; without one it ends
at the timeline's nominal end the same way, or, when the timeline has gotos (which can
finish early), at the tick the last command finishes.

What each row holds: see `sandbox.trajectory`. Wheel speeds are the wheels' own speeds;
`wheel_angles` are what the encoders report of the wheels' angles
(`sandbox.physics.encoders`: exact by default, or whole counts with optional noise), and
odometry (`kinematics.odometry.MecanumOdometry`, "exp") reads those every tick. Every
tick's tracked points go into the robot (and camera) frame through
`kinematics.transforms.field_to_robot_many` when the trajectory is built. Wheel forces
are the last physics step's, and slip is set if the traction cap bound on any physics
step since the previous row.

Same config, same arrays, bit for bit: the step is fixed, the order of every operation is
fixed, and the only randomness (encoder noise, when asked for) comes from a generator
seeded with the scenario's `seed`.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from kinematics import Pose
from kinematics.odometry import MecanumOdometry
from kinematics.transforms import field_to_robot_many, robot_to_camera
from sandbox.checks import positive_number
from sandbox.config import MAX_SECONDS, GotoCommand, ScenarioConfig, whole_steps
from sandbox.control import Controller
from sandbox.physics.encoders import WheelEncoders
from sandbox.physics.robot import DEFAULT_WHEEL_INERTIA, Drivetrain, physics_substeps
from sandbox.physics.world import build_world
from sandbox.scenario.checks import check_config
from sandbox.trajectory import Trajectory, obstacle_poses, require_last_row_finite


def _rate(value, where: str) -> float:
    return positive_number(value, where, "Hz")


class Simulation:
    """One run of one scenario. Mutable: `step()` advances it one control tick.

    Parameters
    ----------
    config : ScenarioConfig
        The run, SI units throughout.
    wheel_inertia : float
        J of each wheel with its gearbox at the wheel shaft, kg m^2 (see `sandbox.physics.robot`).
    """

    def __init__(self, config: ScenarioConfig, *, wheel_inertia: float = DEFAULT_WHEEL_INERTIA):
        if not isinstance(config, ScenarioConfig):
            raise TypeError(
                f"Simulation takes a ScenarioConfig, got {type(config).__name__} {config!r:.60}; "
                "for a file or a bundled name use sandbox.scenario.load_scenario(...) first"
            )
        self.config = config
        requested_hz = _rate(config.sim.physics_hz, f"{config.source}: sim.physics_hz")
        self.control_hz = _rate(config.sim.control_hz, f"{config.source}: sim.control_hz")
        if self.control_hz > requested_hz:
            raise ValueError(
                f"{config.source}: sim.control_hz ({self.control_hz:g}) must not exceed sim.physics_hz ({requested_hz:g})"
            )
        if config.end_time > MAX_SECONDS:
            raise ValueError(
                f"{config.source}: the run would last {config.end_time:g} s; at most {MAX_SECONDS:g} s"
            )
        # A config built in Python meets the physical bounds and checks of a file's robot,
        # field and rates too, so no degenerate body reaches pymunk (a loaded one has already).
        check_config(config, physics_only=True)
        self.substeps = physics_substeps(config.robot, requested_hz, wheel_inertia)
        self.physics_hz = requested_hz * self.substeps
        """The rate pymunk and the wheel model step at: `sim.physics_hz`, split `substeps` times
        when the robot is fast enough (or the rate low enough) to need it."""
        if config.duration is not None and not (
            isinstance(config.duration, (int, float)) and math.isfinite(config.duration) and config.duration >= 0
        ):
            raise ValueError(f"{config.source}: duration must be a number of seconds >= 0, got {config.duration!r}")
        self.world = build_world(config.field, config.source)
        self.drivetrain = Drivetrain(config.robot, self.world.space, 1.0 / self.physics_hz, wheel_inertia)
        self.controller = Controller(config, self.drivetrain.kinematics, self.drivetrain.motor.free_speed)
        start = config.robot.start
        # The scenario's seed drives every random thing in the run (today: encoder noise).
        self._encoders = WheelEncoders(config.robot.encoder_cpr, config.robot.encoder_noise,
                                       np.random.default_rng(config.seed))
        self.odometry = MecanumOdometry(self.drivetrain.kinematics, Pose(start.x, start.y, start.theta), method="exp")
        self._points_field = np.array([(p.x, p.y) for p in config.points], dtype=float).reshape(-1, 2)
        camera = config.robot.camera
        self._camera_mount = None if camera is None else Pose(camera.x, camera.y, camera.heading)
        # Without a duration, a timeline of fixed-length commands still ends at its nominal
        # time (commands switch on control ticks, but the run is not cut short by them);
        # a goto can finish early, so with gotos the run ends when the timeline does.
        end = config.duration
        if end is None and not any(isinstance(c, GotoCommand) for c in config.commands):
            end = config.timeline_end
        self._end_steps = None if end is None else whole_steps(end, self.physics_hz)
        self._steps = 0
        self._tick = 0
        self._slip_since_row = [False, False, False, False]
        self._done = False
        self._rows: dict[str, list] = {
            name: []
            for name in (
                "t", "pose", "twist", "wheel_speeds", "powers", "wheel_forces", "slip", "odometry",
                "contacts", "obstacle_poses", "wheel_angles",
            )
        }
        pose = self._true_pose()
        self._control(pose)
        self._record(pose)
        if self._finished_now():
            self._done = True

    # -- state ---------------------------------------------------------------------------

    @property
    def time(self) -> float:
        """Simulated seconds so far (physics steps / physics_hz)."""
        return self._steps / self.physics_hz

    @property
    def pose(self) -> Pose:
        """The robot's true pose, field frame, SI (heading unwrapped)."""
        body = self.drivetrain.body
        return Pose(body.position.x, body.position.y, body.angle)

    @property
    def done(self) -> bool:
        return self._done

    # -- running -------------------------------------------------------------------------

    def _tick_step(self, tick: int) -> int:
        # tick * physics / control, not (tick / control) * physics: exact for whole rates.
        return int(math.floor(tick * self.physics_hz / self.control_hz + 0.5))

    def _finished_now(self) -> bool:
        if self._end_steps is None:
            return self.controller.finished
        return self._steps >= self._end_steps

    def _true_pose(self) -> tuple[float, float, float]:
        body = self.drivetrain.body
        x, y = body.position
        return (x, y, body.angle)

    def _control(self, pose: tuple[float, float, float]) -> None:
        twist = (self.drivetrain.vx, self.drivetrain.vy, self.drivetrain.omega)
        self.drivetrain.set_powers(self.controller.update(self._tick, pose, twist))

    def step(self) -> None:
        """Advance one control tick (or to the end time, if that comes first) and record it."""
        if self._done:
            return
        target = self._tick_step(self._tick + 1)
        on_tick = True
        if self._end_steps is not None and target > self._end_steps:
            target, on_tick = self._end_steps, False
        drive = self.drivetrain
        drive_step = drive.step
        slip_seen = self._slip_since_row
        for _ in range(target - self._steps):
            if drive_step():
                slip_seen[:] = [a or b for a, b in zip(slip_seen, drive.slip)]
        self._steps = target
        pose = self._true_pose()
        if on_tick:
            self._tick += 1
            self._control(pose)
        else:
            drive.set_powers((0.0, 0.0, 0.0, 0.0))
        self._record(pose)
        if not on_tick or self._finished_now():
            self._done = True

    def run(self) -> Trajectory:
        """Run to the end and return the whole trajectory."""
        while not self._done:
            self.step()
        return self.trajectory()

    # -- recording -----------------------------------------------------------------------

    def _record(self, pose: tuple[float, float, float]) -> None:
        rows = self._rows
        drive = self.drivetrain
        rows["t"].append(self._steps / self.physics_hz)
        rows["pose"].append(pose)
        rows["twist"].append((drive.vx, drive.vy, drive.omega))
        rows["wheel_speeds"].append(tuple(drive.wheel_speeds))
        rows["powers"].append(tuple(drive.powers))
        rows["wheel_forces"].append(drive.wheel_forces() if self._steps else (0.0, 0.0, 0.0, 0.0))
        rows["slip"].append(tuple(self._slip_since_row))
        self._slip_since_row = [False, False, False, False]
        rows["wheel_angles"].append(self._encoders.read(drive.wheel_angles))
        rows["contacts"].append(self._contacts())
        if self.world.moving:
            rows["obstacle_poses"].append(tuple(ob.pose() for ob in self.world.moving))
        # NaN and infinity survive a sum: one cheap test a row stops a diverging run early
        # (the wheels feed the chassis, so their NaN reaches the twist within a step).
        if not math.isfinite(sum(pose) + sum(rows["twist"][-1])
                             + (sum(map(sum, rows["obstacle_poses"][-1])) if self.world.moving else 0.0)):
            require_last_row_finite(self.config, rows)  # NonFiniteState, naming the body and the time

    def _contacts(self) -> int:
        count = [0]

        def add(arbiter) -> None:
            count[0] += len(arbiter.contact_point_set.points)

        self.drivetrain.body.each_arbiter(add)
        return count[0]

    def _fold_odometry(self) -> None:
        """Bring the odometry column up to the last recorded row.

        Odometry reads only the encoder angles recorded at each tick and nothing in the run
        depends on it, so the ticks not yet folded in go through one
        `MecanumOdometry.update_many`, in tick order: the same integration as an
        `update` per tick inside the loop, at a fraction of the cost.
        """
        rows = self._rows
        odometry_rows = rows["odometry"]
        if not odometry_rows:
            start = self.odometry.pose
            odometry_rows.append((start.x, start.y, start.theta))
        pending = rows["wheel_angles"][len(odometry_rows):]
        if pending:
            odometry_rows.extend(map(tuple, self.odometry.update_many(pending).tolist()))

    def trajectory(self, first_row: int = 0) -> Trajectory:
        """The rows recorded so far as a Trajectory (a copy; the run may go on).

        `first_row` > 0 gives only the rows from there on: a live view takes the new rows
        each frame at a cost that does not grow with the run (see `Renderer.extend`).
        """
        self._fold_odometry()
        if not (isinstance(first_row, int) and 0 <= first_row < len(self._rows["t"])):
            raise ValueError(f"first_row must be a row index in [0, {len(self._rows['t'])}), got {first_row!r}")
        rows = {name: column[first_row:] for name, column in self._rows.items()} if first_row else self._rows
        n = len(rows["t"])
        pose = _stack(rows["pose"], n, 3)
        # Nothing in the run depends on where the tracked points sit in the robot or camera
        # frame, so every row converts at once from the recorded poses, through the same
        # kinematics transform (and to the same bits) as one tick at a time would.
        points_robot = field_to_robot_many(pose, self._points_field)
        points_camera = points_in_view = None
        camera = self.config.robot.camera
        if self._camera_mount is not None:
            points_camera = robot_to_camera(self._camera_mount, points_robot)
            distance = np.hypot(points_camera[..., 0], points_camera[..., 1])
            bearing = np.arctan2(points_camera[..., 1], points_camera[..., 0])
            points_in_view = (points_camera[..., 0] > 0) & (np.abs(bearing) <= camera.fov / 2.0) & (distance <= camera.range)
        return Trajectory(
            config=self.config,
            t=np.array(rows["t"], dtype=float),
            pose=pose,
            twist=_stack(rows["twist"], n, 3),
            wheel_speeds=_stack(rows["wheel_speeds"], n, 4),
            powers=_stack(rows["powers"], n, 4),
            wheel_forces=_stack(rows["wheel_forces"], n, 4),
            slip=_stack(rows["slip"], n, 4, dtype=bool),
            odometry=_stack(rows["odometry"], n, 3),
            contacts=np.array(rows["contacts"], dtype=int).reshape(n),
            obstacle_poses=obstacle_poses(self.config.field.obstacles, rows["obstacle_poses"], n),
            points_robot=points_robot,
            points_camera=points_camera,
            points_in_view=points_in_view,
            wheel_angles=_stack(rows["wheel_angles"], n, 4),
        )


def _stack(rows: list, n: int, width: int, dtype: type = float) -> np.ndarray:
    """Rows of `width` numbers as an (n, width) array; np.fromiter over the flattened
    rows is about twice as fast as np.array on a list of tuples."""
    return np.fromiter(itertools.chain.from_iterable(rows), dtype=dtype, count=n * width).reshape(n, width)


def simulate(config: ScenarioConfig) -> Trajectory:
    """Run `config` to the end: ``Simulation(config).run()``."""
    return Simulation(config).run()

"""The robot in pymunk: a chassis box driven by four mecanum wheels with their own spin.

pymunk has no floor, so the wheels are a force model (DESIGN.md, "From kinematics to
forces"). Each wheel i pushes the chassis along its traction direction: a ground torque
tau_i (the torque the floor exerts back on the wheel) gives the force
(tau_i / r) * (1, s_i) at the wheel's contact point, robot frame, s = (-1, +1, -1, +1)
for lf, lb, rb, rf. By virtual work the chassis wrench is H_ik^T @ tau, and the
magnitude sqrt(2) |tau_i| / r is capped at mu * N_i with N_i = m g / 4.

Slip, honestly
--------------
Each wheel (with its gearbox and motor rotor, inertia J at the wheel shaft) has its own
speed w_i, which is what its encoder integrates:

    J dw_i/dt = tau_motor_i(p_i, w_i) - tau_i

While a wheel grips, rolling ties its speed to the chassis motion: w = H_ik @ xi, the
wheel speed the body twist xi implies. Each physics step solves for the four ground
torques that keep that true at the end of the step, given the chassis mass matrix
M = diag(m, m, I) (semi-implicit Euler, as pymunk integrates):

    xi' = xi_rot + dt M^-1 H_ik^T tau          (chassis, no other forces)
    w'  = w + dt (tau_motor - tau) / J         (wheels)
    H_ik xi' = w'   =>   (H_ik M^-1 H_ik^T + I/J) tau = (w - H_ik xi_rot) / dt + tau_motor / J

The 4x4 matrix is constant, so it is inverted once. xi_rot is the twist rotated into the
body frame of the end of the step (pymunk moves the body with its old velocity before it
applies forces); the forces are applied in that same frame, so the prediction matches
pymunk's integration to rounding and a gripping wheel's encoder sees exactly the ground
it rolls over. Where a required |tau_i| exceeds the traction cap mu N_i r / sqrt(2), the
cap binds: a projected Gauss-Seidel pass clamps those wheels at the cap (sliding friction,
opposing the slip) and re-solves the others with them held. A clamped wheel slips: its
speed follows its own dynamics, so it spins up under a hard start or against a wall and
locks under hard braking, and odometry drifts, as on a real robot. When a collision
changes the chassis velocity the wheels' next solve asks for the torque to catch up;
within the cap they re-grip in one step, beyond it they skid.

The rollers are ideal: no resistance along them, and no rolling resistance, so a powered
robot settles exactly at the free-speed twist. Coasting in float mode is slowed only by
the gearbox friction in the motor model.

`DEFAULT_WHEEL_INERTIA`: a goBILDA 96 mm mecanum wheel (about 0.3 kg, rollers near the
rim: about 0.6 m r^2 = 4e-4 kg m^2) plus the 5203 motor's rotor reflected through its
19.2:1 gearbox (a 550-size rotor, roughly 2e-6 kg m^2, times 19.2^2 = 6e-4 kg m^2).
About 1e-3 kg m^2 in all: an estimate, and the results above do not hinge on it.
"""

from __future__ import annotations

import math

import numpy as np
import pymunk

from kinematics import MecanumKinematics
from sandbox.config import RobotConfig
from sandbox.motor import FLOAT_FRICTION_SMOOTHING, DCMotor
from sandbox.physics.world import GRAVITY

DEFAULT_WHEEL_INERTIA = 1.0e-3
"""kg m^2: one wheel with its gearbox and rotor, at the wheel shaft."""

CHASSIS_FRICTION = 0.3
"""Coulomb friction between the chassis bumpers and walls or game elements."""

_PGS_ITERATIONS = 30


def _positive(value: float, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise ValueError(f"robot {what} must be a positive number, got {value!r}")
    return float(value)


class Drivetrain:
    """The chassis body and the four wheels' state; mutable, one per simulation.

    Call :meth:`apply_forces` before each ``space.step(dt)`` and :meth:`sense` right after.
    Everything inside those two runs on plain Python floats precomputed here, because
    numpy calls on 3-vectors cost microseconds each and this runs at the physics rate.
    """

    __slots__ = (
        "body", "shape", "kinematics", "motor", "dt", "inertia",
        "_h", "_ainv", "_a", "_fx", "_fy", "_px", "_py", "_cap", "_tau_stall", "_inv_free",
        "_friction", "_brake", "_inv_j",
        "powers", "wheel_speeds", "wheel_angles", "ground_torques", "motor_torques", "slip",
        "vx", "vy", "omega",
    )

    def __init__(self, robot: RobotConfig, space: pymunk.Space, dt: float, wheel_inertia: float = DEFAULT_WHEEL_INERTIA):
        mass = _positive(robot.mass, "mass")
        length = _positive(robot.length, "length")
        width = _positive(robot.width, "width")
        r = _positive(robot.wheel_radius, "wheel_radius")
        mu = _positive(robot.friction, "friction")
        self.inertia = _positive(wheel_inertia, "wheel_inertia")
        self.dt = _positive(dt, "physics time step")
        if robot.zero_power not in ("brake", "float"):
            raise ValueError(f"robot zero_power must be 'brake' or 'float', got {robot.zero_power!r}")
        self.kinematics = MecanumKinematics(r, _positive(robot.half_track, "half_track"), _positive(robot.half_wheelbase, "half_wheelbase"))
        self.motor = DCMotor(robot.motor)
        if self.motor.damping * self.dt / self.inertia > 1.0:
            raise ValueError(
                f"physics_hz {1.0 / self.dt:g} is too low for motor {robot.motor.name!r} on wheel inertia "
                f"{self.inertia:g} kg m^2: the explicit wheel update needs damping*dt/J <= 1"
            )

        moment = pymunk.moment_for_box(mass, (length, width))
        self.body = pymunk.Body(mass, moment)
        self.body.position = (robot.start.x, robot.start.y)
        self.body.angle = robot.start.theta
        self.shape = pymunk.Poly.create_box(self.body, (length, width))
        self.shape.friction = CHASSIS_FRICTION
        self.shape.elasticity = 0.0
        space.add(self.body, self.shape)

        h_ik = self.kinematics.inverse_matrix
        m_inv = np.diag([1.0 / mass, 1.0 / mass, 1.0 / moment])
        a = h_ik @ m_inv @ h_ik.T + np.eye(4) / self.inertia
        self._a = tuple(tuple(float(v) for v in row) for row in a)
        self._ainv = tuple(tuple(float(v) for v in row) for row in np.linalg.inv(a))
        self._h = tuple(tuple(float(v) for v in row) for row in h_ik)
        # Chassis force per unit ground torque: the wheel's row of H_ik without the moment term.
        self._fx = tuple(float(v) for v in h_ik[:, 0])
        self._fy = tuple(float(v) for v in h_ik[:, 1])
        positions = self.kinematics.wheel_positions
        self._px = tuple(float(v) for v in positions[:, 0])
        self._py = tuple(float(v) for v in positions[:, 1])
        # |F| = sqrt(2) |tau| / r <= mu m g / 4, as a cap on the ground torque.
        self._cap = mu * mass * GRAVITY / 4.0 * r / math.sqrt(2.0)
        self._tau_stall = self.motor.stall_torque
        self._inv_free = 1.0 / self.motor.free_speed
        self._friction = self.motor.friction_torque
        self._brake = robot.zero_power == "brake"
        self._inv_j = 1.0 / self.inertia

        self.powers = [0.0, 0.0, 0.0, 0.0]
        self.wheel_speeds = [0.0, 0.0, 0.0, 0.0]
        self.wheel_angles = [0.0, 0.0, 0.0, 0.0]
        self.ground_torques = [0.0, 0.0, 0.0, 0.0]
        self.motor_torques = [0.0, 0.0, 0.0, 0.0]
        self.slip = [False, False, False, False]
        self.vx = self.vy = self.omega = 0.0
        self.sense()

    @property
    def traction_cap(self) -> float:
        """Largest force magnitude one wheel can put on the floor, N (mu m g / 4)."""
        return self._cap * math.sqrt(2.0) / self.kinematics.wheel_radius

    def wheel_forces(self) -> list[float]:
        """Last step's signed force of each wheel along its traction direction, N."""
        k = math.sqrt(2.0) / self.kinematics.wheel_radius
        return [k * t for t in self.ground_torques]

    def set_powers(self, powers) -> None:
        """Commanded power per wheel (lf, lb, rb, rf), clipped to [-1, 1]."""
        self.powers = [min(1.0, max(-1.0, float(p))) for p in powers]

    def apply_forces(self) -> None:
        """Advance the encoders over the coming step, solve the wheels, push the chassis."""
        dt = self.dt
        w = self.wheel_speeds
        angles = self.wheel_angles
        # pymunk moves the body with its current velocity first, so the wheels turn at w
        # over this step and the encoders see exactly that.
        for i in range(4):
            angles[i] += w[i] * dt

        tau_stall, inv_free, inv_j = self._tau_stall, self._inv_free, self._inv_j
        tau_m = self.motor_torques
        powers = self.powers
        for i in range(4):
            p = powers[i]
            if p == 0.0 and not self._brake:
                ramp = w[i] / FLOAT_FRICTION_SMOOTHING
                tau_m[i] = -self._friction * (1.0 if ramp > 1.0 else -1.0 if ramp < -1.0 else ramp)
            else:
                tau_m[i] = tau_stall * (p - w[i] * inv_free)

        # The body frame at the end of the step is turned by omega*dt from now.
        turn = self.omega * dt
        c, s = math.cos(turn), math.sin(turn)
        vx = c * self.vx + s * self.vy
        vy = c * self.vy - s * self.vx
        om = self.omega
        h = self._h
        rhs = [0.0, 0.0, 0.0, 0.0]
        for i in range(4):
            hi = h[i]
            rhs[i] = (w[i] - (hi[0] * vx + hi[1] * vy + hi[2] * om)) / dt + tau_m[i] * inv_j
        tau = self.ground_torques
        slip = self.slip
        cap = self._cap
        needs_cap = False
        for i in range(4):
            ai = self._ainv[i]
            t = ai[0] * rhs[0] + ai[1] * rhs[1] + ai[2] * rhs[2] + ai[3] * rhs[3]
            if t > cap or t < -cap:
                needs_cap = True
            tau[i] = t
            slip[i] = False
        if needs_cap:
            self._clamp(rhs)

        body = self.body
        fx, fy, px, py = self._fx, self._fy, self._px, self._py
        for i in range(4):
            t = tau[i]
            f_x = t * fx[i]
            f_y = t * fy[i]
            x, y = px[i], py[i]
            body.apply_force_at_local_point((c * f_x - s * f_y, s * f_x + c * f_y), (c * x - s * y, s * x + c * y))

    def _clamp(self, rhs: list[float]) -> None:
        """Projected Gauss-Seidel on A tau = rhs with |tau_i| <= cap; sets the slip flags."""
        a, cap, tau, slip = self._a, self._cap, self.ground_torques, self.slip
        for i in range(4):
            tau[i] = cap if tau[i] > cap else -cap if tau[i] < -cap else tau[i]
        tol = 1e-12 * cap
        for _ in range(_PGS_ITERATIONS):
            change = 0.0
            for i in range(4):
                ai = a[i]
                residual = rhs[i] - (ai[0] * tau[0] + ai[1] * tau[1] + ai[2] * tau[2] + ai[3] * tau[3])
                new = tau[i] + residual / ai[i]
                new = cap if new > cap else -cap if new < -cap else new
                change = max(change, abs(new - tau[i]))
                tau[i] = new
            if change <= tol:
                break
        for i in range(4):
            slip[i] = tau[i] == cap or tau[i] == -cap

    def sense(self) -> None:
        """After ``space.step``: read the body twist and advance each wheel's own speed."""
        body = self.body
        v = body.velocity
        rot = body.rotation_vector
        c, s = rot.x, rot.y
        self.vx = c * v.x + s * v.y
        self.vy = c * v.y - s * v.x
        self.omega = body.angular_velocity
        dt_inv_j = self.dt * self._inv_j
        w, tau_m, tau = self.wheel_speeds, self.motor_torques, self.ground_torques
        for i in range(4):
            w[i] += dt_inv_j * (tau_m[i] - tau[i])

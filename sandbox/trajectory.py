"""A finished (or running) run: numpy arrays over time, SI units, one row per control tick.

This is the contract between the simulation, the scenario/expectation layer and the
renderer. The renderer reads only this (plus the config inside it); it never reaches
into physics.

Row k is the state sampled at control tick k (t = k / control_hz), plus one final row
at the end time if that is not on a tick. Shapes use N rows, P tracked points and K
obstacles (static ones included, in `config.field.obstacles` order).

=================  ===========  ==========================================================
field              shape        meaning (SI; frame)
=================  ===========  ==========================================================
t                  (N,)         seconds
pose               (N, 3)       x, y (m), theta (rad, unwrapped); field frame
twist              (N, 3)       vx, vy (m/s), omega (rad/s); robot (body) frame
wheel_speeds       (N, 4)       rad/s, lf lb rb rf, as the encoders see them
powers             (N, 4)       commanded motor power in [-1, 1], lf lb rb rf
wheel_forces       (N, 4)       N, signed, along each wheel's traction direction
                                (1, s_i)/sqrt(2) in the robot frame, after the traction cap
slip               (N, 4)       bool, the traction cap was hit this tick
odometry           (N, 3)       pose estimated from wheel encoders; field frame
contacts           (N,)         int, contact points between the chassis and anything
obstacle_poses     (N, K, 3)    x, y, theta of each obstacle; field frame
points_robot       (N, P, 2)    each tracked point in the robot frame (m)
points_camera      (N, P, 2)    each tracked point in the camera frame, or None
points_in_view     (N, P)       bool, inside the camera's field of view, or None
=================  ===========  ==========================================================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sandbox.config import ScenarioConfig


@dataclass(frozen=True, slots=True, eq=False)
class Trajectory:
    config: ScenarioConfig
    t: np.ndarray
    pose: np.ndarray
    twist: np.ndarray
    wheel_speeds: np.ndarray
    powers: np.ndarray
    wheel_forces: np.ndarray
    slip: np.ndarray
    odometry: np.ndarray
    contacts: np.ndarray
    obstacle_poses: np.ndarray
    points_robot: np.ndarray
    points_camera: np.ndarray | None = None
    points_in_view: np.ndarray | None = None

    @property
    def point_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.config.points)

    def __len__(self) -> int:
        return int(self.t.shape[0])

"""One live run: the simulation, the input the page sends, and the gamepad timeline it records.

The page's input is held until the next control tick; at each tick the run hands the
simulation what each pad reads (`Simulation.set_gamepad`, from that tick on) and records it,
so the recording is exactly what the program read. A press of the field-/robot-centric
toggle holds `back` down for one tick and lets it go on the next: the built-in TeleOp
switches on that rising edge, and the press is in the recording like any other.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from typing import Any

from sandbox.config import MAX_SECONDS, ScenarioConfig
from sandbox.play.timeline import PADS, GamepadRecorder
from sandbox.programs import GamepadState
from sandbox.simulation import Simulation

TELEOP = "teleop"
"""The bundled program live play runs when neither the scenario nor `--program` names one."""


def live_config(config: ScenarioConfig) -> ScenarioConfig:
    """The scenario as live play runs it: as long as a run may last (the person at the
    keyboard decides when it ends; a save records how long it was)."""
    return dataclasses.replace(config, duration=MAX_SECONDS, commands=())


# --- temporary: until sandbox.programs' Simulation(config, program=...) and the bundled
# TeleOp land, a plain Simulation whose powers come from gamepad1 as the TeleOp will do it.
class _TeleOpSimulation(Simulation):
    def __init__(self, config: ScenarioConfig, field_centric: bool = False):
        self._pads = {pad: GamepadState() for pad in PADS}
        self._field_centric = bool(field_centric)
        self._back = False
        self.telemetry: dict[str, Any] = {}
        super().__init__(config)

    def set_gamepad(self, pad: int, state: GamepadState) -> None:
        self._pads[pad] = state

    def _control(self, pose):
        from sandbox.config import DriveCommand

        pad = self._pads[1]
        if pad.back and not self._back:
            self._field_centric = not self._field_centric
        self._back = pad.back
        command = DriveCommand(forward=-pad.left_stick_y, strafe=-pad.left_stick_x, turn=-pad.right_stick_x,
                               frame="field" if self._field_centric else "robot")
        twist = (self.drivetrain.vx, self.drivetrain.vy, self.drivetrain.omega)
        self.drivetrain.set_powers(self.controller._powers(command, pose, twist, None))
        self.telemetry = {"mode": "field-centric" if self._field_centric else "robot-centric",
                          "forward": command.forward, "strafe": command.strafe, "turn": command.turn}
# --- end temporary


def _default_simulation(config: ScenarioConfig, program: Mapping[str, Any]) -> Simulation:
    return _TeleOpSimulation(config, bool(program.get("params", {}).get("field_centric", False)))


class LiveRun:
    """A simulation driven tick by tick from live input, recording what it read.

    Parameters
    ----------
    config : ScenarioConfig
        The scenario (its duration and command timeline are not used: see `live_config`).
    program : mapping
        The `[program]` table that names what drives the robot, as a saved file will hold it.
    make_simulation : callable, optional
        (config, program table) -> Simulation.
    """

    def __init__(self, config: ScenarioConfig, program: Mapping[str, Any],
                 make_simulation: Callable[[ScenarioConfig, Mapping[str, Any]], Simulation] = _default_simulation):
        self.scenario = config
        self.config = live_config(config)
        self.program = dict(program)
        self._make = make_simulation
        self.reset()

    def reset(self) -> None:
        """Back to t = 0 with the pads at rest and an empty recording."""
        self.sim = self._make(self.config, self.program)
        self.recorder = GamepadRecorder()
        self.ticks = 0
        self._input = {pad: GamepadState() for pad in PADS}
        self._input_seq = 0
        self.applied_seq = 0
        """The sequence number of the last input message a tick has read."""
        self._back_press = 0  # 2: hold back down at the next tick; 1: let it go at the one after
        self.field_centric = bool(self.program.get("params", {}).get("field_centric", False))

    @property
    def time(self) -> float:
        return self.sim.time

    @property
    def done(self) -> bool:
        return self.sim.done

    @property
    def rows(self) -> int:
        """Trajectory rows recorded so far: one per tick, tick 0 included."""
        return self.ticks + 1

    def set_input(self, pad: int, state: GamepadState, seq: int = 0) -> None:
        """What `pad` reads from the next tick on (until the next call)."""
        if pad not in PADS:
            raise ValueError(f"pad: must be one of {PADS} (got {pad!r:.20})")
        self._input[pad] = state
        self._input_seq = max(self._input_seq, int(seq))

    def press_back(self) -> None:
        """Tap gamepad1's back button for one tick (the built-in TeleOp's centric toggle)."""
        if not self._back_press:
            self._back_press = 2

    def _reads(self, pad: int) -> GamepadState:
        state = self._input[pad]
        if pad == 1 and self._back_press == 2:
            return state.replace(back=True)
        return state

    def step(self) -> None:
        """Run one control tick with the input held now."""
        if self.sim.done:
            return
        tick = self.ticks + 1
        for pad in PADS:
            before = self.recorder.held(pad)
            state = self._reads(pad)
            if self.recorder.record(tick, pad, state):
                self.sim.set_gamepad(pad, state)
                if pad == 1 and state.back and not before.back:
                    self.field_centric = not self.field_centric
        if self._back_press:
            self._back_press -= 1
        self.applied_seq = self._input_seq
        self.sim.step()
        self.ticks = tick

    def pad_state(self, pad: int) -> GamepadState:
        """What `pad` read at the last tick."""
        return self.recorder.held(pad)

    def telemetry(self) -> dict[str, Any]:
        """The program's telemetry after the last tick."""
        return dict(getattr(self.sim, "telemetry", {}) or {})

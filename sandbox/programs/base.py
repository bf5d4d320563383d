"""Optional base classes in FTC's shape. A program does not need them: any class with
``loop(robot)`` (iterative) or ``run(robot)`` (linear, a generator) is a program."""

from __future__ import annotations


class OpMode:
    """An iterative program: ``init(robot)`` once, ``start(robot)`` once, then ``loop(robot)``
    every control tick (all three at tick 0), and ``stop(robot)`` when the run ends.

    Subclasses write `loop` (and whichever of the others they need)::

        class Drive(OpMode):
            def loop(self, robot):
                robot.set_powers(0.5, 0.5, 0.5, 0.5)
    """

    def init(self, robot) -> None:
        pass

    def start(self, robot) -> None:
        pass

    def stop(self, robot) -> None:
        pass


class LinearOpMode:
    """A linear program: ``run(robot)`` is a generator and each ``yield`` ends a control tick::

        class Forward(LinearOpMode):
            def run(self, robot):
                robot.set_powers(0.5, 0.5, 0.5, 0.5)
                yield from robot.sleep(1.0)

    ``init(robot)``, if written, runs first at tick 0. When `run` returns the program is
    finished: the motors stop (and without a `duration` the run ends there).
    """

    def init(self, robot) -> None:
        pass

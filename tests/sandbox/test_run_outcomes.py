"""Run outcomes (issue 11, items 7 to 9): how gotos ended, expectations past the run's end,
and whether the robot was still at the end. Numbers are worked out by hand in the comments."""

from __future__ import annotations

import json
import math

import pytest

from sandbox.cli import main
from sandbox.expect import evaluate_expectations, expectation_problems, final_state
from sandbox.scenario import ScenarioError, load_scenario_text
from sandbox.testing import assert_expectations, simulate

# A goto to where the robot already stands is in tolerance and still at tick 0, so the
# timeline (and, without a duration, the run) ends at t = 0 exactly.
ARRIVED_AT_ONCE = """
[[commands]]
goto = { x = 0, y = 0, heading = 0 }
timeout = 5
"""


def _run(text: str, source: str = "demo.toml"):
    return simulate(load_scenario_text(text, source=source))


# ----------------------------------------------------------------------------- item 8: at after the end


def test_an_expectation_after_the_actual_end_names_the_end_time():
    trajectory = _run(ARRIVED_AT_ONCE + "[[expect]]\nat = 4.5\nx = 0\n[[expect]]\nx = 0\n")
    assert float(trajectory.t[-1]) == 0.0
    (problem,) = expectation_problems(trajectory)
    assert str(problem).startswith("demo.toml: expect[0].at: must be within the run, which ended at 0 s ")
    assert str(problem).endswith("(got 4.5)")
    with pytest.raises(ScenarioError, match=r"expect\[0\]\.at: must be within the run, which ended at 0 s"):
        evaluate_expectations(trajectory)
    # The block at "end" still reads; only the one past the end is left out.
    (result,) = evaluate_expectations(trajectory, past_end="skip")
    assert (result.index, result.key, result.passed) == (1, "x", True)
    with pytest.raises(AssertionError, match="cannot be checked"):
        assert_expectations(trajectory)


def test_an_expectation_past_the_longest_possible_end_is_refused_at_load():
    # 5 s of timeout is the longest this timeline can run: 5.5 s is known to be outside.
    with pytest.raises(ScenarioError, match=r"expect\[0\]\.at: must be within the run, \[0, 5\] s \(got 5.5\)"):
        load_scenario_text(ARRIVED_AT_ONCE + "[[expect]]\nat = 5.5\nx = 0\n", source="demo.toml")


def test_run_and_check_report_an_expectation_past_the_end_with_exit_2(tmp_path, capsys):
    path = tmp_path / "early.toml"
    path.write_text(ARRIVED_AT_ONCE + "[[expect]]\nat = 4.5\nx = 0\n[[expect]]\nx = 0\n")
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out), "--no-video"]) == 2
    captured = capsys.readouterr()
    assert f"{path}: expect[0].at: must be within the run, which ended at 0 s" in captured.err
    assert "1 of 1 expectations passed" in captured.out
    summary = json.loads((out / "summary.json").read_text())  # the outputs are kept, to show why
    assert summary["passed"] is False
    assert summary["problems"][0].startswith(f"{path}: expect[0].at: must be within the run, which ended at 0 s")
    assert main(["check", str(path)]) == 2
    captured = capsys.readouterr()
    assert "error: " in captured.out and "which ended at 0 s" in captured.out
    assert "1 scenario could not run" in captured.out


# ----------------------------------------------------------------------------- item 7: reached


# ----------------------------------------------------------------------------- item 9: still at the end


def test_final_state_says_whether_the_robot_is_still(capsys):
    resting = _run("[[commands]]\nwait = 0.5\n")
    final = final_state(resting)
    assert final["still"] is True and final["speed"] == 0.0
    # Full power forward for 0.5 s: the strafer is still accelerating towards r w_free
    # = 0.048 m * 32.67 rad/s = 61.7 in/s when the run stops, so "end" is a moving robot.
    moving = _run("[[commands]]\npower = [1, 1, 1, 1]\nduration = 0.5\n")
    final = final_state(moving)
    assert final["still"] is False
    assert 20 < final["speed"] < 61.8
    assert final["speed"] == pytest.approx(math.hypot(final["vx"], final["vy"]))


def test_the_cli_line_gives_the_final_speed_only_when_the_robot_still_moves(tmp_path, capsys):
    moving = tmp_path / "moving.toml"
    moving.write_text("[[commands]]\npower = [1, 1, 1, 1]\nduration = 0.5\n")
    assert main(["run", str(moving), "--out", str(tmp_path / "a"), "--no-video", "--quiet"]) == 0
    line = capsys.readouterr().out
    speed = json.loads((tmp_path / "a" / "summary.json").read_text())["final"]["speed"]
    assert f"; still moving at {round(speed, 3):g} in/s" in line
    resting = tmp_path / "resting.toml"
    resting.write_text("[[commands]]\nwait = 0.5\n")
    assert main(["run", str(resting), "--out", str(tmp_path / "b"), "--no-video", "--quiet"]) == 0
    assert "still moving" not in capsys.readouterr().out

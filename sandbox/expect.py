"""Evaluating a scenario's `[[expect]]` blocks against a trajectory, and `summary.json`.

Everything a person reads here (expected, measured, error, tolerance) is in the
scenario's own units: lengths in `[units] length`, angles in `[units] angle`, speeds
per second. Heading errors are wrapped to half a turn either way, so an expected
heading of 0 matches a robot that spun a full turn.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any


from kinematics.transforms import wrap_angle
from sandbox.atomic import write_text_atomic
from sandbox.config import ScenarioConfig, Units
from sandbox.scenario import quantity_kind
from sandbox.trajectory import Trajectory

__all__ = [
    "ExpectationResult",
    "evaluate_expectations",
    "final_state",
    "format_table",
    "quantity_unit",
    "summary_dict",
    "to_file_units",
    "write_summary",
]

_POSE_KEYS = ("x", "y", "heading", "vx", "vy", "omega")


@dataclass(frozen=True, slots=True)
class ExpectationResult:
    """One expected quantity of one `[[expect]]` block, checked.

    `expected`, `measured`, `error` (measured - expected, wrapped for angles) and
    `tolerance` are in the scenario's units, named by `unit`; `time` is the time sampled (s).
    """

    index: int
    at: float | str
    time: float
    key: str
    expected: float
    measured: float
    error: float
    tolerance: float
    unit: str
    passed: bool

    @property
    def label(self) -> str:
        """What was checked, as "expect[0] x @ end"."""
        when = "end" if self.at == "end" else f"{_num(float(self.at))} s"
        return f"expect[{self.index}] {self.key} @ {when}"

    def as_dict(self) -> dict[str, Any]:
        return {
            "expect": self.index,
            "at": self.at,
            "t": self.time,
            "quantity": self.key,
            "unit": self.unit,
            "expected": self.expected,
            "measured": self.measured,
            "error": self.error,
            "tolerance": self.tolerance,
            "passed": self.passed,
        }


def quantity_unit(key: str, units: Units) -> str:
    """The unit a person reads `key` in.

    >>> quantity_unit("vx", Units()), quantity_unit("omega", Units("m", "rad"))
    ('in/s', 'rad/s')
    """
    return {
        "length": units.length,
        "speed": f"{units.length}/s",
        "angle": units.angle,
        "rate": f"{units.angle}/s",
    }[quantity_kind(key)]


def to_file_units(key: str, value_si: float, units: Units) -> float:
    """An SI value of quantity `key` in the scenario's units.

    >>> round(to_file_units("x", 0.0254, Units()), 9), round(to_file_units("heading", math.pi, Units()), 9)
    (1.0, 180.0)
    """
    if quantity_kind(key) in ("length", "speed"):
        return float(units.length_from_si(value_si))
    return float(units.angle_from_si(value_si))


def _clean(value: float) -> float:
    """A number the file gave, back from SI: -23.999999999999996 in reads as -24 again."""
    return float(f"{value:.12g}")


def evaluate_expectations(trajectory: Trajectory) -> list[ExpectationResult]:
    """Check every `[[expect]]` of the trajectory's scenario; one result per quantity."""
    cfg: ScenarioConfig = trajectory.config
    units = cfg.units
    end = float(trajectory.t[-1])
    results = []
    for index, ex in enumerate(cfg.expect):
        time = end if ex.at == "end" else float(ex.at)
        values = trajectory.sample(time)  # every expectable quantity, SI
        for key, expected_si in ex.targets:
            if key not in values:
                raise KeyError(f"the trajectory does not record {key!r} (have {sorted(values)})")
            measured_si = values[key]
            kind = quantity_kind(key)
            error_si = measured_si - expected_si
            if kind == "angle":
                error_si = wrap_angle(error_si)
            tol_si = ex.heading if kind in ("angle", "rate") else ex.position
            results.append(
                ExpectationResult(
                    index=index,
                    at=ex.at,
                    time=min(time, end),
                    key=key,
                    expected=_clean(to_file_units(key, expected_si, units)),
                    measured=to_file_units(key, measured_si, units),
                    error=to_file_units(key, error_si, units),
                    tolerance=_clean(to_file_units(key, tol_si, units)),
                    unit=quantity_unit(key, units),
                    passed=bool(abs(error_si) <= tol_si * (1 + 1e-12)),
                )
            )
    return results


def final_state(trajectory: Trajectory) -> dict[str, float]:
    """t, x, y, heading, vx, vy, omega at the end of the run, in the scenario's units."""
    end = float(trajectory.t[-1])
    values = trajectory.sample(end)
    units = trajectory.config.units
    out = {"t": end}
    for key in _POSE_KEYS:
        out[key] = to_file_units(key, float(values[key]), units)
    return out


def summary_dict(trajectory: Trajectory, results: Sequence[ExpectationResult]) -> dict[str, Any]:
    """What `summary.json` holds: scenario, units, final state, each expectation, verdict."""
    cfg = trajectory.config
    u = cfg.units
    return {
        "scenario": cfg.name,
        "description": cfg.description,
        "source": cfg.source,
        "units": {
            "length": u.length,
            "angle": u.angle,
            "time": "s",
            "speed": f"{u.length}/s",
            "rate": f"{u.angle}/s",
        },
        "final": final_state(trajectory),
        "expectations": [r.as_dict() for r in results],
        "passed": all(r.passed for r in results),
    }


def write_summary(path: str | os.PathLike[str], trajectory: Trajectory, results: Sequence[ExpectationResult]) -> Path:
    """Write `summary.json` atomically; return its path."""
    import json

    text = json.dumps(summary_dict(trajectory, results), indent=2, allow_nan=True) + "\n"
    return write_text_atomic(path, text)


def _num(x: float) -> str:
    if not math.isfinite(x):
        return str(x)
    if abs(x) < 5e-7:  # round-off, not a measurement: -4.37e-15 in reads as 0
        return "0"
    if abs(x) >= 1e5 or (0 < abs(x) < 1e-3):
        return f"{x:.3g}"
    text = f"{x:.3f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def format_table(rows: Iterable[tuple[str, ExpectationResult]], *, failures_only: bool = False) -> str:
    """A plain-text table: scenario, expectation, expected, measured, error, verdict.

    >>> r = ExpectationResult(0, "end", 2.0, "x", 24.0, 24.31, 0.31, 1.0, "in", True)
    >>> print(format_table([("demo", r)]))
    scenario  expectation        expected  measured  error             verdict
    demo      expect[0] x @ end  24 in     24.31 in  +0.31 (tol 1) in  pass
    """
    header = ("scenario", "expectation", "expected", "measured", "error", "verdict")
    lines = []
    for scenario, r in rows:
        if failures_only and r.passed:
            continue
        error = _num(r.error)
        error = error if error.startswith("-") else "+" + error
        lines.append(
            (
                scenario,
                r.label,
                f"{_num(r.expected)} {r.unit}",
                f"{_num(r.measured)} {r.unit}",
                f"{error} (tol {_num(r.tolerance)}) {r.unit}",
                "pass" if r.passed else "FAIL",
            )
        )
    return _align([header, *lines])


def _align(rows: Sequence[Sequence[str]]) -> str:
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    out = []
    for row in rows:
        out.append("  ".join(cell.ljust(w) for cell, w in zip(row, widths, strict=True)).rstrip())
    return "\n".join(out)


def format_rows(rows: Sequence[Mapping[str, str]], columns: Sequence[str]) -> str:
    """Align arbitrary rows of text under `columns` (used for rows that are not results)."""
    return _align([tuple(columns), *[tuple(r.get(c, "") for c in columns) for r in rows]])

"""Checks on numbers handed to the Python API (configs built in a notebook, not read from a
file: the scenario loader has already checked those, with key paths).

They accept Python and numpy numbers, refuse bools and text, and raise ValueError naming
what was wrong and what was received.

>>> positive_number(np.float32(2.5), "robot mass")
2.5
>>> finite_number(float("nan"), "commands[0].forward")
Traceback (most recent call last):
...
ValueError: commands[0].forward must be a finite number, got nan
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))


def finite_number(value: Any, what: str) -> float:
    """`value` as a float, or ValueError "WHAT must be a finite number, got VALUE"."""
    if not _is_number(value) or not math.isfinite(value):
        raise ValueError(f"{what} must be a finite number, got {value!r}")
    return float(value)


def positive_number(value: Any, what: str, unit: str = "") -> float:
    """`value` as a float > 0, or ValueError "WHAT must be a positive number[ of UNIT], got VALUE"."""
    if not _is_number(value) or not math.isfinite(value) or value <= 0:
        of = f" of {unit}" if unit else ""
        raise ValueError(f"{what} must be a positive number{of}, got {value!r}")
    return float(value)

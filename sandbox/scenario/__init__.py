"""Scenario files: TOML in a person's units -> a validated, SI `ScenarioConfig`.

The format is declared once, as pydantic models in the file's own units
(`sandbox.scenario.model`); everything else derives from them: the SI config (one
conversion, `convert`), the cross-field checks on that config (`checks`), the wording of
every problem with did-you-mean from the models' field names (`problems`), the JSON Schema
editors use (`sandbox schema`) and the README's key table. Every problem in a file is
reported at once, as ``FILE: key.path: what is wrong (got VALUE)``; the cross-field checks
run on every part that read cleanly.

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
    sandbox.scenario.problems.ScenarioError: demo.toml: commands[0].power[1]: must be within [-1, 1] (got 1.5)

Adding a key is one model field, plus at most one conversion line:

1. the field, on its table in `model.py`, in the file's units, with its bounds and a
   description::

       class Robot(Table):
           ...
           track_slip: Amount("", ge=0, le=1) = F(0, "Rollers' slip ratio")

   The value types come from `values.py`: `Num` is the one number check (finite, bounds,
   `integer`, `kind="length"`/`"angle"` for a quantity in the file's units, `sane=(lo, hi)`
   SI bounds for the physics); `Coord`, `Angle`, `Size(lo, hi)`, `Amount(unit, lo, hi)`,
   `Seconds` are the common ones; `choice(...)` a fixed set of words, `plain_name(...)`,
   `Check(test)` anything else; a new type of value goes there too. A new table is a
   `Table` subclass in `model.py` (`_inline = True` for an inline table such as `{ x, y }`).
2. the conversion: `convert._si` copies every key whose name the config dataclass also has
   (lengths and angles converted by their kind, defaults from the preset or the dataclass),
   so a key named as its config field needs no line at all; otherwise one line in
   `convert.py` where that table's config is built. `to_document` is the way back (for
   `check_config`): a renamed key needs its line there too.

A check across fields goes in `checks.config_problems`. Then run `sandbox schema --write`,
which rewrites `assets/scenario.schema.json` and the README key table (tests fail until then).
"""

from sandbox.config import MAX_SECONDS
from sandbox.scenario.convert import parse_scenario
from sandbox.scenario.files import (
    DEFAULT_SCENARIO,
    bundled_scenarios,
    load_scenario,
    load_scenario_text,
    read_scenario_data,
    resolve_scenario,
    scenario_files,
    update_expectations,
)
from sandbox.scenario.model import expectation_keys, layer_problems, quantity_kind
from sandbox.scenario.overrides import apply_overrides, parse_set_option
from sandbox.scenario.problems import Problem, ScenarioError, show

__all__ = [
    "DEFAULT_SCENARIO",
    "MAX_SECONDS",
    "Problem",
    "ScenarioError",
    "apply_overrides",
    "bundled_scenarios",
    "expectation_keys",
    "layer_problems",
    "load_scenario",
    "load_scenario_text",
    "parse_scenario",
    "parse_set_option",
    "quantity_kind",
    "read_scenario_data",
    "resolve_scenario",
    "scenario_files",
    "show",
    "update_expectations",
]

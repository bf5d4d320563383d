"""Where the bundled assets live: scenarios, presets, pictures.

In a source checkout (or an editable install) that is the repository's `assets/`;
in a built wheel the same folder ships as `sandbox/_assets`.
"""

from __future__ import annotations

from pathlib import Path

_HERE = Path(__file__).resolve().parent


def assets_dir() -> Path:
    """The folder holding `scenarios/` and `presets/`."""
    packaged = _HERE / "_assets"
    if packaged.is_dir():
        return packaged
    return _HERE.parent / "assets"


def scenarios_dir() -> Path:
    return assets_dir() / "scenarios"


def presets_dir() -> Path:
    return assets_dir() / "presets"

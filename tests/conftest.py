"""Shared test settings."""

import os

from hypothesis import settings

# CI runs must be reproducible: the same commit gives the same verdict. Locally hypothesis
# keeps exploring new examples each run, which is where fuzzing finds new bugs.
settings.register_profile("ci", derandomize=True)
if os.environ.get("CI"):
    settings.load_profile("ci")

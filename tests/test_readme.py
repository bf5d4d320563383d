"""The README's two opening commands are the project's promise; keep them true."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _opening_commands() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    first_block = re.search(r"```(?:bash|sh|console)?\n(.*?)```", text, re.S)
    assert first_block, "README.md must open with a fenced block of commands"
    return [line for line in first_block.group(1).splitlines() if line.strip() and not line.startswith("#")]


def test_readme_opens_with_two_commands():
    commands = _opening_commands()
    assert len(commands) == 2, commands
    run, test = commands
    assert "pip install" in run and "sandbox run" in run
    assert "[test]" in test and "pytest" in test


def test_ci_runs_the_readme_test_command_verbatim():
    test_command = _opening_commands()[1]
    # The venv creation is CI's own business; the install-and-test part must match.
    tail = test_command.split("&&", 2)[-1].strip() if test_command.count("&&") >= 2 else test_command
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert tail in ci, f"{tail!r} not found in .ci/run"

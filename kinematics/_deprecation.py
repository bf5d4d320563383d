"""Old names kept working for one release, each with a warning that says what to use instead.

The warnings are a subclass of ``DeprecationWarning`` so the project's own test run can turn
exactly these into errors (pyproject's ``filterwarnings``): nothing in the project may still
call an old name.
"""

from __future__ import annotations

import warnings


class KinematicsDeprecationWarning(DeprecationWarning):
    """An old ``kinematics`` name or call form, still working, going in the next release."""


def warn(message: str, stacklevel: int = 3) -> None:
    """Warn about the caller's caller (``stacklevel`` 3): the user's line, not ours."""
    warnings.warn(message, KinematicsDeprecationWarning, stacklevel=stacklevel)

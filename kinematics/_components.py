"""The shared shape of the small value types: frozen dataclasses of named finite floats.

A subclass is a ``@dataclass(frozen=True, slots=True)`` whose fields are all floats, named
in ``_FIELDS``. :class:`Components` checks them on the way in and converts to and from the
lecture's vectors; :class:`VectorComponents` adds the algebra of a vector space (scale, add,
subtract, negate), which holds only between values of one type: a velocity plus a
displacement is a mistake, and raises ``TypeError``.
"""

from __future__ import annotations

from typing import Any, ClassVar, TypeVar

import numpy as np

from kinematics import _validate

_Self = TypeVar("_Self", bound="Components")


class Components:
    __slots__ = ()

    _FIELDS: ClassVar[tuple[str, ...]]
    _VECTOR_NAME: ClassVar[str]  # what the vector is called in error messages

    # numpy scalars on the left (np.float64(2) * x) defer to __rmul__ and keep the type.
    __array_priority__ = 1.0

    def __post_init__(self) -> None:
        _validate.finite_fields(self, self._FIELDS)

    @classmethod
    def from_vector(cls: type[_Self], vector: Any) -> _Self:
        """From the vector of the fields, in order."""
        values = _validate.vector(vector, len(cls._FIELDS), cls._VECTOR_NAME)
        return cls(*values.tolist())

    def as_vector(self) -> np.ndarray:
        """The fields as a float vector, in order."""
        return np.array(self._values())

    def _values(self) -> tuple[float, ...]:
        return tuple([getattr(self, name) for name in self._FIELDS])

    def __array__(self, dtype: Any = None, copy: Any = None) -> np.ndarray:
        # np.asarray(x) gives the lecture's vector, not an object array.
        vector = self.as_vector()
        return vector if dtype is None else vector.astype(dtype)


class VectorComponents(Components):
    __slots__ = ()

    def __mul__(self: _Self, factor: Any) -> _Self:
        k = _validate.finite_float(factor, "factor")
        return type(self)(*[value * k for value in self._values()])

    __rmul__ = __mul__

    def __truediv__(self: _Self, divisor: Any) -> _Self:
        k = _validate.finite_float(divisor, "divisor")
        if k == 0.0:
            raise ValueError("divisor must not be 0")
        return type(self)(*[value / k for value in self._values()])

    def __add__(self: _Self, other: Any) -> _Self:
        if type(other) is not type(self):
            return NotImplemented
        return type(self)(*[a + b for a, b in zip(self._values(), other._values())])

    def __sub__(self: _Self, other: Any) -> _Self:
        if type(other) is not type(self):
            return NotImplemented
        return type(self)(*[a - b for a, b in zip(self._values(), other._values())])

    def __neg__(self: _Self) -> _Self:
        return type(self)(*[-value for value in self._values()])

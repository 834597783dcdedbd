"""Input validation shared by the library's entry points (raise, never assert)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TypeVar

import numpy as np
from numpy.typing import NDArray

from pandapen.errors import InvalidParameterError

FloatArray = NDArray[np.float64]
T = TypeVar("T")

MAX_SAMPLES = 2_000_000
"""Most samples a path may have (about 0.5 GB of tracker arrays): a bound on memory."""


def finite_float(name: str, value: float) -> float:
    """Return ``value`` as a float if it is finite, else raise.

    Raises:
        InvalidParameterError: If ``value`` is not a finite number.
    """
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InvalidParameterError(name, value, "a finite number") from None
    if not math.isfinite(number):
        raise InvalidParameterError(name, value, "a finite number")
    return number


def positive_float(name: str, value: float) -> float:
    """Return ``value`` as a float if it is finite and > 0, else raise.

    Raises:
        InvalidParameterError: If ``value`` is not a finite positive number.
    """
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InvalidParameterError(name, value, "a finite number > 0") from None
    if not math.isfinite(number) or number <= 0.0:
        raise InvalidParameterError(name, value, "a finite number > 0")
    return number


def nonnegative_float(name: str, value: float) -> float:
    """Return ``value`` as a float if it is finite and >= 0, else raise.

    Raises:
        InvalidParameterError: If ``value`` is not a finite non-negative number.
    """
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InvalidParameterError(name, value, "a finite number >= 0") from None
    if not math.isfinite(number) or number < 0.0:
        raise InvalidParameterError(name, value, "a finite number >= 0")
    return number


def positive_int(name: str, value: int) -> int:
    """Return ``value`` if it is an integer >= 1, else raise.

    Raises:
        InvalidParameterError: If ``value`` is not a whole number >= 1.
    """
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 1:
        raise InvalidParameterError(name, value, "a whole number >= 1")
    return int(value)


def finite_vector(name: str, value: Sequence[float] | FloatArray, size: int) -> FloatArray:
    """Return ``value`` as a float array of shape ``(size,)`` with finite entries, else raise.

    Raises:
        InvalidParameterError: If ``value`` has the wrong length or a non-finite entry.
    """
    valid = f"{size} finite numbers"
    try:
        array = np.array(value, dtype=np.float64)  # a copy: never alias the caller's memory
    except (TypeError, ValueError):
        raise InvalidParameterError(name, value, valid) from None
    if array.shape != (size,) or not np.all(np.isfinite(array)):
        raise InvalidParameterError(name, value, valid)
    return array


def of_type(name: str, value: T, kind: type[T]) -> T:
    """``value`` if it is a ``kind``, else a clear error (not an AttributeError later).

    Raises:
        InvalidParameterError: If ``value`` is not an instance of ``kind``.
    """
    if not isinstance(value, kind):
        raise InvalidParameterError(name, value, f"a {kind.__name__}")
    return value

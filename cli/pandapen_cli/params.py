"""click parameter types for pandapen's options: positive numbers and 3-vectors."""

from __future__ import annotations

import math
from typing import Any

import click

__all__ = ["NONNEGATIVE_FLOAT", "POSITIVE_FLOAT", "POSITIVE_INT", "VECTOR3", "FiniteFloat"]


class FiniteFloat(click.ParamType[float]):
    """A finite number > 0, or >= 0 (click's FLOAT accepts nan and inf)."""

    name = "number"

    def __init__(self, allow_zero: bool = False) -> None:
        self.allow_zero = allow_zero
        self.valid = "a finite number >= 0" if allow_zero else "a finite number > 0"

    def convert(
        self, value: Any, param: click.Parameter | None, ctx: click.Context | None
    ) -> float:
        """Parse ``value`` or fail with a message naming the option."""
        try:
            number = float(value)
        except (TypeError, ValueError):
            self.fail(f"{value!r} is not a number", param, ctx)
        if not math.isfinite(number) or number < 0.0 or (number == 0.0 and not self.allow_zero):
            self.fail(f"{value!r} is not {self.valid}", param, ctx)
        return number


class PositiveInt(click.ParamType[int]):
    """A whole number >= 1."""

    name = "integer"

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> int:
        """Parse ``value`` or fail with a message naming the option."""
        try:
            number = int(str(value), 10)
        except ValueError:
            self.fail(f"{value!r} is not a whole number", param, ctx)
        if number < 1:
            self.fail(f"{value!r} is not a whole number >= 1", param, ctx)
        return number


class Vector3(click.ParamType[tuple[float, float, float]]):
    """Three finite numbers separated by commas, e.g. ``-5,0,0``."""

    name = "x,y,z"

    def convert(
        self, value: Any, param: click.Parameter | None, ctx: click.Context | None
    ) -> tuple[float, float, float]:
        """Parse ``value`` or fail with a message naming the option."""
        if isinstance(value, tuple):
            return value
        parts = str(value).split(",")
        if len(parts) != 3:
            self.fail(f"{value!r} has {len(parts)} values; give three, like -5,0,0", param, ctx)
        try:
            numbers = [float(part) for part in parts]
        except ValueError:
            self.fail(f"{value!r} is not three numbers, like -5,0,0", param, ctx)
        if not all(math.isfinite(n) for n in numbers):
            self.fail(f"{value!r} has a value that is not finite", param, ctx)
        return numbers[0], numbers[1], numbers[2]


POSITIVE_FLOAT = FiniteFloat()
NONNEGATIVE_FLOAT = FiniteFloat(allow_zero=True)
POSITIVE_INT = PositiveInt()
VECTOR3 = Vector3()

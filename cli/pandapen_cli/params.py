"""click parameter types for pandapen's options: positive numbers, vectors, start poses."""

from __future__ import annotations

import math
from typing import Any

import click

__all__ = [
    "CONFIGURATION",
    "DRAWING_START",
    "FINITE_FLOAT",
    "NONNEGATIVE_FLOAT",
    "PAIR",
    "POINTS",
    "POSITIVE_FLOAT",
    "POSITIVE_INT",
    "START",
    "VECTOR3",
    "FiniteFloat",
    "OutputPath",
    "PositiveInt",
    "Start",
    "Vector3",
]


class FiniteFloat(click.ParamType[float]):
    """A finite number > 0, or >= 0, or any (click's FLOAT accepts nan and inf)."""

    name = "number"

    def __init__(self, allow_zero: bool = False, allow_negative: bool = False) -> None:
        self.allow_zero = allow_zero or allow_negative
        self.allow_negative = allow_negative
        self.valid = "a finite number >= 0" if allow_zero else "a finite number > 0"
        if allow_negative:
            self.valid = "a finite number"

    def convert(
        self, value: Any, param: click.Parameter | None, ctx: click.Context | None
    ) -> float:
        """Parse ``value`` or fail with a message naming the option."""
        try:
            number = float(value)
        except (TypeError, ValueError):
            self.fail(f"{value!r} is not a number", param, ctx)
        negative = number < 0.0 and not self.allow_negative
        if not math.isfinite(number) or negative or (number == 0.0 and not self.allow_zero):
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


def _numbers(
    kind: click.ParamType[Any],
    value: Any,
    count: int,
    example: str,
    param: click.Parameter | None,
    ctx: click.Context | None,
) -> list[float]:
    """``count`` finite numbers separated by commas, or a failure naming the option."""
    parts = str(value).split(",")
    if len(parts) != count:
        kind.fail(f"{value!r} has {len(parts)} values; give {count}, like {example}", param, ctx)
    try:
        numbers = [float(part) for part in parts]
    except ValueError:
        kind.fail(f"{value!r} is not {count} numbers, like {example}", param, ctx)
    if not all(math.isfinite(n) for n in numbers):
        kind.fail(f"{value!r} has a value that is not finite", param, ctx)
    return numbers


class Vector3(click.ParamType[tuple[float, float, float]]):
    """Three finite numbers separated by commas, e.g. ``-5,0,0``."""

    name = "x,y,z"

    def convert(
        self, value: Any, param: click.Parameter | None, ctx: click.Context | None
    ) -> tuple[float, float, float]:
        """Parse ``value`` or fail with a message naming the option."""
        if isinstance(value, tuple):
            return value
        x, y, z = _numbers(self, value, 3, "-5,0,0", param, ctx)
        return x, y, z


class Start(click.ParamType[str | tuple[float, ...]]):
    """``seed``, ``auto``, or seven joint angles ``q1,...,q7`` [rad]."""

    name = "seed|auto|q1,...,q7"

    def get_metavar(self, param: click.Parameter, ctx: click.Context) -> str:
        """Show the choices as written (click would capitalise the name)."""
        return self.name

    def convert(
        self, value: Any, param: click.Parameter | None, ctx: click.Context | None
    ) -> str | tuple[float, ...]:
        """Parse ``value`` or fail with a message naming the option."""
        if isinstance(value, tuple) or value in ("seed", "auto"):
            return value  # type: ignore[no-any-return]
        if "," not in str(value):
            self.fail(f"{value!r} is not seed, auto or seven numbers q1,...,q7", param, ctx)
        return tuple(_numbers(self, value, 7, "1.2,0.89,-2,-1.44,1.86,2.47,-0.86", param, ctx))


class DrawingStart(Start):
    """``auto``, or seven joint angles ``q1,...,q7`` [rad] (a drawing has no seed pose)."""

    name = "auto|q1,...,q7"

    def convert(
        self, value: Any, param: click.Parameter | None, ctx: click.Context | None
    ) -> str | tuple[float, ...]:
        """Parse ``value`` or fail with a message naming the option."""
        if value == "seed":
            self.fail("'seed' is the circle's start: a drawing takes auto or q1,...,q7", param, ctx)
        return super().convert(value, param, ctx)


class Configuration(click.ParamType[tuple[float, ...]]):
    """Seven joint angles ``q1,...,q7`` [rad]."""

    name = "q1,...,q7"

    def convert(
        self, value: Any, param: click.Parameter | None, ctx: click.Context | None
    ) -> tuple[float, ...]:
        """Parse ``value`` or fail with a message naming the option."""
        if isinstance(value, tuple):
            return value
        return tuple(_numbers(self, value, 7, "0,-0.785,0,-2.356,0,1.571,0.785", param, ctx))


class Points(click.ParamType[tuple[tuple[float, float, float], ...]]):
    """Three or more points ``X,Y,Z;X,Y,Z;X,Y,Z`` [m]."""

    name = "X,Y,Z;X,Y,Z;X,Y,Z[;...]"

    def get_metavar(self, param: click.Parameter, ctx: click.Context) -> str:
        """Show the form as written."""
        return self.name

    def convert(
        self, value: Any, param: click.Parameter | None, ctx: click.Context | None
    ) -> tuple[tuple[float, float, float], ...]:
        """Parse ``value`` or fail with a message naming the option."""
        if isinstance(value, tuple):
            return value
        parts = [part for part in str(value).split(";") if part.strip()]
        if len(parts) < 3:
            self.fail(f"{_cut(value)!r} has {len(parts)} points; give at least 3", param, ctx)
        points = []
        for part in parts:
            x, y, z = _numbers(self, part, 3, "0.6,0,0.7", param, ctx)
            points.append((x, y, z))
        return tuple(points)


class Pair(click.ParamType[tuple[float, float]]):
    """Two finite numbers > 0, ``W,H``."""

    name = "W,H"

    def convert(
        self, value: Any, param: click.Parameter | None, ctx: click.Context | None
    ) -> tuple[float, float]:
        """Parse ``value`` or fail with a message naming the option."""
        if isinstance(value, tuple):
            return value
        width, height = _numbers(self, value, 2, "0.6,0.4", param, ctx)
        if not (width > 0.0 and height > 0.0):
            self.fail(f"{_cut(value)!r} is not two sizes > 0", param, ctx)
        return width, height


class Range(click.ParamType[tuple[float, float]]):
    """A range of finite numbers ``LOW:HIGH`` (LOW <= HIGH), or one number."""

    name = "LOW:HIGH"

    def convert(
        self, value: Any, param: click.Parameter | None, ctx: click.Context | None
    ) -> tuple[float, float]:
        """Parse ``value`` or fail with a message naming the option."""
        if isinstance(value, tuple):
            return value
        parts = str(value).split(":")
        try:
            numbers = [float(part) for part in parts]
        except ValueError:
            numbers = []
        if len(numbers) not in (1, 2) or not all(math.isfinite(v) for v in numbers):
            self.fail(f"{_cut(value)!r} is not LOW:HIGH or one number", param, ctx)
        low, high = numbers[0], numbers[-1]
        if low > high:
            self.fail(f"{_cut(value)!r}: LOW is above HIGH", param, ctx)
        return low, high


class OutputPath(click.Path):
    """A file or folder path that is not empty (an empty one would mean the current folder)."""

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> Any:
        """Refuse an empty path, then convert as click.Path does."""
        if isinstance(value, str) and not value.strip():
            self.fail("an empty folder name is not accepted (give '.' for this folder)", param, ctx)
        return super().convert(value, param, ctx)


def _cut(value: Any, length: int = 80) -> str:
    """An argument cut for a message."""
    text = str(value)
    return text if len(text) <= length else text[:length] + "..."


CONFIGURATION = Configuration()
DRAWING_START = DrawingStart()
POSITIVE_FLOAT = FiniteFloat()
FINITE_FLOAT = FiniteFloat(allow_negative=True)
POINTS = Points()
PAIR = Pair()
RANGE = Range()
NONNEGATIVE_FLOAT = FiniteFloat(allow_zero=True)
POSITIVE_INT = PositiveInt()
VECTOR3 = Vector3()
START = Start()


def given(name: str) -> bool:
    """Whether the running command's option ``name`` was given, not defaulted.

    False outside a command (a library caller of the command's helpers).
    """
    context = click.get_current_context(silent=True)
    source = None if context is None else context.get_parameter_source(name)
    return source not in (None, click.core.ParameterSource.DEFAULT)


def refuse_together(first: str, second: str, why: str) -> None:
    """Refuse two options that contradict each other as bad input.

    Raises:
        click.UsageError: If both were given.
    """
    if given(first) and given(second):
        names = [f"--{name.replace('_', '-')}" for name in (first, second)]
        raise click.UsageError(f"{names[0]} and {names[1]} together: {why}")

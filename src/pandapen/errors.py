"""Exceptions raised by pandapen: one root, specific subclasses that carry the facts."""

from __future__ import annotations

from pathlib import Path

__all__ = [
    "BoundHeldError",
    "ConnectionFailedError",
    "InfeasibleError",
    "InvalidParameterError",
    "MissingDependencyError",
    "OutputError",
    "PandapenError",
    "ProbeError",
    "ReaderError",
    "SingularityError",
    "TrackingError",
]


class PandapenError(Exception):
    """Root of every error pandapen raises on purpose."""


class InvalidParameterError(PandapenError, ValueError):
    """A parameter is out of its valid range or malformed.

    Attributes:
        name: Name of the parameter, as the user wrote it (``radius_m``, ``--force``).
        value: The offending value.
        valid: Human-readable description of the valid range.
    """

    def __init__(self, name: str, value: object, valid: str) -> None:
        self.name = name
        self.value = value
        self.valid = valid
        super().__init__(f"invalid {name} {value!r}: expected {valid}")


class TrackingError(PandapenError):
    """The pen could not follow the path: the trajectory would be garbage.

    Attributes:
        time_s: Time along the path at which tracking failed [s].
        sample: Index of the sample at which tracking failed.
        position_error_m: Pen-tip position error there [m].
        reason: What went wrong, in words.
    """

    def __init__(self, time_s: float, sample: int, position_error_m: float, reason: str) -> None:
        self.time_s = time_s
        self.sample = sample
        self.position_error_m = position_error_m
        self.reason = reason
        super().__init__(f"tracking failed at t = {time_s:.3f} s (sample {sample}): {reason}")


class BoundHeldError(TrackingError):
    """The path asks for more than the joints can give within their bounds, at a sample.

    Attributes:
        joints: The joints held at a position or velocity bound there.
    """

    def __init__(
        self, time_s: float, sample: int, position_error_m: float, joints: tuple[str, ...]
    ) -> None:
        self.joints = joints
        reason = f"the task cannot be met within the joint limits ({', '.join(joints)} held)"
        super().__init__(time_s, sample, position_error_m, reason)


class SingularityError(TrackingError):
    """The pen-tip Jacobian became (nearly) singular along the path.

    Attributes:
        sigma_min: Smallest singular value of the 6x6 Jacobian there.
        condition_number: Its condition number there.
        max_condition_number: The largest condition number allowed.
    """

    def __init__(
        self,
        time_s: float,
        sample: int,
        position_error_m: float,
        sigma_min: float,
        condition_number: float,
        max_condition_number: float,
    ) -> None:
        self.sigma_min = sigma_min
        self.condition_number = condition_number
        self.max_condition_number = max_condition_number
        reason = (
            f"the pen-tip Jacobian is near-singular (condition number {condition_number:.3g} "
            f"> {max_condition_number:.3g}, smallest singular value {sigma_min:.3g}); "
            "the circle is too large or leaves the arm's reach from this start"
        )
        super().__init__(time_s, sample, position_error_m, reason)


class OutputError(PandapenError):
    """An output file or folder cannot be written.

    Attributes:
        path: The path that could not be written.
        reason: Why.
    """

    def __init__(self, path: Path | str, reason: str) -> None:
        self.path = Path(path)
        self.reason = reason
        super().__init__(f"cannot write {self.path}: {reason}")


class InfeasibleError(PandapenError):
    """No motion of the kind asked for stays inside the robot's limits.

    Attributes:
        reason: What was tried and the limit that fails first.
    """

    def __init__(self, reason: str) -> None:
        self.reason = reason
        super().__init__(reason)


class MissingDependencyError(PandapenError):
    """An optional dependency needed for a feature is not installed.

    Attributes:
        package: The missing package.
        extra: The pandapen extra that installs it.
    """

    def __init__(self, package: str, extra: str, feature: str) -> None:
        self.package = package
        self.extra = extra
        super().__init__(
            f"{feature} needs {package}, which is not installed: pip install 'pandapen[{extra}]'"
        )


class ConnectionFailedError(PandapenError):
    """A robot, or a cluster to run on, could not be reached or refused the connection.

    Attributes:
        what: What was to be reached (``"the robot"``, ``"the Dask scheduler"``).
        address: The address tried.
        reason: What its library said.
    """

    def __init__(self, what: str, address: str, reason: str) -> None:
        self.what = what
        self.address = address
        self.reason = reason
        super().__init__(f"cannot connect to {what} at {address}: {reason}")


class ReaderError(PandapenError):
    """A well-formed input file that the reader it goes through fails on (pandapen's limit).

    Attributes:
        path: The file.
        reason: What the reader raised.
    """

    def __init__(self, path: Path | str, reason: str) -> None:
        self.path = Path(path)
        self.reason = reason
        super().__init__(
            f"{self.path} is a well-formed SVG document, but the SVG reader failed on it "
            f"({reason}); converting it (for example with Inkscape's plain-SVG export) may help"
        )


class ProbeError(PandapenError):
    """The board could not be felt where it was looked for, or not as one plane.

    Attributes:
        what: What failed (``"no contact"``, ``"force"``, ``"flatness"``, ``"points"``).
        value: The value measured.
        valid: What it had to be.
    """

    def __init__(self, what: str, value: object, valid: str, detail: str) -> None:
        self.what = what
        self.value = value
        self.valid = valid
        super().__init__(detail)

"""A run's output files appear together or not at all, and never replace what is not a file.

``OutputSet`` hands out a staging name beside each output; whatever writes there (the
tables, the figures, the animation, each atomically) leaves a complete file under that
name. ``commit`` renames them all to their final names while it holds a lock on each
folder (``flock`` on the folder itself), so that two runs into one folder do not
interleave their files; if the block fails or is interrupted, every staged file is
removed and the outputs are left as they were.
An existing output that is not a regular file (a device, a folder, a symbolic link) is
refused, never replaced. What a run on the robot recorded in a drawing folder
(``ROBOT_RECORDS``) is never replaced nor removed: a command that would leave it without
its drawing is refused, and each execution writes a record of its own.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import secrets
from collections.abc import Iterator
from pathlib import Path
from types import TracebackType

from pandapen.errors import OutputError

__all__ = [
    "ROBOT_RECORDS",
    "RUN_FILES",
    "OutputSet",
    "check_output_folder",
    "check_replaceable",
    "files_replaced_by",
    "new_record_path",
    "prepare_output_dir",
    "robot_records",
]

ROBOT_RECORDS = ("executed*.csv", "execute.journal.json")
"""What a run on the robot leaves in its drawing folder (glob patterns): the record of
each execution and the journal a resume goes on from."""

RUN_FILES: dict[str, tuple[str, ...]] = {
    "circle": (
        "trace.csv",
        "trace.png",
        "torques.csv",
        "torques.png",
        "compare.png",
        "feasibility.png",
    ),
    "drawing": (
        "drawing.parquet",
        "drawing.csv",
        "drawing.json",
        "approach.csv",
        "retreat.csv",
        "drawing.png",
        "feasibility.png",
        "drawing.ros2.yaml",
        "simulated.csv",
        "simulated.png",
    ),
}
"""The files of each kind of run. A folder holds one kind's: a drawing's run replaces
every file of either kind it does not write itself (the simulation and execution of an
earlier drawing included), the circle's commands replace a drawing's files and keep each
other's (``make demo`` writes trace and torques into one folder)."""


def files_replaced_by(kind: str) -> tuple[str, ...]:
    """The file names a run of ``kind`` (``"circle"`` or ``"drawing"``) replaces.

    Raises:
        OutputError: If the kind is unknown.
    """
    if kind == "drawing":
        return tuple(dict.fromkeys(RUN_FILES["drawing"] + RUN_FILES["circle"]))
    if kind == "circle":
        return tuple(name for name in RUN_FILES["drawing"] if name not in RUN_FILES["circle"])
    raise OutputError(kind, "not a kind of run: circle or drawing")


def robot_records(folder: Path | str) -> list[Path]:
    """The records of runs on the robot in ``folder`` (``ROBOT_RECORDS``), sorted."""
    found = {path for pattern in ROBOT_RECORDS for path in Path(folder).glob(pattern)}
    return sorted(found)


def new_record_path(folder: Path | str, stem: str = "executed") -> Path:
    """Where an execution's record goes, keeping every earlier one.

    ``executed.csv``, else the first free ``executed-2.csv``, ``executed-3.csv``...
    """
    path = Path(folder) / f"{stem}.csv"
    number = 1
    while os.path.lexists(path):
        number += 1
        path = Path(folder) / f"{stem}-{number}.csv"
    return path


def check_output_folder(folder: Path | str, kind: str, extras: tuple[Path, ...] = ()) -> Path:
    """Before a run plans anything: where its files go can take them, losing nothing.

    Args:
        folder: The run's output folder (not created here).
        kind: ``"circle"`` or ``"drawing"``: the files the run writes and replaces.
        extras: Other files the run writes (a snapshot, an animation).

    Returns:
        The folder.

    Raises:
        OutputError: If the folder cannot be written, holds the record of a run on the
            robot that this run would leave without its drawing, or an extra file takes
            the name of one of the run's own.
    """
    out = Path(folder)
    if not str(folder):
        raise OutputError(out, "an empty folder name")
    # Nothing is created yet (bad input found later leaves no folder behind): the folder,
    # or the nearest one that exists above it, must be a folder that can be written.
    existing = out
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        raise OutputError(out, f"{existing} exists and is not a folder")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise OutputError(out, f"{existing} is not writable")
    if out.is_dir():
        _refuse_over_records(out, kind)
    own = {(out / name).resolve() for name in RUN_FILES.get(kind, ())}
    for extra in extras:
        if Path(extra).resolve() in own:
            raise OutputError(
                extra, f"{Path(extra).name} is one of this run's own files: give it another name"
            )
    return out


def _refuse_over_records(folder: Path, kind: str) -> None:
    """Raise if ``folder`` holds a robot's record that a ``kind`` run would orphan."""
    records = robot_records(folder)
    if records:
        names = ", ".join(path.name for path in records)
        raise OutputError(
            folder,
            f"it holds {names}, recorded on the robot for the drawing there, which a new "
            f"{kind} would replace: choose another --out folder, or move them away",
        )


def prepare_output_dir(path: Path | str) -> Path:
    """Create the output folder if needed and check that it can be written.

    Raises:
        OutputError: If ``path`` is a file, cannot be created or is not writable.
    """
    folder = Path(path)
    if not str(path):
        raise OutputError(folder, "an empty folder name")
    try:
        exists = folder.exists()
    except OSError as exc:
        raise OutputError(folder, exc.strerror or str(exc)) from None
    if exists and not folder.is_dir():
        raise OutputError(folder, "it exists and is not a folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(folder, exc.strerror or str(exc)) from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputError(folder, "the folder is not writable")
    return folder


def check_replaceable(path: Path | str) -> Path:
    """Raise unless ``path`` is absent or a regular file (which may then be replaced).

    Raises:
        OutputError: If it exists and is a symbolic link, a device, a folder or anything
            but a regular file.
    """
    target = Path(path)
    try:
        mode = os.lstat(target).st_mode
    except FileNotFoundError:
        return target
    except OSError as exc:
        raise OutputError(target, exc.strerror or str(exc)) from None
    import stat

    if stat.S_ISLNK(mode):
        raise OutputError(target, "it is a symbolic link: give the path of the file itself")
    if not stat.S_ISREG(mode):
        raise OutputError(target, "it exists and is not a regular file: it is not replaced")
    return target


class OutputSet:
    """Files staged under temporary names and renamed together by ``commit``.

    Use it as a context manager: leaving the block without ``commit`` (an error, an
    interrupt) removes every staged file.

    Args:
        replaces: File names an earlier run left in the folders written to that this
            run's files replace (``files_replaced_by``): those it does not write itself
            are removed by ``commit``, under the same lock, and listed in ``replaced``.
    """

    def __init__(self, replaces: tuple[str, ...] = ()) -> None:
        self._staged: list[tuple[Path, Path]] = []
        self._replaces = replaces
        self.files: list[Path] = []
        self.replaced: list[Path] = []

    def stage(self, path: Path | str) -> Path:
        """The staging name for ``path``; the final name is checked first.

        Raises:
            OutputError: If ``path`` exists and is not a regular file, is too long, or
                its folder cannot be made or written.
        """
        target = check_replaceable(path)
        prepare_output_dir(target.parent)  # the folder is made when its first file is
        if any(target.resolve() == staged.resolve() for _, staged in self._staged):
            raise OutputError(target, "two outputs of this run would have this one name")
        token = secrets.token_hex(4)
        staging = target.with_name(f".{target.stem}.{token}.staged{target.suffix}")
        if len(staging.name) > 255:
            raise OutputError(target, "the file name is too long")
        self._staged.append((staging, target))
        return staging

    def commit(self) -> list[Path]:
        """Rename every staged file to its final name, under each folder's lock.

        Returns:
            The final paths, in the order they were staged.

        Raises:
            OutputError: If a staged file is missing or a rename fails (none is then left).
        """
        folders = sorted({target.parent.resolve() for _, target in self._staged})
        with contextlib.ExitStack() as locks:
            for folder in folders:
                locks.enter_context(_locked(folder))
            for staging, target in self._staged:
                check_replaceable(target)
                if not staging.is_file():
                    raise OutputError(target, "its staged file was not written")
            if self._replaces:
                for folder in folders:
                    _refuse_over_records(folder, "run")
            written = {target.resolve() for _, target in self._staged}
            stale = [
                folder / name
                for folder in folders
                for name in self._replaces
                if (folder / name).resolve() not in written and (folder / name).is_file()
            ]
            for path in stale:
                check_replaceable(path)
            for staging, target in self._staged:
                try:
                    os.replace(staging, target)
                except OSError as exc:
                    raise OutputError(target, exc.strerror or str(exc)) from None
                self.files.append(target)
            for path in stale:
                with contextlib.suppress(FileNotFoundError):
                    path.unlink()
                self.replaced.append(path)
        self._staged = []
        return self.files

    def discard(self) -> None:
        """Remove every staged file."""
        for staging, _ in self._staged:
            with contextlib.suppress(OSError):
                staging.unlink()
        self._staged = []

    def __enter__(self) -> OutputSet:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        value: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        self.discard()


@contextlib.contextmanager
def _locked(folder: Path) -> Iterator[None]:
    """An exclusive lock on ``folder`` itself while the block runs (no lock file left)."""
    try:
        handle = os.open(folder, os.O_RDONLY | os.O_DIRECTORY)
    except OSError as exc:
        raise OutputError(folder, exc.strerror or str(exc)) from None
    try:
        fcntl.flock(handle, fcntl.LOCK_EX)
        yield
    finally:
        os.close(handle)

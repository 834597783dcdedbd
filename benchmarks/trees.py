"""``pandapen`` processes run from a source tree: this checkout's or a revision's.

The benchmarks that set a change against an earlier revision run both as processes, so
that each pays its own imports and each one's CPU and peak memory are its own
(``os.wait4``), alternately, in one run.
"""

from __future__ import annotations

import contextlib
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

RUN = "import sys; sys.argv[0] = 'pandapen'; from pandapen_cli.main import main; main()"
"""A ``pandapen`` process from a source tree's ``src`` and ``cli`` (``PYTHONPATH``)."""
ROOT = Path(__file__).resolve().parent.parent


@contextlib.contextmanager
def revision_tree(revision: str) -> Iterator[Path]:
    """A source tree of ``revision``: a temporary git worktree, removed afterwards."""
    with tempfile.TemporaryDirectory() as folder:
        tree = Path(folder) / "earlier"
        subprocess.run(
            ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(tree), revision],
            check=True, capture_output=True,
        )  # fmt: skip
        try:
            yield tree
        finally:
            subprocess.run(
                ["git", "-C", str(ROOT), "worktree", "remove", "--force", str(tree)],
                check=False, capture_output=True,
            )  # fmt: skip


def tree_environment(tree: Path) -> dict[str, str]:
    """The environment of a ``pandapen`` process run from a source tree (``RUN``)."""
    return {"PYTHONPATH": f"{tree / 'src'}:{tree / 'cli'}", "PATH": "/usr/bin:/bin"}


@dataclass(frozen=True)
class Ran:
    """One ``pandapen`` process: what it printed and what it cost.

    Attributes:
        exit_code: Its exit code.
        printed: Its stdout (with stderr when asked for).
        wall_s: Wall time from start to end [s].
        cpu_s: Its CPU, user and system [s].
        peak_memory_gb: Its peak resident memory [GB].
    """

    exit_code: int
    printed: str
    wall_s: float
    cpu_s: float
    peak_memory_gb: float


def run_pandapen(tree: Path, arguments: list[str], with_stderr: bool = False) -> Ran:
    """Run ``pandapen arguments`` from ``tree`` and measure that process alone."""
    start = time.perf_counter()
    process = subprocess.Popen(
        [sys.executable, "-c", RUN, *arguments],
        env=tree_environment(tree), stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT if with_stderr else subprocess.DEVNULL, text=True,
    )  # fmt: skip
    assert process.stdout is not None
    printed = process.stdout.read()
    _, status, usage = os.wait4(process.pid, 0)  # this process's own usage
    return Ran(
        exit_code=os.waitstatus_to_exitcode(status),
        printed=printed,
        wall_s=time.perf_counter() - start,
        cpu_s=usage.ru_utime + usage.ru_stime,
        peak_memory_gb=usage.ru_maxrss / 1e6,
    )

"""The README and the docs show what the commands print: each shown block is run and compared.

Every fenced block with ``$ pandapen ...`` lines is run in a fresh folder, the commands in
order, stderr and stdout together as a terminal shows them. Each shown output line must
appear in what they print, in the same order; ``...`` stands for lines left out, and a
shown line ending in ``(...)`` or ``...`` matches a printed line that starts like it.
"""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCUMENTS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def shown_blocks() -> list[tuple[str, list[str], list[str]]]:
    """(where, commands, shown output lines) of every block that runs pandapen."""
    found = []
    for document in DOCUMENTS:
        text = document.read_text()
        for match in re.finditer(r"```[a-z]*\n(.*?)```", text, re.S):
            lines = match.group(1).splitlines()
            if not any(line.startswith("$ pandapen") for line in lines):
                continue
            commands = [line[2:].split("#")[0].strip() for line in lines if line.startswith("$ ")]
            output = [line.rstrip() for line in lines if not line.startswith("$ ")]
            line_number = text[: match.start()].count("\n") + 1
            found.append((f"{document.name}:{line_number}", commands, output))
    return found


def matches(shown: str, printed: str) -> bool:
    for ellipsis in ("(...)", "..."):
        if shown.endswith(ellipsis) and shown.strip() != "...":
            return printed.rstrip().startswith(shown[: -len(ellipsis)].rstrip())
    return printed.rstrip() == shown


BLOCKS = shown_blocks()


@pytest.mark.parametrize(("where", "commands", "output"), BLOCKS, ids=[b[0] for b in BLOCKS])
def test_the_shown_output_is_what_the_command_prints(
    where: str, commands: list[str], output: list[str], tmp_path: Path
) -> None:
    printed: list[str] = []
    for command in commands:
        words = shlex.split(command)
        assert words[0] == "pandapen", where
        result = subprocess.run(
            [sys.executable, "-m", "pandapen", *words[1:]],
            cwd=tmp_path,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            timeout=600,
        )
        printed += result.stdout.splitlines()
    position = 0
    for line in output:
        if line.strip() in ("", "..."):
            continue
        while position < len(printed) and not matches(line, printed[position]):
            position += 1
        assert position < len(printed), f"{where}: not printed (or out of order): {line!r}"
        position += 1


def library_examples() -> list[tuple[str, str]]:
    """(document, its ``python`` blocks joined in order) for every document that has some."""
    found = []
    for document in DOCUMENTS:
        blocks = re.findall(r"```python\n(.*?)```", document.read_text(), re.S)
        if blocks:
            found.append((document.name, "\n".join(blocks)))
    return found


EXAMPLES = library_examples()


@pytest.mark.parametrize(("where", "code"), EXAMPLES, ids=[e[0] for e in EXAMPLES])
def test_the_library_examples_run(
    where: str, code: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # The blocks of a document run in order in one namespace, in a fresh folder: each
    # name they use must be the library's, each call must succeed as shown.
    monkeypatch.chdir(tmp_path)
    exec(compile(code, where, "exec"), {"__name__": "__docs__"})

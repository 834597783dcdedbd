"""The library's parts and their one-way order, read from the source's imports (ast).

A module of a part imports only from its own part and the parts below it; the package's
``errors`` and ``_validation`` are below every part; nothing in the library imports
click, prints or exits; and no import cycle runs through the modules.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "src" / "pandapen"

ORDER: tuple[tuple[str, ...], ...] = (
    ("robot", "drawing"),
    ("path",),
    ("tracking",),
    ("checks",),
    ("timing",),
    ("planning",),
    ("io",),
    ("run",),
    ("touch", "viz"),
    ("studio",),
)
"""The parts, lowest first; parts on one rank do not import each other."""

BASE = {"errors", "_validation", "_jobs"}
"""Top-level modules every part may use."""
TOP = {"__init__", "__main__"}
"""Top-level modules that may use every part."""
RANK = {part: rank for rank, parts in enumerate(ORDER) for part in parts}


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in sorted(ROOT.rglob("*.py"))}


def imports(path: Path, *, typing_only: bool = True) -> list[tuple[int, str]]:
    """(line, module) of every pandapen import, those under ``if TYPE_CHECKING`` optional."""
    tree = ast.parse(path.read_text())
    skipped: set[int] = set()
    if not typing_only:
        for node in ast.walk(tree):
            if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
                skipped.update(id(child) for child in ast.walk(node))
    found = []
    for node in ast.walk(tree):
        if id(node) in skipped:
            continue
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
            found += [(node.lineno, n) for n in names if n in MODULES or n == node.module]
        elif isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names]
    return [(line, name) for line, name in found if name.split(".")[0] == "pandapen"]


def part_of(module: str) -> str:
    """``pandapen.tracking.trace`` -> ``tracking``; ``pandapen.errors`` -> ``errors``."""
    pieces = module.split(".")
    return pieces[1] if len(pieces) > 1 else "__init__"


def test_every_module_belongs_to_a_declared_part_or_the_base() -> None:
    top_level = {p.stem for p in ROOT.glob("*.py")}
    assert top_level - BASE - TOP == set(), "a module directly in pandapen/ outside the base"
    folders = {p.name for p in ROOT.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    assert folders == set(RANK)


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_part_imports_a_part_above_it_or_beside_it(module: str) -> None:
    source = part_of(module)
    if source in TOP or module == "pandapen":
        return
    for line, target in imports(MODULES[module]):
        destination = part_of(target)
        if destination in BASE or destination == source:
            continue
        assert destination not in TOP, f"{module}:{line} imports the top level"
        assert RANK[destination] < RANK[source], (
            f"{module}:{line} imports {target}: {source} may not use {destination}"
        )


def test_no_import_cycle_runs_through_the_modules() -> None:
    graph: dict[str, set[str]] = {}
    for module, path in MODULES.items():
        targets = set()
        for _, target in imports(path, typing_only=False):
            while target not in MODULES and "." in target:
                target = target.rsplit(".", 1)[0]
            if target != module and target != "pandapen":
                targets.add(target)
        graph[module] = targets
    # A package's __init__ imports its modules; its modules importing it back is a cycle
    # only through the __init__, which the rule above forbids for pandapen itself.
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 1:
                cycle = [*stack[stack.index(nxt) :], nxt]
                pytest.fail("import cycle: " + " -> ".join(cycle))
            if nxt not in state:
                visit(nxt)
        stack.pop()
        state[node] = 2

    for module in sorted(graph):
        if module not in state:
            visit(module)


@pytest.mark.parametrize("module", sorted(MODULES))
def test_the_library_never_imports_click_prints_or_exits(module: str) -> None:
    tree = ast.parse(MODULES[module].read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Import | ast.ImportFrom):
            names = [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            names += [a.name for a in node.names]
            assert not any(n.split(".")[0] == "click" for n in names), f"{module} imports click"
        if isinstance(node, ast.Call):
            called = ast.unparse(node.func)
            assert called not in {"print", "sys.exit", "exit", "quit", "os._exit"}, (
                f"{module}:{node.lineno} calls {called}"
            )


def test_each_part_says_what_it_is_and_what_it_may_use() -> None:
    for part in RANK:
        package = ast.parse((ROOT / part / "__init__.py").read_text())
        doc = ast.get_docstring(package)
        assert doc, f"pandapen.{part} has no docstring"
        exported = next(
            node.value
            for node in package.body
            if isinstance(node, ast.Assign) and ast.unparse(node.targets[0]) == "__all__"
        )
        module = __import__(f"pandapen.{part}", fromlist=["__all__"])
        assert list(ast.literal_eval(exported)) == list(module.__all__)
        assert all(hasattr(module, name) for name in module.__all__), part

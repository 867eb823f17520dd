"""The floors of the package hold: the import-linter contract in pyproject.toml is kept, and
no modules or packages import each other in a circle, counting imports inside functions.

The contract says which package may import which (cli at the top, errors and units at the
bottom); a circle means a name sits in the wrong module. Both read the source, so they
run in milliseconds and without Exudyn or CasADi.
"""

from __future__ import annotations

import ast
import os
import re
import shutil
import subprocess
from functools import cache
from pathlib import Path

import pytest
from support import REPO

PACKAGE = REPO / "fsae_mbs"


def _module_name(path: Path) -> str:
    parts = path.relative_to(REPO).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imported(node: ast.AST, module: str, is_package: bool) -> list[str]:
    """Dotted names an import statement reads (relative imports resolved)."""
    if isinstance(node, ast.Import):
        return [alias.name for alias in node.names]
    if not isinstance(node, ast.ImportFrom):
        return []
    base = node.module or ""
    if node.level:
        parts = module.split(".")[: len(module.split(".")) - node.level + is_package]
        base = ".".join([*parts, base] if base else parts)
    return [base, *(f"{base}.{alias.name}" for alias in node.names)]


@cache  # read by three tests: the source is parsed once a session
def module_graph() -> dict[str, set[str]]:
    """Module -> the package's modules it imports (anywhere in its body)."""
    files = {_module_name(path): path for path in PACKAGE.rglob("*.py")}
    graph = {}
    for name, path in files.items():
        is_package = path.name == "__init__.py"
        targets = set()
        for node in ast.walk(ast.parse(path.read_text())):
            targets.update(t for t in _imported(node, name, is_package) if t in files)
        # A module's own package __init__ runs before it whatever it imports: not an edge.
        parents = {name.rsplit(".", k)[0] for k in range(1, name.count(".") + 1)}
        graph[name] = targets - {name} - parents
    return graph


def package_graph() -> dict[str, set[str]]:
    """Subpackage (or top-level module) -> the others it imports."""

    def room(module: str) -> str:
        return ".".join(module.split(".")[:2])

    graph: dict[str, set[str]] = {}
    for module, targets in module_graph().items():
        graph.setdefault(room(module), set()).update(room(t) for t in targets)
    return {name: targets - {name} for name, targets in graph.items()}


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one node (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        for target in graph.get(node, ()):
            if target not in index:
                visit(target)
                low[node] = min(low[node], low[target])
            elif target in stack:
                low[node] = min(low[node], index[target])
        if low[node] == index[node]:
            component = []
            while not component or component[-1] != node:
                component.append(stack.pop())
            if len(component) > 1:
                found.append(sorted(component))

    for node in graph:
        if node not in index:
            visit(node)
    return found


def test_the_checker_finds_a_circle():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert cycles(graph) == [["a", "b", "c"]]


def test_the_graph_sees_imports_inside_functions():
    graph = module_graph()
    # cli/ocp.py imports the command's body only inside its handler (to keep --help cheap).
    assert "fsae_mbs.cli.ocp_command" in graph["fsae_mbs.cli.ocp"]


def test_no_two_modules_import_each_other():
    assert cycles(module_graph()) == []


def test_no_two_packages_import_each_other():
    graph = package_graph()
    assert len(graph) > 10
    assert cycles(graph) == []


def test_the_layer_contract_is_kept():
    lint_imports = shutil.which("lint-imports")
    if lint_imports is None:
        pytest.fail("lint-imports is missing: it comes with the 'test' extra (import-linter)")
    environment = {**os.environ, "PYTHONPATH": str(REPO)}  # the checkout, not an install
    run = subprocess.run(
        [lint_imports, "--no-cache", "--config", str(REPO / "pyproject.toml")],
        cwd=REPO, capture_output=True, text=True, env=environment,
    )  # fmt: skip
    assert run.returncode == 0, run.stdout + run.stderr
    assert "1 kept, 0 broken" in run.stdout


def imports_inside_functions() -> list[tuple[str, int, str]]:
    """(file, line, source) of every import statement inside a function of the package."""
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        lines = path.read_text().splitlines()
        for function in ast.walk(ast.parse("\n".join(lines))):
            if not isinstance(function, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            for node in ast.walk(function):
                if isinstance(node, (ast.Import, ast.ImportFrom)):
                    text = " ".join(lines[node.lineno - 1 : node.end_lineno])
                    found.append((path.relative_to(REPO).as_posix(), node.lineno, text))
    return found


def test_every_import_inside_a_function_names_the_dependency_it_defers():
    """An import inside a function is there to keep Exudyn, CasADi, SciPy, pandas and the
    like out of a cheap import path; it says which (``# lazy: casadi``). Any other import
    belongs at the top of its module."""
    found = imports_inside_functions()
    assert len(found) > 20  # the walk sees them
    unnamed = [f"{file}:{line}: {text.strip()}" for file, line, text in found
               if not re.search(r"# lazy: \w", text)]  # fmt: skip
    assert unnamed == []

"""No import circles in the data and kinematics layers: every import (module level or
inside a function) of fsae_mbs.vehicle, io, kinematics and drivers read from the source,
and the graph between their modules checked for cycles (Tarjan's strongly connected
components). A circle means a name sits in the wrong module."""

from __future__ import annotations

import ast

from support import REPO

PACKAGES = ("vehicle", "io", "kinematics", "drivers")


def _module_name(path) -> str:
    parts = path.relative_to(REPO).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _import_graph(package: str) -> dict[str, set[str]]:
    """Module -> modules of the same package it imports (a package's own __init__ aside)."""
    files = {_module_name(p): p for p in (REPO / "fsae_mbs" / package).rglob("*.py")}
    graph = {}
    for name, path in files.items():
        targets = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module:
                for alias in node.names:
                    submodule = f"{node.module}.{alias.name}"
                    targets.add(submodule if submodule in files else node.module)
            elif isinstance(node, ast.Import):
                targets.update(alias.name for alias in node.names)
        parent = name.rsplit(".", 1)[0]
        graph[name] = {t for t in targets if t in files and t not in (name, parent)}
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        for target in graph[node]:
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
    assert _cycles(graph) == [["a", "b", "c"]]


def test_no_import_circles():
    for package in PACKAGES:
        graph = _import_graph(package)
        assert len(graph) > 1, package
        assert _cycles(graph) == [], package

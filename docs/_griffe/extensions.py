"""Griffe extensions of the API pages (``mkdocs.yml``: the python handler's ``extensions``).

``LazyExports``: ``fsae_mbs`` and several of its sub-packages export names lazily, through
a module-level ``__getattr__`` made by ``fsae_mbs._lazy.lazy_names(__name__, EXPORTS)``,
where ``EXPORTS`` is a literal dict ``{public name: module that defines it}``. Static
analysis sees no such member, so ``::: fsae_mbs.run_event`` would not resolve. This
extension reads the dict from each module's source and adds every name as an alias of
``module.name``: the API pages cite the flat public names, whatever module holds them.

``SphinxRoles``: the docstrings are NumPy style with Sphinx roles (``:class:`Outcome```),
which Markdown would print as raw text; each becomes a link where the site documents the
target and plain code where it does not.
"""

from __future__ import annotations

import ast
import html
import re
from functools import partial
from typing import Any

import griffe


def _lazy_dict_name(tree: ast.Module) -> str | None:
    """Name of the dict passed to ``lazy_names(__name__, NAME)`` at module level, if any."""
    for statement in tree.body:
        value = getattr(statement, "value", None)
        if (
            isinstance(value, ast.Call)
            and getattr(value.func, "id", None) == "lazy_names"
            and len(value.args) == 2
            and isinstance(value.args[1], ast.Name)
        ):
            return value.args[1].id
    return None


def _literal_assignment(tree: ast.Module, name: str) -> dict[str, str]:
    """The literal dict assigned to ``name`` at module level (empty if there is none)."""
    for statement in tree.body:
        if isinstance(statement, ast.Assign):
            targets = [t.id for t in statement.targets if isinstance(t, ast.Name)]
        elif isinstance(statement, ast.AnnAssign) and isinstance(statement.target, ast.Name):
            targets = [statement.target.id]
        else:
            continue
        if name in targets and statement.value is not None:
            try:
                value = ast.literal_eval(statement.value)
            except ValueError:
                return {}
            return value if isinstance(value, dict) else {}
    return {}


class LazyExports(griffe.Extension):
    """Add a package's lazily exported names as aliases of their defining modules."""

    def on_module_members(self, *, node: Any, mod: griffe.Module, **kwargs: Any) -> None:
        if not isinstance(node, ast.Module):
            return
        dict_name = _lazy_dict_name(node)
        if dict_name is None:
            return
        for public, module in _literal_assignment(node, dict_name).items():
            if public not in mod.members:
                mod.set_member(public, griffe.Alias(public, f"{module}.{public}", parent=mod))


#: A Sphinx cross-reference role in a docstring: ``:class:`~fsae_mbs.result.Outcome```,
#: ``:func:`load_study```, ``:mod:`fsae_mbs.track```, ``:meth:`Title <target>```.
_ROLE = re.compile(
    r":(?:py:)?(?:class|func|meth|mod|data|attr|exc|obj|const):`(?P<tilde>~?)(?P<text>[^`]+)`"
)


def _resolve(obj: griffe.Object, identifier: str) -> str:
    """Full path of a possibly relative ``identifier`` seen from ``obj`` (as is if unknown)."""
    scope: griffe.Object | None = obj if obj.is_class or obj.is_module else obj.parent
    head = identifier.split(".", 1)[0]
    rest = identifier[len(head) :]
    while scope is not None:
        member = scope.members.get(head)
        if member is not None:
            try:
                return member.final_target.path + rest if member.is_alias else member.path + rest
            except (griffe.AliasResolutionError, griffe.CyclicAliasError):
                return member.target_path + rest
        scope = scope.parent
    return identifier


class SphinxRoles(griffe.Extension):
    """Turn the docstrings' Sphinx roles into code that links where the target is shown.

    The package's docstrings are NumPy style with Sphinx roles, which Markdown would print
    as raw text. Each role becomes an optional cross-reference: a link where the site
    documents the target, plain code where it does not (never a broken link).
    """

    def on_package(self, *, pkg: griffe.Module, **kwargs: Any) -> None:
        for obj in _walk(pkg):
            docstring = obj.docstring
            if docstring is not None and ":`" in docstring.value:
                docstring.value = _ROLE.sub(partial(_autoref, obj), docstring.value)


def _walk(obj: griffe.Object):
    yield obj
    for member in obj.members.values():
        if not member.is_alias:
            yield from _walk(member)


def _autoref(obj: griffe.Object, match: re.Match) -> str:
    text = match["text"].strip()
    if text.endswith(">") and " <" in text:
        shown, target = text[:-1].split(" <", 1)
    else:
        target = text.lstrip("~")
        shown = target.rsplit(".", 1)[-1] if match["tilde"] else target
    identifier = html.escape(_resolve(obj, target.lstrip("~")))
    code = f"<code>{html.escape(shown)}</code>"
    return f'<autoref identifier="{identifier}" optional>{code}</autoref>'

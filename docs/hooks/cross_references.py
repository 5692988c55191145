"""A griffe extension for the API reference (mkdocs.yml): the Sphinx-style cross-references
of the docstrings, such as ``:func:`models``` or ``:meth:`Robot.from_dh```, become links.

The docstrings keep the roles that read well in ``help()`` and in editors; here each target
is resolved as Python resolves a name where the docstring stands (the object itself when it
is a class, then each enclosing class and module, then the absolute path) and written as an
autorefs link to the object's canonical path, under which mkdocstrings registers every
object it renders. A target that resolves to nothing is a warning, which fails the strict
build.
"""

from __future__ import annotations

import re
from typing import Any

import griffe

ROLE = re.compile(r":(?P<role>func|meth|class|mod|attr|data|exc|obj):`(?P<target>~?[\w.]+)`")
CALLABLE_ROLES = ("func", "meth")
KINDS = {
    "func": {griffe.Kind.FUNCTION},
    "meth": {griffe.Kind.FUNCTION},
    "class": {griffe.Kind.CLASS},
    "exc": {griffe.Kind.CLASS},
    "mod": {griffe.Kind.MODULE},
    "attr": {griffe.Kind.ATTRIBUTE},
    "data": {griffe.Kind.ATTRIBUTE},
    "obj": set(griffe.Kind),
}
"""The kinds of object that each role may name: ``:func:`equivalent``` in a class with a
field ``equivalent`` still names the function."""


def _resolve(
    obj: griffe.Object | griffe.Alias, role: str, target: str, collection: griffe.ModulesCollection
) -> str | None:
    """The canonical path of the object of kind ``role`` that ``target`` names where ``obj``
    is documented, or None."""
    scopes: list[str] = []
    scope: griffe.Object | griffe.Alias | None = obj if obj.is_class or obj.is_module else obj.parent
    while scope is not None:
        scopes.append(f"{scope.path}.{target}")
        scope = scope.parent
    for path in [*scopes, target]:
        try:
            found = collection.get_member(path)
            final = found.final_target if found.is_alias else found
        except (KeyError, ValueError, griffe.AliasResolutionError, griffe.CyclicAliasError):
            continue
        if final.kind in KINDS[role]:
            return final.canonical_path
    return None


def _link(match: re.Match[str], obj: griffe.Object | griffe.Alias, collection: griffe.ModulesCollection) -> str:
    target = match["target"].lstrip("~")
    path = _resolve(obj, match["role"], target, collection)
    if path is None:
        griffe.logger.warning(f"{obj.path}: cannot resolve the cross-reference {match[0]}")
        return match[0]
    text = target.rsplit(".", 1)[-1] if match["target"].startswith("~") else target
    return f"[`{text}{'()' if match['role'] in CALLABLE_ROLES else ''}`][{path}]"


class CrossReferences(griffe.Extension):
    """Rewrites the roles of every docstring of a package once it is loaded."""

    def on_package(self, *, pkg: griffe.Module, loader: griffe.GriffeLoader, **kwargs: Any) -> None:
        seen: set[int] = set()
        stack: list[griffe.Object | griffe.Alias] = [pkg]
        while stack:
            obj = stack.pop()
            if id(obj) in seen or obj.is_alias:
                continue
            seen.add(id(obj))
            if obj.docstring is not None and ":" in obj.docstring.value:
                obj.docstring.value = ROLE.sub(
                    lambda m, obj=obj: _link(m, obj, loader.modules_collection), obj.docstring.value
                )
            stack.extend(obj.members.values())

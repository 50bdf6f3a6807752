"""Sphinx extension of the book: cross-references to the names a subpackage re-exports.

The API pages document every object once, in the module that defines it
(``ssclib.control.drf.mfdrf``, ...), while each subpackage re-exports the public names of its
modules and docstrings may refer to them by the subpackage's name (``ssclib.control.mfdrf``), or
by a bare name from another module of the same subpackage. Sphinx finds no object of that name;
this resolves such a reference to the object documented in the module whose ``__all__`` lists
the name. Any other missing reference is left to Sphinx, so ``-n`` still reports it.
"""

from __future__ import annotations

import functools
import importlib
import pkgutil

#: Packages that re-export the ``__all__`` of their submodules, which the API pages document.
PACKAGES = ("ssclib.core", "ssclib.model", "ssclib.optim", "ssclib.control", "ssclib.calibration",
            "ssclib.digital", "ssclib.experiment", "ssclib.study", "ssclib.cli")


@functools.cache
def _owners(package: str) -> dict:
    """Name -> the submodule of ``package`` whose ``__all__`` lists it."""
    pkg = importlib.import_module(package)
    owners = {}
    for info in pkgutil.iter_modules(pkg.__path__, package + "."):
        for name in getattr(importlib.import_module(info.name), "__all__", ()):
            owners.setdefault(name, info.name)
    return owners


def _resolve_reexport(app, env, node, contnode):
    if node.get("refdomain") != "py":
        return None
    target = node["reftarget"]
    context = node.get("py:module") or ""
    for package in PACKAGES:
        if target.startswith(package + "."):
            rest = target[len(package) + 1:]
        elif context == package or context.startswith(package + "."):
            rest = target
        else:
            continue
        owner = _owners(package).get(rest.partition(".")[0])
        domain = env.get_domain("py")
        if owner is None or f"{owner}.{rest}" not in domain.objects:
            continue
        return domain.resolve_xref(env, node.get("refdoc", env.docname), app.builder, node["reftype"],
                                   f"{owner}.{rest}", node, contnode)
    return None


def setup(app):
    app.connect("missing-reference", _resolve_reexport)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

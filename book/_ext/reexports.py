"""Sphinx extension of the book: cross-references to re-exported names and inherited methods.

The API pages document every object once, in the module that defines it
(``ssclib.laws.drf.mfdrf``, ...), while each subpackage re-exports the public names of its
modules and docstrings may refer to them by the subpackage's name (``ssclib.laws.mfdrf``), or
by a bare name from another module of the same subpackage; a class may take a method from a
base class of another module (documented there). Sphinx finds no object of such a name; this
resolves the reference to the object documented where it is defined. Any other missing
reference is left to Sphinx, so ``-n`` still reports it.
"""

from __future__ import annotations

import functools
import importlib
import inspect
import pkgutil

#: Packages that re-export the ``__all__`` of their submodules, which the API pages document.
PACKAGES = ("ssclib.core", "ssclib.model", "ssclib.optim", "ssclib.laws", "ssclib.calibration",
            "ssclib.digital", "ssclib.experiment", "ssclib.robust", "ssclib.study", "ssclib.cli", "ssclib.plots")


@functools.cache
def _owners(package: str) -> dict:
    """Name -> the submodules of ``package`` whose ``__all__`` lists it (a re-exporting module
    and the defining one may both list it)."""
    pkg = importlib.import_module(package)
    owners = {}
    for info in pkgutil.iter_modules(pkg.__path__, package + "."):
        for name in getattr(importlib.import_module(info.name), "__all__", ()):
            owners.setdefault(name, []).append(info.name)
    return owners


def _candidates(target: str, context: str):
    """Fully qualified names the object of ``target`` may be documented under."""
    for package in PACKAGES:
        if target.startswith(package + "."):
            rest = target[len(package) + 1:]
        elif context == package or context.startswith(package + "."):
            rest = target
        else:
            continue
        first, _, tail = rest.partition(".")
        if first in _owners(package):
            yield from (f"{owner}.{rest}" for owner in _owners(package)[first])
        elif tail and f"{package}.{first}" in {m for ms in _owners(package).values() for m in ms}:
            # package.module.name where module re-exports name from another module of package
            second = tail.partition(".")[0]
            yield from (f"{owner}.{tail}" for owner in _owners(package).get(second, ()))


def _defining_class(target: str) -> str | None:
    """``module.Base.attr`` for a target ``module.Class.attr`` whose class takes ``attr`` from a
    base class of another module; None for any other target."""
    class_path, _, attr = target.rpartition(".")
    module_name, _, class_name = class_path.rpartition(".")
    if not module_name.startswith("ssclib"):
        return None
    try:
        cls = getattr(importlib.import_module(module_name), class_name, None)
    except ImportError:
        return None
    if not inspect.isclass(cls) or attr in vars(cls):
        return None
    for base in inspect.getmro(cls)[1:]:
        if attr in vars(base):
            return f"{base.__module__}.{base.__qualname__}.{attr}"
    return None


def _resolve_reexport(app, env, node, contnode):
    if node.get("refdomain") != "py":
        return None
    target = node["reftarget"]
    context = node.get("py:module") or ""
    klass = node.get("py:class")
    domain = env.get_domain("py")
    names = list(_candidates(target, context))
    if klass and "." not in target:
        # a bare name inside a class: a method of the class or of one of its bases
        names.append(f"{context}.{klass}.{target}")
    for name in list(names) + [target]:
        owner = _defining_class(name)
        if owner is not None:
            names.append(owner)
    for name in names:
        if name in domain.objects:
            return domain.resolve_xref(env, node.get("refdoc", env.docname), app.builder, node["reftype"],
                                       name, node, contnode)
    return None


def setup(app):
    app.connect("missing-reference", _resolve_reexport)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

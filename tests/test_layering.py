"""The package's layers, checked on its import graph (an AST reading of every module of
``ssclib``; nothing is imported).

The layers, low to high; a module may import from its own layer and from lower ones only:

0. ``fileio``: files written so that they are always complete. A utility of every layer
   (``digital.pc1000`` writes its coefficient files with it), so it sits at the bottom, not
   with the presentation as ``ssclib/__init__.py``'s docstring groups it; it imports nothing
   of ``ssclib``.
1. ``core``; 2. ``model``; 3. ``optim``; 4. ``laws``; 5. ``calibration``; 6. ``digital``;
   7. ``experiment``; 8. ``robust``: the *method layer*, the paper's methods. It imports no
   pandas or matplotlib (its results are arrays and dataclasses) and nothing of the study or
   the book's helpers.
9. ``study``: the paper's study, tables as DataFrames.
10. ``cli``: ``python -m ssclib``.
11. ``plots``, ``notebook``, ``style``: the presentation of the chapters.

The top-level package (``ssclib/__init__.py``, ``__main__.py``) only re-exports lazily and is
outside the layers; importing it (``ssclib.__version__``) is allowed everywhere.

Rules, each a test below:

* **No import circle** among the modules of ``ssclib`` through *module-level* imports (those
  run when a module is imported, including the implicit import of a target's packages).
  An import inside a function runs when the function is called: it cannot leave a module
  half-initialized, so it is not a circle of the import system, and such *lazy* imports are
  left out of this rule; a lazy circle is still a design smell, and those left are the ones
  of :data:`LAZY_CIRCLES_ALLOWED`.
* **Layers**: every import, lazy or not, under ``TYPE_CHECKING`` or not, goes down or stays
  in its layer.
* **The method layer** imports no pandas or matplotlib and no ``ssclib.study``,
  ``ssclib.plots`` or ``ssclib.notebook``.
* **No private name crosses a module boundary**: no module imports a ``_name`` from another
  module (``from .x import _helper``) or reads one as an attribute of an imported module
  (``x._helper``). A helper that several modules share is public (no underscore), in a private
  module if it is not part of the API (``ssclib/core/_checks.py``: the module's name keeps its
  underscore, its functions have none). Importing a private *module* is allowed.

Known exceptions, each listed with the reason, are the allow-lists below: they are to be
emptied, not extended.
"""

from __future__ import annotations

import ast
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "ssclib"

#: The layers, low to high (see the module's docstring). A subpackage or top-level module of
#: ssclib belongs to the layer that names it.
LAYERS = (
    ("fileio",),
    ("core",), ("model",), ("optim",), ("laws",), ("calibration",), ("digital",),
    ("experiment",), ("robust",),
    ("study",),
    ("cli",),
    ("plots", "notebook", "style"),
)
METHOD_LAYER = {"core", "model", "optim", "laws", "calibration", "digital", "experiment",
                "robust"}
METHOD_FORBIDDEN = ("pandas", "matplotlib", "ssclib.study", "ssclib.plots", "ssclib.notebook")

# --- allow-lists: known exceptions, to be emptied --------------------------------------------

#: Private names imported across modules, (importer, defining module, name): none. A helper
#: shared by two modules is public in its (possibly private) module.
PRIVATE_IMPORTS_ALLOWED: set = set()

#: Private names read as attributes of another module, (reader, module, name): none.
PRIVATE_ATTRIBUTES_ALLOWED: set = set()

#: pandas or matplotlib in the method layer, (module, imported package): none. The paper's
#: numbers are arrays (ssclib.model.paper) and their tables ssclib.study.published; the
#: calibration's reports are record arrays.
METHOD_IMPORTS_ALLOWED: set[tuple[str, str]] = set()

#: Circles through lazy imports that are allowed: none (the study's results are functions of
#: the scenario that import what they need, downwards).
LAZY_CIRCLES_ALLOWED: set[str] = set()


# --- the import graph ------------------------------------------------------------------------

@dataclass(frozen=True)
class Import:
    """One imported name (``name`` None for ``import x``) of module ``source``."""

    source: str
    target: str  # the module imported from (absolute)
    name: str | None
    line: int
    lazy: bool  # inside a function
    typing_only: bool  # under ``if TYPE_CHECKING:``


def modules(package: Path = PACKAGE) -> dict[str, tuple[Path, bool]]:
    """``{dotted name: (file, is a package)}`` of every module of the package."""
    out = {}
    for path in sorted(package.rglob("*.py")):
        parts = list(path.relative_to(package.parent).with_suffix("").parts)
        is_pkg = parts[-1] == "__init__"
        if is_pkg:
            parts = parts[:-1]
        out[".".join(parts)] = (path, is_pkg)
    return out


def _absolute(module: str, is_pkg: bool, level: int, name: str | None) -> str:
    if level == 0:
        return name or ""
    base = module.split(".") if is_pkg else module.split(".")[:-1]
    base = base[: len(base) - (level - 1)]
    return ".".join(base + ([name] if name else []))


def _is_type_checking(test: ast.expr) -> bool:
    return "TYPE_CHECKING" in ast.unparse(test)


def read_imports(module: str, source: str, is_pkg: bool = False) -> tuple[list[Import], list]:
    """The imports of one module's source, and the private attributes it reads from modules it
    imported (``(line, module alias target, attribute)``)."""
    tree = ast.parse(source)
    imports: list[Import] = []
    aliases: dict[str, str] = {}  # a local name bound to an imported module -> that module

    def visit(node, lazy, typing_only):
        for child in ast.iter_child_nodes(node):
            inner_lazy = lazy or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef,
                                                    ast.Lambda))
            inner_typing = typing_only or (isinstance(child, ast.If)
                                           and _is_type_checking(child.test))
            if isinstance(child, ast.Import):
                for a in child.names:
                    imports.append(Import(module, a.name, None, child.lineno, lazy, typing_only))
                    if a.asname:
                        aliases[a.asname] = a.name
            elif isinstance(child, ast.ImportFrom):
                target = _absolute(module, is_pkg, child.level, child.module)
                for a in child.names:
                    imports.append(Import(module, target, a.name, child.lineno, lazy,
                                          typing_only))
                    aliases[a.asname or a.name] = f"{target}.{a.name}"
            if isinstance(child, ast.If) and _is_type_checking(child.test):
                for stmt in child.body:
                    visit(ast.Module(body=[stmt], type_ignores=[]), lazy, True)
                for stmt in child.orelse:
                    visit(ast.Module(body=[stmt], type_ignores=[]), lazy, typing_only)
                continue
            visit(child, inner_lazy, inner_typing)

    visit(tree, False, False)
    private_attrs = [(n.lineno, aliases[n.value.id], n.attr) for n in ast.walk(tree)
                     if isinstance(n, ast.Attribute) and isinstance(n.value, ast.Name)
                     and n.value.id in aliases and _private(n.attr)]
    return imports, private_attrs


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def _resolved(imp: Import, mods) -> str:
    """The module an import reaches: the submodule when the imported name is one."""
    if imp.name and f"{imp.target}.{imp.name}" in mods:
        return f"{imp.target}.{imp.name}"
    return imp.target


def layer_of(module: str) -> int | None:
    """Index of the module's layer in :data:`LAYERS` (None: the top-level package)."""
    parts = module.split(".")
    if len(parts) < 2 or parts[1] == "__main__":
        return None
    for i, names in enumerate(LAYERS):
        if parts[1] in names:
            return i
    raise AssertionError(f"{module} is in no layer: add ssclib.{parts[1]} to LAYERS")


def module_graph(all_imports, mods, lazy: bool) -> dict[str, set[str]]:
    """Module -> the ssclib modules its import runs (with the packages of each target outside
    the importer's own packages, which Python imports first)."""
    graph: dict[str, set[str]] = {m: set() for m in mods}
    for imp in all_imports:
        if imp.typing_only or (imp.lazy and not lazy) or not imp.target.startswith("ssclib"):
            continue
        target = _resolved(imp, mods)
        if target not in mods:
            continue
        parts = target.split(".")
        own = {".".join(imp.source.split(".")[:i]) for i in range(1, imp.source.count(".") + 2)}
        reached = {target} | {".".join(parts[:i]) for i in range(2, len(parts))} - own
        graph[imp.source] |= {t for t in reached if t != imp.source}
    return graph


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan, iterative)."""
    index, low, on, stack, out, counter = {}, {}, set(), [], [], [0]
    for start in graph:
        if start in index:
            continue
        work = [(start, iter(sorted(graph[start])))]
        index[start] = low[start] = counter[0]
        counter[0] += 1
        stack.append(start)
        on.add(start)
        while work:
            v, it = work[-1]
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(graph.get(w, ())))))
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[v])
                if low[v] == index[v]:
                    comp = []
                    while True:
                        w = stack.pop()
                        on.discard(w)
                        comp.append(w)
                        if w == v:
                            break
                    if len(comp) > 1:
                        out.append(sorted(comp))
    return out


@pytest.fixture(scope="module")
def graph_data():
    mods = modules()
    all_imports, attrs = [], []
    for name, (path, is_pkg) in mods.items():
        imps, priv = read_imports(name, path.read_text(encoding="utf-8"), is_pkg)
        all_imports += imps
        attrs += [(name, *a) for a in priv]
    return mods, all_imports, attrs


# --- the rules on the package ----------------------------------------------------------------

def test_every_subpackage_has_a_layer(graph_data):
    mods, _, _ = graph_data
    for m in mods:
        layer_of(m)  # raises for a subpackage missing from LAYERS


def test_no_import_circle_at_module_level(graph_data):
    mods, imports, _ = graph_data
    assert circles(module_graph(imports, mods, lazy=False)) == []


def test_lazy_import_circles_stay_inside_the_allowed_packages(graph_data):
    mods, imports, _ = graph_data
    bad = [c for c in circles(module_graph(imports, mods, lazy=True))
           if not all(any(m == p or m.startswith(p + ".") for p in LAZY_CIRCLES_ALLOWED)
                      for m in c)]
    assert bad == []


def test_no_layer_imports_a_higher_one(graph_data):
    mods, imports, _ = graph_data
    up = []
    for imp in imports:
        if not imp.target.startswith("ssclib"):
            continue
        src, dst = layer_of(imp.source), layer_of(_resolved(imp, mods))
        if src is not None and dst is not None and dst > src:
            up.append(f"{imp.source}:{imp.line} imports {_resolved(imp, mods)}"
                      f"{' (lazy)' if imp.lazy else ''}")
    assert up == []


def test_method_layer_imports_no_tables_plots_or_study(graph_data):
    mods, imports, _ = graph_data
    bad = []
    for imp in imports:
        top = imp.source.split(".")[1] if "." in imp.source else ""
        if top not in METHOD_LAYER:
            continue
        target = _resolved(imp, mods)
        for forbidden in METHOD_FORBIDDEN:
            if target == forbidden or target.startswith(forbidden + "."):
                if (imp.source, forbidden) not in METHOD_IMPORTS_ALLOWED:
                    bad.append(f"{imp.source}:{imp.line} imports {target}")
    assert bad == []


def test_no_private_name_crosses_a_module_boundary(graph_data):
    mods, imports, attrs = graph_data
    bad = []
    for imp in imports:
        if not (imp.target.startswith("ssclib") and imp.name and _private(imp.name)):
            continue
        if f"{imp.target}.{imp.name}" in mods or imp.target == imp.source:
            continue  # a private module, or the module itself
        if (imp.source, imp.target, imp.name) not in PRIVATE_IMPORTS_ALLOWED:
            bad.append(f"{imp.source}:{imp.line} imports {imp.name} from {imp.target}")
    for source, line, target, attr in attrs:
        if (target.startswith("ssclib") and target in mods and target != source
                and (source, target, attr) not in PRIVATE_ATTRIBUTES_ALLOWED):
            bad.append(f"{source}:{line} reads {target}.{attr}")
    assert bad == []


def test_allow_lists_name_only_what_exists(graph_data):
    """An allow-list entry that no longer matches an import is deleted, not kept."""
    mods, imports, attrs = graph_data
    present = {(i.source, i.target, i.name) for i in imports}
    assert {e for e in PRIVATE_IMPORTS_ALLOWED if e not in present} == set()
    assert PRIVATE_ATTRIBUTES_ALLOWED - {(s, t, a) for s, _, t, a in attrs} == set()
    method = {(i.source, f) for i in imports for f in METHOD_FORBIDDEN
              if _resolved(i, mods) == f or _resolved(i, mods).startswith(f + ".")}
    assert METHOD_IMPORTS_ALLOWED - method == set()


# --- the checks find what they must find -----------------------------------------------------

def _graph_of(sources: dict[str, str]):
    mods = {m: (Path(m), False) for m in sources}
    imports, attrs = [], []
    for m, text in sources.items():
        i, a = read_imports(m, text)
        imports += i
        attrs += [(m, *x) for x in a]
    return mods, imports, attrs


def test_a_circle_is_found_and_a_lazy_one_only_when_asked():
    mods, imports, _ = _graph_of({
        "ssclib.core.a": "from .b import f\n",
        "ssclib.core.b": "from .a import g\n",
        "ssclib.core.c": "def h():\n    from .d import x\n",
        "ssclib.core.d": "from .c import h\n",
    })
    assert circles(module_graph(imports, mods, lazy=False)) == [["ssclib.core.a", "ssclib.core.b"]]
    assert ["ssclib.core.c", "ssclib.core.d"] in circles(module_graph(imports, mods, lazy=True))


def test_an_upward_import_and_a_private_name_are_found():
    mods, imports, attrs = _graph_of({
        "ssclib.core.x": "def f():\n    from ..study import Study\n",
        "ssclib.laws.y": ("import pandas as pd\nfrom ..core.x import _helper\n"
                          "from ..core import _checks\nfrom ..core import x as xm\n"
                          "v = xm._secret\n"),
        "ssclib.core._checks": "",
    })
    lazy_up = [i for i in imports if i.source == "ssclib.core.x"]
    assert lazy_up[0].lazy and layer_of(_resolved(lazy_up[0], mods)) > layer_of("ssclib.core.x")
    names = {(i.target, i.name) for i in imports if i.source == "ssclib.laws.y"}
    assert ("ssclib.core.x", "_helper") in names and ("pandas", None) in names
    assert ("ssclib.core", "_checks") in names  # a private module: allowed by the rule
    assert attrs == [("ssclib.laws.y", 5, "ssclib.core.x", "_secret")]


def test_type_checking_imports_are_marked():
    source = ("from typing import TYPE_CHECKING\n"
              "if TYPE_CHECKING:\n    from ..study import Study\n")
    imports, _ = read_imports("ssclib.core.z", source)
    (study,) = [i for i in imports if i.name == "Study"]
    assert study.typing_only and not study.lazy


if __name__ == "__main__":  # pragma: no cover - a report of the graph for a reader
    mods = modules()
    for name, (path, is_pkg) in mods.items():
        for imp in read_imports(name, path.read_text(encoding="utf-8"), is_pkg)[0]:
            if imp.target.startswith("ssclib"):
                print(f"{imp.source} -> {_resolved(imp, mods)}{' (lazy)' if imp.lazy else ''}")
    sys.exit(0)

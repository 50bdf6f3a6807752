"""The docstring examples of every module of ssclib, run as doctests (one test per module).

Every module is collected by walking the package, so a new module is checked as soon as it
exists; none is skipped. Examples print rounded values, so they do not depend on the BLAS
thread count or on library versions.
"""

import doctest
import importlib
import pkgutil

import matplotlib
import pytest

import ssclib

matplotlib.use("Agg")  # a docstring that draws must not need a display

MODULES = sorted(m.name for m in pkgutil.walk_packages(ssclib.__path__, prefix="ssclib."))


def test_every_module_is_collected():
    # the walk finds the subpackages and their modules (not only the top level)
    for name in ("ssclib.core._checks", "ssclib.core.structure", "ssclib.cli.reproduce", "ssclib.study.cache"):
        assert name in MODULES


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name):
    module = importlib.import_module(name)
    finder = doctest.DocTestFinder(exclude_empty=True)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    for test in finder.find(module, name, globs=vars(module).copy()):
        runner.run(test)
    results = runner.summarize(verbose=False)
    assert results.failed == 0, f"{results.failed} of {results.attempted} doctest examples of {name} failed (output above)"

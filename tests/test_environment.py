"""The version ranges are stated once and tested at their floors.

environment.txt holds the ranges of the book's environment, pyproject.toml repeats those of the
package's own dependencies, and constraints/oldest.txt pins every floor of environment.txt so the
suite can be run against the oldest versions allowed. A floor raised in one file and not in the
others fails here.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version

ROOT = Path(__file__).resolve().parents[1]


def requirements(lines):
    """Requirement per canonical name from requirement-file lines (comments and ``-e`` lines skipped)."""
    out = {}
    for line in lines:
        line = line.split("#", 1)[0].strip()
        if not line or line.startswith("-"):
            continue
        req = Requirement(line)
        out[canonicalize_name(req.name)] = req
    return out


def floor(req):
    """The version of the single ``>=`` clause of `req`."""
    lower = [Version(s.version) for s in req.specifier if s.operator == ">="]
    if len(lower) != 1:
        raise ValueError(f"requirement {req} must have exactly one '>=' floor, has {len(lower)}")
    return lower[0]


def pins(lines):
    """Pinned `Version` per canonical name; every requirement must be ``name==version``."""
    out = {}
    for name, req in requirements(lines).items():
        spec = list(req.specifier)
        if len(spec) != 1 or spec[0].operator != "==":
            raise ValueError(f"constraint {req} must pin one version with '=='")
        out[name] = Version(spec[0].version)
    return out


@pytest.fixture(scope="module")
def environment():
    return requirements((ROOT / "environment.txt").read_text().splitlines())


def test_oldest_constraints_pin_every_floor(environment):
    oldest = pins((ROOT / "constraints" / "oldest.txt").read_text().splitlines())
    assert set(oldest) == set(environment)
    assert {name: floor(req) for name, req in environment.items()} == oldest


def test_package_dependencies_have_the_ranges_of_the_environment(environment):
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    deps = requirements(project["dependencies"])
    assert deps, "pyproject.toml lists no dependencies"
    for name, req in deps.items():
        assert name in environment, f"{name} is a dependency of the package but not in environment.txt"
        assert req.specifier == environment[name].specifier, name


def test_helpers_refuse_what_they_cannot_compare():
    with pytest.raises(ValueError, match="exactly one '>=' floor"):
        floor(Requirement("numpy<3"))
    with pytest.raises(ValueError, match="must pin one version"):
        pins(["numpy>=1.26"])
    assert requirements(["# comment", "-e .", "SciPy>=1.11.1,<2  # why"])["scipy"].specifier.contains("1.11.1")


def import_names(environment) -> set[str]:
    """The top-level import names of the environment's distributions (from their installed
    metadata; the distribution's name with ``-`` as ``_`` when it is not installed)."""
    from importlib.metadata import PackageNotFoundError, distribution

    names = set()
    for name in environment:
        try:
            top = distribution(name).read_text("top_level.txt")
        except PackageNotFoundError:
            top = None
        names |= set(top.split()) if top else {name.replace("-", "_")}
    return names


def shadowing(modules, names) -> list[str]:
    """The ssclib modules whose last name part is an import name of the environment."""
    return sorted(m for m in modules if m.rsplit(".", 1)[-1] in names)


def test_no_module_of_ssclib_is_named_like_a_dependency(environment):
    import pkgutil

    import ssclib

    names = import_names(environment)
    assert {"control", "numpy", "pandas", "joblib"} <= names
    modules = [m.name for m in pkgutil.walk_packages(ssclib.__path__, "ssclib.")]
    assert shadowing(modules, names) == []
    assert shadowing(["ssclib.control", "ssclib.laws.lq"], names) == ["ssclib.control"]  # the check can fail

"""The API pages (book/api/*.md) document every public module of ssclib once, and nothing else.

A module that is added, renamed or removed must be added to, renamed in or removed from its
page; this test names it.
"""

from __future__ import annotations

import pkgutil
import re
from pathlib import Path

import ssclib

PAGES = Path(__file__).resolve().parents[1] / "book" / "api"
DIRECTIVE = re.compile(r"^\.\. automodule:: (\S+)\s*$((?:\n   :[^\n]*)*)", re.M)


def public_modules() -> dict[str, bool]:
    """Every importable module of ssclib without a private part, with whether it is a package."""
    out = {"ssclib": True}
    for info in pkgutil.walk_packages(ssclib.__path__, "ssclib."):
        if not any(part.startswith("_") for part in info.name.split(".")):
            out[info.name] = info.ispkg
    return out


def documented() -> list[tuple[str, bool, str]]:
    """(module, with members, page) of every automodule directive of the API pages."""
    rows = []
    for page in sorted(PAGES.glob("*.md")):
        for m in DIRECTIVE.finditer(page.read_text(encoding="utf-8")):
            rows.append((m.group(1), ":members:" in m.group(2), page.name))
    return rows


def check(modules: dict[str, bool], rows: list[tuple[str, bool, str]]) -> list[str]:
    problems = []
    names = [r[0] for r in rows]
    for name in sorted(set(names)):
        if name not in modules:
            problems.append(f"{name}: documented but not a module of ssclib")
        elif names.count(name) > 1:
            problems.append(f"{name}: documented {names.count(name)} times")
    for name, is_pkg in modules.items():
        if is_pkg or name == "ssclib.__main__":
            continue
        if not any(r[0] == name and r[1] for r in rows):
            problems.append(f"{name}: not on an API page (an automodule with :members:)")
    return problems


def test_every_public_module_is_documented_once():
    assert check(public_modules(), documented()) == []


def test_the_check_names_a_missing_and_a_stale_module():
    modules = {"ssclib": True, "ssclib.a": False, "ssclib.b": False}
    rows = [("ssclib.a", True, "x.md"), ("ssclib.gone", True, "x.md"), ("ssclib.a", True, "y.md")]
    assert check(modules, rows) == ["ssclib.a: documented 2 times", "ssclib.gone: documented but not a module of ssclib",
                                    "ssclib.b: not on an API page (an automodule with :members:)"]

"""The layout of the package (issue 12): no module of ssclib over about 600 lines.

A module that grows past :data:`LIMIT` lines is split by concern (as ``ssclib.study.ensemble``
and ``ssclib.plots`` were), its public names re-exported from where they were; this lists the
offenders with their lengths.
"""

from __future__ import annotations

import ast
from pathlib import Path

import ssclib

#: Most lines a module of ssclib may have (the aim is about 600).
LIMIT = 650
PACKAGE = Path(ssclib.__file__).resolve().parent


def long_modules(root: Path, limit: int = LIMIT) -> dict[str, int]:
    """``{path relative to root: lines}`` of the ``.py`` files under ``root`` longer than ``limit``."""
    out = {}
    for path in sorted(root.rglob("*.py")):
        n = len(path.read_text(encoding="utf-8").splitlines())
        if n > limit:
            out[path.relative_to(root).as_posix()] = n
    return out


def test_no_module_is_longer_than_the_limit():
    offenders = long_modules(PACKAGE)
    assert not offenders, f"modules of ssclib over {LIMIT} lines (split them by concern): {offenders}"


def test_every_module_opens_with_a_docstring():
    missing = [p.relative_to(PACKAGE).as_posix() for p in sorted(PACKAGE.rglob("*.py"))
               if not ast.get_docstring(ast.parse(p.read_text(encoding="utf-8")))]
    assert not missing, f"modules of ssclib without an opening docstring: {missing}"


def test_the_check_can_fail(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "short.py").write_text('"""Short."""\n')
    (tmp_path / "sub" / "long.py").write_text("x = 1\n" * (LIMIT + 1))
    (tmp_path / "sub" / "at_limit.py").write_text("x = 1\n" * LIMIT)
    assert long_modules(tmp_path) == {"sub/long.py": LIMIT + 1}

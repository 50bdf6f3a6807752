"""The tables of the reproduction contract, registered for ``python -m ssclib reproduce``.

One :class:`~ssclib.study.Study` of the book's scenario serves a whole run: a table several
others share (the designs) is computed once. The study is made when the first table asks for it
and belongs to the run (:func:`run_study`), not to this module.
"""

from __future__ import annotations

from ..reproduce import register
from ..study import CONTRACT_TABLES, Study

__all__ = ["run_study"]


class _Run:
    """The study of the current run (a new one for every :func:`run_study` reset)."""

    study: Study | None = None


def run_study(reset: bool = False) -> Study:
    """The study the registered tables use; ``reset=True`` starts a new one (a new run)."""
    if reset or _Run.study is None:
        _Run.study = Study()
    return _Run.study


def _register(name):
    register(name)(lambda: run_study().tables.compute(name))


for _name in CONTRACT_TABLES:
    _register(_name)

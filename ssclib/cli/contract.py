"""The tables of the reproduction contract, registered for ``python -m ssclib reproduce``.

Every table comes from one :class:`~ssclib.study.Study` of the book's scenario
(:func:`book_study`, made once per process), so a design several tables share is computed once
and the CSV files show exactly what the chapters show (``study.tables``).
"""

from __future__ import annotations

import functools

from ..study import CONTRACT_TABLES, Study
from .reproduce import register

__all__ = ["book_study"]


@functools.cache
def book_study() -> Study:
    """The book's study that the registered tables are computed from (one per process)."""
    return Study()


def _register(name: str) -> None:
    register(name)(lambda: book_study().tables.compute(name))


for _name in CONTRACT_TABLES:
    _register(_name)


@register("ensemble.csv")
def _ensemble_summary():
    """Median and 95 % band of every result over the shipped ensemble (chapter 7), beside the
    paper and the book's model (:func:`ssclib.study.ensemble.ensemble_summary`)."""
    from ..study.ensemble import ensemble_summary

    return ensemble_summary(book_study())


@register("robust.csv")
def _robust():
    """Chapter 8: damping, performance, disk margins, small-gain certificate and the sampled
    loop's stability of the book's designs and of the two tuned by structured H-infinity
    (:func:`ssclib.study.robust.robust_table`)."""
    from ..study.robust import robust_table

    return robust_table(book_study().scenario)

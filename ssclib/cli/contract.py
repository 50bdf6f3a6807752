"""The tables of the reproduction contract, registered for ``python -m ssclib reproduce``.

Every table is a function of the book's scenario (:class:`~ssclib.study.Scenario` ``()``) in
:mod:`ssclib.study.tables`; the study's one cache (:mod:`ssclib.study.cache`) computes a
design several tables share once, and the CSV files show exactly what the chapters show.
"""

from __future__ import annotations

from ..study import Scenario
from ..study.tables import CONTRACT_TABLES, compute
from .reproduce import register

__all__: list[str] = []


def _register(name: str) -> None:
    register(name)(lambda: compute(Scenario(), name))


for _name in CONTRACT_TABLES:
    _register(_name)


@register("ensemble.csv")
def _ensemble_summary():
    """Median and 95 % band of every result over the shipped ensemble (chapter 7), beside the
    paper and the book's model (:func:`ssclib.study.ensemble.ensemble_summary`)."""
    from ..study.ensemble import ensemble_summary

    return ensemble_summary(Scenario())


@register("robust.csv")
def _robust():
    """Chapter 8: damping, performance, disk margins, small-gain certificate and the sampled
    loop's stability of the book's designs and of the two tuned by structured H-infinity
    (:func:`ssclib.study.robust.robust_table`)."""
    from ..study.robust import robust_table

    return robust_table(Scenario())

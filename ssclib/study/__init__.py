"""The paper's study on the laboratory structure: its settings and every result of the chapters,
each a function of the scenario.

* :mod:`ssclib.study.scenario`: :class:`Scenario`, the settings, each tagged paper, choice or
  fitted;
* :mod:`ssclib.study.cache`: the one cache of every result, keyed by (function, scenario,
  arguments); :mod:`ssclib.study.designs`: the names of the designs (:class:`Design`,
  :class:`LQDRFVariant`);
* :mod:`ssclib.study.lab`: the laboratory structure and plants of a scenario (chapter 1);
  :mod:`ssclib.study.published`: the paper's tables as DataFrames;
* :mod:`ssclib.study.lq` (chapter 2), :mod:`ssclib.study.drf` (chapter 3),
  :mod:`ssclib.study.digital` with :mod:`ssclib.study.digital_roots` (chapter 4),
  :mod:`ssclib.study.vlab` (chapter 5): the results of each chapter, ``f(scenario, ...)``;
* :mod:`ssclib.study.large` with :mod:`ssclib.study.large_rules` and
  :mod:`ssclib.study.refinement`: the paper's methods beyond the laboratory, the lab beam
  refined and the three designs on a structure of any size by the modal path (chapter 6);
* :mod:`ssclib.study.robust` with :mod:`ssclib.study.robust_designs` and
  :mod:`ssclib.study.robust_large` (chapter 8): today's robustness measures of the book's designs
  and of two tuned by structured H-infinity;
* :mod:`ssclib.study.tables`: the tables of the reproduction contract;
  :mod:`ssclib.study.findings`: each of the paper's results beside the model's, with a verdict;
* :mod:`ssclib.study.ensemble` with :mod:`ssclib.study.ensemble_targets`,
  :mod:`ssclib.study.ensemble_files` and :mod:`ssclib.study.ensemble_results`: an ensemble of
  plausible laboratory models, each a scenario of its own, and the spread of every result over
  it (chapter 7);
* :mod:`ssclib.study.text`: computed numbers as prose.

A result is asked for with the scenario it belongs to; the first call computes it, every later
call (with an equal scenario and arguments) returns the same object.

Examples
--------
>>> from ssclib import study
>>> from ssclib.study import Design, Scenario
>>> scenario = Scenario()
>>> study.drf.design(scenario, Design.MFDRF).D.shape
(3, 3)
>>> study.lq.loop(scenario, "LQG") is study.lq.loop(Scenario(), Design.LQG)
True
"""

from . import cache, designs, digital, drf, lab, lq, published, robust, scenario, tables, vlab
from .cache import clear_cache
from .designs import DIGITAL_DESIGNS, DRF_DESIGNS, LQ_DESIGNS, VLAB_DESIGNS, Design, LQDRFVariant
from .digital_roots import DigitalRoots, LQGControllerDesign
from .lab import LabModels
from .lq import LQ_WEIGHTS, TABLE5_REDUCED_WEIGHTS, LQLoop
from .scenario import SOURCES, Scenario
from .tables import CONTRACT_TABLES
from .text import mode_numbers_text
from .vlab import TheoryLoop, VlabMeasurement

__all__ = [
    "Scenario",
    "SOURCES",
    "Design",
    "LQDRFVariant",
    "clear_cache",
    "LabModels",
    "LQLoop",
    "LQ_DESIGNS",
    "LQ_WEIGHTS",
    "TABLE5_REDUCED_WEIGHTS",
    "DRF_DESIGNS",
    "DIGITAL_DESIGNS",
    "DigitalRoots",
    "LQGControllerDesign",
    "VLAB_DESIGNS",
    "TheoryLoop",
    "VlabMeasurement",
    "CONTRACT_TABLES",
    "mode_numbers_text",
]

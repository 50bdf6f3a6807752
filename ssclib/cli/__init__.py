"""The command line ``python -m ssclib reproduce`` and ``python -m ssclib ensemble``.

* :mod:`ssclib.cli.main`: argument parsing, checks, progress and exit codes;
* :mod:`ssclib.cli.reproduce`: the registry of tables and how they are written (all computed,
  then each written to a temporary file and renamed into place);
* :mod:`ssclib.cli.contract`: the tables of the reproduction contract, functions of the book's
  :class:`~ssclib.study.Scenario` (:mod:`ssclib.study.tables`);
* :mod:`ssclib.cli.ensemble`: the ensemble of plausible models of chapter 7
  (:mod:`ssclib.study.ensemble`).
"""

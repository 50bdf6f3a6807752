"""The command line ``python -m ssclib reproduce``.

* :mod:`ssclib.cli.main`: argument parsing, checks, progress and exit codes;
* :mod:`ssclib.cli.reproduce`: the registry of tables and how they are written (all computed,
  then each written to a temporary file and renamed into place);
* :mod:`ssclib.cli.contract`: the tables of the reproduction contract, from one
  :class:`~ssclib.study.Study`.
"""

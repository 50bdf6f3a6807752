"""The command line: ``python -m ssclib reproduce`` (:mod:`ssclib.cli.contract` registers the
tables of the reproduction contract)."""

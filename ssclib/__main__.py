"""``python -m ssclib``: the command line of :mod:`ssclib.cli.main`."""

import sys

from .cli.main import main

if __name__ == "__main__":
    sys.exit(main())

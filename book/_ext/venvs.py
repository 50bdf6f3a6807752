"""Sphinx extension of the book: virtual environments inside the source tree are not sources.

The book's source directory is the repository root, so a virtual environment created there
(``python -m venv venv``, ``.venv``, ``env-3.12``, any name) lies inside it, with thousands of
Markdown, reStructuredText and notebook files in its ``site-packages``. This adds every folder
that holds a ``pyvenv.cfg`` file (the marker that ``venv`` and ``virtualenv`` write, PEP 405) to
``exclude_patterns`` before the table of contents and Sphinx look for sources, so no name has to
be listed in ``_config.yml``.
"""

from __future__ import annotations

import os
from pathlib import Path

#: The file that marks the root of a virtual environment (PEP 405).
MARKER = "pyvenv.cfg"


def find_venvs(srcdir: str | os.PathLike) -> list[str]:
    """Folders under ``srcdir`` that are virtual environments.

    Parameters
    ----------
    srcdir : str or path-like
        The Sphinx source directory (the repository root for this book).

    Returns
    -------
    list of str
        POSIX paths relative to ``srcdir``, sorted, of every folder that contains a
        ``pyvenv.cfg`` file; the search does not descend into a virtual environment it found.
        ``srcdir`` itself is never returned.

    Raises
    ------
    NotADirectoryError
        If ``srcdir`` is not a directory.
    """
    root = Path(srcdir)
    if not root.is_dir():
        raise NotADirectoryError(f"srcdir must be a directory, got {str(srcdir)!r}")
    found = []
    for dirpath, dirnames, filenames in os.walk(root):
        here = Path(dirpath)
        if here != root and MARKER in filenames:
            found.append(here.relative_to(root).as_posix())
            dirnames.clear()  # nothing inside a virtual environment is searched further
        elif ".git" in dirnames:
            dirnames.remove(".git")
    return sorted(found)


def _exclude_venvs(app, config):
    patterns = list(config.exclude_patterns)
    for venv in find_venvs(app.srcdir):
        for pattern in (venv, f"{venv}/**"):
            if pattern not in patterns:
                patterns.append(pattern)
    config.exclude_patterns = patterns


def setup(app):
    # Before sphinx_external_toc (priority 900) lists the files that are not in _toc.yml.
    app.connect("config-inited", _exclude_venvs, priority=400)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

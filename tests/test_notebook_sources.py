"""Every chapter notebook holds the cells of its source in book/src/ (jupytext pairing).

A chapter is edited in ``book/src/NN-name.py`` (percent format) and brought into its notebook
``book/NN-name.ipynb`` with ``jupytext --sync`` (README.md). These tests fail when the two have
drifted apart: a cell edited on one side only, a cell added or removed, or a cell tag
(``hide-input``, ``nbval-skip`` ...) set on one side only. Outputs and other metadata are not
compared: the notebook alone stores them.
"""

from __future__ import annotations

import difflib
from pathlib import Path

import jupytext
import nbformat
import pytest
from jupytext.config import load_jupytext_config
from jupytext.paired_paths import paired_paths

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"
NOTEBOOKS = sorted(BOOK.glob("[0-9][0-9]-*.ipynb"))
SOURCES = sorted((BOOK / "src").glob("[0-9][0-9]-*.py"))


def paired_source(notebook: Path) -> Path:
    """The text file that jupytext.toml pairs with ``notebook``."""
    config = load_jupytext_config(str(notebook))
    assert config is not None, f"no jupytext configuration applies to {notebook}"
    formats = config.default_formats(str(notebook))
    assert formats, f"jupytext.toml pairs {notebook} with nothing"
    paths = [Path(p) for p, _ in paired_paths(str(notebook), "ipynb", formats)]
    others = [p for p in paths if p.suffix == ".py"]
    assert len(others) == 1, paths
    return others[0]


def cell_differences(text_nb, ipynb) -> list[str]:
    """Human-readable differences of cell types, sources and tags; empty when they agree."""
    found = []
    a, b = text_nb.cells, ipynb.cells
    if len(a) != len(b):
        found.append(f"{len(a)} cells in the source, {len(b)} in the notebook")
    for i, (x, y) in enumerate(zip(a, b)):
        if x.cell_type != y.cell_type:
            found.append(f"cell {i}: {x.cell_type} in the source, {y.cell_type} in the notebook")
        elif x.source != y.source:
            diff = difflib.unified_diff(y.source.splitlines(), x.source.splitlines(),
                                        "notebook", "source", lineterm="", n=1)
            found.append(f"cell {i} ({y.get('id', '?')}):\n" + "\n".join(diff))
        elif x.metadata.get("tags", []) != y.metadata.get("tags", []):
            found.append(f"cell {i}: tags {x.metadata.get('tags', [])} in the source, "
                         f"{y.metadata.get('tags', [])} in the notebook")
        if len(found) >= 5:
            break
    return found


def test_every_chapter_has_a_source_and_every_source_a_notebook():
    assert NOTEBOOKS, "no chapter notebooks found in book/"
    assert sorted(paired_source(nb) for nb in NOTEBOOKS) == SOURCES


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_cells_match_source(notebook):
    source = paired_source(notebook)
    found = cell_differences(jupytext.read(source), nbformat.read(notebook, as_version=4))
    assert not found, (f"{notebook.name} differs from {source.relative_to(ROOT)}; run "
                       f"`jupytext --sync {source.relative_to(ROOT)}` (README.md):\n"
                       + "\n".join(found))


def test_a_difference_is_reported():
    source = SOURCES[0]
    text_nb = jupytext.read(source)
    ipynb = jupytext.read(source)
    assert cell_differences(text_nb, ipynb) == []
    ipynb.cells[-1].source += "\n# edited in the notebook only"
    assert "edited in the notebook only" in cell_differences(text_nb, ipynb)[0]
    ipynb = jupytext.read(source)
    ipynb.cells[0].metadata["tags"] = ["hide-input"]
    assert "tags" in cell_differences(text_nb, ipynb)[0]
    ipynb.cells.pop()
    assert "cells in the source" in cell_differences(text_nb, ipynb)[0]

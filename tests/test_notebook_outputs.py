"""The stored outputs of the book's notebooks: what the book shows and what nbval checks.

Each page is built from the outputs stored in its notebook (``execute_notebooks: auto`` in
``_config.yml``), so those outputs must be complete and clean: every code cell has one (a
notebook with a cell lacking output is re-executed by the build, which then shows this
machine's outputs instead of the committed ones), no cell stored an error or a warning, a figure
is stored as its image only (no ``<Figure size ... with 1 Axes>`` text, which
``nbconvert_config.py`` drops), no chapter sets a matplotlib backend, and every notebook runs on
the ``python3`` kernel.
"""

from __future__ import annotations

import re
from pathlib import Path

import nbformat
import pytest

BOOK = Path(__file__).resolve().parents[1] / "book"
NOTEBOOKS = sorted(BOOK.glob("*.ipynb"))


def output_problems(nb) -> list[str]:
    """What is wrong with the stored outputs of ``nb``, one line per problem (empty when none)."""
    problems = []
    kernel = nb.metadata.get("kernelspec", {}).get("name")
    if kernel != "python3":
        problems.append(f"kernelspec is {kernel!r}, not 'python3'")
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        if re.search(r"matplotlib\.use\(|^%matplotlib", cell.source, re.M):
            problems.append(f"cell {i} sets a matplotlib backend")
        if not cell.get("outputs"):
            problems.append(f"cell {i} has no output (end it with a value to show)")
        for out in cell.get("outputs", []):
            if out.get("output_type") == "error":
                problems.append(f"cell {i} stored an error: {out.get('ename')}")
            if out.get("output_type") == "stream" and out.get("name") == "stderr":
                problems.append(f"cell {i} wrote to stderr: {out.get('text', '')[:120]!r}")
            plain = str(out.get("data", {}).get("text/plain", ""))
            if plain.startswith("<Figure"):
                problems.append(f"cell {i} stores a figure's text repr {plain!r}")
    return problems


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.name)
def test_stored_outputs_are_complete_and_clean(notebook):
    problems = output_problems(nbformat.read(notebook, as_version=4))
    assert not problems, f"{notebook.name}:\n  " + "\n  ".join(problems)


def test_a_problem_is_reported():
    nb = nbformat.v4.new_notebook(metadata={"kernelspec": {"name": "other", "display_name": "Other"}})
    nb.cells = [
        nbformat.v4.new_code_cell("import matplotlib\nmatplotlib.use('Agg')"),
        nbformat.v4.new_code_cell("fig", outputs=[nbformat.v4.new_output(
            "display_data", data={"image/png": "", "text/plain": "<Figure size 10x10 with 1 Axes>"})]),
        nbformat.v4.new_code_cell("1/0", outputs=[nbformat.v4.new_output(
            "error", ename="ZeroDivisionError", evalue="", traceback=[])]),
    ]
    text = "\n".join(output_problems(nb))
    for expected in ("kernelspec", "backend", "cell 0 has no output", "text repr", "error"):
        assert expected in text

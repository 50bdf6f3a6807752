"""tools/compare_results.py: relative differences of two reproduce output folders."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

_spec = importlib.util.spec_from_file_location(
    "compare_results", Path(__file__).resolve().parents[1] / "tools" / "compare_results.py")
compare_results = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(compare_results)


def test_relative_difference_is_symmetric_and_ignores_round_off_zeros():
    a = np.array([1.0, 0.0, 2e-14, -1e-14, np.nan, 1.0, 4.0])
    b = np.array([1.0 + 1e-6, 0.0, -3e-14, 1e-14, np.nan, np.nan, -4.0])
    rel = compare_results.relative_difference(a, b, atol=1e-10)
    np.testing.assert_allclose(rel[[0, 1, 2, 3, 4, 6]], [1e-6 / (1 + 1e-6), 0, 0, 0, 0, 2.0])
    assert rel[5] == np.inf
    np.testing.assert_array_equal(rel, compare_results.relative_difference(b, a, atol=1e-10))
    assert compare_results.relative_difference([2e-14], [-3e-14], atol=1e-15)[0] == pytest.approx(5 / 3)


def _write(folder, model, mode=(1, 2)):
    folder.mkdir()
    pd.DataFrame({"mode": list(mode), "design": ["LQR", "MFDRF"], "paper": [1.0, 2.0],
                  "model": model, "error %": [0.0, 0.0]}).to_csv(folder / "table2.csv", index=False)
    np.savetxt(folder / "pc1000_LQG.csv", np.array([[0.0, 1.0], [2.0, model[1]]]), delimiter=",")


def test_compare_names_the_row_and_column_of_the_largest_difference(tmp_path):
    _write(tmp_path / "a", [1.0, 0.01])
    _write(tmp_path / "b", [1.0, 0.01 * (1 + 1e-3)])
    keys, cols, rel, scaled = compare_results.compare(tmp_path / "a" / "table2.csv", tmp_path / "b" / "table2.csv")
    assert keys == ["1 LQR", "2 MFDRF"] and cols == ["model"]
    np.testing.assert_allclose(rel[:, 0], [0.0, 1e-3 / (1 + 1e-3)])
    assert scaled == pytest.approx(1e-5)  # scaled by the column's largest value, 1.0
    keys, cols, rel, scaled = compare_results.compare(tmp_path / "a" / "pc1000_LQG.csv",
                                                      tmp_path / "b" / "pc1000_LQG.csv")
    assert rel.shape == (2, 2) and rel.argmax() == 3
    assert scaled == pytest.approx(1e-5 / 2)  # scaled by the matrix's largest entry, 2.0


def test_compare_refuses_different_keys_and_unknown_columns(tmp_path):
    _write(tmp_path / "a", [1.0, 2.0])
    _write(tmp_path / "b", [1.0, 2.0], mode=(1, 3))
    with pytest.raises(ValueError, match="key column 'mode'"):
        compare_results.compare(tmp_path / "a" / "table2.csv", tmp_path / "b" / "table2.csv")
    with pytest.raises(KeyError, match="not numeric columns"):
        compare_results.compare(tmp_path / "a" / "table2.csv", tmp_path / "a" / "table2.csv", columns=["design"])


def test_main_prints_one_line_per_common_file(tmp_path, capsys):
    _write(tmp_path / "a", [1.0, 2.0])
    _write(tmp_path / "b", [1.0, 2.0 + 2e-6])
    assert compare_results.main([str(tmp_path / "a"), str(tmp_path / "b"), "--rows"]) == 0
    out = capsys.readouterr().out
    assert "table2.csv" in out and "pc1000_LQG.csv" in out and "1.0e-06" in out
    with pytest.raises(ValueError, match="must be an output folder"):
        compare_results.main([str(tmp_path / "a"), str(tmp_path / "missing")])

"""Tests of the large models of ssclib.model: the lattice platform (ssclib.model.grid), its
shipped Matrix Market example, and the laboratory beam refined by n_sub elements per bay."""

import json
import tomllib
from pathlib import Path

import numpy as np
import scipy.io
import pytest
import scipy.linalg as sla

import ssclib
from ssclib.core import DENSE_LIMIT, SparseStructure, Structure
from ssclib.model import (
    EXAMPLE_BAYS,
    GRID_PORTS,
    GRID_ZETA,
    PAIRS,
    REDUCED_DOF,
    SUSPENSION_HZ,
    bays_for_dof,
    build_lab_structure,
    example_grid,
    lab_parameters,
    lab_structure,
    node_labels,
    space_grid,
)
from ssclib.model import grid as grid_module

ROOT = Path(__file__).resolve().parents[1]


def _rigid(s, kind):
    """Rigid-body motion of the platform: heave, or rotation about the x or y axis."""
    r = np.zeros(s.n)
    nx, ny = s.info["bays"]
    hx, hy = s.info["lengths"][0] / nx, s.info["lengths"][1] / ny
    for i in range(nx + 1):
        for j in range(ny + 1):
            w, tx, ty = s.index([f"w{i}_{j}", f"tx{i}_{j}", f"ty{i}_{j}"])
            if kind == "heave":
                r[w] = 1.0
            elif kind == "x":  # rotation about x: w = y theta_x
                r[w], r[tx] = j * hy, 1.0
            else:  # about y: w = -x theta_y
                r[w], r[ty] = -i * hx, 1.0
    return r


def test_size_labels_and_ports():
    s = space_grid(7, 5)
    assert isinstance(s, SparseStructure) and s.n == 3 * 8 * 6
    assert s.dof_labels[:3] == ("w0_0", "tx0_0", "ty0_0") and s.dof_labels[-1] == "ty7_5"
    ports = s.info["ports"]
    assert list(ports) == list(GRID_PORTS) and ports["corner_11"] == "w7_5" and ports["edge_x"] == "w4_0"
    assert all(lab.startswith("w") for lab in ports.values())
    assert s.load_matrix(list(ports.values())).shape == (s.n, 6)
    assert s.info["zeta"] == GRID_ZETA == 0.005 and "illustrative" in s.info["description"]
    for n in (100, 1000, 10_000, 100_000):
        nx, ny = bays_for_dof(n)
        assert abs(3 * (nx + 1) * (ny + 1) / n - 1) < 0.1


def test_mass_suspension_and_rigid_body_closed_forms():
    s = space_grid(8, 6)
    sec, (Lx, Ly), (nx, ny) = s.info["members"], s.info["lengths"], s.info["bays"]
    total = sec["mass_per_length"] * ((ny + 1) * Lx + (nx + 1) * Ly)
    heave = _rigid(s, "heave")
    assert np.isclose(heave @ s.M @ heave, total, rtol=1e-12)
    assert np.isclose(s.info["total_mass"], total, rtol=1e-12)
    # the members carry no load in a rigid motion: only the springs resist it
    for kind in ("x", "y"):
        r = _rigid(s, kind)
        assert np.isclose(r @ s.K @ r, s.info["suspension"]["stiffness"] * sum(
            (r[s.index(lab)]) ** 2 for lab in s.info["suspension"]["labels"]), rtol=1e-9)
    assert np.isclose((heave @ s.K @ heave) / total, (2 * np.pi * SUSPENSION_HZ) ** 2, rtol=1e-12)


def test_no_rigid_body_modes_and_distinct_low_modes():
    s = space_grid(*bays_for_dof(3000))
    modes = s.lowest_modes(40)
    assert modes.hz[0] > 0.01
    assert np.all(np.diff(modes.omega) > 1e-5 * modes.omega[1:])  # distinct: mode tracking works
    assert modes.hz[3] > 2 * modes.hz[2]  # three suspension modes below the first flexible one


def test_low_frequencies_change_little_with_the_lattice():
    # the same platform with twice the bays: a plate-like lattice, its first flexible modes close
    a = space_grid(10).lowest_modes(8).hz[3:]
    b = space_grid(20).lowest_modes(8).hz[3:]
    assert np.all(np.abs(b / a - 1) < 0.15)


def test_shipped_example_round_trips():
    e, s = example_grid(), space_grid(*EXAMPLE_BAYS)
    assert 200 <= e.n <= 500 and e.dof_labels == s.dof_labels
    assert (e.K != s.K).nnz == 0 and (e.M != s.M).nnz == 0  # 17 digits: read back exactly
    assert e.info["ports"] == s.info["ports"] and e.info["zeta"] == GRID_ZETA
    meta = json.loads((ROOT / "ssclib" / "data" / "grid_example.json").read_text())
    assert meta["made_by"] == f"ssclib.model.grid.space_grid{EXAMPLE_BAYS}"


def test_shipped_example_files_are_what_the_tool_writes(tmp_path, monkeypatch):
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_grid_example", ROOT / "tools" / "make_grid_example.py")
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    monkeypatch.setattr(tool, "DATA", tmp_path)
    tool.main()
    # the matrices to the last bit (the bytes of the files depend on scipy's writer version)
    for name in ("grid_example_M.mtx.gz", "grid_example_K.mtx.gz"):
        new, shipped = (scipy.io.mmread(p).tocsr() for p in (tmp_path / name, ROOT / "ssclib" / "data" / name))
        assert new.shape == shipped.shape and (new != shipped).nnz == 0, name
    assert (tmp_path / "grid_example.json").read_text() == (ROOT / "ssclib" / "data" / "grid_example.json").read_text()


def test_example_files_are_package_data():
    patterns = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]["ssclib"]
    data = Path(ssclib.__file__).parent / "data"
    shipped = {p.name for pat in patterns for p in data.glob(pat.removeprefix("data/"))}
    assert {"grid_example_M.mtx.gz", "grid_example_K.mtx.gz", "grid_example.json"} <= shipped


def test_grid_bad_input():
    with pytest.raises(ValueError, match="nx"):
        space_grid(0)
    with pytest.raises(TypeError, match="nx"):
        space_grid(4.0)
    with pytest.raises(ValueError, match="ny"):
        space_grid(4, 0)
    with pytest.raises(ValueError, match="length_x"):
        space_grid(4, length_x=-1.0)
    with pytest.raises(ValueError, match="suspension_hz"):
        space_grid(4, suspension_hz=np.nan)
    with pytest.raises(ValueError, match="n_dof"):
        bays_for_dof(5)


# --------------------------------------------------------------------------------------------
# the laboratory beam refined
# --------------------------------------------------------------------------------------------


def test_n_sub_1_is_the_paper_model_exactly():
    p = lab_parameters()
    a, b = build_lab_structure(p, n_sub=1), lab_structure()
    assert np.array_equal(a.M, b.M) and np.array_equal(a.K, b.K) and a.dof_labels == b.dof_labels
    s = build_lab_structure(p, sparse=True)
    assert np.allclose(s.K.toarray(), b.K, rtol=0, atol=1e-15 * np.abs(b.K).max())
    assert np.allclose(s.M.toarray(), b.M, rtol=0, atol=1e-15 * np.abs(b.M).max())


def test_refined_model_keeps_the_named_dof_and_the_mass():
    p = lab_parameters()
    s1, s4 = build_lab_structure(p), build_lab_structure(p, n_sub=4)
    assert isinstance(s4, Structure) and s4.n == 2 * (8 * 4 + 1) + 1
    assert s4.dof_labels[:4] == ("w1", "t1", "w1_1", "t1_1") and node_labels(4)[4] == ("w2", "t2")
    for lab in (*PAIRS, *REDUCED_DOF, "w1", "w9"):
        s4.index(lab)  # the actuators, sensors and the reduced model's DOF are all there

    def translation(s):
        r = np.array([0.0 if lab.startswith("t") else 1.0 for lab in s.dof_labels])
        return r @ s.M @ r

    assert np.isclose(translation(s4), translation(s1), rtol=1e-12)  # the same mass, redistributed


def test_refined_frequencies_converge():
    p = lab_parameters()
    f = [sla.eigh(s.K, s.M, eigvals_only=True)[:8] for s in (build_lab_structure(p, n_sub=n) for n in (1, 2, 4, 8))]
    d = np.array([np.abs(f[i + 1] / f[i] - 1) for i in range(3)])
    assert d[2].max() < d[1].max() < d[0].max() and d[2].max() < 1e-4
    assert np.allclose(f[0][:6], f[3][:6], rtol=0.01)  # the paper's 8 elements are close already


def test_refined_model_bad_input():
    p = lab_parameters()
    with pytest.raises(ValueError, match="n_sub"):
        build_lab_structure(p, n_sub=0)
    with pytest.raises(TypeError, match="n_sub"):
        build_lab_structure(p, n_sub=2.0)
    with pytest.raises(TypeError, match="sparse"):
        build_lab_structure(p, sparse=1)
    n_sub = (DENSE_LIMIT - 3) // 16 + 1
    with pytest.raises(ValueError, match="sparse=True"):
        build_lab_structure(p, n_sub=n_sub)
    assert build_lab_structure(p, n_sub=n_sub, sparse=True).n > DENSE_LIMIT
    assert grid_module.SUSPENSION_HZ == SUSPENSION_HZ

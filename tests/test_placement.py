"""Pair placement by effective independence and the modal participation of pairs."""

import numpy as np
import pytest

from ssclib import study
from ssclib.core import Structure
from ssclib.laws.placement import check_dof_labels, modal_participation, propose_pairs, translation_dofs
from ssclib.model.tower import tower_frame


def _chain(n=7):
    K = 2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)
    return Structure(np.eye(n), K, tuple(f"q{i}" for i in range(n)))


def test_participation_is_zero_at_a_node_and_one_at_the_largest_motion():
    s = _chain(3)
    p = modal_participation(s.modes(), s, "q1")  # the middle mass: node of mode 2
    np.testing.assert_allclose(p, [1.0, 0.0, 1.0], atol=1e-12)
    p = modal_participation(s.modes(), s, ["q0", "q1"])
    assert p[1] == pytest.approx(1.0)


def test_lab_beam_pairs_reach_modes_1_to_6(scenario):
    S = study.lab.structure(scenario, 0.0)
    m = S.modes().lowest(6)
    for k in (3, 6):
        pairs = propose_pairs(m, k, 6, labels=S)
        assert len(pairs) == k and set(pairs) <= set(translation_dofs(S.dof_labels))
        assert not any(p.startswith("t") for p in pairs)
        assert modal_participation(m, S, pairs).min() > 0.9
    # the book's pairs reach them less evenly than the proposal
    assert modal_participation(m, S, ("w5", "w7", "w9")).min() < \
        modal_participation(m, S, propose_pairs(m, 3, 6, labels=S)).min()


def test_tower_pairs_reach_its_sway_modes():
    s = tower_frame(12, 2)
    m = s.lowest_modes(8)
    pairs = propose_pairs(m, 4, 6, labels=s)
    assert len(set(pairs)) == 4 and all(p[0] in "uw" for p in pairs)
    assert modal_participation(m.lowest(6), s, pairs).min() > 0.5
    # a pair at the base-most floor alone reaches the sway modes poorly: the proposal is better
    assert modal_participation(m.lowest(6), s, ["u1_0"]).min() < 0.2


def test_candidates_restrict_the_choice_and_fewer_pairs_than_modes():
    s = _chain(9)
    m = s.modes().lowest(4)
    cand = ["q0", "q2", "q4", "q6", "q8"]
    pairs = propose_pairs(m, 2, 4, cand, labels=s)
    assert set(pairs) <= set(cand) and len(pairs) == 2
    assert modal_participation(m, s, pairs).min() > 0.3  # every target mode moves at some pair


def test_bad_input_is_refused_clearly():
    s = _chain(4)
    m = s.modes()
    with pytest.raises(ValueError, match="k_pairs"):
        propose_pairs(m, 5, 2, labels=s)
    with pytest.raises(TypeError, match="k_pairs"):
        propose_pairs(m, 1.5, 2, labels=s)
    with pytest.raises(ValueError, match="target_modes"):
        propose_pairs(m, 2, [0], labels=s)
    with pytest.raises(ValueError, match="rows"):
        propose_pairs(m, 2, 2, labels=("a", "b"))
    with pytest.raises(TypeError, match="Modes"):
        modal_participation(np.eye(4), s, "q0")
    with pytest.raises(KeyError, match="unknown label.*'q11'; known: q0, q1"):
        modal_participation(m, s, "q11")


def test_label_check_keeps_a_string_whole_and_summarizes_many_labels():
    known = tuple(f"w{i}_{j}" for i in range(300) for j in range(300))
    assert check_dof_labels("w1_2", "actuators", known) == ("w1_2",)
    with pytest.raises(KeyError) as err:
        check_dof_labels(["w1_2", "w1_2000"], "actuators", known)
    msg = str(err.value)
    assert "90,000 labels" in msg and "w1_200" in msg and len(msg) < 300
    with pytest.raises(TypeError, match="string"):
        check_dof_labels(3, "actuators", known)
    with pytest.raises(ValueError, match="unique"):
        check_dof_labels(["w1_2", "w1_2"], "actuators", known)

"""The names of the study's designs (ssclib.study.designs): one check for every chapter."""

import pytest

from ssclib.study.designs import DRF_DESIGNS, LQ_DESIGNS, Design, LQDRFVariant, check_design, design_named, labels


def test_a_label_or_a_member_gives_the_member():
    assert check_design("LQG 5-sensor", LQ_DESIGNS) is Design.LQG_5_SENSOR
    assert check_design(Design.MFDRF, DRF_DESIGNS) is Design.MFDRF
    assert labels(DRF_DESIGNS) == ("MFDRF", "LQDRF")


def test_a_design_outside_the_chapter_is_refused_by_name():
    with pytest.raises(ValueError, match="designs entries must be one of 'MFDRF', 'LQDRF'"):
        check_design("LQG", DRF_DESIGNS, "designs entries")
    with pytest.raises(KeyError, match=r"DRF designs are \('MFDRF', 'LQDRF'\); got 'LQR'"):
        design_named("LQR", DRF_DESIGNS, "DRF design")
    with pytest.raises(KeyError, match="DRF designs are"):
        design_named(3, DRF_DESIGNS, "DRF design")


def test_variants_have_their_labels():
    assert LQDRFVariant().label == "LQDRF"
    assert LQDRFVariant(3).label == "LQDRF (n_f = 3)"
    assert LQDRFVariant(exact=True) == LQDRFVariant(None, True)

"""What the reproduction finds: each of the paper's results beside the model's, with a verdict.

:func:`findings` gathers, for one :class:`~ssclib.study.Scenario`, the results the paper states
(Tables 1-5, the spillover modes, the stability of the rate feedback, the discretization check of
Eq. 42, the Fig. 5 features) and the model's, each with the tolerance it is judged by and whether
it is met. The introduction shows this table, so its summary of what is and is not reproduced is
computed, never typed. The tolerances are stated with each row; they are the book's, chosen
before the comparison: for a reconstructed structure, a few per cent on frequencies and damping
ratios, a fraction of the smallest printed digit on the gains.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..model import paper
from . import published
from . import digital, drf, lq, tables, vlab
from .designs import DRF_DESIGNS, Design
from .scenario import Scenario
from .text import mode_numbers_text

__all__ = ["findings"]


def _largest(df: pd.DataFrame, design: str, col: str = "error %") -> float:
    e = df.loc[df["design"] == design, col].abs()
    return float(e.max()) if e.notna().any() else float("nan")


def _median(df: pd.DataFrame, design: str, col: str = "error %") -> float:
    e = df.loc[df["design"] == design, col].abs()
    return float(e.median()) if e.notna().any() else float("nan")


def findings(scenario: Scenario) -> pd.DataFrame:
    """The paper's results beside the model's, each with its tolerance and verdict.

    Parameters
    ----------
    scenario : ssclib.study.Scenario

    Returns
    -------
    pandas.DataFrame
        One row per result: ``result`` (what is compared), ``paper`` and ``model`` (as text, with
        units), ``criterion`` (the tolerance), ``reproduced`` (bool) and ``chapter``.
    """
    rows = []

    def add(result, paper_text, model_text, criterion, ok, chapter):
        rows.append((result, paper_text, model_text, criterion, bool(ok), chapter))

    freq = tables.frequencies(scenario)
    e6, e19 = freq["error %"].abs()[:6].max(), freq["error %"].abs().max()
    add("natural frequencies, modes 1-6", "Table 4", f"within {e6:.2f} %", "within 1 %", e6 <= 1.0, 1)
    add("natural frequencies, all 19 modes", "Table 4", f"within {e19:.2f} %", "within 3 %", e19 <= 3.0, 1)

    t1 = tables.table1(scenario)
    for design, tol in (("MFDRF", 0.003), ("LQDRF", 0.015)):
        d = float(t1.loc[t1["design"] == design, "difference"].abs().max())
        add(f"{design} gains (Table 1)", "Table 1", f"largest difference {d:.4f} lb-s/in",
            f"within {tol:g} lb-s/in", d <= tol, 3)

    t2 = tables.table2(scenario)
    for design, tol, ch in (("LQR", 8.0, 2), ("LQG", 12.0, 2), ("LQG 5-sensor", 12.0, 2), ("MFDRF", 5.0, 3),
                            ("LQDRF", 10.0, 3)):
        e = _largest(t2, design)
        add(f"{design} damping of modes 1-6 (Table 2)", "Table 2", f"within {e:.1f} %", f"within {tol:g} %",
            e <= tol, ch)

    t3 = tables.table3(scenario)
    z3 = scenario.higher_mode_damping_table3
    for design, tol, ch in (("LQR", 10.0, 2), ("LQG 5-sensor", 10.0, 2), ("MFDRF", 15.0, 3), ("LQDRF", 15.0, 3)):
        e = _median(t3, design)
        add(f"{design} performance index (Table 3)", "Table 3", f"median error {e:.1f} %", f"median within {tol:g} %",
            e <= tol, ch)
    lqg3 = t3.loc[t3["design"] == "LQG", "model"]
    add(f"LQG (3 sensors) index with damping {z3:g} in modes 7-19 (Table 3)", "Table 3, a value per mode",
        "computed" if lqg3.notna().all() else "the loop is unstable at that damping: no index",
        "the loop is stable there", lqg3.notna().all(), 2)

    spill_paper = tuple(int(k) for k in paper.value("LQG spillover modes"))
    spill_model = lq.loop(scenario, Design.LQG).unstable_modes
    add("modes the reduced LQG destabilizes (no damping in modes 7-19)", f"modes {mode_numbers_text(spill_paper)}",
        f"modes {mode_numbers_text(spill_model)}", "the same modes", set(spill_model) == set(spill_paper), 2)

    worst = max(float(np.max(drf.tracking(scenario, drf.design(scenario, d).D).roots.real)) for d in DRF_DESIGNS)
    add("every mode stable under both rate feedback designs", "yes", "yes" if worst < 0 else "no",
        "all 19 roots in the left half plane", worst < 0, 3)

    t5 = tables.table5(scenario).set_index(["mode", "design"])["model"]
    p5 = published.table(5, wide=True)
    r_paper = float(p5.loc[6, "LQG"] / p5.loc[6, "LQR"])
    r_model = float(t5.loc[(6, "LQG")] / t5.loc[(6, "LQR")])
    add("reduced LQG against LQR in mode 6, energy Q (Table 5)", f"{r_paper:.1f} times", f"{r_model:.2f} times",
        "within 20 %", abs(r_model / r_paper - 1) <= 0.2, 2)
    loss_paper = float(paper.value("Table 5 LQDRF largest loss"))
    loss_model = float(max(t5.loc[(k, "LQDRF")] / t5.loc[(k, "LQR")] - 1 for k in range(1, 7)))
    add("largest loss of LQDRF against LQR, energy Q (Table 5)", f"{100 * loss_paper:.0f} %",
        f"{100 * loss_model:.0f} %", "within 5 points", abs(loss_model - loss_paper) <= 0.05, 3)
    bound = float(paper.value("Table 5 LQG full model loss bound"))
    loss_full = float(max(t5.loc[(k, "LQG full model")] / t5.loc[(k, "LQR")] - 1 for k in range(1, 7)))
    add("loss of the full-model LQG against LQR, energy Q (Table 5)", f"below {100 * bound:.0f} %",
        f"{100 * loss_full:.1f} %", f"below {100 * bound:.0f} %", loss_full < bound, 2)

    digits = float(np.min(digital.pole_check(scenario).digits))
    need = float(paper.value("discrete pole agreement"))
    add("discrete controller poles against continuous ones (Eq. 42)", f"{need:.0f} significant digits or more",
        f"{min(digits, 12.0):.0f} or more" if digits >= 12 else f"{digits:.1f}", f"at least {need:.0f}",
        digits >= need, 4)

    crit = vlab.fig5_criteria(scenario)
    add("Fig. 5 features: frequencies, theory magnitudes, measurement against theory", "Sec. V",
        f"{int(crit['pass'].sum())} of {len(crit)} features within the limits", "every feature", crit["pass"].all(), 5)
    return pd.DataFrame(rows, columns=["result", "paper", "model", "criterion", "reproduced", "chapter"])

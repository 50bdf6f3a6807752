# %% [markdown]
# # How sure is each conclusion?
#
# Everything in this book rests on one reconstruction of the laboratory structure: the
# parameter set of chapter 1 that fits the published frequencies and rate-feedback roots best.
# The paper's model itself (its Ref. 15) was never published, and chapter 1's sensitivity table
# showed that the published numbers leave some parameters loose: other parameter sets fit them
# almost as well. Where the book disagrees with the paper (the sixth mode of Table 5, the LQDRF
# gains, which modes spill over), is that a property of *the* reconstruction or of *any*
# structure consistent with what the paper publishes?
#
# This chapter answers it by brute force. It makes an ensemble of plausible laboratory models,
# each a refit of chapter 1's calibration to targets perturbed as much as their printed digits
# and the fit's own misfit allow, recomputes every result of the book on each with the same
# code as the chapters, and states for every entry of Tables 2-5 and Fig. 5 the ensemble's
# median and 95 % band beside the paper's value and the book's model.
#
# **In this chapter you will learn**
#
# * how to turn a published number's printed digits and a fit's residuals into a model of the
#   uncertainty of calibration targets (rounding plus a residual bootstrap);
# * how an ensemble of refits, seeded member by member, carries that uncertainty through every
#   design and table, with its failures counted rather than dropped;
# * how to read a band against the paper's value: the spread the reconstruction allows, and the
#   distance no plausible reconstruction closes;
# * which of the book's conclusions hold across the plausible models and which depend on the
#   reconstruction, and how to ask the ensemble a question of your own in one line.
#
# ```{note}
# This page is a notebook. To run it yourself, set up the book as in {doc}`before-you-start`,
# then download the page (the download button at the top) or open `book/07-ensemble.ipynb`.
# ```

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ssclib import calibration, style
from ssclib.model import lab, paper
from ssclib.study import published
from ssclib.notebook import glue_all, mode_numbers_text, show
from ssclib.plots import ensemble as figures
from ssclib.study import Scenario, ensemble, ensemble_results, ensemble_targets
from ssclib.study.ensemble_results import outside_mark, paper_layout, paper_rows

style.use_book_style()
ens = ensemble_results.load_ensemble()
scenario = Scenario()
book = ensemble.member_entries(scenario)  # the book's own values, by the chapters' code
summary = ens.summary(reference=book).set_index("entry")
print(f"{ens.size} members, {len(ens.ok)} converged, "
      f"{len(ens.entries)} quantities each")

# %% [markdown]
# ## What is uncertain: the targets
#
# Chapter 1 fitted {glue:text}`n_params` unknown parameters to {glue:text}`n_targets` published
# numbers: the 19
# open-loop frequencies of Table 4, and the real parts (Table 4) and damping ratios (Table 2) of
# modes 1-6 under the two published gains of Table 1. Two things make those numbers uncertain
# as targets, and {class}`ssclib.study.ensemble_targets.Perturbation` draws both for every member:
#
# * **Rounding.** A printed number is known to its last digit: `0.0304` stands for anything
#   within $\pm 0.00005$, `-2.1` for anything within $\pm 0.05$. The half unit is read from the
#   printed value itself ({func}`~ssclib.study.ensemble_targets.printed_half_units`; the data file keeps
#   the paper's trailing zeros), with one reading stated: Table 4's frequencies end in `.0`
#   throughout, as every entry of Tables 3 and 5 does (`10675.0`), which is how the recovered
#   text writes whole numbers; they are taken as whole rad/s, $\pm 0.5$, as chapter 1 reads them.
#   The published gains, inputs of the fit, are rounded in the same way. Each target is drawn
#   uniformly within its interval.
# * **Misfit.** No parameter set of the model reproduces the targets exactly; the stored fit
#   leaves log-ratio residuals of a few per cent. A *residual bootstrap* adds to each target a
#   residual drawn, with replacement, from the fit's own (centred) residuals of the same group,
#   in log space, so that every member's targets sit as far from the paper's as the book's model
#   does.
#
# What each part amounts to, per group of targets (relative sizes; the rounding is the
# largest over the group):

# %% tags=["remove-input"]
half = ensemble_targets.printed_half_units()
data = calibration.calibration_data()
res = ensemble_targets.fit_log_residuals()
d6 = ("MFDRF", "LQDRF")
def both(key):
    return (np.concatenate([data[key][d] for d in d6]),
            np.concatenate([half[key][d] for d in d6]))


groups = [
    ("frequency 1-6", "frequencies, modes 1-6 (Table 4, rad/s)",
     data["omega"][:6], half["omega"][:6]),
    ("frequency 7-19", "frequencies, modes 7-19 (Table 4, rad/s)",
     data["omega"][6:], half["omega"][6:]),
    ("DRF root", "DRF real parts, modes 1-6 (Table 4, 1/s)", *both("drf_rp")),
    ("DRF damping", "DRF damping ratios, modes 1-6 (Table 2)", *both("drf_zeta")),
]
rows = [(label, len(v), float(np.min(h)), 100 * float(np.max(h / np.abs(v))),
         100 * float(np.sqrt(np.mean((res[g] - res[g].mean()) ** 2))))
        for g, label, v, h in groups]
uncertainty = pd.DataFrame(rows, columns=["targets", "n", "half unit", "rounding %",
                                          "misfit %"])
glue_all({"n_params": len(lab.LabParameters.names()),
          "n_targets": int(uncertainty["n"].sum()),
          "round_f1": 100 * half["omega"][0] / data["omega"][0]})

# %% tags=["nbval-check-output"]
show(uncertainty, {"targets": "targets (unit)", "n": "number",
                   "half unit": "half unit of the last digit (unit of the target)",
                   "rounding %": "largest rounding (%)", "misfit %": "rms misfit (%)"},
     digits={"half unit of the last digit (unit of the target)": "g2",
             "largest rounding (%)": 2,
             "rms misfit (%)": 2})

# %% [markdown]
# Rounding is the larger part for the first frequencies ($\pm${glue:text}`round_f1:.1f` % for
# mode 1) and for the rate-feedback real parts, printed to one decimal; the damping ratios of
# Table 2, printed to four decimals, are the most precise targets, and for them and the higher
# frequencies the misfit dominates. The measured open-loop damping of modes 1-6 stays as
# published: the study uses it as the structure's inherent damping, not as a target.
#
# ## The ensemble
#
# Each member is {func}`ssclib.study.ensemble.compute_member`: its targets from its own seed
# (the member number's child of one `numpy.random.SeedSequence`, so a member does not depend on
# the size of the ensemble), the fit of chapter 1 warm-started from the stored parameters
# (`fit_lab_parameters(n_starts=0, x0=stored, data=targets)`, same bounds and weights), then
# every result of the book on `Scenario(lab=fitted)`:
# {func}`~ssclib.study.ensemble.member_entries` calls the same methods the chapters call. A
# member *fails*, and is counted with its reason, when the fit raises, when it ends above
# {glue:text}`max_cost:.0f` times the stored fit's cost, or when a design of the study raises.
# The book's ensemble is shipped with the package; `python -m ssclib ensemble --n 200 --out DIR`
# computes it again (README, "The ensemble of plausible models").

# %% tags=["remove-input"]
ok, prov = ens.ok, ens.provenance
cost_ratio = ok["fit cost"] / prov["stored fit cost"]
glue_all({
    "size": ens.size, "seed": prov["seed"], "n_ok": len(ok),
    "n_failed": len(ens.failures),
    "date": prov["date"], "cpu_member": prov["seconds per member"]["median cpu"],
    "cost_lo": float(cost_ratio.quantile(0.025)),
    "cost_hi": float(cost_ratio.quantile(0.975)),
    "nfev": int(np.median(ok["fit nfev"])), "max_cost": prov["max cost ratio"],
})

# %% [markdown]
# The shipped ensemble has {glue:text}`size` members (seed {glue:text}`seed`, computed
# {glue:text}`date`, about {glue:text}`cpu_member:.1f` s of one core per member):
# {glue:text}`n_ok` converged and {glue:text}`n_failed` failed. The failed members and their
# reasons:

# %% tags=["nbval-check-output"]
if len(ens.failures):
    display(show(ens.failures, {"member": "member", "reason": "reason"}))
else:
    print("no member failed")

# %% [markdown]
# The refits end with costs between {glue:text}`cost_lo:.1f` and {glue:text}`cost_hi:.1f` times
# the stored fit's (the perturbed targets are harder to meet than the published ones, by about
# the added misfit), after a median of {glue:text}`nfev` residual evaluations. How far the
# parameters move ({numref}`fig-ch7-parameters`) mirrors chapter 1's sensitivity table: the
# sharply determined ones (the bottom cable tension, the crosspiece's position, stiffness and
# mass) move by a few per cent or less, the loose ones (the cable lengths, the lumped masses) by
# up to a few tens of per cent, and the clamp's rotary inertia by more than a factor of two.

# %% mystnb={"figure": {"caption": "The fitted parameters of the converged members relative to the stored fit: the central 95 % of the members (line), the middle half (box) and the median (tick). The order is that of chapter 1's sensitivity table, most sharply determined first.", "name": "fig-ch7-parameters"}} tags=["hide-input"]
sens = calibration.fit_sensitivity(lab.lab_parameters())
names = list(pd.DataFrame(sens).sort_values("jacobian norm",
                                            ascending=False)["parameter"])
stored = {n: getattr(lab.lab_parameters(), n) for n in names}
figures.plot_parameter_spread(ok, stored, names)
plt.show()

# %% [markdown]
# ## Tables 2-5 and Fig. 5 against the band
#
# For every published entry, {meth}`ssclib.study.ensemble_results.Ensemble.summary` gives the median of
# the members and the band that holds the central 95 % of them, beside the paper and the book's
# model. The paper *lies inside* when its value, read as the interval its printed digits allow,
# meets the band. The count per table and design first:

# %% tags=["remove-input"]
pub = summary[summary["paper"].notna() & (summary["members"] > 0)].copy()
pub["table"] = [e.split()[0] for e in pub.index]
pub["design"] = [" ".join(e.split()[1:-2]) for e in pub.index]
pub.loc[pub["table"] == "frequency", "design"] = "open loop IP"
pub.loc[pub["table"] == "fig5", "design"] = "MFDRF"
tables = ["frequency", "table2", "table3", "table4", "table5", "fig5"]
counts = (pub[pub["table"].isin(tables)]
          .groupby(["table", "design"], sort=False)["paper inside"]
          .agg(inside="sum", entries="size").reset_index())
counts["inside"] = counts["inside"].astype(int)
counts["table"] = counts["table"].map(
    {"frequency": "frequencies (Table 4)", "fig5": "Fig. 5"}
    | {f"table{i}": f"Table {i}" for i in range(2, 6)})
no_value = summary[summary["paper"].notna() & (summary["members"] == 0)]
inside_all = ensemble_results.inside_counts(summary)
glue_all({f"in_{t}": f"{a} of {b}" for t, (a, b) in inside_all.items()})
FULL = {"mode": "mode", "column": "design", "paper": "paper", "model": "book",
        "median": "median", "low": "2.5 %", "high": "97.5 %", "side": "paper vs band"}


def in_paper_layout(table):
    """The paper's Table ``table`` with the entries outside the band highlighted."""
    cells = paper_layout(summary, table)
    marks = {c: outside_mark for c in cells.columns[1:]}
    return show(cells, index="mode", highlight=marks)


def in_full(table, unit="", digits="g4"):
    """Every entry of Table ``table``: paper, book, median and band."""
    valued = ("paper", "model", "median", "low", "high")
    heads = {k: (f"{v} ({unit})" if unit and k in valued else v)
             for k, v in FULL.items()}
    if table == 4:
        heads["column"] = "column"
    return show(paper_rows(summary, table), heads, digits=digits, tiny=1e-9,
                highlight={heads["side"]: lambda v: v in ("above", "below")})


missing = sorted({" ".join(e.split()[:2]) for e in no_value.index})
missing = [m.replace("table", "Table ") for m in missing]
glue_all({"no_value": ", ".join(missing) or "none",
          "z3": scenario.higher_mode_damping_table3})

# %% tags=["nbval-check-output"]
show(counts, {"table": "table", "design": "design or column",
              "inside": "paper inside the band", "entries": "entries"},
     highlight={"paper inside the band": lambda v: v == 0})

# %% [markdown]
# Entries for which no member has a value are left out: {glue:text}`no_value` (the reduced LQG
# with the paper's damping of {glue:text}`z3` in modes 7-19 is unstable in the members, so its
# Table 3 indices do not exist; see the section on the stabilizing damping below).
#
# {numref}`fig-ch7-bands` draws Tables 2, 3 and 5 relative to the ensemble's median: a bar is a
# band, a cross the paper. A band is narrow where the targets pin the result down; a cross far
# outside it is a difference between the paper and the book that no plausible reconstruction
# closes.

# %% mystnb={"figure": {"caption": "Tables 2, 3 and 5: the ensemble's central 95 % (bars) and the paper's value (crosses), each relative to the ensemble's median, for modes 1-6 of each design (left to right; the tick labels are the mode numbers). A logarithmic scale: the paper's Table 5 LQG index of mode 6 lies six to eight times above the band.", "name": "fig-ch7-bands"}} tags=["hide-input"]
designs = {"table2": paper.TABLE2_DESIGNS, "table3": paper.TABLE2_DESIGNS,
           "table5": paper.TABLE5_DESIGNS}
figures.plot_table_bands(summary, designs)
plt.show()

# %% [markdown]
# The paper's tables themselves, in the paper's layout: each cell is the paper's value, in red
# and marked ▲ where it lies above the band of the plausible models, ▼ where below. The
# figure above shows how far; each entry in full (the book's model, the ensemble's median and
# band) is in the dropdown under its table.
#
# **Table 2**, closed-loop damping ratios (dimensionless):

# %% tags=["hide-input", "nbval-check-output"]
in_paper_layout(2)

# %% tags=["remove-input", "hide-output"]
in_full(2)

# %% [markdown]
# **Table 3**, performance indices with $Q = I$, in the design time unit (the LQG column needs
# a stable loop, which no member has; see below):

# %% tags=["hide-input", "nbval-check-output"]
in_paper_layout(3)

# %% tags=["remove-input", "hide-output"]
in_full(3, digits=1)

# %% [markdown]
# **Table 4**, open- and closed-loop roots of the 19 modes (real parts RP in 1/s, imaginary
# parts IP in rad/s):

# %% tags=["hide-input", "nbval-check-output"]
in_paper_layout(4)

# %% tags=["remove-input", "hide-output"]
in_full(4, "1/s")

# %% [markdown]
# **Table 5**, performance indices with the energy weight of Eq. (36), in the design time unit:

# %% tags=["hide-input", "nbval-check-output"]
in_paper_layout(5)

# %% tags=["remove-input", "hide-output"]
in_full(5, digits=0)

# %% [markdown]
# **Fig. 5**, the features of the MFDRF frequency response at grid point 6 (frequencies in Hz,
# magnitudes in in./lb; the experiment magnitude from the simulated measurement of chapter 5):

# %% tags=["hide-input", "nbval-check-output"]
fig5 = ensemble_results.entry_rows(summary, "fig5 ")
words = fig5["entry"].str.removeprefix("fig5 ").str.split()
cut = [2 if w[1] == "peak" else 1 for w in words]  # "first peak", ..., "antiresonance"
fig5["feature"] = [" ".join(w[:n]) for w, n in zip(words, cut)]
fig5["quantity"] = [" ".join(w[n:]) for w, n in zip(words, cut)]
show(fig5, {"feature": "feature", "quantity": "quantity", "paper": "paper",
            "model": "book", "median": "median", "low": "2.5 %", "high": "97.5 %",
            "inside": "paper inside the band"},
     digits="g4", highlight={"paper inside the band": lambda v: v == "no"})

# %% tags=["remove-input"]
lq = pub["design"].isin(["LQR", "LQG", "LQG 5-sensor"])
t2_lqr = pub[(pub["table"] == "table2") & lq]
r5 = {k: summary.loc[f"table5 {k} mode 6"] for k in ("LQR", "LQG")}
glue_all({
    "t5_lqg6_paper": r5["LQG"]["paper"],
    "t2lq_in": f"{int(t2_lqr['paper inside'].sum())} of {len(t2_lqr)}",
    "t2lq_above": f"{int((t2_lqr['paper'] > t2_lqr['median']).sum())} of {len(t2_lqr)}",
    "t2lq_dev": 100 * float(np.median(np.abs(t2_lqr["paper"] / t2_lqr["median"] - 1))),
    "t5_lqg6_lo": r5["LQG"]["low"], "t5_lqg6_hi": r5["LQG"]["high"],
})

# %% [markdown]
# The LQ columns of Table 2 ({glue:text}`t2lq_in` of their entries inside) show the pattern of
# the whole comparison: the bands are narrow, a few per cent wide, and the paper's values sit
# a median {glue:text}`t2lq_dev:.1f` % away from the ensemble's median, above it in
# {glue:text}`t2lq_above`. The
# plausible reconstructions agree with each other more closely than any of them agrees with the
# paper: the book's differences from the paper are not an accident of its one reconstruction but
# of the model family (a 19-DOF beam, cables and spring-mass fitted to these targets) and of
# what the paper did not state. The largest of them, the Table 5 LQG index of mode 6 (paper
# {glue:text}`t5_lqg6_paper:.0f`), stays between {glue:text}`t5_lqg6_lo:.0f` and
# {glue:text}`t5_lqg6_hi:.0f` in the ensemble.
#
# **Self-check.** The book's model gives a Table 2 damping ratio two per cent below the
# paper's, and the paper's value lies outside the band. Does that mean the book's model is a
# poor reconstruction?
#
# ```{dropdown} Answer
# No. The band measures how far the plausible reconstructions differ from each other, and they
# agree to a per cent or two; the book's model sits inside it like any other member. A paper
# value outside the band says that no structure of this model family fitted to the published
# numbers gives it: the difference lies in the family or in a choice the paper did not state,
# which a better fit cannot remove.
# ```
#
# ## Which modes spill over?
#
# The paper's reduced LQG makes modes 9, 10 and 18 unstable (Table 4). In how many plausible
# models does the book's reduced LQG make each of modes 7-19 unstable, with the paper's zero
# damping in those modes and with the damping of {glue:text}`z3` of Table 3?

# %% tags=["remove-input"]
spill_rows = []
z3 = scenario.higher_mode_damping_table3
for k in range(7, 20):
    f0, f3 = ens.unstable_fraction(k), ens.unstable_fraction(k, z3)
    f5 = ens.fraction(f"table4 LQG 5-sensor RP mode {k} >= 0")
    rp = summary.loc[f"table4 LQG RP mode {k}"]
    spill_rows.append((k, rp["paper"], rp["model"], 100 * f0.value, 100 * f0.low,
                       100 * f0.high, 100 * f3.value, 100 * f5.value))
spill = pd.DataFrame(spill_rows, columns=["mode", "paper RP", "book RP", "unstable %",
                                          "low %", "high %", "unstable at 0.001 %",
                                          "5-sensor unstable %"])
always = spill.loc[spill["unstable %"] >= 99.5, "mode"].tolist()
never = spill.loc[spill["unstable %"] <= 0.5, "mode"].tolist()
share = spill["unstable %"]
split = spill.loc[(share > 0.5) & (share < 99.5), "mode"].tolist()
glue_all({"always": mode_numbers_text(always) if always else "none",
          "split": mode_numbers_text(split) if split else "none",
          "never": mode_numbers_text(never) if never else "none",
          "spill18": float(spill.set_index("mode").loc[18, "unstable %"]),
          "any3": 100 * ens.fraction(lambda m: any(
              m[f"LQG RP mode {k} (higher modes 0.001)"] >= 0
              for k in range(7, 20))).value})

# %% tags=["nbval-check-output"]
show(spill, {"mode": "mode", "paper RP": "paper RP (1/s)", "book RP": "book RP (1/s)",
             "unstable %": "unstable (% of members)", "low %": "95 % interval from",
             "high %": "to", "unstable at 0.001 %": "unstable with 0.001 (%)",
             "5-sensor unstable %": "5-sensor: unstable (%)"},
     digits={"paper RP (1/s)": "g2", "book RP (1/s)": "g2",
             "unstable (% of members)": 0, "95 % interval from": 0, "to": 0,
             "unstable with 0.001 (%)": 0, "5-sensor: unstable (%)": 0},
     index="mode", highlight={"paper RP (1/s)": lambda v: v > 0,
                              "book RP (1/s)": lambda v: v > 0})

# %% mystnb={"figure": {"caption": "The fraction of plausible models in which the reduced LQG (three sensors, zero damping in modes 7-19) makes each mode unstable, with its 95 % interval (Clopper-Pearson, from the number of members). Crosses: the modes the paper finds unstable.", "name": "fig-ch7-spillover"}} tags=["hide-input"]
figures.plot_spillover_fraction(spill, paper.value("LQG spillover modes"))
plt.show()

# %% [markdown]
# The conclusion the paper draws holds in every plausible model: the reduced LQG leaves the
# unmodelled modes almost without margin, and destabilizes some of them. Which ones is less
# sure. Modes {glue:text}`always` are unstable in every member; {glue:text}`split` in some
# members and not in others, so whether they spill over is decided by details of the structure
# the published numbers do not fix; {glue:text}`never` in none. Mode 18, unstable in the paper,
# is unstable in {glue:text}`spill18:.0f` % of the members. With the damping of 0.001, some
# mode is still unstable in {glue:text}`any3:.0f` % of the members.
#
# **Self-check.** A mode is unstable in three quarters of the members. Is the laboratory
# structure's mode unstable with a probability of 75 %?
#
# ```{dropdown} Answer
# Not in that sense. The share is over the models that the uncertainty model of this chapter
# draws (rounding and misfit, with those choices); another model of the uncertainty would give
# another share. What it does say is that the published numbers do not decide the question:
# plausible structures exist on both sides of the stability boundary. The interval in the
# table says only how well the number of members pins the share down.
# ```
#
# ## How much damping stabilizes the reduced LQG?
#
# The paper adds $\zeta = 0.001$ to modes 7-19 for Table 3 and finds that it "stabilizes the
# analytically unstable modes". Chapter 2 computes the smallest uniform damping of those modes
# that stabilizes the loop,
# {func}`~ssclib.study.lq.stabilizing_higher_mode_damping`; its distribution over the
# members, and that of the quantity behind the largest disagreement with the paper, the ratio of
# the reduced LQG's Table 5 index of mode 6 to the LQR's, are in {numref}`fig-ch7-damping-ratio`.

# %% tags=["remove-input"]
zs = ens.values("parameter LQG stabilizing higher-mode damping")
zs5 = ens.values("parameter LQG 5-sensor stabilizing higher-mode damping")
z_book = summary.loc["parameter LQG stabilizing higher-mode damping", "model"]
suff = ens.fraction(f"parameter LQG stabilizing higher-mode damping <= {z3}")
readings = []
for q_r in ("modal", "partition", "Guyan", "identity"):
    for r_label in ("0.22 I", "3 % rule"):
        e = f"table5 reading Q_R {q_r}, R {r_label}: LQG/LQR mode 6"
        med, lo, hi, n = ens.band(e)
        readings.append((q_r, r_label, 100 * n / len(ok), med, lo, hi))
readings = pd.DataFrame(readings, columns=["Q_R", "R", "stable %", "median", "low",
                                          "high"])
paper_ratio = published.table(5, wide=True)["LQG"][6] / published.table(5, wide=True)["LQR"][6]
main_ratio = ens.values("table5 LQG mode 6") / ens.values("table5 LQR mode 6")
glue_all({"z_max": float(zs.max()), "z_med": float(np.median(zs)),
          "z_lo": float(np.quantile(zs, 0.025)), "z_hi": float(np.quantile(zs, 0.975)),
          "z_book": z_book, "z5_med": float(np.median(zs5)), "suff": 100 * suff.value,
          "paper_ratio": paper_ratio, "ratio_lo": float(main_ratio.min()),
          "ratio_hi": float(main_ratio.max()),
          "ratio_max_all": float(np.nanmax(readings["high"]))})

# %% mystnb={"figure": {"caption": "Left: the smallest damping ratio of modes 7-19 that stabilizes the reduced LQG, three sensors (bars) and five sensors (outline), over the members; the book's model and the paper's 0.001 marked. Right: the Table 5 loss of mode 6, the reduced LQG's index over the LQR's, for each reading of chapter 2 that gives a stable loop (one dot per member), against the paper's ratio.", "name": "fig-ch7-damping-ratio"}} tags=["hide-input"]
ratios = {f"{r.Q_R}\n{r.R}": ens.values(f"table5 reading Q_R {r.Q_R}, R {r.R}: "
                                         "LQG/LQR mode 6")
          for r in readings.itertuples()}
figures.plot_damping_and_ratio(zs, zs5, z_book, z3, ratios, paper_ratio)
plt.show()

# %% [markdown]
# The stabilizing damping lies between {glue:text}`z_lo:.4f` and {glue:text}`z_hi:.4f` (median
# {glue:text}`z_med:.4f`; the book's model {glue:text}`z_book:.4f`), and the paper's 0.001
# suffices in {glue:text}`suff:.0f` % of the members: in the plausible models, as in the book's,
# the Table 3 variant of the paper needs more damping than the paper added to be stable. The
# five-sensor design needs less (median {glue:text}`z5_med:.4f`). Even the largest,
# {glue:text}`z_max:.4f`, is a small fraction of the 1-3 % that structures like this one
# commonly have, so the paper's explanation of why the spillover was not seen in the laboratory
# holds in every member.
#
# The Table 5 loss of mode 6 is the one entry where the paper and the book are an order of
# magnitude apart (paper: {glue:text}`paper_ratio:.1f` times the LQR index). Over the members,
# the book's reading gives ratios from {glue:text}`ratio_lo:.3f` to {glue:text}`ratio_hi:.3f`,
# and no reading that gives a stable loop comes above {glue:text}`ratio_max_all:.2f`. Per
# reading of chapter 2 (the share of members in which its loop is stable, and the band of the
# ratio where it is):

# %% tags=["nbval-check-output"]
show(readings, {"Q_R": "reduced Q_R", "R": "R", "stable %": "stable (% of members)",
                "median": "median", "low": "2.5 %", "high": "97.5 %"},
     digits={"stable (% of members)": 0, "median": 3, "2.5 %": 3, "97.5 %": 3})

# %% [markdown]
# So the paper's factor of almost nine is not within reach of any plausible reconstruction
# under any reading the text allows: chapter 2's conclusion that it cannot be reproduced does not
# depend on the reconstruction. Chapter 2 shows how such a loss arises close to the stability
# boundary of the reduced design; the ensemble says that the published model sat much closer to
# that boundary than any structure fitted to the published numbers does.
#
# ## The gains: LQDRF against MFDRF
#
# The paper finds "the gains in the LQDRF design ... substantially larger than for the MFDRF
# design". {numref}`fig-ch7-gains` shows the six distinct entries of each symmetric gain over
# the members, with Table 1's values.

# %% mystnb={"figure": {"caption": "The six distinct entries of the gain matrices D (lb-s/in.) over the members: MFDRF, the LQDRF interior-penalty design and its exact optimum (one dot per member), with the published gains of Table 1 (crosses). Actuator and sensor grid points as 'a-s'.", "name": "fig-ch7-gains"}} tags=["hide-input"]
pairs = [(5, 5), (5, 7), (5, 9), (7, 7), (7, 9), (9, 9)]
kinds = [("MFDRF", "MFDRF", {}), ("LQDRF", "LQDRF", {}),
         ("LQDRF (exact optimum)", "LQDRF", {"mfc": "none"})]
gain = {(d, a, s_): f"table1 {d} actuator {a} sensor {s_}" for d, _, _ in kinds
        for a, s_ in pairs}
figures.plot_gain_spread({k: ens.values(e) for k, e in gain.items()},
                         {k: summary.loc[e, "paper"] for k, e in gain.items()},
                         pairs, kinds)
plt.show()

# %% tags=["remove-input"]
diag = [(5, 5), (7, 7), (9, 9)]


def excess(m, a):
    """The LQDRF diagonal gain at grid point ``a`` minus the MFDRF one."""
    return (m[f"table1 LQDRF actuator {a} sensor {a}"]
            - m[f"table1 MFDRF actuator {a} sensor {a}"])


def lqdrf_larger_everywhere(m):
    return all(excess(m, a) > 0 for a, _ in diag)


def lqdrf_larger_in_sum(m):
    return sum(excess(m, a) for a, _ in diag) > 0


larger = ens.fraction(lqdrf_larger_everywhere)
larger_sum = ens.fraction(lqdrf_larger_in_sum)
glue_all({"larger": 100 * larger.value, "larger_sum": 100 * larger_sum.value})

# %% tags=["remove-input"]
d55 = summary.loc["table1 LQDRF actuator 5 sensor 5"]
pairs6 = [(5, 5), (5, 7), (5, 9), (7, 7), (7, 9), (9, 9)]
def lqdrf_gap(a, s_):
    """The largest distance of an LQDRF gain from the exact optimum's, over members."""
    exact = ok[f"table1 LQDRF (exact optimum) actuator {a} sensor {s_}"]
    return float(np.abs(ok[f"table1 LQDRF actuator {a} sensor {s_}"] - exact).max())


gain_gap = max(lqdrf_gap(a, s_) for a, s_ in pairs6)
beta_ratio = ok["parameter LQDRF beta"] / ok["parameter LQDRF (exact optimum) beta"]
beta_gap = float((beta_ratio - 1).abs().max())
other_optimum = ens.fraction("table1 MFDRF actuator 7 sensor 7 > 0.045")
gam = ens.band("parameter MFDRF gamma")
beta = ens.band("parameter LQDRF beta")
d77 = summary.loc["table1 LQDRF actuator 7 sensor 7"]
glue_all({"gain_gap": gain_gap, "beta_gap": 100 * beta_gap,
          "other_opt": 100 * other_optimum.value, "d55_hi": d55["high"],
          "d55_mf": summary.loc["table1 MFDRF actuator 5 sensor 5", "median"],
          "gam_lo": gam[1], "gam_hi": gam[2], "gam_paper": paper.mfdrf_gamma(),
          "d77_lo": d77["low"], "d77_hi": d77["high"], "d77_paper": d77["paper"],
          "beta_lo": beta[1], "beta_hi": beta[2]})

# %% [markdown]
# The MFDRF gains come out close to Table 1 in most members (its force ratio $\gamma$ between
# {glue:text}`gam_lo:.4f` and {glue:text}`gam_hi:.4f` lb-s/in., the paper's
# {glue:text}`gam_paper:.4f`); in {glue:text}`other_opt:.0f` % of the members the multistart
# ends on the other local optimum of chapter 3, with a larger gain at grid point 7. The paper's
# statement about the LQDRF gains holds only in part: their diagonal is larger in sum than the
# MFDRF one in {glue:text}`larger_sum:.0f` % of the members, but larger in every diagonal entry
# in {glue:text}`larger:.0f` %: at grid point 5 the LQDRF gain (at most {glue:text}`d55_hi:.4f`)
# stays below the MFDRF one (median {glue:text}`d55_mf:.4f`), where Table 1 has it larger. And
# the published LQDRF gains lie outside the band of every entry: the 7-7 gain, for instance, is
# {glue:text}`d77_lo:.4f` to {glue:text}`d77_hi:.4f` in the ensemble against
# {glue:text}`d77_paper:.4f` in Table 1. Chapter 3 found the LQDRF problem nearly degenerate on
# the book's model, its optimum hardly fixing the gains; the ensemble adds that the optimum of
# every plausible model is far from the published point, which is consistent with chapter 3's
# reading that the paper's optimizer stopped on the way to the optimum. The interior-penalty
# design and the exact optimum agree in every member, their gains within
# {glue:text}`gain_gap:.4f` lb-s/in. and their objectives within {glue:text}`beta_gap:.3f` %.
#
# ## A question of your own
#
# {meth}`~ssclib.study.ensemble_results.Ensemble.fraction` answers "in what fraction of plausible models
# ..." in one call, with the 95 % interval that the number of members allows. A condition is an
# entry compared with a number (the entries are the names in the tables above, and
# `ens.entries` lists them all), or any function of a member's row. In what fraction of plausible
# models is mode 12 unstable under the reduced LQG when modes 7-19 have the damping 0.001?

# %% tags=["nbval-check-output"]
print(ens.fraction("LQG RP mode 12 (higher modes 0.001) >= 0"))

# %% [markdown]
# And in what fraction are modes 9 and 10 both unstable without damping, as in the paper, while
# the reduced LQG's Table 2 damping of mode 2 stays within 5 % of the paper's 0.1881?

# %% tags=["nbval-check-output"]
lqg_mode2 = published.table(2, wide=True)["LQG"][2]  # Table 2, LQG, mode 2


def spills_as_in_the_paper(m):
    return (m["table4 LQG RP mode 9"] > 0 and m["table4 LQG RP mode 10"] > 0
            and abs(m["table2 LQG mode 2"] / lqg_mode2 - 1) < 0.05)


print(ens.fraction(spills_as_in_the_paper))

# %% [markdown]
# ## Try it
#
# The ensemble is data: `ens.ok` is a table with one row per converged member, the fitted
# parameters (`lab ...`) and every result, so any relation between them is one line of pandas
# away. A new ensemble, with another seed or another uncertainty model, is
# `ensemble.run_ensemble("results/mine", n=20, seed=7)` (a few seconds of one core per member;
# `ensemble.compute_member(0, perturbation=ensemble_targets.Perturbation(bootstrap=False))` computes one
# member with rounding alone).
#
# ## Exercises
#
# ```{exercise} What decides the stabilizing damping?
# :label: ex-ch7-correlation
#
# Which fitted parameter goes most closely with the damping that stabilizes the reduced LQG
# across the members? Compute the rank correlation of each `lab ...` column with
# `parameter LQG stabilizing higher-mode damping`, and compare with chapter 1's sensitivity
# table: is the most influential parameter a sharply or a loosely determined one?
# ```
#
# ```{solution-start} ex-ch7-correlation
# :class: dropdown
# ```
#
# A rank (Spearman) correlation is the correlation of the ranks, insensitive to the scale of
# each parameter:

# %%
zcol = ok["parameter LQG stabilizing higher-mode damping"].rank()
corr = {n: float(np.corrcoef(ok[f"lab {n}"].rank(), zcol)[0, 1])
        for n in lab.LabParameters.names()}
print(pd.Series(corr).sort_values(key=np.abs, ascending=False).round(2).to_string())

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} Are 200 members enough?
# :label: ex-ch7-size
#
# The band of an entry is itself an estimate. Draw 50 members at random, many times, and see how
# much the 2.5 % and 97.5 % quantiles of the Table 2 LQR damping of mode 3 move. How many members
# would a band good to a tenth of its width need?
# ```
#
# ```{solution-start} ex-ch7-size
# :class: dropdown
# ```
#
# The quantiles of 50 members scatter by a good part of the band's width; their scatter falls
# roughly as one over the square root of the number of members.

# %%
v = ens.values("table2 LQR mode 3")
draws = np.random.default_rng(2).choice(v, size=(500, 50))
q = np.quantile(draws, [0.025, 0.975], axis=1)
width = np.quantile(v, 0.975) - np.quantile(v, 0.025)
print(f"band of all members: width {width:.4f}")
print("scatter of the quantiles with 50 members, relative to that width:")
print(f"{np.std(q[0]) / width:.2f} (2.5 %), {np.std(q[1]) / width:.2f} (97.5 %)")

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} The paper's comparison of the two DRF laws
# :label: ex-ch7-drf
#
# The paper concludes from Table 3 that "LQDRF is better than MFDRF control for all but the
# fifth mode". In what fraction of plausible models does the LQDRF index lie below the MFDRF one
# in modes 1-4 and 6, and above it in mode 5?
# ```
#
# ```{solution-start} ex-ch7-drf
# :class: dropdown
# ```

# %%
def ranked_as_in_the_paper(m):
    better = [m[f"table3 LQDRF mode {k}"] < m[f"table3 MFDRF mode {k}"]
              for k in range(1, 7)]
    return all(better[k - 1] for k in (1, 2, 3, 4, 6)) and not better[4]


print(ens.fraction(ranked_as_in_the_paper))

# %% [markdown]
# ```{solution-end}
# ```
#
# ## What you learned
#
# * A published number is uncertain as a calibration target in two ways: by its printed digits
#   and by the misfit that any model of the family leaves. Refitting to targets perturbed by
#   both, and recomputing every result on each refit with the chapters' own code, carries that
#   uncertainty through the whole study; members that fail are counted with their reasons,
#   not dropped.
# * The bands are narrow: the plausible reconstructions agree with each other more closely
#   than any of them agrees with the paper. Where the book differs from the paper, the
#   difference belongs to the model family and to what the paper did not state, not to the one
#   reconstruction the book rests on.
# * The paper's main conclusion survives in every plausible model: the reduced LQG
#   destabilizes unmodelled modes (modes {glue:text}`always` in every member), and a damping of
#   those modes far below what real structures have (at most {glue:text}`z_max:.4f`) restores
#   stability. Which modes spill over, and whether the paper's added damping suffices, depend on
#   details the published numbers do not fix.
# * Some published numbers lie outside everything a plausible reconstruction gives, whatever
#   reading of the text is taken: the Table 5 loss of mode 6 (a factor of
#   {glue:text}`paper_ratio:.1f` in the paper) and the LQDRF gains. Those are the places to look
#   for an unstated choice of the paper, not for a better fit.
# * "In what fraction of the plausible models ...?" is one call, and its answer comes with the
#   interval that the number of members allows.

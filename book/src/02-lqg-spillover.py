# %% [markdown]
# # LQG control and spillover
#
# The paper's first control law is the standard one: a linear quadratic regulator (LQR) with a
# Kalman filter to estimate the state it cannot measure (together: LQG). A controller of the
# full 19-DOF model is too large for the hardware, so the LQG controller is designed on a
# reduced model of six modes and then connected to the real structure. This chapter recomputes
# the paper's LQ results on the structure reconstructed in chapter 1 and shows the price of the
# reduction: the modelled modes are controlled almost as well as by the full-state regulator,
# but the unmodelled modes lose nearly all their stability margin, and some become unstable
# (*spillover*).
#
# None of the LQ numbers below entered the reconstruction of chapter 1: they are its test, and
# they are reported as they come.

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from ssclib.notebook import glue, mode_numbers_text, side_by_side

import ssclib
from ssclib import plots
from ssclib.control.lq import kalman_alpha_shift
from ssclib.control.performance import UnstableLoopError
from ssclib.core import TIME_UNIT_CS
from ssclib.model import paper
from ssclib.model.lab import lab_damping_ratios
from ssclib.study import Study

study = Study()

pd.set_option("display.precision", 4)


# the Kalman filter settings chosen for this chapter (`study.scenario`)
glue("alpha_cs", float(study.scenario.kalman_alpha), display=False)
glue("alpha_s", float(study.scenario.kalman_alpha / TIME_UNIT_CS), display=False)
glue("two_alpha_s", float(2 * study.scenario.kalman_alpha / TIME_UNIT_CS), display=False)
glue("kalman_w", float(study.scenario.kalman_w), display=False)
glue("kalman_v", float(study.scenario.kalman_v), display=False)
print(f"ssclib {ssclib.__version__}; Kalman alpha {study.scenario.kalman_alpha} per cs, "
      f"W = {study.scenario.kalman_w:g} I, V = {study.scenario.kalman_v:g} I")

# %% [markdown]
# ## Formulation
#
# ### The plant (Eqs. 1-5) and the design time unit
#
# The structure $m\ddot q + c\dot q + kq = Uu$ (Eq. 1), with three force actuators at grid
# points 5, 7 and 9, becomes $\dot x = Ax + Bu + w_1$ (Eq. 2) with the state
# $x^T = [\dot q^T, q^T]$ (Eq. 5, velocities first) and
#
# $$
# A = \begin{bmatrix} -m^{-1}c & -m^{-1}k\\ I & 0\end{bmatrix} \quad (3), \qquad
# B = \begin{bmatrix} m^{-1}U\\ 0\end{bmatrix} \quad (4).
# $$
#
# The paper's LQ designs use the time unit $10^{-2}$ s ("cs") so that velocities and
# displacements are of the same size. The conversion is explicit
# ({meth}`ssclib.core.statespace.Plant.in_time_unit`): with $t' = t/t_u$ the velocities become
# $t_u\dot q$, so $A' = t_u S A S^{-1}$ and $B' = t_u S B$ with $S = \mathrm{diag}(t_u I, I)$;
# forces stay in lb and displacements in inches; eigenvalues scale as $\lambda' = t_u \lambda$.
# The weights $Q = I$, $R = 0.22\,I$ and the performance indices are in cs, every root in this
# chapter is converted back to 1/s.

# %%
# NBVAL_CHECK_OUTPUT
m0 = study.models(0.0)
p_s = m0.full.in_time_unit(1.0)  # the same plant with the second as time unit
root_cs = study.lq.open_loop().roots[0]
print(f"design time unit: {TIME_UNIT_CS} s")
print(f"mode 1 open-loop root: {root_cs:.5f} 1/cs = {m0.full.per_second(root_cs):.3f} 1/s")
print(f"largest |lambda|: {np.abs(np.linalg.eigvals(p_s.A)).max():.1f} 1/s = "
      f"{np.abs(np.linalg.eigvals(m0.full.A)).max():.2f} 1/cs")
print(f"cs -> s -> cs round trip exact: {np.allclose(p_s.in_time_unit(TIME_UNIT_CS).A, m0.full.A)}")
glue("n_plant", int(m0.full.n_states), display=False)
glue("n_ctrl", int(m0.reduced_plant.n_states), display=False)

# %% [markdown]
# ### Linear quadratic regulator (Eqs. 9-13)
#
# The regulator $u = -Fx$ minimizes $J = \int_0^\infty (x^TQx + u^TRu)\,dt$ (Eq. 9); the
# optimum from $x_0$ is $J_{\min} = x_0^T S x_0$ (Eq. 10) with $S$ the solution of the
# algebraic Riccati equation and $F = R^{-1}B^TS$ (Eq. 13). The paper uses $Q = I$ and
# $R = 0.22\,I$, "selected to just achieve 3% damping in the first six vibration modes".
# `study.lq.control_weight_rule` applies that rule to our model: the largest
# $r$ in $R = rI$ for which the least damped of modes 1-6 has $\zeta = 0.03$.

# %%
# NBVAL_CHECK_OUTPUT
rule = study.lq.control_weight_rule("identity")
print(f"r by the 3 % rule: {rule.r:.4f} (paper: {study.scenario.lq_r:g})")
print("damping of modes 1-6 at that r:", np.round(rule.zeta, 4))
glue("r_rule", float(rule.r), display=False)
glue("r_rule_pct", float(100 * (1 - rule.r / study.scenario.lq_r)), display=False)
glue("r_rule_mode", int(np.argmin(rule.zeta) + 1), display=False)

# %% [markdown]
# The rule gives $r$ = {glue:text}`r_rule:.3f` against the paper's 0.22, a control weight
# {glue:text}`r_rule_pct:.1f` % smaller: our model needs more control effort for the same 3 % in
# mode {glue:text}`r_rule_mode`, the least damped of modes 1-6 and so the mode the rule is
# decided by. **Choice
# made here:** the tables below use the paper's $R = 0.22\,I$, as the paper's tables do, so that
# they compare like with like; `parameters.csv` reports the rule's $r$ in its `LQR R` row
# (model column), and the tables carry an extra design `LQR (rule r)` that shows what changes
# with it.

# %%
pub4 = paper.table(4, wide=True)
pflt = pub4["LQG full filter RP"]
glue("pflt_lo", float(pflt.min()), display=False)
glue("pflt_hi", float(pflt.max()), display=False)
glue("pflt_lo_mode", int(pflt.idxmin()), display=False)
print(f"paper's Table 4 filter real parts: {pflt.min():.2f} (mode {pflt.idxmin()}) to {pflt.max():.2f} 1/s")

# %% [markdown]
# ### Kalman filter with a prescribed stability margin (Eq. 11)
#
# The observer $\dot{\hat x} = A\hat x + Bu + K(y - C\hat x)$ (Eq. 11) uses the three velocity
# sensors colocated with the actuators. Its gain is a Kalman filter with an "alpha shift": the
# filter Riccati equation is solved for $A + \alpha I$, so that every pole of $A - KC$ lies left
# of $-\alpha$ ({func}`ssclib.control.lq.kalman_alpha_shift`). The paper chose alpha and the noise
# "to make the real parts of the filter poles about three times larger than the real parts of
# the regulator poles", found that alpha dominated, and printed filter real parts between
# {glue:text}`pflt_lo:.2f` and {glue:text}`pflt_hi:.2f` 1/s (Table 4). **Choice made here:**
# $\alpha$ = {glue:text}`alpha_cs:g` per cs, that is {glue:text}`alpha_s:.0f` 1/s, with process
# noise $W$ = {glue:text}`kalman_w:g` $I$ on every state and measurement noise
# $V$ = {glue:text}`kalman_v:g` $I$ (constants `KALMAN_ALPHA`, `KALMAN_W`, `KALMAN_V` of
# {mod}`ssclib.study`). With so little noise the shifted filter mirrors the lightly damped
# poles of $A$ about the line $\mathrm{Re}\,s = -\alpha$, which puts the filter
# poles at about $-2\alpha$ = -{glue:text}`two_alpha_s:.0f` 1/s. The same alpha and noise are used
# for every filter of the chapter (full model, reduced model with three and with five sensors).

# %%
# NBVAL_CHECK_OUTPUT
flt = study.lq.filter_tracking().roots / TIME_UNIT_CS
reg = study.lq.regulator_tracking().roots / TIME_UNIT_CS
ratio = study.lq.filter_regulator_ratio()
print(f"alpha = {study.scenario.kalman_alpha} per cs = {study.scenario.kalman_alpha / TIME_UNIT_CS:.0f} 1/s")
print(f"filter real parts: {flt.real.min():.2f} to {flt.real.max():.2f} 1/s")
print(f"fastest regulator root: {reg.real.min():.2f} 1/s (mode {np.argmin(reg.real) + 1})")
print(f"slowest filter / fastest regulator real part: {ratio:.2f} (paper: about "
      f"{paper.value('Kalman filter to regulator real-part ratio')})")
glue("ratio", float(ratio), display=False)
glue("flt_lo", float(flt.real.min()), display=False)
glue("flt_hi", float(flt.real.max()), display=False)

# %%
# NBVAL_CHECK_OUTPUT
p = m0.full
noise = {}
for w in (study.scenario.kalman_w / 100, study.scenario.kalman_w, study.scenario.kalman_w * 100):
    kf = kalman_alpha_shift(p, w * np.eye(p.n_states), study.scenario.kalman_v * np.eye(p.C.shape[0]), study.scenario.kalman_alpha)
    noise[w] = rp = p.per_second(kf.poles).real
    print(f"W = {w:.0e} I: filter real parts {rp.min():7.2f} to {rp.max():7.2f} 1/s")
glue("noise_shift", float(max(abs(rp.max() - noise[study.scenario.kalman_w].max()) for rp in noise.values())), display=False)
glue("noise_w_hi", float(max(noise)), display=False)
glue("noise_lo", float(noise[max(noise)].min()), display=False)

# %% [markdown]
# The noise matters little for the margin, as the paper says: scaling the process noise by a
# factor of 100 up or down moves the slowest filter pole by at most
# {glue:text}`noise_shift:.2f` 1/s. More process noise pushes some of the faster filter poles
# further left (down to {glue:text}`noise_lo:.1f` 1/s at $W$ = {glue:text}`noise_w_hi:g` $I$);
# the paper's filter roots reach {glue:text}`pflt_lo:.2f` 1/s (mode
# {glue:text}`pflt_lo_mode`), ours only {glue:text}`flt_lo:.1f` 1/s, which suggests its noise
# was somewhat larger than ours.
#
# ### LQG on the full model (Eqs. 14-19)
#
# With $e = x - \hat x$ (Eq. 16) and $u = -F\hat x$ (Eq. 12), the loop is
# $\dot{\bar x} = \bar A\bar x$ (Eq. 14) with
#
# $$
# \bar A = \begin{bmatrix} A - BF & BF\\ 0 & A - KC\end{bmatrix} \quad (15), \qquad
# \bar Q = \begin{bmatrix} Q + F^TRF & -F^TRF\\ -F^TRF & F^TRF\end{bmatrix} \quad (19);
# $$
#
# its roots are those of the regulator and of the filter (separation), and its index from
# $\bar x_0 = [x_0; x_0]$ (the estimate starts at zero) is $\bar x_0^T\bar P\bar x_0$ (Eq. 17)
# with $\bar A^T\bar P + \bar P\bar A + \bar Q = 0$ (Eq. 18). This is the design Table 4 calls
# "LQG full design" and Table 5 "LQG (full model)": the filter designed on the unreduced model.
#
# ### LQG on the reduced model, connected to the structure (Eqs. 20-24)
#
# The hardware design uses the reduced model of chapter 1 (translations at grid points 1, 3, 5,
# 7, 9 and the crosspiece, six modes, Eqs. 6-8): $F_R$ and $K_R$ are computed from $A_R$, $B_R$,
# $C_R$ with the same $Q = I$, $R = 0.22\,I$, alpha and noise. Connected to the full
# structure, with $x_E^T = [x^T, \hat x_R^T]$,
#
# $$
# A_E = \begin{bmatrix} A & -BF_R\\ K_RC & A_R - K_RC_R - B_RF_R\end{bmatrix} \quad (21), \qquad
# Q_E = \begin{bmatrix} Q & 0\\ 0 & F_R^TRF_R\end{bmatrix} \quad (24),
# $$
#
# and the index from $x_{E0} = [x_0; 0]$ is $x_{E0}^TP_Ex_{E0}$ (Eqs. 22-23). The five-sensor
# variant adds velocity sensors at grid points 1 and 3 to the filter (same $F_R$, alpha and
# noise). On the reduced plant itself, $A_E$ has exactly the regulator and filter roots of the
# design (the test suite checks this); on the full plant it does not, because the controller's
# model misses modes 7-19 while its sensors and actuators still see them.
#
# ### Which root belongs to which mode
#
# A closed loop has {glue:text}`n_plant` plant roots plus {glue:text}`n_ctrl` controller roots
# (or {glue:text}`n_plant` filter roots), and the
# tables speak of "the root of mode $j$". Sorting by frequency fails where roots move and
# cross. {func}`ssclib.core.tracking.track_modes` assigns roots by eigenvector content instead: for each
# closed-loop eigenvector it takes the plant part $(\dot q, q)$, projects it on the open-loop
# mass-normalized modes ($\eta = \Phi^T m q$), measures the share of each mode in its
# kinetic-plus-strain energy, weights that share by the fraction of the eigenvector that lies in
# the plant (so that controller roots, which hardly move the structure, score low), and solves
# the assignment problem so that every mode gets exactly one root. The smallest modal content of
# an assigned root tells how clear the association is:

# %%
# NBVAL_CHECK_OUTPUT
for d in ssclib.study.LQ_DESIGNS:
    loop = study.lq.loop(d)
    print(f"{d:13s} states {loop.A_cl.shape[0]:3d}, smallest modal content of an assigned root "
          f"{loop.tracking.min_content:.2f}")

# %% [markdown]
# ## Closed-loop damping: Table 2
#
# Damping ratios of modes 1-6 (the paper's model, with no damping in modes 7-19):

# %%
# NBVAL_CHECK_OUTPUT
t2 = study.lq.table2()
side_by_side(t2[t2.design != "LQR (rule r)"], "design")

# %%
# NBVAL_CHECK_OUTPUT
e2 = t2.dropna(subset=["paper"]).assign(err=lambda x: x["error %"].abs()).groupby("design", sort=False)["err"]
print(e2.agg(["max", "median"]).round(2).rename(columns={"max": "largest |error| %", "median": "median |error| %"}))
glue("t2_lqr_max", float(t2.loc[t2.design == "LQR", "error %"].abs().max()), display=False)
glue("t2_lqg_max", float(t2.loc[t2.design.isin(["LQG", "LQG 5-sensor"]), "error %"].abs().max()), display=False)
pub2 = t2.dropna(subset=["paper"])
print(f"model below paper in {(pub2.model < pub2.paper).sum()} of {len(pub2)} entries; "
      f"largest |error| in mode {pub2.loc[pub2['error %'].abs().idxmax(), 'mode']}")
glue("t2_worst_mode", int(pub2.loc[pub2["error %"].abs().idxmax(), "mode"]), display=False)
glue("t2_err_lo", float(pub2["error %"].abs().min()), display=False)
glue("t2_err_hi", float(pub2["error %"].abs().max()), display=False)

# damping lost by the reduced LQG against the LQR, and changed by the five-sensor filter (%)
z2 = t2.pivot(index="mode", columns="design", values="model")
z2p = t2.pivot(index="mode", columns="design", values="paper")
loss, loss_p = 100 * (1 - z2["LQG"] / z2["LQR"]), 100 * (1 - z2p["LQG"] / z2p["LQR"])
five, five_p = 100 * (z2["LQG 5-sensor"] / z2["LQG"] - 1).abs(), 100 * (z2p["LQG 5-sensor"] / z2p["LQG"] - 1).abs()
up = 100 * (z2["LQR (rule r)"] / z2["LQR"] - 1)
print(f"LQG loss against LQR: largest in mode {loss.idxmax()}: {loss.max():.1f} % (paper {loss_p[loss.idxmax()]:.1f} %, "
      f"largest in mode {loss_p.idxmax()})")
print(f"5-sensor against 3-sensor LQG: at most {five.max():.2f} % (paper {five_p.max():.2f} %)")
print(f"rule r against 0.22: LQR damping up by {up.min():.1f} to {up.max():.1f} %")
glue("loss_mode", int(loss.idxmax()), display=False)
glue("loss_model", float(loss.max()), display=False)
glue("loss_paper", float(loss_p[loss.idxmax()]), display=False)
glue("five_model", float(five.max()), display=False)
glue("five_paper", float(five_p.max()), display=False)
glue("up_lo", float(up.min()), display=False)
glue("up_hi", float(up.max()), display=False)

# %% [markdown]
# The LQR damping agrees within {glue:text}`t2_lqr_max:.1f` %, both reduced LQG designs within
# {glue:text}`t2_lqg_max:.1f` %. Every model value is *below* the paper's (by
# {glue:text}`t2_err_lo:.1f` % to {glue:text}`t2_err_hi:.1f` %, most in mode
# {glue:text}`t2_worst_mode`): with the same $R$ our structure takes less damping from the same
# control weight (which is also why the 3 % rule gives a smaller $r$). The paper's observations
# hold in the model: the reduced-model LQG loses damping against the LQR, most in mode
# {glue:text}`loss_mode` ({glue:text}`loss_model:.1f` % in the model,
# {glue:text}`loss_paper:.1f` % in the paper, which says "up to 20% (mode 2)"), and the
# five-sensor filter changes the damping of modes 1-6 by at most {glue:text}`five_model:.1f` %
# (paper {glue:text}`five_paper:.1f` %), so that the loss is due to the model reduction rather
# than the estimator.
#
# With the rule's $r$ instead of 0.22 the LQR damping of every mode moves up, by
# {glue:text}`up_lo:.1f` % to {glue:text}`up_hi:.1f` %:

# %%
# NBVAL_CHECK_OUTPUT
cmp = z2[["LQR", "LQR (rule r)"]].assign(**{"paper LQR": z2p["LQR"]})
cmp.round(4)

# %% [markdown]
# ## Roots and spillover: Table 4
#
# Open-loop roots, the full-order regulator ($A - BF$) and filter ($A - KC$) roots, and the
# roots of the reduced-model LQG on the full structure with three and five sensors (all in 1/s,
# paper's zero damping in modes 7-19):

# %%
# NBVAL_CHECK_OUTPUT
t4 = study.lq.table4()
with pd.option_context("display.float_format", "{:.4g}".format):
    display(t4.pivot(index="mode", columns="column", values="model")[list(dict.fromkeys(t4.column))].round(4) + 0.0)

# %% [markdown]
# The paper's values beside ours, column by column (model minus paper):

# %%
# NBVAL_CHECK_OUTPUT
with pd.option_context("display.float_format", "{:.4g}".format):
    display(side_by_side(t4[t4.column.isin(["LQG full regulator RP", "LQG RP", "LQG 5-sensor RP"])], "column", 4))


# %%
# NBVAL_CHECK_OUTPUT
def errs(column, modes):
    rows = t4[(t4.column == column) & t4["mode"].isin(modes)]
    e = rows["error %"].abs()
    return e.max(), e.median()

for column in ("LQG full regulator RP", "LQG full filter RP", "LQG RP", "LQG 5-sensor RP"):
    (a, b), (c, d_) = errs(column, range(1, 7)), errs(column, range(7, 20))
    print(f"{column:22s} modes 1-6: max {a:5.1f} %, median {b:4.1f} %;  modes 7-19: max {c:7.1f} %, median {d_:5.1f} %")
glue("t4_reg6", float(errs("LQG full regulator RP", range(1, 7))[0]), display=False)
glue("t4_reg19", float(errs("LQG full regulator RP", range(7, 20))[0]), display=False)
glue("t4_reg19med", float(errs("LQG full regulator RP", range(7, 20))[1]), display=False)
glue("t4_flt", float(errs("LQG full filter RP", range(1, 20))[0]), display=False)
reg_hi = t4[(t4.column == "LQG full regulator RP") & (t4["mode"] > 6)]["model"]
glue("reg_hi_lo", float(reg_hi.min()), display=False)
glue("reg_hi_hi", float(reg_hi.max()), display=False)

# %%
# NBVAL_CHECK_OUTPUT
clear = 0.05  # 1/s: a real part above this counts as "clearly" unstable in the text below
lqg_cols = {"LQG": "LQG RP", "LQG 5-sensor": "LQG 5-sensor RP"}
rp = {}  # real parts of the reduced LQG roots per mode, 1/s: (design, 'model' or 'paper')
for d, col in lqg_cols.items():
    loop = study.lq.loop(d)
    rp[d, "model"], rp[d, "paper"] = pd.Series(loop.roots.real, index=pub4.index), pub4[col]
    published = tuple(int(k) for k in pub4.index[pub4[col] > 0])
    print(f"{d:13s} unstable modes: model {loop.unstable_modes}, paper {published}; "
          f"largest real part {loop.max_real_part:.3f} 1/s (paper {pub4[col].max():.3f})")
print("paper text: modes", paper.value("LQG spillover modes"))
clearly = sorted(set.intersection(*(set(r.index[r > clear]) for r in rp.values())))
others = max(r.drop(clearly).max() for r in rp.values())
small = max(r.loc[11:].abs().max() for r in rp.values())
print(f"real part > {clear} 1/s in model and paper, both designs: modes {clearly}; "
      f"largest other real part {others:.3f} 1/s; largest |real part| of modes 11-19 {small:.3f} 1/s")
glue("clear", clear, display=False)
glue("clearly", mode_numbers_text(clearly), display=False)
glue("others", float(others), display=False)
glue("others3", float(rp["LQG", "model"].drop(clearly).max()), display=False)
glue("small", float(small), display=False)
glue("unstable", mode_numbers_text(study.lq.loop("LQG").unstable_modes), display=False)
glue("unstable_paper", mode_numbers_text(paper.value("LQG spillover modes")), display=False)

# %% [markdown]
# The regulator roots of modes 1-6 agree within {glue:text}`t4_reg6:.1f` %; those of the
# unmodelled modes 7-19 with a median error of {glue:text}`t4_reg19med:.0f` % and at most
# {glue:text}`t4_reg19:.0f` %. A regulator root of a high mode is set by its mass-normalized
# shape at the three actuators, which the reconstruction fitted only through frequencies: the
# reconstruction is close to the paper's structure, not identical to it. The filter roots agree
# within {glue:text}`t4_flt:.0f` % (the paper's noise matrices were not exactly ours, see above).
#
# The reduced-model LQG shows what the paper reports. In modes 1-6 it is close to the
# full-order regulator (the controller's model is exact there). In modes 7-19 the real parts
# collapse from the regulator's {glue:text}`reg_hi_hi:.2f` to {glue:text}`reg_hi_lo:.2f` 1/s,
# most of them to within a few thousandths of a 1/s of the axis, and some cross into the right
# half plane. Whether a
# given mode lands just left or just right of the axis depends on real parts of at most
# {glue:text}`small:.3f` 1/s in magnitude (modes 11-19, model and paper), which a small change
# in the high modes' shapes at the sensors can flip. Only modes {glue:text}`clearly` have a real
# part above {glue:text}`clear:g` 1/s in both models and with both sensor sets; no other root of
# the reduced LQG, in either model, exceeds {glue:text}`others:.3f` 1/s.

# %% [markdown]
# The figure shows the spillover: open-loop roots (on the axis, undamped above mode 6), the
# full-state LQR roots, and the reduced LQG roots on the full structure. The real axis is
# logarithmic on both sides of a narrow linear band around zero (its width is given in the axis
# label), so that roots a thousandth of a 1/s from the axis are visible; the shaded half plane
# is unstable.

# %%
ol = study.lq.open_loop().roots / TIME_UNIT_CS
fig, ax = plt.subplots(figsize=(8, 5.5))
plots.plot_s_plane_spillover({
    "open loop": (ol, {"marker": "x", "color": "0.4"}),
    "LQR (full state)": (study.lq.loop("LQR").roots, {"marker": "o", "mfc": "none", "color": "tab:blue"}),
    "reduced LQG, 3 sensors": (study.lq.loop("LQG").roots, {"marker": "s", "color": "tab:red", "ms": 5}),
    "reduced LQG, 5 sensors": (study.lq.loop("LQG 5-sensor").roots, {"marker": "^", "color": "tab:orange", "ms": 5}),
}, ax=ax, linthresh=1e-2, title="Roots of the 19 structural modes (paper's zero damping in modes 7-19)")
ax.axhline(0.5 * (ol.imag[5] + ol.imag[6]), color="0.6", ls=":", lw=1)
ax.annotate("modelled modes 1-6 below, unmodelled 7-19 above", (-10, 0.5 * (ol.imag[5] + ol.imag[6])),
            xytext=(0, 4), textcoords="offset points", fontsize=8, color="0.4")
plt.show()

# %% [markdown]
# ## How much damping do the unmodelled modes need?
#
# The paper explains why its predicted instabilities did not occur in the laboratory: the real
# structure has damping in modes 7-19, the model had none. How much is enough? The controller
# stays the one designed on the reduced model: its model contains modes 1-6 with their measured
# damping only, so no damping of the higher modes changes $F_R$ or $K_R$. Only the plant
# changes. `study.lq.stabilizing_higher_mode_damping` bisects on a uniform damping
# ratio of modes 7-19 for the largest real part of all eigenvalues of $A_E$:

# %%
# NBVAL_CHECK_OUTPUT
z3 = study.lq.stabilizing_higher_mode_damping("LQG")
z5 = study.lq.stabilizing_higher_mode_damping("LQG 5-sensor")
print(f"smallest higher-mode damping that stabilizes the 3-sensor LQG: {z3:.5f}")
print(f"                                   and the 5-sensor LQG: {z5:.5f}")
print(f"the paper's Table 3 value: {study.scenario.higher_mode_damping_table3}")
glue("z3", float(z3), display=False)
glue("z5", float(z5), display=False)
zeta_meas = lab_damping_ratios()[:study.scenario.n_modelled]
print(f"measured damping of modes 1-6: {zeta_meas.min():.4f} (mode {zeta_meas.argmin() + 1}) to {zeta_meas.max():.4f}")
glue("zmeas_lo", float(zeta_meas.min()), display=False)
glue("zmeas_lo_mode", int(zeta_meas.argmin() + 1), display=False)
glue("zmeas_hi", float(zeta_meas.max()), display=False)
glue("n_above", int((zeta_meas > z3).sum()), display=False)
# the most unstable mode of the 3-sensor LQG, and what the paper's 0.001 does to it
z_t3 = study.scenario.higher_mode_damping_table3
k = int(rp["LQG", "model"].idxmax())
omega_k = m0.modes.omega[k - 1]
rp_k = study.lq.loop("LQG", z_t3).roots.real[k - 1]
print(f"mode {k}: real part {rp['LQG', 'model'][k]:.3f} 1/s (paper {pub4.loc[k, 'LQG RP']:.2f}); "
      f"omega = {omega_k:.1f} rad/s; with zeta = {z_t3:g}: {rp_k:.3f} 1/s")
glue("k_worst", k, display=False)
glue("rp_k", float(rp["LQG", "model"][k]), display=False)
glue("rp_k_paper", float(pub4.loc[k, "LQG RP"]), display=False)
glue("omega_k", float(omega_k), display=False)
glue("shift_k", float(z_t3 * omega_k), display=False)
glue("rp_k_t3", float(rp_k), display=False)

# %% [markdown]
# A damping ratio of {glue:text}`z3:.5f` in every unmodelled mode stabilizes the three-sensor
# loop, {glue:text}`z5:.5f` the five-sensor loop. Both are small: the measured damping of modes
# 1-6 of the same structure lies between {glue:text}`zmeas_lo:.4f` (mode
# {glue:text}`zmeas_lo_mode`) and {glue:text}`zmeas_hi:.4f`, and the paper calls its 0.001 "a
# low estimate of the actual levels of open-loop damping present in the test structure".
# {glue:text}`n_above` of the six measured modes are damped more than the three-sensor loop
# needs: higher modes damped like the lower ones suffice, which is consistent with the
# laboratory observation.
# In our model the paper's 0.001 is, however, not quite enough for the three-sensor loop: its
# mode {glue:text}`k_worst` is more unstable than the paper's (+{glue:text}`rp_k:.2f` against
# +{glue:text}`rp_k_paper:.2f` 1/s at zero damping), and a damping ratio $\zeta$ moves a root
# of frequency $\omega$ left by about $\zeta\omega$, here 0.001 $\times$
# {glue:text}`omega_k:.0f` rad/s = {glue:text}`shift_k:.2f` 1/s: the loop keeps a root at
# +{glue:text}`rp_k_t3:.3f` 1/s.
#
# ## Performance indices: Table 3
#
# Indices from the first six mode shapes, each with a maximum deflection of 1 in.
# ($x_0^T = [0, \phi_i^T]$), with $Q = I$, $R = 0.22\,I$ in cs: Eq. (10) for the LQR, Eqs.
# (22)-(24) for the reduced LQG. The index of an unstable loop is infinite;
# {func}`ssclib.control.performance.quadratic_index` checks stability first and raises
# {class}`ssclib.control.performance.UnstableLoopError` instead of returning the meaningless number a
# Lyapunov solver produces. With the paper's zero damping in modes 7-19:

# %%
# NBVAL_CHECK_OUTPUT
try:
    study.lq.index("LQG", 0.0)
except UnstableLoopError as exc:
    print(str(exc)[:160] + " ...")
z_lqg3 = study.lq.table3_lqg_damping()
J5s = [study.lq.index("LQG 5-sensor", z) for z in (z_t3, z_lqg3)]
print(f"Table 3 extra LQG: higher-mode damping {z_lqg3:g}; the 5-sensor LQG indices change by "
      f"{100 * np.abs(J5s[1] / J5s[0] - 1).max():.3f} % between {z_t3:g} and {z_lqg3:g}")
glue("z_lqg3", float(z_lqg3), display=False)
glue("j_change", float(100 * np.abs(J5s[1] / J5s[0] - 1).max()), display=False)

# %% [markdown]
# The paper therefore added $\zeta = 0.001$ to modes 7-19 for Table 3, and so does the model
# column here. Since that is not enough for our three-sensor LQG (see above), its `model`
# entries are empty, and an extra design `LQG (higher modes ...)` with damping
# {glue:text}`z_lqg3:g` in modes 7-19 (the smallest multiple of the paper's 0.001 that
# stabilizes our loop,
# {meth}`ssclib.study.lq.LQDesigns.table3_lqg_damping`) takes its place; it is not the paper's variant, so
# its `paper` column is blank. Once a loop is stable, the indices hardly depend on the
# higher-mode damping (mode-shape initial conditions barely excite modes 7-19): those of the
# five-sensor LQG change by {glue:text}`j_change:.1g` % between the two dampings.

# %%
# NBVAL_CHECK_OUTPUT
t3 = study.lq.table3()
show3 = t3.copy()
show3.loc[show3.design.str.startswith("LQG (higher"), "paper"] = t3.loc[t3.design == "LQG", "paper"].to_numpy()
side_by_side(show3[show3.design != "LQG"], "design", 1)

# %% [markdown]
# (The `paper` column beside the extra LQG design is the paper's LQG column, shown for
# reading: the paper's loop had 0.001.)

# %%
# NBVAL_CHECK_OUTPUT
for d in ("LQR", "LQG 5-sensor"):
    e = t3.loc[t3.design == d, "error %"].abs()
    print(f"{d:13s} largest |error| {e.max():5.1f} %, median {e.median():4.1f} %")
lq = show3[show3.design.str.startswith("LQG (higher")]
e = (100 * (lq.model / lq.paper - 1)).abs()
print(f"LQG ({z_lqg3:g})   largest |error| {e.max():5.1f} %, median {e.median():4.1f} % "
      f"(against the paper's LQG at {z_t3:g})")
e3 = t3.loc[t3.design == "LQR"].set_index("mode")["error %"]
glue("t3_lqr_max", float(e3.abs().max()), display=False)
glue("t3_lqr_med", float(e3.abs().median()), display=False)
top = e3.abs().sort_values(ascending=False).index[:2]
glue("t3_top1", int(top[0]), display=False)
glue("t3_top1_err", float(e3[top[0]]), display=False)
glue("t3_top2", int(top[1]), display=False)
glue("t3_top2_err", float(e3[top[1]]), display=False)
# five against three sensors: the extra LQG design stands in for the model's 3-sensor LQG
J3 = show3.pivot(index="mode", columns="design", values=["model", "paper"])
lqg3 = f"LQG (higher modes {z_lqg3:g})"
d53 = 100 * (J3["model", "LQG 5-sensor"] / J3["model", lqg3] - 1)
d53p = 100 * (J3["paper", "LQG 5-sensor"] / J3["paper", lqg3] - 1)
print("5-sensor against 3-sensor LQG, %: model", d53.round(0).tolist(), "paper", d53p.round(0).tolist())
for i in (5, 6):
    glue(f"d53_{i}", float(d53[i]), display=False)
    glue(f"d53p_{i}", float(d53p[i]), display=False)
# the observer's cost: the model's stable LQG (extra design) and the paper's LQG against the LQR
obs_m = 100 * (J3["model", lqg3] / J3["model", "LQR"] - 1)
obs_p = 100 * (J3["paper", "LQG"] / J3["paper", "LQR"] - 1)
print("LQG against LQR, %: model", obs_m.round(0).tolist(), "paper", obs_p.round(0).tolist())
glue("obs_m1", float(obs_m[1]), display=False)
glue("obs_p1", float(obs_p[1]), display=False)
glue("obs_m_lo", float(obs_m.loc[2:6].min()), display=False)
glue("obs_m_hi", float(obs_m.loc[2:6].max()), display=False)
glue("obs_p_lo", float(obs_p.loc[2:6].min()), display=False)
glue("obs_p_hi", float(obs_p.loc[2:6].max()), display=False)

# %% [markdown]
# The LQR indices agree with a median error of {glue:text}`t3_lqr_med:.1f` %; the largest
# errors are {glue:text}`t3_top1_err:+.0f` % in mode {glue:text}`t3_top1` and
# {glue:text}`t3_top2_err:+.0f` % in mode {glue:text}`t3_top2`. Mode
# {glue:text}`t2_worst_mode` is also the mode whose LQR damping our model underestimates most
# (Table 2): a less damped mode decays more slowly and accumulates more of the integral. The
# pattern between the columns is the paper's. The observer's cost (LQG against LQR) follows the
# paper's mode by mode: largest in mode 1 (model {glue:text}`obs_m1:+.0f` %, paper
# {glue:text}`obs_p1:+.0f` %), {glue:text}`obs_m_lo:.0f` to {glue:text}`obs_m_hi:.0f` % in modes
# 2-6 (paper {glue:text}`obs_p_lo:.0f` to {glue:text}`obs_p_hi:.0f` %); and the five-sensor
# filter makes mode 5 clearly worse than the
# three-sensor LQG (model {glue:text}`d53_5:+.0f` %, paper {glue:text}`d53p_5:+.0f` %) and
# mode 6 better (model {glue:text}`d53_6:+.0f` %, paper {glue:text}`d53p_6:+.0f` %).
#
# ## The energy-based weight: Table 5
#
# The paper repeats the comparison with $Q = \begin{bmatrix}0 & 0\\ 0 & k\end{bmatrix}$
# (Eq. 36), for which $x^TQx$ is twice the strain energy ({func}`ssclib.control.performance.strain_energy_weight`).
# The reduced-model design needs a reduced stiffness. Eq. (7) gives only $m_R^{-1}k_R$; with
# mass-normalized modes the reduced mass is $m_R = \Phi_R^{-T}\Phi_R^{-1}$ (so that
# $\Phi_R^Tm_R\Phi_R = I$), hence
#
# $$
# k_R = \Phi_R^{-T}\,\mathrm{diag}(\omega_i^2)\,\Phi_R^{-1}, \qquad \Phi_R^T k_R \Phi_R = \mathrm{diag}(\omega_i^2)
# $$
#
# (`ssclib.core.reduced_stiffness`): the reduced model stores the strain energy of the
# six modes exactly. The index of every column is evaluated with the full $k$.
#
# The paper does not say which control weight it used with this $Q$. Two readings: the same
# $R = 0.22\,I$, or $R = rI$ re-selected by the same 3 % rule. Nor does it say which higher-mode
# damping Table 5 used; we try 0 and 0.001.

# %%
# NBVAL_CHECK_OUTPUT
r_e = study.lq.control_weight_rule("energy")
print(f"r by the 3 % rule with the energy weight: {r_e.r:.3f}")
t5_pub = paper.table(5, wide=True)
rows = {}
for label, r in ((f"R = {study.scenario.lq_r:g} I", None), (f"R = {r_e.r:.3f} I (rule)", "rule")):
    for z in (0.0, study.scenario.higher_mode_damping_table3):
        J = study.lq.index("LQR", z, "energy", r)
        rows[(label, z)] = 100 * (J / t5_pub["LQR"].to_numpy() - 1)
err5 = pd.DataFrame(rows, index=pd.RangeIndex(1, 7, name="mode"))
print("LQR index, error % against Table 5:")
print(err5.round(1).to_string())
glue("r_energy", float(r_e.r), display=False)
glue("r_energy_mode", int(np.argmin(r_e.zeta) + 1), display=False)
ratio022 = 1 + err5[f"R = {study.scenario.lq_r:g} I"] / 100  # model / paper, LQR, R = 0.22 I
glue("ratio022_lo", float(ratio022.min().min()), display=False)
glue("ratio022_hi", float(ratio022.max().max()), display=False)
dz = (err5.xs(0.0, axis=1, level=1) - err5.xs(study.scenario.higher_mode_damping_table3, axis=1, level=1)).abs()
glue("dz5", float(dz.max().max()), display=False)

# %% [markdown]
# With $R = 0.22\,I$ the LQR indices are only {glue:text}`ratio022_lo:.2f` to
# {glue:text}`ratio022_hi:.2f` times the paper's: that reading does not reproduce. With $r$
# re-selected by the rule ({glue:text}`r_energy:.2f`, decided by mode
# {glue:text}`r_energy_mode`) the LQR column is reproduced, and the higher-mode damping changes
# its error by at most {glue:text}`dz5:.1g` percentage points. The model column of Table 5 is
# therefore computed with the rule's $r$ and, for the LQG columns, the paper's index variant
# $\zeta = 0.001$ in modes 7-19; the $R = 0.22\,I$ reading is kept as extra designs.

# %%
# NBVAL_CHECK_OUTPUT
t5 = study.lq.table5()
side_by_side(t5[t5.design.isin(["LQR", "LQG full model", "LQG"])], "design", 1)

# %%
# NBVAL_CHECK_OUTPUT
J5 = t5.pivot(index="mode", columns="design", values="model")
e5 = t5.loc[t5.design == "LQR", "error %"].abs()
print(f"LQR: largest |error| {e5.max():.1f} % (mode {int(t5.loc[e5.idxmax(), 'mode'])}), median {e5.median():.1f} %")
loss = 100 * (J5["LQG full model"] / J5["LQR"] - 1)
print(f"full-model LQG against LQR: loss {loss.min():.1f} to {loss.max():.1f} % (paper: less than 5 %)")
print(f"reduced LQG against LQR, mode 6: {J5.loc[6, 'LQG'] / J5.loc[6, 'LQR']:.2f} times "
      f"(paper: {t5_pub.loc[6, 'LQG'] / t5_pub.loc[6, 'LQR']:.2f})")
glue("t5_lqr_med", float(e5.median()), display=False)
glue("t5_lqr_max", float(e5.max()), display=False)
glue("t5_loss_max", float(loss.max()), display=False)
glue("t5_ratio6", float(J5.loc[6, "LQG"] / J5.loc[6, "LQR"]), display=False)
glue("t5_worst_mode", int(t5.loc[e5.idxmax(), "mode"]), display=False)
det_p = t5_pub["LQG"] / t5_pub["LQR"]  # the paper's reduced LQG against its LQR
glue("det_p_lo", float(100 * (det_p.loc[3:5].min() - 1)), display=False)
glue("det_p_hi", float(100 * (det_p.loc[3:5].max() - 1)), display=False)
glue("det_p_6", float(det_p[6]), display=False)
glue("red_full", float(100 * (J5["LQG"] / J5["LQG full model"] - 1).abs().max()), display=False)
u022 = {z: study.lq.loop("LQG", z, "energy").unstable_modes for z in (0.0, study.scenario.table5_higher_modes)}
print(f"R = {study.scenario.lq_r:g} I reading, reduced LQG unstable modes by higher-mode damping:", u022)
glue("u022_0", mode_numbers_text(u022[0.0]), display=False)
glue("u022_t5", mode_numbers_text(u022[study.scenario.table5_higher_modes]), display=False)

# %% [markdown]
# Two of the paper's three statements about Table 5 are reproduced. The LQR column agrees with
# a median error of {glue:text}`t5_lqr_med:.0f` % (largest {glue:text}`t5_lqr_max:.0f` %, in
# mode {glue:text}`t5_worst_mode`; compare Table 2), and the full-model LQG loses
# at most {glue:text}`t5_loss_max:.1f` % against the LQR: the observer itself costs little.
#
# The third is **not** reproduced. In the paper the reduced-model LQG deteriorates strongly
# against its LQR (by {glue:text}`det_p_lo:.0f` % to {glue:text}`det_p_hi:.0f` % in modes 3-5
# and by a factor of {glue:text}`det_p_6:.1f` in mode 6); in our model it stays within
# {glue:text}`red_full:.1f` % of the full-model LQG (mode 6: {glue:text}`t5_ratio6:.2f` times
# the LQR). With the rule's $r$ the energy design is a gentle one (3 % damping in mode
# {glue:text}`r_energy_mode`, as with $Q = I$):
# our reduced controller then barely excites the unmodelled modes, and all of them stay stable
# even without damping. The paper's text points to a stronger energy design ("higher damping
# ratios ... and spillover values about four times as large as the LQG design with $Q = I$"),
# which fits the $R = 0.22\,I$ reading; but that reading gives LQR indices of only
# {glue:text}`ratio022_lo:.2f` to {glue:text}`ratio022_hi:.2f` times the paper's in our model
# (above),
# and its reduced LQG is unstable with higher-mode damping 0 (modes {glue:text}`u022_0`) and
# 0.001 (mode {glue:text}`u022_t5`), so it has no finite index to compare.
#
# The reduced design leaves two more choices open: the reduced stiffness in $Q_R$ and the
# control weight. Besides the modal $k_R$ above, $Q_R$ can use the partition $k_{rr}$ of $k$ at
# the six retained DOF, or its Guyan condensation $k_{rr} - k_{ro}k_{oo}^{-1}k_{or}$
# ({func}`ssclib.core.reduction.retained_stiffness`), or stay $Q_R = I$; each with $R = 0.22\,I$ or the
# rule's $r$ (the same $R$ in the LQR, the reduced design and the indices).
# {meth}`ssclib.study.lq_table5.LQTable5.table5_readings` evaluates these {glue:text}`t5r_n` readings with the
# filter as designed and damping {glue:text}`t5r_z:g` in modes 7-19. Its spillover column is the
# largest real part of the roots of modes 7-19, divided by that of the $Q = I$ design of
# Tables 2-4 ({glue:text}`t5r_ref:.3f` 1/s: mode {glue:text}`t5r_ref_modes` is unstable with this
# damping), so a negative ratio means all unmodelled modes are stable.

# %%
# NBVAL_CHECK_OUTPUT
readings = study.lq.table5_readings()
print(f"paper, mode 6: LQR {t5_pub.loc[6, 'LQR']:.0f}, LQG {t5_pub.loc[6, 'LQG']:.0f} "
      f"({t5_pub.loc[6, 'LQG'] / t5_pub.loc[6, 'LQR']:.2f} times)")
stable_r = readings[readings.note == ""]
best_r = stable_r.loc[stable_r["LQG/LQR mode 6"].idxmax()]
larger = readings[readings["spillover / Q = I"] > 1 + 1e-9]  # more spillover than Q = I
assert (larger.note != "").all(), "the prose below says these readings are all unstable"
glue("t5r_n", len(readings), display=False)
glue("t5r_z", float(study.scenario.table5_higher_modes), display=False)
ref_loop = study.lq.loop("LQG", study.scenario.table5_higher_modes)
glue("t5r_ref", float(ref_loop.roots.real[study.scenario.n_modelled:].max()), display=False)
glue("t5r_ref_modes", mode_numbers_text(ref_loop.unstable_modes), display=False)
glue("t5r_n_stable", len(stable_r), display=False)
glue("t5r_best", float(best_r["LQG/LQR mode 6"]), display=False)
glue("t5r_best_qr", str(best_r["Q_R"]), display=False)
glue("t5r_best_r", str(best_r["R"]), display=False)
glue("t5r_n_larger", len(larger), display=False)
glue("t5r_larger_lo", float(larger["spillover / Q = I"].min()), display=False)
glue("t5r_larger_hi", float(larger["spillover / Q = I"].max()), display=False)
readings.set_index(["Q_R", "R"]).round(3)

# %% [markdown]
# Only {glue:text}`t5r_n_stable` of the {glue:text}`t5r_n` readings give a stable reduced LQG,
# and none of them deteriorates mode 6 by more than a factor {glue:text}`t5r_best:.2f` against
# its LQR (reading $Q_R$ = {glue:text}`t5r_best_qr`, $R$ = {glue:text}`t5r_best_r`; paper
# {glue:text}`det_p_6:.1f`). The {glue:text}`t5r_n_larger` readings with more spillover than
# the $Q = I$ design, as the paper describes ({glue:text}`t5r_larger_lo:.1f` to
# {glue:text}`t5r_larger_hi:.0f` times its largest real part), are all unstable and have no
# finite index. So no reading of the text
# reproduces both the LQR column and the reduced-LQG column of Table 5 in one model; the
# structure was not adjusted to force one (it is fixed by chapter 1's fit).
#
# ### How large a loss can the reduced LQG show?
#
# Between the two readings of $R$ lies a whole family: the reduced energy LQG (modal $k_R$) is
# unstable at $r$ = 0.22 and stable at the rule's $r$, so at some $r$ in between an unmodelled
# mode crosses into the right half-plane. Near that boundary the mode is barely damped, and an
# initial condition that excites it, even slightly, has a large index. With damping
# {glue:text}`t5r_z:g` in modes 7-19 as in the readings above, and for stability margins
# (largest real part of modes 7-19 equal to minus the margin) from {glue:text}`t5m_mhi:.0e` down
# to {glue:text}`t5m_mlo:.0e` 1/s,
# {meth}`ssclib.study.lq_table5.LQTable5.table5_margin_sweep` finds the $r$, the LQR column's error against
# the paper, and the reduced-LQG to LQR ratio per initial condition:

# %%
# NBVAL_CHECK_OUTPUT
sweep = study.lq.table5_margin_sweep()
ratio_cols = [f"LQG/LQR mode {i + 1}" for i in range(6)]
big6 = sweep[sweep["LQG/LQR mode 6"] >= 3.0]
glue("t5m_rb", sweep.attrs["r_boundary"], display=False)
glue("t5m_mode", mode_numbers_text(sorted(set(sweep["least stable mode"]))), display=False)
glue("t5m_margin3", float(sweep.loc[sweep["LQG/LQR mode 6"] < 3.0, "margin 1/s"].min()), display=False)
glue("t5m_margin_big", float(big6.iloc[0]["margin 1/s"]), display=False)
last = sweep.iloc[-1]
glue("t5m_excited", mode_numbers_text([i + 1 for i, c in enumerate(ratio_cols) if last[c] >= 3.0]), display=False)
glue("t5m_m5", float(big6.iloc[0]["LQG/LQR mode 5"]), display=False)
glue("t5m_m6", float(big6.iloc[0]["LQG/LQR mode 6"]), display=False)
glue("t5m_lqr", float(sweep["LQR median error %"].min()), display=False)
glue("t5m_mhi", float(sweep["margin 1/s"].max()), display=False)
glue("t5m_mlo", float(sweep["margin 1/s"].min()), display=False)
flat = sweep[sweep[ratio_cols].max(axis=1) < 1.25]  # no marked loss yet
glue("t5m_flat_margin", float(flat["margin 1/s"].min()), display=False)
glue("t5m_flat", float(flat[ratio_cols].to_numpy().max()), display=False)
print(f"stability boundary at r = {sweep.attrs['r_boundary']:.4f}")
show = sweep.copy()
show["margin 1/s"] = show["margin 1/s"].map("{:.0e}".format)
show.round({"r": 4, "LQR median error %": 1, "LQR max error %": 1, **{c: 2 for c in ratio_cols}})

# %% [markdown]
# The boundary is at $r$ = {glue:text}`t5m_rb:.4f`, where mode {glue:text}`t5m_mode` becomes
# unstable. The ratios stay at or below {glue:text}`t5m_flat:.2f` down to a margin of
# {glue:text}`t5m_flat_margin:.0e` 1/s, then grow without bound as the margin shrinks; a
# mode-6 loss of three times the LQR or more needs a margin below {glue:text}`t5m_margin3:.0e` 1/s.
# Even then the pattern is not the paper's: mode 5 loses more than mode 6
# ({glue:text}`t5m_m5:.1f` and {glue:text}`t5m_m6:.1f` times the LQR at a margin of
# {glue:text}`t5m_margin_big:.0e` 1/s; the paper's reduced LQG loses {glue:text}`det_p_lo:.0f` % to
# {glue:text}`det_p_hi:.0f` % in modes 3-5 and a factor {glue:text}`det_p_6:.1f` in mode 6), and
# the LQR column is off by at least {glue:text}`t5m_lqr:.0f` % (median) at every $r$ of this range. In this model a large mode-6
# loss is a sign of an unmodelled mode on the edge of instability that the mode-6 initial
# condition excites (here the initial conditions of modes {glue:text}`t5m_excited` do, at the
# smallest margin); the paper's number is very sensitive to that margin, which depends on
# details of the model (the higher-mode shapes and the damping) that the paper does not give.
#
# ## Summary
#
# * The 3 % rule gives $r$ = {glue:text}`r_rule:.3f` on the reconstructed structure (paper:
#   0.22); the tables use the paper's 0.22.
# * The Kalman filter uses an alpha shift of {glue:text}`alpha_s:.0f` 1/s
#   ($W$ = {glue:text}`kalman_w:g` $I$, $V$ = {glue:text}`kalman_v:g` $I$): filter real parts
#   {glue:text}`flt_lo:.1f` to {glue:text}`flt_hi:.1f` 1/s, the slowest {glue:text}`ratio:.2f`
#   times the fastest regulator root.
# * Table 2: LQR damping within {glue:text}`t2_lqr_max:.1f` %, reduced LQG (3 and 5 sensors)
#   within {glue:text}`t2_lqg_max:.1f` %; Table 4 regulator roots of modes 1-6 within
#   {glue:text}`t4_reg6:.1f` %.
# * Spillover: with no damping in modes 7-19 the reduced LQG destabilizes modes
#   {glue:text}`unstable` (paper: {glue:text}`unstable_paper`); modes {glue:text}`clearly`
#   clearly, the others by less than {glue:text}`others3:.3f` 1/s. A damping ratio of
#   {glue:text}`z3:.5f` in the unmodelled modes, with the same controller, stabilizes the loop.
# * Table 3: LQR indices with a median error of {glue:text}`t3_lqr_med:.1f` % (largest
#   {glue:text}`t3_lqr_max:.0f` %); the paper's 0.001 does not stabilize our three-sensor LQG,
#   {glue:text}`z_lqg3:g` does.
# * Table 5: with $r$ re-selected by the rule the LQR column (median error
#   {glue:text}`t5_lqr_med:.0f` %, largest {glue:text}`t5_lqr_max:.0f` %) and the small loss of
#   the full-model LQG are reproduced; the strong deterioration of the paper's reduced LQG is
#   not: no stable reading of $Q_R$ and $R$ gives more than {glue:text}`t5r_best:.1f` times the
#   LQR index in mode 6 (paper {glue:text}`det_p_6:.1f`). A loss that large needs an
#   unmodelled mode within {glue:text}`t5m_margin3:.0e` 1/s of instability, at a control weight
#   where the LQR column is off by at least {glue:text}`t5m_lqr:.0f` % (median).

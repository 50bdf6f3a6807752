# %% [markdown]
# # Direct rate feedback
#
# The paper's two proposals replace the LQG controller of chapter 2 by a constant matrix: each
# of the three force actuators is driven by the velocities measured at the three colocated
# sensors, $u = -Dy$. With $D$ positive definite this feedback can only remove energy, so it
# cannot destabilize the ideal structure, whatever modes the model leaves out. The matrix is
# found by constrained optimization, once to make the largest actuator force as small as
# possible (MFDRF) and once to minimize the LQ index of chapter 2 over mode-shape initial
# conditions (LQDRF), both with at least 3 % damping in the first six modes.
#
# This chapter solves both problems on the structure of chapter 1 with exact gradients, shows
# the evidence that the optima are real, compares them with Table 1, and evaluates the
# published gains on our model too, so that differences of the model and differences of the
# optimizer can be told apart.

# %%
import time

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from ssclib.notebook import glue, mode_numbers_text, side_by_side

import ssclib
from ssclib import control, plots
from ssclib.control import DRFOptions
from ssclib.control.performance import rate_feedback_index
from ssclib.core import TIME_UNIT_CS
from ssclib.model import paper
from ssclib.study import Study

study = Study()

pd.set_option("display.precision", 4)
pd.set_option("display.width", 160)
models = study.models(0.0)
GRID = [int(p[1:]) for p in ssclib.model.lab.PAIRS]
ENTRIES = [f"d{GRID[i]}{GRID[j]}" for i, j in zip(*np.triu_indices(3))]


def upper(D):
    return np.asarray(D)[np.triu_indices(3)]


print(f"ssclib {ssclib.__version__}")

# %% [markdown]
# ## Formulation
#
# ### Colocated rate feedback and its guarantee (Eqs. 25-26)
#
# Velocity sensors and force actuators sit in pairs at grid points 5, 7 and 9, and only the
# measured velocities are fed back:
#
# $$
# u(t) = -D\,y(t) \tag{25}
# $$
#
# $$
# u_i = -\sum_{j=1}^{n_c} d_{ij}\,\dot q_j, \qquad i = 1,\dots,n_c \tag{26}
# $$
#
# The closed loop is $\tilde A = A - BF_D$ with $F_D = DC$ (Eq. 31). Because the pairs are
# colocated, the feedback force on the structure is $-UDU^T\dot q$, and the energy
# $E = \tfrac12\dot q^Tm\dot q + \tfrac12 q^Tkq$ changes as
# $\dot E = -\dot q^Tc\,\dot q - \dot q^TUDU^T\dot q \le 0$ whenever $D$ is positive definite:
# every mode that moves at a pair is damped, none can be destabilized, however many modes the
# design model leaves out. {func}`ssclib.control.ratefb.closed_loop_matrix` builds $\tilde A$;
# `tests/test_drf.py` checks the guarantee as a property on random structures and random
# positive definite gains, and shows it failing for an indefinite gain. $D$ is in lb-s/in.
# (the unit of Table 1) throughout; the plant's time unit is converted explicitly.
#
# ### MFDRF: the smallest largest force (Eqs. 27-28)
#
# If every sensor velocity is bounded by $\dot q_{\max}$, actuator $i$ needs at most
#
# $$
# f_i = \frac{u_{\max}}{\dot q_{\max}} = \sum_{j=1}^{n_c} |d_{ij}| \tag{27}
# $$
#
# and the design problem is
#
# $$
# \min_{D,\gamma}\ \gamma \quad\text{s.t.}\quad g_j = \zeta_j - \zeta_L \ge 0\ (j = 1..n_m),\quad
# D > 0,\quad \sum_{j} |d_{ij}| \le \gamma\ (i = 1..n_c) \tag{28}
# $$
#
# with $n_m = 6$, $\zeta_L = 0.03$. As in the paper, $|x|$ is replaced near zero by a quartic
# with continuous second derivative ({func}`ssclib.control.ratefb.smooth_abs`). The damping $\zeta_j$ of
# mode $j$ is that of the closed-loop root assigned to open-loop mode $j$ by eigenvector
# content, not by sorting, and its gradient is exact: $d\lambda = v^H\,d\tilde A\,w/(v^Hw)$, with
# $w$ and $v$ the right and left eigenvectors.
#
# ### The quadratic index of a rate feedback loop (Eqs. 29-32)
#
# $$
# J = x_0^T\tilde P x_0 \tag{29}
# $$
#
# $$
# \tilde A^T\tilde P + \tilde P\tilde A + \tilde Q = 0 \tag{30}
# $$
#
# $$
# \tilde A = A - BF_D \tag{31}
# $$
#
# $$
# \tilde Q = Q + F_D^TRF_D \tag{32}
# $$
#
# Its gradient with respect to $D$ costs one more Lyapunov solve per initial condition
# (Levine-Athans; {func}`ssclib.control.performance.rate_feedback_index_and_gradient`).
#
# ### LQDRF: the LQ index over mode-shape initial conditions (Eqs. 33-35)
#
# $$
# J_{\mathrm{LQDRF}} = \max_{x_0}\int_0^\infty \left[q\,x^TQx + u^TRu\right]dt \tag{33a}
# $$
#
# $$
# x_0 = [0^T\ \phi_i^T]^T, \qquad i = 1,\dots,n_f \tag{33b}
# $$
#
# in the smooth bound form
#
# $$
# \min_{q,\beta,D}\ \beta \quad\text{s.t.}\quad J_i(D, q) \le \beta\ (i = 1..n_f),\quad
# \zeta_j - \zeta_L \ge 0\ (j = 1..n_m),\quad D > 0 \tag{34}
# $$
#
# with
#
# $$
# \tilde Q = qQ + F_D^TRF_D \tag{35}
# $$
#
# and $Q = I$, $R = 0.22\,I$ in the design time unit cs, $n_f = 6$, each $\phi_i$ scaled to a
# largest translation of 1 in. Every $J_i = q\,x_0^TP_Qx_0 + J_{R,i}$ grows with $q$
# ($dJ_i/dq = \mathrm{tr}(QX_i) > 0$), so $q$ always goes to the lower end of its range: the
# problem does not determine $q$, its lower bound does. We search $q \ge 10^{-4}$ and report
# where the optimum ends, which reproduces the paper's "the optimum value of q was 0.0001,
# indicating that the system was designed to minimize the control effort".
#
# ### The optimizers
#
# The paper solved Eqs. (28) and (34) with NEWSUMT-A, a sequence of unconstrained
# minimizations of an extended interior penalty function by Newton's method. We use two
# methods, both with exact gradients ({func}`ssclib.control.drf.mfdrf`, {func}`ssclib.control.drf.lqdrf`):
#
# * **SLSQP** (sequential quadratic programming, scipy) from several deterministic starts,
#   polished to a tight tolerance: it finds the exact optimum, a point where the KKT
#   conditions hold with the active constraints.
# * **Interior penalty** (`method="interior-penalty"`, the paper's kind of method): minimize
#   $\phi(z, r) = \beta/\beta_0 - r\sum_j \log g_j(z)$ (with $-\log\det D$ for $D > 0$) by a
#   quasi-Newton method whose first matrix is the Gauss-Newton part of the barrier Hessian,
#   for $r = r_0, 0.1\,r_0, 0.01\,r_0, \dots$, each cycle started from the previous minimizer,
#   every iterate strictly feasible. Settings, fixed before any comparison with the paper
#   ({class}`ssclib.optim.sumt.SUMTOptions` defaults): $r_0 = 0.1/m$ for $m$ constraints (the
#   barrier's bound $m\,r$ on the distance from the optimum starts at 10 % of the objective),
#   reduction factor 0.1, and the SUMT stopping rule: stop when $\beta$ changes by at most
#   $10^{-3}$ relative between two cycles. NEWSUMT-A's own penalty function, the quadratic
#   extended interior penalty ($1/g$ inside, a quadratic below a transition
#   $g_0 = c\sqrt{r}$), is the option `SUMTOptions(penalty="extended")`; the two are compared
#   below. Both follow a path through the interior to the same optimum as $r \to 0$.
#
# The project's `MFDRF` design is the SLSQP optimum (the interior method would reach the same
# point: the MFDRF optimum is a vertex of active constraints). The project's `LQDRF` design is
# the interior-penalty solution, the paper's method; its exact SLSQP optimum is kept as the
# extra design `LQDRF (exact optimum)`. Why this distinction matters for LQDRF, and hardly at
# all for MFDRF, is the main finding of this chapter.

# %%
# NBVAL_CHECK_OUTPUT
print(f"pairs (grid points): {GRID}; zeta_L = {study.scenario.zeta_l}; constrained modes 1-{len(study.drf.modes)}")
print(f"LQDRF: n_f = {study.scenario.lqdrf_n_f}, Q = I, R = {study.scenario.lq_r} I (cs), q in {(study.scenario.lqdrf_q_lower, study.scenario.lqdrf_q_upper)}")
o = study.scenario.lqdrf_sumt
n_con = len(study.drf.modes) + 1 + study.scenario.lqdrf_n_f
print(f"interior penalty: r0 = 0.1/{n_con} = {o.schedule(n_con)[0]:.3g}, factor {o.factor}, "
      f"stop at relative change of beta <= {o.tol:g}")

# %% [markdown]
# ## MFDRF
#
# The starts are the first-order diagonal estimate ({func}`ssclib.control.drfproblem.diagonal_gain_estimate`),
# the same with off-diagonal couplings of all eight sign patterns, then seeded random
# perturbations; every start is screened, the best are polished. The problem has two local
# optima, a nearly diagonal one and a slightly better one with a coupling between grid points
# 7 and 9:

# %%
# NBVAL_CHECK_OUTPUT
mf = study.drf.design("MFDRF")
starts = study.drf.start_summary()
found = np.isclose(starts.gamma, starts.gamma.min(), rtol=1e-4)
optima = []  # group the end points of the starts within the same tolerance as `found`
for g_ in np.sort(starts.gamma.to_numpy()):
    if optima and np.isclose(g_, optima[-1][0], rtol=1e-4):
        optima[-1][1] += 1
    else:
        optima.append([g_, 1])
print(f"{len(starts)} starts; local optima reached (gamma at the end of each start, before polishing, lb-s/in): "
      + ", ".join(f"{g_:.5f} ({n} starts)" for g_, n in optima))
print(f"starts reaching the better optimum: {list(starts.start[found])} "
      f"(of the first 10 only start {list(starts.start[found & (starts.start < 10)])})")
print(f"gamma = {mf.gamma:.5f} lb-s/in (paper, from Table 1: {paper.mfdrf_gamma():.4f})")
print("D (lb-s/in) =\n" + np.array2string(mf.D, precision=4, suppress_small=True))
glue("mf_gamma", float(mf.gamma), display=False)
glue("mf_gamma_err", float(100 * (mf.gamma / paper.mfdrf_gamma() - 1)), display=False)
glue("mf_nbest", int(found.sum()), display=False)
glue("mf_nstarts", int(len(starts)), display=False)
glue("mf_nbest10", int((found & (starts.start < 10)).sum()), display=False)
glue("gamma_paper", float(paper.mfdrf_gamma()), display=False)


# %% [markdown]
# The better optimum is reached by only {glue:text}`mf_nbest10` of the first ten starts, so the design uses
# {glue:text}`mf_nstarts` starts ({glue:text}`mf_nbest` reach it; the starts are deterministic,
# so the result is too). $\gamma$ = {glue:text}`mf_gamma:.5f` lb-s/in., which is
# {glue:text}`mf_gamma_err:.1f` % from the {glue:text}`gamma_paper:.4f` of Table 1.
#
# ### The evidence that it is an optimum
#
# Feasibility and the active set, recomputed from the returned gain; the KKT residual
# $\|\nabla f - \sum_k \mu_k\nabla g_k\|/\|\nabla f\|$ with non-negative multipliers of the
# active constraints; and a sampled neighbourhood: 200 random perturbations of the gain at
# radii $10^{-5}$ to $10^{-2}$ of its size, of which the feasible ones are checked for a
# smaller objective.

# %%
# NBVAL_CHECK_OUTPUT
def evidence(d):
    zeta = study.drf.tracking(d.D).zeta[:6]
    print(f"  damping of modes 1-6: {np.round(zeta, 4)} (floor {d.zeta_floor})")
    print(f"  smallest eigenvalue of D: {np.linalg.eigvalsh(d.D).min():.4f} lb-s/in")
    print(f"  active: {', '.join(d.active)}")
    print("  multipliers: " + ", ".join(f"{k} {v:.3g}" for k, v in d.multipliers.items()))
    print(f"  largest violation {d.max_violation:.0e}, KKT residual {d.kkt_residual:.0e}")
    better = "none better" if d.local_improvement <= 1e-6 else f"{100 * d.local_improvement:.3f} % better"
    print(f"  neighbourhood: {d.local_feasible} of {d.local_samples} samples feasible, {better}")


print("MFDRF (SLSQP):")
evidence(mf)

# %% [markdown]
# Five constraints are active at the optimum: the damping floors of modes 2, 4 and 6 and the
# force bounds of the actuators at grid points 5 and 7. Together with the two couplings that
# sit at the kink of $|x|$ (the gains $d_{57}$ and $d_{59}$ are zero to the width of the
# quartic smoothing), that is seven conditions on the six free gains and $\gamma$: the optimum
# is a vertex, and the published gains sit at the same vertex: every MFDRF gain agrees with
# Table 1 within {glue:text}`mf_dD:.4f` lb-s/in. (Table 1 below).
#
# ## LQDRF
#
# ### The exact optimum, and why it is weakly determined
#
# SLSQP finds the exact optimum of Eq. (34):

# %%
# NBVAL_CHECK_OUTPUT
ex = study.drf.variant("LQDRF (exact optimum)")
print("LQDRF (exact optimum, SLSQP):")
print(f"  beta = {ex.objective:.3f}, q = {ex.q:.0e}")
print(f"  J_i = {np.round(ex.J, 2)}")
J_effort = rate_feedback_index(models.full, ex.D, np.eye(models.full.n_states), study.scenario.lq_r * np.eye(3),
                               models.x0, 0.0)
glue("q_share", float(1 - J_effort[5] / ex.J[5]), display=False)
print("  D (lb-s/in) =\n" + np.array2string(ex.D, precision=4, suppress_small=True))
evidence(ex)

# %% [markdown]
# With $q = 10^{-4}$ the index is almost pure control effort: $q\,x^TQx$ contributes
# {glue:text}`q_share:.1e` of $\beta$ (mode 6's index, at the exact optimum). The largest index is always mode 6's, and for one lightly damped mode
# under rate feedback the control energy is fixed by the damping it is given: a mode with
# frequency $\omega$ and modal rate gain $g$ decays with $\zeta \approx g/(2\omega)$, and its
# control energy from a unit deflection is about
# $\int u^TRu\,dt \approx R\,g^2\omega^2/(4\zeta\omega) = R\,g\,\omega^2/2$, that is, proportional
# to $g$ and hence to $\zeta$. The smallest $\beta$ therefore wants mode 6 exactly at its floor and
# nothing else: $J_6$ is nearly fixed by the floor of mode 6, and the five other gain directions
# change $\beta$ very little. The published gain shows how flat the objective is. On our model:

# %%
# NBVAL_CHECK_OUTPUT
m0 = study.models(0.0)
Dpub = paper.table1("LQDRF")
Jpub = rate_feedback_index(m0.full, Dpub, np.eye(m0.full.n_states), study.scenario.lq_r * np.eye(3), m0.x0, ex.q)
zpub = study.drf.tracking(Dpub).zeta[:6]
print(f"published LQDRF gain: beta = {Jpub.max():.3f} ({100 * (Jpub.max() / ex.objective - 1):+.2f} % from "
      f"the exact optimum), damping {np.round(zpub, 4)}")
print(f"largest gain difference from the exact optimum: {np.abs(Dpub - ex.D).max():.4f} lb-s/in")
glue("pub_beta_pct", float(100 * (Jpub.max() / ex.objective - 1)), display=False)
glue("pub_zeta6", float(zpub[5]), display=False)
glue("pub_ex_dD", float(np.abs(Dpub - ex.D).max()), display=False)

# %% [markdown]
# The published gain is {glue:text}`pub_beta_pct:.1f` % from the exact optimum in $\beta$ (it
# is slightly *below* it because it sits a hair under the floor of mode 6, $\zeta_6$ =
# {glue:text}`pub_zeta6:.4f` on our model), while its gains differ from the optimum's by up to
# {glue:text}`pub_ex_dD:.3f` lb-s/in., about as large as the gains themselves. On such a flat
# objective, the point an optimizer returns depends on how it approaches the optimum.
#
# ### The interior-penalty path
#
# An interior penalty method approaches the optimum from inside the feasible region, along the
# path of barrier minimizers $z(r)$. The figure follows this path on a fine grid of $r$
# (the design time unit cs; $r$ is a fraction of the objective at the start), with the gains of
# Table 1 as dashed lines in the colour of each entry:

# %%
# NBVAL_CHECK_OUTPUT
fine = study.drf.barrier_path()
r = np.array([c.r for c in fine.path])
G = np.array([upper(c.D) for c in fine.path])
c = study.drf.path_closest_to_table1("log")
dist_c = float(np.abs(c.D - Dpub).max())
print(f"{len(r)} cycles, r = {r[0]:.1e} to {r[-1]:.1e} (then refined to 0.02 decades near the closest cycle)")
print(f"closest to Table 1 at r = {c.r:.1e}: beta = {c.beta:.3f} ({100 * (c.beta / ex.objective - 1):+.2f} % "
      f"from the exact optimum), largest gain difference {dist_c:.4f} lb-s/in")
print("  gains " + ", ".join(f"{e} {v:.4f}" for e, v in zip(ENTRIES, upper(c.D))))
print("  Table 1 " + ", ".join(f"{e} {v:.4f}" for e, v in zip(ENTRIES, upper(Dpub))))
print(f"  damping of modes 1-6 {np.round(c.zeta, 4)} (Table 2: {paper.table(2, wide=True)['LQDRF'].to_numpy()})")
glue("path_r", float(c.r), display=False)
glue("path_z6", float(c.zeta[5]), display=False)
glue("path_dist", dist_c, display=False)
glue("path_beta_pct", float(100 * (c.beta / ex.objective - 1)), display=False)

# %%
fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
plots.plot_barrier_path(r, G, [c_.beta for c_ in fine.path], reference=upper(Dpub),
                        exact=(upper(ex.D), ex.objective), axes=axes, entry_labels=ENTRIES)
axes[0].axvline(c.r, color="0.5", lw=0.8, ls=":", label="closest to Table 1")
axes[0].legend(fontsize=7, ncol=2)
fig.suptitle("LQDRF: interior-penalty path of Eq. (34) on the lab model (r decreasing to the right)")
fig.tight_layout()
plt.show()

# %% [markdown]
# Along the path every mode but the sixth is kept away from its floor by the barrier, mode 1
# most (it is cheap to damp); mode 6, whose floor sets $\beta$, is pressed closest to its floor
# ($\zeta_6$ = {glue:text}`path_z6:.4f` at the closest point below). The gains shrink towards the exact optimum as $r \to 0$. Near
# $r$ = {glue:text}`path_r:.0e` (dotted line) the path passes within
# {glue:text}`path_dist:.3f` lb-s/in. of every published gain, with $\beta$
# {glue:text}`path_beta_pct:.1f` % above the exact optimum and the damping ratios printed above
# (compare Table 2's LQDRF column). The published point itself is not on the path (its $\beta$
# is {glue:text}`pub_beta_pct:.1f` % from the optimum), but it has the path's character: the
# floors of modes 1-5 far inside, a point a penalty method returns when stopped early on a flat
# objective, not the exact optimum of Eq. (34).
#
# Where does a SUMT stopping rule end this path? With the standard schedule ($r_0 = 0.1/m$,
# factor 0.1) the stopping cycle for several tolerances on the relative change of $\beta$:

# %%
# NBVAL_CHECK_OUTPUT
stop = study.drf.stopping_sensitivity()
show = stop.copy()
show["r"] = show["r"].map("{:.1e}".format)
show.round(4)

# %%
# NBVAL_CHECK_OUTPUT
lq = study.drf.design("LQDRF")
print(f"LQDRF (interior penalty, tol {study.scenario.lqdrf_sumt.tol:g}): {len(lq.path)} cycles, stopped at r = {lq.info['r']:.1e}")
print(f"  beta = {lq.objective:.3f} ({100 * (lq.objective / ex.objective - 1):+.3f} % from the exact optimum), "
      f"q = {lq.q:.0e} (lower bound of the search)")
print("  D (lb-s/in) =\n" + np.array2string(lq.D, precision=4, suppress_small=True))
print(f"  largest gain difference from Table 1: {np.abs(lq.D - Dpub).max():.4f}, from the exact optimum: "
      f"{np.abs(lq.D - ex.D).max():.4f} lb-s/in")
print(f"  smallest slack {lq.info['min_slack']:.1e} (scaled), last quasi-Newton decrement <= 1e-10: "
      f"{lq.info['barrier_decrement'] <= 1e-10}")
print(f"  damping of modes 1-6 {np.round(study.drf.tracking(lq.D).zeta[:6], 4)}")
glue("lq_dD", float(np.abs(lq.D - Dpub).max()), display=False)
glue("lq_beta_pct", float(100 * (lq.objective / ex.objective - 1)), display=False)

# %% [markdown]
# ### The paper's penalty function
#
# NEWSUMT-A does not use the log barrier but the quadratic extended interior penalty
# ({func}`ssclib.optim.sumt.extended_penalty`): $p(g) = 1/g$ above a transition $g_0 = c\sqrt{r}$ and
# a quadratic below it, so that Newton steps may leave the feasible region. Its multipliers are
# $\mu_j = r/g_j^2$: a constraint approaches its bound only as $\sqrt r$, and the path runs
# further inside than the log barrier's. Both paths on fine grids of $r$, and both methods with
# the same standard settings ({meth}`ssclib.study.drf.DRFDesigns.penalty_comparison`; $\beta$ against
# the exact optimum, gains against Table 1, damping of modes 1-6 against Table 2):

# %%
# NBVAL_CHECK_OUTPUT
pen = study.drf.penalty_comparison()
show = pen.copy()
show["r"] = show["r"].map("{:.1e}".format)
show["cycles"] = show["cycles"].map(lambda v: "" if np.isnan(v) else f"{v:.0f}")
ext = pen.set_index(["penalty", "point"]).loc["extended"]
glue("pen_ext_dist", float(ext.loc["closest to Table 1", "max |D - D_Table1|"]), display=False)
glue("pen_ext_dz", float(ext.loc["closest to Table 1", "max |zeta - zeta_Table2|"]), display=False)
glue("pen_ext_beta", float(ext.loc["closest to Table 1", "beta above optimum %"]), display=False)
glue("pen_ext_std", float(ext.loc["standard stop", "max |D - D_Table1|"]), display=False)
show.round(4)

# %% [markdown]
# The paper's penalty function passes closer to the published gain, within
# {glue:text}`pen_ext_dist:.4f` lb-s/in. of every entry and {glue:text}`pen_ext_dz:.4f` of every
# Table 2 damping ratio, but at a point where $\beta$ is still
# {glue:text}`pen_ext_beta:.1f` % above the optimum, while the published gain's $\beta$ is
# {glue:text}`pub_beta_pct:.1f` % from it (a hair under mode 6's floor). The published point is
# therefore not a point of either path: it has mode 6's floor converged and the other floors
# left far inside, which is what a penalty method stopped early on a flat valley returns, with
# settings the paper does not give. With the same standard settings both penalty functions run
# on to the exact optimum ({glue:text}`pen_ext_std:.4f` lb-s/in. from Table 1).
#
# **The result depends on the stopping tolerance, and we do not tune it.** With the
# standard $10^{-3}$ the method runs to within {glue:text}`lq_beta_pct:.3f` % of the exact
# optimum, and its gains are those of the exact optimum (up to
# {glue:text}`lq_dD:.3f` lb-s/in. from Table 1). Only the loosest tolerance of the table (first
# row) stops at the cycle closest to the published gains. The project's `LQDRF` design is
# the interior-penalty solution with the standard settings; the tables also carry
# `LQDRF (exact optimum)` and `LQDRF (published D)` (Table 1's gain on our model), and the
# comparison below keeps the three apart. Since the interior solution and the exact optimum
# nearly coincide here, the differences from the paper's LQDRF columns are differences of the
# optimizer's stopping point, not of the model: the published gain reproduces the paper's
# LQDRF damping and roots closely on our model.
#
# The barrier point is strictly feasible (no constraint is active, so the active-set KKT
# test does not apply to it); its evidence is the perturbed KKT condition
# $\nabla\beta = \sum_j (r/g_j)\nabla g_j$ with complementarity $r$, met to the decrement above
# (the predicted decrease of the barrier function by one more quasi-Newton step). The
# neighbourhood check, asked of this point, does find better feasible points nearby: the
# exact optimum is one of them.
#
# ## Table 1: the gains
#
# `model` is the project's design (MFDRF: SLSQP; LQDRF: interior penalty), in lb-s/in.:

# %%
# NBVAL_CHECK_OUTPUT
t1 = study.drf.table1()
wide1 = t1[t1.design.isin(ssclib.study.DRF_DESIGNS)].pivot_table(index=["design", "actuator"], columns="sensor",
                                                            values=["paper", "model"], sort=False)
wide1.round(4)

# %%
# NBVAL_CHECK_OUTPUT
for d in ssclib.study.DRF_DESIGNS + ("LQDRF (exact optimum)",):
    diff = np.abs(study.drf.gains()[d] - paper.table1(d.split(" (")[0])).max()
    print(f"{d:22s} largest |model - Table 1| = {diff:.5f} lb-s/in")
g_mf = np.abs(mf.D - paper.table1("MFDRF")).max()
glue("mf_dD", float(g_mf), display=False)
print(f"norm of D: MFDRF {np.linalg.norm(mf.D):.4f}, LQDRF {np.linalg.norm(lq.D):.4f}, "
      f"LQDRF published {np.linalg.norm(Dpub):.4f} lb-s/in")
print(f"largest row sum of |D|: MFDRF {mf.gamma:.4f}, LQDRF {np.abs(lq.D).sum(1).max():.4f}, "
      f"LQDRF published {np.abs(Dpub).sum(1).max():.4f} lb-s/in")

# %% [markdown]
# The MFDRF gains agree with Table 1 within {glue:text}`mf_dD:.4f` lb-s/in. The LQDRF gains
# are "substantially larger than for the MFDRF design" in the paper; ours are larger in norm
# and in the largest actuator force, but less so, and the gain at grid point 5 is smaller
# than MFDRF's: the exact optimum spends only what mode 6's floor demands.
#
# ## The guarantee on all 19 modes
#
# With no damping in modes 7-19 (the paper's model), every mode of the loop is stable for both
# designs and for the published gains, and so is the loop for random positive definite gains of
# the same size:

# %%
# NBVAL_CHECK_OUTPUT
rng = np.random.default_rng(3)
for name, D in study.drf.gains().items():
    tr = study.drf.tracking(D)
    rp = tr.roots.real / TIME_UNIT_CS
    print(f"{name:22s} largest real part of modes 1-19: {rp.max():8.4f} 1/s (mode {int(np.argmax(rp)) + 1}); "
          f"all stable: {bool(rp.max() < 0)}")
worst = -np.inf
for _ in range(200):
    A = rng.standard_normal((3, 3)) * 0.05
    D = A @ A.T + 1e-3 * np.eye(3)
    worst = max(worst, np.linalg.eigvals(control.closed_loop_matrix(m0.full, D)).real.max() / TIME_UNIT_CS)
print(f"200 random positive definite gains: largest real part of any root {worst:.2e} 1/s")

# %% [markdown]
# The figure puts the stability margins $-\mathrm{Re}\,\lambda$ of the 19 modes of the two
# designs beside those of the reduced-model LQG of chapter 2 (same zero damping in modes 7-19):

# %%
margins = {
    "MFDRF": study.drf.tracking(mf.D).roots.real / TIME_UNIT_CS,
    "LQDRF": study.drf.tracking(lq.D).roots.real / TIME_UNIT_CS,
    "LQDRF (published D)": study.drf.tracking(Dpub).roots.real / TIME_UNIT_CS,
    "reduced LQG (3 sensors)": study.lq.loop("LQG").roots.real,
}
drf_hi = {k: -margins[k][6:] for k in ("MFDRF", "LQDRF")}
worst = min(drf_hi, key=lambda k: drf_hi[k].min())
glue("min_margin", float(drf_hi[worst].min()), display=False)
glue("min_margin_mode", int(7 + np.argmin(drf_hi[worst])), display=False)
lqg_hi = margins["reduced LQG (3 sensors)"][6:]
glue("lqg_small", float(np.abs(lqg_hi[4:]).max()), display=False)  # modes 11-19
glue("lqg_unstable", mode_numbers_text([7 + i for i in np.flatnonzero(lqg_hi > 0)]), display=False)
fig, ax = plt.subplots(figsize=(9, 4.5))
plots.plot_stability_margins(margins, ax=ax, linthresh=1e-3,
                             title="Stability margins of the 19 modes (no damping in modes 7-19)")
plt.show()

# %% [markdown]
# Rate feedback gives every unmodelled mode a margin of at least {glue:text}`min_margin:.2f`
# 1/s (the smallest in mode {glue:text}`min_margin_mode`), several comparable to the controlled
# modes. The reduced LQG leaves modes 11-19 within {glue:text}`lqg_small:.3f` 1/s of the
# imaginary axis and destabilizes modes {glue:text}`lqg_unstable` (below zero, shaded).
#
# ## Table 2: closed-loop damping
#
# Damping of modes 1-6 (no damping in modes 7-19). For the `(published D)` rows `paper` is the
# paper's value for that same gain, so that model minus paper is the difference of the models:

# %%
# NBVAL_CHECK_OUTPUT
t2 = study.drf.table2()
side_by_side(t2, "design", 4)


# %%
# NBVAL_CHECK_OUTPUT
def max_abs_diff(df, design):
    x = df[df.design == design]
    return float((x.model - x.paper).abs().max())


for d in ("MFDRF", "LQDRF", "MFDRF (published D)", "LQDRF (published D)"):
    print(f"{d:22s} largest |model - paper| damping: {max_abs_diff(t2, d):.4f}")
glue("t2_mf", max_abs_diff(t2, "MFDRF"), display=False)
glue("t2_lq", max_abs_diff(t2, "LQDRF"), display=False)
glue("t2_lqp", max_abs_diff(t2, "LQDRF (published D)"), display=False)

# %% [markdown]
# MFDRF damping agrees within {glue:text}`t2_mf:.4f`. The LQDRF design does not reproduce the
# paper's column (up to {glue:text}`t2_lq:.2f` off, in mode 1): it keeps modes 2 and 4 at their
# floors where the paper's gain leaves them well above. The published LQDRF gain on our model
# reproduces the column within {glue:text}`t2_lqp:.4f`: the model is not the cause.
#
# ## Table 3: performance indices
#
# Evaluated as the paper did for its Table 3: $Q = I$, $R = 0.22\,I$ and $q = 1$ (not the
# design's $q$), with damping 0.001 added to modes 7-19 (cs units):

# %%
# NBVAL_CHECK_OUTPUT
t3 = study.drf.table3()
side_by_side(t3, "design", 1)

# %%
# NBVAL_CHECK_OUTPUT
J3 = t3.pivot(index="mode", columns="design", values="model")
lq3 = study.lq.table3()
lqg_label = [d for d in lq3.design.unique() if d.startswith("LQG (higher")][0]
Jlqg = lq3[lq3.design == lqg_label].model.to_numpy()
for d in ("LQDRF", "LQDRF (exact optimum)", "LQDRF (published D)"):
    base = "MFDRF (published D)" if "published" in d else "MFDRF"
    ok = [k for k in (1, 2, 3, 4, 6) if J3.loc[k, d] <= J3.loc[k, base]]
    print(f"{d:22s} not above {base} in modes {ok} (of 1, 2, 3, 4, 6); largest index {J3[d].max():.1f}")
print(f"largest LQG index ({lqg_label}, the LQG of our model that is stable): {Jlqg.max():.1f}; paper's LQG "
      f"{paper.table(3, wide=True)['LQG'].max():.0f}, LQDRF {paper.table(3, wide=True)['LQDRF'].max():.0f}")
glue("j3_lq_max", float(J3["LQDRF"].max()), display=False)
glue("j3_lqg_max", float(Jlqg.max()), display=False)
glue("j3_lq2", float(J3.loc[2, "LQDRF"]), display=False)
glue("j3_ex2", float(100 * (J3.loc[2, "LQDRF (exact optimum)"] / J3.loc[2, "MFDRF"] - 1)), display=False)
glue("j3_lqp2", float(J3.loc[2, "LQDRF (published D)"]), display=False)
glue("j3_paper2", float(paper.table(3, wide=True).loc[2, "LQDRF"]), display=False)
glue("j3_lqg_damping", float(study.lq.table3_lqg_damping()), display=False)
e_pub = t3[t3.design.str.endswith("(published D)") & t3["mode"].isin([4, 5, 6])]["error %"]
glue("j3_pub_lo", float(e_pub.min()), display=False)
glue("j3_pub_hi", float(e_pub.max()), display=False)

# %% [markdown]
# Measured with $q = 1$, the flat directions of the design problem are no longer flat: the
# published gain, which damps modes 2-5 well above their floors, has a mode 2 index of
# {glue:text}`j3_lqp2:.0f` (paper {glue:text}`j3_paper2:.0f`), our LQDRF design {glue:text}`j3_lq2:.0f`. Our design
# still meets the paper's comparison with MFDRF in modes 1-4 and 6 (only
# just, in mode 2; the exact optimum misses it there by {glue:text}`j3_ex2:.1f` %), and the published gain
# meets it clearly, as in the paper. The largest LQDRF index, {glue:text}`j3_lq_max:.0f`, is below the largest
# index of the LQG of our model ({glue:text}`j3_lqg_max:.0f`; chapter 2 explains why it needs
# damping {glue:text}`j3_lqg_damping:.3f` in modes 7-19). The model differences show in the `(published D)` rows:
# modes 4-6 are {glue:text}`j3_pub_lo:.0f` to {glue:text}`j3_pub_hi:.0f` % above the paper for both
# gains, as the LQ indices of chapter 2 are.
#
# ## Table 4: roots of the 19 modes
#
# Real parts in 1/s (no damping in modes 7-19):

# %%
# NBVAL_CHECK_OUTPUT
t4 = study.drf.table4()
with pd.option_context("display.float_format", "{:.4g}".format):
    display(side_by_side(t4[t4.column.isin(["MFDRF RP", "LQDRF RP", "LQDRF (published D) RP"])], "column", 3))

# %%
# NBVAL_CHECK_OUTPUT
for col in ("MFDRF RP", "LQDRF RP", "MFDRF (published D) RP", "LQDRF (published D) RP"):
    x = t4[t4.column == col]
    lo, hi = x[x["mode"] <= 6], x[x["mode"] > 6]
    print(f"{col:24s} modes 1-6: median |error| {lo['error %'].abs().median():5.1f} % (largest "
          f"{lo['error %'].abs().max():4.1f} %);  modes 7-19: median |error| {hi['error %'].abs().median():5.1f} %, "
          f"all stable: {bool((x.model < 0).all())}")
    if col == "MFDRF RP":
        glue("t4_mf_max", float(lo["error %"].abs().max()), display=False)

# %% [markdown]
# The MFDRF roots of modes 1-6 agree within {glue:text}`t4_mf_max:.1f` %. For modes 7-19 a root's real part
# depends on the mode's shape at the three pairs, which chapter 1's reconstruction fitted only
# through frequencies, so errors of tens of per cent appear for both the model's and the
# published gains alike: a model difference. Every root of every DRF loop is stable.
#
# ## The number of initial conditions
#
# The paper repeated the LQDRF design with $n_f = 3$ and 9 and found "only small variations in
# the damping ratios and performance indices". Both methods, the indices with $q = 1$ as in
# Table 3:

# %%
# NBVAL_CHECK_OUTPUT
nf = study.drf.nf_sensitivity()
ip = nf[nf.method == "interior penalty"].set_index("n_f")
glue("nf_z1_3", float(ip.loc[3, "zeta 1"]), display=False)
glue("nf_z1_9", float(ip.loc[9, "zeta 1"]), display=False)
nf.round(3)

# %% [markdown]
# The two methods agree for every $n_f$ (the interior solution is again within the tolerance
# of the exact optimum). $\beta$ is the largest index over the design's own initial conditions,
# so it is not comparable between rows; with $n_f = 9$ the high modes 7-9 enter and their
# control effort shapes the gains: mode 1's damping is {glue:text}`nf_z1_3:.2f`
# with $n_f = 3$ and {glue:text}`nf_z1_9:.2f` with $n_f = 9$, and the mode 2 index improves. The variations are larger than the paper's "small", which fits
# the degeneracy above: a different $n_f$ moves the optimum along directions the objective
# hardly sees.
#
# ## Table 5: the energy weight
#
# The LQDRF design evaluated with the $Q$ of Eq. (36) and $R = rI$ with the $r$ of the 3 % rule
# for that $Q$ (the reading chapter 2 uses for Table 5), $q = 1$:

# %%
# NBVAL_CHECK_OUTPUT
t5 = study.drf.table5()
e5 = t5.set_index(["design", "mode"])["error %"]
for d in ("LQDRF", "LQDRF (published D)"):
    glue(f"t5_{'pub' if 'published' in d else 'lq'}_lo", float(e5[d].abs().min()), display=False)
    glue(f"t5_{'pub' if 'published' in d else 'lq'}_hi", float(e5[d].abs().max()), display=False)
t5p = paper.table(5, wide=True)
glue("t5_paper_loss", float(100 * (t5p["LQDRF"] / t5p["LQR"] - 1).abs().max()), display=False)
lqr5 = study.lq.table5().query("design == 'LQR'").set_index("mode")["model"]
pub5 = t5[t5.design == "LQDRF (published D)"].set_index("mode")["model"]
glue("t5_pub_loss", float(100 * (pub5 / lqr5 - 1).max()), display=False)
side_by_side(t5, "design", 1)

# %% [markdown]
# Against the paper's LQDRF column, the published gain on our model is off by
# {glue:text}`t5_pub_lo:.0f` to {glue:text}`t5_pub_hi:.0f` %, our design by {glue:text}`t5_lq_lo:.0f`
# to {glue:text}`t5_lq_hi:.0f` % (largest in mode 2, for the same reason as in Table 3). The
# row `LQDRF (R = 0.22 I)` evaluates our design with the other reading of $R$. The paper does not
# state how its Table 5 LQDRF column was obtained (the gain of Table 1, designed with $Q = I$, or
# a design with the energy $Q$); we evaluate the $Q = I$ designs, the project's and the
# published one. Since the paper's LQDRF column is within {glue:text}`t5_paper_loss:.0f` % of
# its LQR column in every mode, while the published $Q = I$ gain on our model is up to
# {glue:text}`t5_pub_loss:.0f` % above our LQR, a redesign with the energy $Q$ is the likelier
# reading; the paper gives no gain for it.
#
# ## What the optimizers did
#
# Iterations, evaluations, active constraints (timings are of this machine and not checked):

# %%
rows = []
for name, d in (("MFDRF (SLSQP)", mf), ("LQDRF (interior penalty)", lq), ("LQDRF (exact optimum, SLSQP)", ex)):
    rows.append((name, d.nit, d.nfev, d.njev, len(d.starts) or len(d.path), ", ".join(d.active) or "none",
                 f"{d.wall_time:.2f}"))
pd.DataFrame(rows, columns=["design", "iterations", "evaluations", "gradients", "starts / cycles",
                            "active constraints", "time (s)"]).set_index("design")


# %% [markdown]
# ### Exact against finite-difference gradients
#
# `benchmarks/bench_drf.py` times each design with analytic gradients and with central finite
# differences (each gradient then costs $2n$ more evaluations of the constraints). A small
# timing here, one start each (not checked; machine-dependent):

# %%
def timed(fn):
    t0 = time.perf_counter()
    d = fn()
    return time.perf_counter() - t0, d


m = study.models(0.0)
sc = study.scenario
rows = []
for g in ("analytic", "fd"):
    t_mf, d_mf = timed(lambda: control.mfdrf(m.full, m.modes.Phi, sc.zeta_l, study.drf.modes, M=m.structure.M,
                                             options=DRFOptions(n_starts=2, gradient=g, local_samples=0)))
    t_lq, d_lq = timed(lambda: control.lqdrf(m.full, m.modes.Phi, sc.zeta_l, np.eye(m.full.n_states),
                                             sc.lq_r * np.eye(3), study.drf.modes, M=m.structure.M,
                                             q_bounds=(sc.lqdrf_q_lower, sc.lqdrf_q_upper),
                                             options=DRFOptions(method="interior-penalty", gradient=g,
                                                                local_samples=0)))
    rows.append((g, t_mf, d_mf.objective, t_lq, d_lq.objective))
bench = pd.DataFrame(rows, columns=["gradient", "MFDRF time (s)", "MFDRF gamma", "LQDRF time (s)", "LQDRF beta"])
bench = bench.set_index("gradient")
ratio = bench.loc["fd", ["MFDRF time (s)", "LQDRF time (s)"]] / bench.loc["analytic", ["MFDRF time (s)", "LQDRF time (s)"]]
print("time ratio FD / analytic:", ", ".join(f"{k.split()[0]} {v:.1f}" for k, v in ratio.items()))
n_gain = len(upper(d_mf.D))  # free entries of a symmetric 3 x 3 gain
glue("fd_mf", 2 * (n_gain + 1), display=False)  # gains and gamma
glue("fd_lq", 2 * (n_gain + 2), display=False)  # gains, beta and log10 q
bench

# %% [markdown]
# Both gradient kinds reach the same optimum, and the exact gradients are several times faster
# (the ratio above; `python benchmarks/bench_drf.py` gives the same comparison for the full
# design calls, including the 10-start SLSQP design of LQDRF). The analytic gradient of a damping ratio
# comes with the eigendecomposition that the constraint needs anyway (left eigenvectors), and
# that of the indices with one Lyapunov solve per initial condition; the central differences
# cost {glue:text}`fd_mf` evaluations per gradient for MFDRF and {glue:text}`fd_lq` for LQDRF
# (two per variable). Both methods also spend the evaluations of their line searches, and each
# analytic gradient still needs the left eigenvectors and the extra Lyapunov solves, so the
# ratio stays well below the number of evaluations a finite-difference gradient costs.
#
# ## Summary
#
# * MFDRF: $\gamma$ = {glue:text}`mf_gamma:.5f` lb-s/in. ({glue:text}`mf_gamma_err:.1f` % from
#   Table 1), every gain within {glue:text}`mf_dD:.4f` lb-s/in. of Table 1, damping within
#   {glue:text}`t2_mf:.4f` of Table 2; an exact optimum (five active constraints, KKT residual
#   at rounding level, no better feasible point nearby).
# * LQDRF: $q$ goes to the lower bound of its search, as in the paper. The problem is
#   degenerate: $\beta$ is set by mode 6's damping floor, and gains that differ by as much as
#   the gains themselves give nearly the same $\beta$. The interior-penalty path passes within
#   {glue:text}`path_dist:.3f` lb-s/in. of every published gain, {glue:text}`path_beta_pct:.1f` %
#   above the exact optimum; the path with the standard stopping
#   tolerance runs on to the exact optimum, whose gains are up to {glue:text}`lq_dD:.3f`
#   lb-s/in. from Table 1. NEWSUMT-A's own extended interior penalty passes within
#   {glue:text}`pen_ext_dist:.4f` lb-s/in. of the published gains and runs on to the same
#   optimum with the same settings. On our model the published gain reproduces the paper's LQDRF damping
#   within {glue:text}`t2_lqp:.4f`.
# * Every mode of the ideal structure is stable with either design (all 19 modes, and for
#   random positive definite gains): the guarantee the reduced LQG does not have.

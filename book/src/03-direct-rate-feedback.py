# %% [markdown]
# # Direct rate feedback
#
# The paper's two proposals replace the linear-quadratic-Gaussian ({term}`LQG`) controller of
# chapter 2 by a constant matrix: each of the three force actuators is driven by the velocities
# measured at the three colocated sensors, $u = -Dy$. This is direct rate feedback
# ({term}`DRF`). With $D$ positive definite the feedback can only remove energy, so it cannot
# destabilize the ideal structure, whatever modes the model leaves out. The matrix is found by
# constrained optimization, once to make the largest actuator force as small as possible
# (minimized maximum force direct rate feedback, {term}`MFDRF`) and once to minimize the linear
# quadratic ({term}`LQ`) index of chapter 2 over mode-shape initial conditions (linear quadratic
# direct rate feedback, {term}`LQDRF`), both with a floor on the damping of the first six modes.
#
# This chapter solves both problems on the structure of chapter 1 with exact gradients, shows
# the evidence that the optima are real, compares them with the paper's Tables 1-5, and evaluates
# the published gains on our model too, so that differences of the model and differences of the
# optimizer can be told apart.
#
# **In this chapter you will learn**
#
# * why colocated rate feedback with a positive definite gain cannot destabilize a structure;
# * how the two design problems (Eqs. 27-28 and 33-35) are posed and solved, and how to check
#   that a returned gain is an optimum: feasibility, active constraints, the Karush-Kuhn-Tucker
#   ({term}`KKT`) conditions, a sampled neighbourhood, and what the solver did besides converging;
# * why the LQDRF problem is degenerate, and why on such a problem the point an interior-penalty
#   method returns depends on where it is stopped;
# * how the designs compare with the paper's gains, damping ratios, indices and roots.
#
# ```{note}
# This page is a notebook. To run it yourself, set up the book as in {doc}`before-you-start`,
# then download the page (the download button at the top) or open
# `book/03-direct-rate-feedback.ipynb`.
# ```

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ssclib import laws, plots, study, style
from ssclib.laws.performance import rate_feedback_index
from ssclib.core import TIME_UNIT_CS
from ssclib.model import paper
from myst_nb import glue
from scipy.linalg import solve_continuous_lyapunov
from scipy.optimize import nnls

from ssclib.laws import DRFOptions
from ssclib.notebook import below, glue_all, mode_numbers_text, show
from ssclib.study import Design, LQDRFVariant, Scenario, published

style.use_book_style()
scenario = Scenario()
sc = scenario  # the settings
m0 = study.lab.models(scenario, 0.0)  # the paper's model: no damping in modes 7-19
Phi, M, MODES = m0.modes.Phi, m0.structure.M, tuple(range(sc.n_m))
print(f"{m0.structure.n} degrees of freedom, {m0.full.n_states} states, "
      f"pairs at {', '.join(m0.full.actuators)}")

# %% [markdown]
# ## The settings
#
# The designs use these settings of the study's scenario ({class}`ssclib.study.Scenario`), each
# tagged with where it comes from: `paper` (stated in the paper, with its sentence) or `choice`
# (this book's, with the reason). Every one can be changed ({ref}`sec-ch3-try-it`).

# %% tags=["nbval-check-output", "hide-output"]
show(study.drf.settings(scenario), {"name": "setting", "value": "value", "unit": "unit",
                                    "source": "source", "note": "where it comes from"})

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
# design model leaves out. {func}`ssclib.laws.ratefb.closed_loop_matrix` builds $\tilde A$;
# `tests/test_drf.py` checks the guarantee as a property on random structures and random
# positive definite gains, and shows it failing for an indefinite gain
# ({numref}`ex-ch3-indefinite` tries one on the lab structure). $D$ is in lb-s/in. (the unit of
# Table 1) throughout; the plant's time unit is converted explicitly.
#
# The loop of Eq. (31) for the published MFDRF gain, and its 38 roots:

# %%
D = paper.table1("MFDRF")  # lb-s/in.
A_cl = laws.closed_loop_matrix(m0.full, D)  # Eq. (31): A - B D C, time unit cs
lam = np.linalg.eigvals(A_cl) / TIME_UNIT_CS  # 1/s
print("eigenvalues of D (lb-s/in.):", np.linalg.eigvalsh(D).round(4))
print(f"largest real part of the {lam.size} roots: {lam.real.max():.3f} 1/s")

# %% [markdown]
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
# with $n_m$ = {glue:text}`n_m` and $\zeta_L$ = {glue:text}`zeta_l`. As in the paper, $|x|$ is
# replaced near zero by a quartic with continuous second derivative
# ({func}`ssclib.laws.ratefb.smooth_abs`). The damping $\zeta_j$ of mode $j$ is that of the
# closed-loop root assigned to open-loop mode $j$ by eigenvector content, not by sorting, and its
# gradient is exact: $d\lambda = v^H\,d\tilde A\,w/(v^Hw)$, with $w$ and $v$ the right and left
# eigenvectors. The index and the constraints of Eq. (28) at the published gain, with the exact
# gradient of the damping ratios ({func}`ssclib.laws.sensitivity.damping_and_gradient`):

# %%
f = np.abs(D).sum(axis=1)  # Eq. (27): f_i of each actuator, lb-s/in.
zeta, dzeta = laws.damping_and_gradient(m0.full, D, Phi, MODES, M=M)
print("f_i =", f.round(4), "lb-s/in.; γ = max f_i =", f.max().round(4))
print("ζ_j / ζ_L, modes 1-6:", (zeta / sc.zeta_l).round(3))  # g_j >= 0: ratio >= 1
print("D > 0:", "yes" if np.linalg.eigvalsh(D).min() > 0 else "no")

# %% [markdown]
# The exact gradient against central differences, for a step in $d_{57}$ alone:

# %%
E = np.zeros((3, 3))
E[0, 1] = 1e-6  # lb-s/in.
zp, zm = (laws.damping_and_gradient(m0.full, D + s * E, Phi, MODES, M=M)[0]
          for s in (1, -1))
print("∂ζ_j/∂d57, exact:      ", dzeta[:, 0, 1].round(3))
print("∂ζ_j/∂d57, differences:", ((zp - zm) / 2e-6).round(3))

# %% [markdown]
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
# (Levine-Athans; {func}`ssclib.laws.performance.rate_feedback_index_and_gradient`). The index
# of the same gain for the {glue:text}`n_f` mode-shape initial conditions of Eq. (33b), with
# $Q = I$, $R = 0.22\,I$ (cs) and $q = 1$, by one Lyapunov solve of scipy and by
# {func}`ssclib.laws.performance.rate_feedback_index`:

# %%
Q, R = np.eye(m0.full.n_states), sc.lq_r * np.eye(3)  # the LQ weights, cs units
F_D = m0.full.rate_gain(D) @ m0.full.C  # Eq. (31), D in the plant's time unit
A_t = m0.full.A - m0.full.B @ F_D
P = solve_continuous_lyapunov(A_t.T, -(Q + F_D.T @ R @ F_D))  # Eqs. (30), (32)
J = np.einsum("ki,kl,li->i", m0.x0, P, m0.x0)  # Eq. (29), one per x0 (in.² cs)
print("J_i, scipy:               ", J.round(2))
print("J_i, rate_feedback_index: ",
      laws.rate_feedback_index(m0.full, D, Q, R, m0.x0).round(2))

# %% [markdown]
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
# and $Q = I$, $R = 0.22\,I$ in the design time unit {term}`cs`, $n_f$ = {glue:text}`n_f`, each
# $\phi_i$ scaled to a largest translation of 1 in. Every $J_i = q\,x_0^TP_Qx_0 + J_{R,i}$ grows
# with $q$ ($dJ_i/dq = \mathrm{tr}(QX_i) > 0$), so $q$ always goes to the lower end of its range:
# the problem does not determine $q$, its lower bound does. We search $q$ from
# {glue:text}`q_lower` to {glue:text}`q_upper` and report where the optimum ends, which is the
# paper's "the optimum value of q was 0.0001, indicating that the system was designed to minimize
# the control effort" ({numref}`ex-ch3-q` moves the bound). The indices of Eq. (35) for the
# published MFDRF gain at two values of $q$:

# %%
for q in (sc.lqdrf_q_lower, 1.0):
    Jq = laws.rate_feedback_index(m0.full, D, Q, R, m0.x0, q)  # Eqs. (29)-(31), (35)
    print(f"q = {q:g}: J_i = {Jq.round(2)}, beta = {Jq.max():.2f} in.² cs")

# %% [markdown]
#
# ### The optimizers
#
# The paper solved Eqs. (28) and (34) with {term}`NEWSUMT-A`, a general-purpose program of the
# sequential unconstrained minimization technique ({term}`SUMT`): a sequence of unconstrained
# minimizations of an extended interior penalty function by Newton's method. We use two methods,
# both with exact gradients ({func}`ssclib.laws.drf.mfdrf`, {func}`ssclib.laws.drf.lqdrf`):
#
# * sequential least squares quadratic programming ({term}`SLSQP`, from scipy) from several
#   deterministic starts, polished to a tight tolerance: it finds the exact optimum, a point
#   where the KKT conditions hold with the active constraints;
# * an interior penalty method (`method="interior-penalty"`, the paper's kind of method):
#   minimize $\phi(z, r) = \beta/\beta_0 - r\sum_j \log g_j(z)$ (with $-\log\det D$ for $D > 0$)
#   by a quasi-Newton method whose first matrix is the Gauss-Newton part of the barrier Hessian,
#   for $r = r_0, 0.1\,r_0, 0.01\,r_0, \dots$, each cycle started from the previous minimizer,
#   every iterate strictly feasible. Its settings ({class}`ssclib.optim.sumt.SUMTOptions`
#   defaults, the scenario's `lqdrf_sumt`) were fixed before any comparison with the paper:
#   $r_0 = 0.1/m$ for $m$ constraints (the barrier's bound $m\,r$ on the distance from the
#   optimum starts at 10 % of the objective), reduction factor 0.1, and the SUMT stopping rule:
#   stop when $\beta$ changes by at most {glue:text}`sumt_tol` relative between two cycles.
#   NEWSUMT-A's own penalty function, the quadratic extended interior penalty ($1/g$ inside, a
#   quadratic below a transition $g_0 = c\sqrt{r}$), is the option
#   `SUMTOptions(penalty="extended")`; the two are compared below.
#
# The project's `MFDRF` design is the SLSQP optimum. The project's `LQDRF` design is the
# interior-penalty solution, the paper's method; its exact SLSQP optimum is kept as the extra
# design `LQDRF (exact optimum)`. Why this distinction matters for LQDRF and not for MFDRF is
# the main finding of this chapter.

# %% [markdown]
# **Self-check.** (1) Why can a positive definite $D$ not destabilize the structure, whatever
# the model leaves out? (2) Why does $q$ end on the lower bound of its range in Eq. (34)?
#
# ```{dropdown} Answers
# (1) With colocated pairs the feedback force is $-UDU^T\dot q$, so the energy changes by
# $-\dot q^TUDU^T\dot q \le 0$: every mode that moves at a pair loses energy.
# (2) Every index $J_i$ grows with $q$ ($dJ_i/dq = \mathrm{tr}(QX_i) > 0$), so the largest of
# them, $\beta$, is smallest at the smallest $q$ allowed.
# ```

# %% tags=["remove-input"]
n_con = len(MODES) + 1 + sc.lqdrf_n_f
glue_all({"n_m": sc.n_m, "zeta_l": sc.zeta_l, "n_f": sc.lqdrf_n_f, "q_lower": f"{sc.lqdrf_q_lower:g}",
          "q_upper": f"{sc.lqdrf_q_upper:g}", "sumt_tol": f"{sc.lqdrf_sumt.tol:g}", "n_con": n_con,
          "r0": sc.lqdrf_sumt.schedule(n_con)[0]})

# %% [markdown]
# ## MFDRF
#
# ### The starts
#
# The starts are the first-order diagonal estimate
# ({func}`ssclib.laws.drfproblem.diagonal_gain_estimate`), the same with off-diagonal couplings
# of all eight sign patterns, then seeded random perturbations; every start is screened with a
# loose tolerance and the best are polished. Where the {glue:text}`mf_nstarts` starts end, before
# polishing ({func}`ssclib.study.drf.start_optima`), and what the solver did besides
# converging ({meth}`ssclib.laws.drfdesign.DRFDesign.fallback_summary`). The multistart solve
# is `laws.mfdrf(m0.full, Phi, sc.zeta_l, MODES, M=M,
# options=DRFOptions(n_starts=sc.mfdrf_starts))`; the study keeps its result (the tables of
# the starts open on a click):

# %% tags=["nbval-check-output", "hide-output"]
mf = study.drf.design(scenario, Design.MFDRF)  # the cached result of laws.mfdrf
ENTRIES = study.drf.entries(scenario)  # d55, d57, ... of a gain
upper = study.drf.free_entries
print(mf.fallback_summary())
starts = study.drf.start_summary(scenario)
failed = starts[~starts.feasible]
if len(failed):
    display(show(failed, {"start": "start", "message": "why it failed"}))
show(study.drf.start_optima(scenario),
     {"gamma": "γ at the end of the start (lb-s/in.)", "starts": "starts",
      "start numbers": "start numbers"}, digits=5)

# %% tags=["remove-input"]
optima = study.drf.start_optima(scenario)
best = [int(k) for k in optima["start numbers"][0].split(", ")]
glue_all({"mf_nstarts": len(starts), "mf_noptima": len(optima), "mf_nbest": len(best),
          "mf_nbest10": sum(k < 10 for k in best), "mf_gamma": mf.gamma, "gamma_paper": paper.mfdrf_gamma(),
          "mf_gamma_err": 100 * (mf.gamma / paper.mfdrf_gamma() - 1), "mf_nfailed": len(failed)})

# %% [markdown]
# The starts end at {glue:text}`mf_noptima` local optima. The better one is reached by
# {glue:text}`mf_nbest` starts, but by only {glue:text}`mf_nbest10` of the first ten, so the
# design uses {glue:text}`mf_nstarts` starts (the starts are deterministic, and so is the
# result); {glue:text}`mf_nfailed` failed. The polished optimum has $\gamma$ =
# {glue:text}`mf_gamma:.4f` lb-s/in., {glue:text}`mf_gamma_err:.1f` % from the
# {glue:text}`gamma_paper:.4f` of Table 1.
#
# ### The evidence that it is an optimum
#
# Feasibility and the active set, recomputed from the returned gain; the KKT residual
# $\|\nabla f - \sum_k \mu_k\nabla g_k\|/\|\nabla f\|$ with non-negative multipliers $\mu_k$ of
# the active constraints; and a sampled neighbourhood: random perturbations of the gain at radii
# $10^{-5}$ to $10^{-2}$ of its size, of which the feasible ones are checked for a smaller
# objective ({func}`ssclib.study.drf.evidence`). First what the method layer says
# of the returned gain: one more SLSQP start from it, and its loop's roots:

# %%
again = laws.mfdrf(m0.full, Phi, sc.zeta_l, MODES, M=M,
                   options=DRFOptions(start=mf.D, n_starts=1, local_samples=0))
lam = np.linalg.eigvals(laws.closed_loop_matrix(m0.full, mf.D)) / TIME_UNIT_CS
print(f"γ = {mf.gamma:.4f} lb-s/in.; one more start from it ends at {again.gamma:.4f}")
print(f"largest real part of the loop: {lam.real.max():.3f} 1/s")

# %% [markdown]
# The KKT conditions in sight: the active constraints recomputed from the gain, their gradients
# in the six free entries and $\gamma$, and non-negative multipliers by non-negative least
# squares ({func}`scipy.optimize.nnls`) on $\nabla\gamma = \sum_k \mu_k\nabla g_k$:

# %%
par = laws.GainParameterisation(3, 3)  # the six free entries of a symmetric D
zeta, dzeta = laws.damping_and_gradient(m0.full, mf.D, Phi, MODES, M=M)
s, ds = laws.smooth_abs(mf.D, mf.info["abs_eps"])  # the smoothed |d_ij| and its slope
z_act = np.flatnonzero(np.abs(zeta / sc.zeta_l - 1) < 1e-6)  # floors met exactly
r_act = np.flatnonzero(np.abs(s.sum(1) / mf.objective - 1) < 1e-6)  # rows at gamma
grads = [np.append(par.pullback(dzeta[j]), 0.0) for j in z_act]
grads += [np.append(par.pullback(-ds * (np.arange(3) == i)[:, None]), 1.0)
          for i in r_act]  # g = gamma - sum_j s(d_ij)
mu, res = nnls(np.array(grads).T, np.eye(par.size + 1)[-1])  # ∇γ = Σ μ ∇g
print("active floors: modes", mode_numbers_text(z_act + 1), "; active rows:",
      ", ".join(m0.full.actuators[i] for i in r_act))
print(f"multipliers {np.round(mu, 2)}; KKT residual {below(res, 1e-6)}")

# %% [markdown]
# The design's own evidence (in scaled variables; round-off-level quantities stated as bounds)
# and its active constraints with their multipliers:

# %% tags=["nbval-check-output", "hide-output"]
ACTIVE = {"constraint": "active constraint", "meaning": "meaning",
          "multiplier": "multiplier"}
display(show(study.drf.evidence(scenario, Design.MFDRF)))
show(study.drf.active_constraints(scenario, Design.MFDRF), ACTIVE, digits="g2")

# %% tags=["remove-input"]
eps = mf.info["abs_eps"]
kink = [e for e, v in zip(ENTRIES, upper(mf.D)) if abs(v) < eps]
zero_pub = [(e, v) for e, v, p in zip(ENTRIES, upper(mf.D), upper(paper.table1("MFDRF"))) if p == 0]
n_var = len(ENTRIES) + 1  # six gains and gamma
SUB = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")  # d57 -> d₅₇: plain text, no LaTeX
glue_all({"mf_nactive": len(mf.active), "mf_active": study.drf.active_text(scenario, Design.MFDRF),
          "mf_eps": eps,
          "mf_kink": ", ".join(f"d{e[1:].translate(SUB)}" for e in kink) or "no entry",
          "mf_zero_pub": " and ".join(f"d{e[1:].translate(SUB)}" for e, _ in zero_pub),
          "mf_zero_model": " and ".join(f"{v:.5f}" for _, v in zero_pub),
          "mf_nvar": n_var, "mf_ncond": len(mf.active) + len(kink),
          "mf_free": n_var - len(mf.active) - len(kink)})

# %% [markdown]
# {glue:text}`mf_nactive` constraints are active at the optimum: {glue:text}`mf_active`. Table 1
# gives {glue:text}`mf_zero_pub` as zero; ours are {glue:text}`mf_zero_model` lb-s/in., and
# {glue:text}`mf_kink` sits at the kink of $|x|$ (within the smoothing half-width
# $\varepsilon$ = {glue:text}`mf_eps:.1e` lb-s/in.). Active constraints and kinks give
# {glue:text}`mf_ncond` conditions on the {glue:text}`mf_nvar` unknowns (six gains and
# $\gamma$); the stationarity condition, which the KKT residual checks, fixes the remaining
# {glue:text}`mf_free`. The published gains sit at the same optimum: every MFDRF gain agrees with
# Table 1 within {glue:text}`mf_dD:.4f` lb-s/in. ({numref}`fig-ch3-gains`).
#
# ### Scaling the gain
#
# What the floor costs, seen from the roots: the loop $A - B(sD)C$ for the MFDRF gain scaled by
# $s$ from 0 (the open loop) to 2 ({numref}`fig-ch3-scale`):

# %%
scales = np.linspace(0.0, 2.0, 21)
roots = [np.linalg.eigvals(laws.closed_loop_matrix(m0.full, k * mf.D)) / TIME_UNIT_CS
         for k in scales]  # Eq. (31) for each scale, 1/s
anim = plots.drf.animate_gain_scaling(scales, roots, floor=sc.zeta_l,
                                      label="MFDRF gain")
glue("anim-ch3-scale", anim, display=False)
worst = max(r.real.max() for r in roots[1:])
print(f"{scales.size} scales; largest real part for s > 0: {worst:.3f} 1/s")

# %% [markdown]
# ```{glue:figure} anim-ch3-scale
# :name: fig-ch3-scale
#
# The roots of the 19 modes (upper half plane; real part in 1/s on a scale linear within
# 0.1 1/s of zero, imaginary part in rad/s) as the MFDRF gain is scaled from 0 to 2 times its
# value (press play or drag the slider); grey: the roots at every scale, dotted: the damping
# floor of Eq. (28), shaded: the unstable half plane. Every root leaves the imaginary axis as
# the gain grows from zero and none reaches the shaded half plane; at scale 1 the modes whose
# floors are active sit on the dotted line.
# ```
#
# **Self-check.** (1) Which conditions make the MFDRF point an optimum and not merely a point
# where SLSQP stopped? (2) In {numref}`fig-ch3-scale`, why does no root cross into the shaded
# half plane at any scale?
#
# ```{dropdown} Answers
# (1) It is feasible, the gradient of $\gamma$ is a non-negative combination of the gradients
# of the active constraints (KKT residual at round-off), and no sampled feasible neighbour is
# better. (2) $sD$ is positive definite for every $s > 0$, and colocated rate feedback with a
# positive definite gain only removes energy.
# ```
#
# ## LQDRF
#
# ### The exact optimum, and why it is weakly determined
#
# SLSQP finds the exact optimum of Eq. (34), from ten starts (`laws.lqdrf(m0.full, Phi,
# sc.zeta_l, Q, R, MODES, M=M, x0=sc.lqdrf_n_f, q_bounds=(sc.lqdrf_q_lower, sc.lqdrf_q_upper))`,
# kept by the study):

# %% tags=["nbval-check-output"]
EXACT = LQDRFVariant(exact=True)
ex = study.drf.variant(scenario, EXACT)  # the cached result of laws.lqdrf
print(f"beta = {ex.objective:.3f} at q = {ex.q:.0e}; J_i = {np.round(ex.J, 2)}")
print(ex.fallback_summary().replace("; ", "\n"))

# %% [markdown]
# Checked with the method layer: the indices of Eqs. (29)-(35) recomputed at the returned gain
# and $q$, the damping floors, and one more SLSQP start from the optimum:

# %%
J_ex = laws.rate_feedback_index(m0.full, ex.D, Q, R, m0.x0, ex.q)  # Eq. (35)
zeta_ex = m0.track(laws.closed_loop_matrix(m0.full, ex.D)).zeta[:sc.n_m]
again = laws.lqdrf(m0.full, Phi, sc.zeta_l, Q, R, MODES, M=M, x0=sc.lqdrf_n_f,
                   q_bounds=(sc.lqdrf_q_lower, sc.lqdrf_q_upper),
                   options=DRFOptions(start=ex.D, n_starts=1, local_samples=0))
print(f"β = max J_i = {J_ex.max():.3f} in.² cs; smallest ζ_j / ζ_L = "
      f"{(zeta_ex / sc.zeta_l).min():.4f}")
print(f"one more start: β = {again.objective:.3f}, q = {again.q:.0e}")

# %% [markdown]
# The design's evidence and active constraints:

# %% tags=["nbval-check-output", "hide-output"]
display(show(study.drf.evidence(scenario, EXACT)))
show(study.drf.active_constraints(scenario, EXACT), ACTIVE, digits="g2")

# %% tags=["remove-input"]
J_effort = rate_feedback_index(m0.full, ex.D, np.eye(38), sc.lq_r * np.eye(3), m0.x0, 0.0)
jmax = int(np.argmax(ex.J)) + 1
glue_all({"q_share": 1 - J_effort[jmax - 1] / ex.J[jmax - 1], "ex_jmax": jmax,
          "ex_active": study.drf.active_text(scenario, EXACT), "ex_q": f"{ex.q:g}",
          "ex_q_at_bound": "the lower bound" if np.isclose(ex.q, sc.lqdrf_q_lower) else "inside the range"})

# %% [markdown]
# The active constraints are {glue:text}`ex_active`: $q$ = {glue:text}`ex_q` is
# {glue:text}`ex_q_at_bound`. With it the index is almost pure control effort: $q\,x^TQx$
# contributes {glue:text}`q_share:.1e` of $\beta$ (mode {glue:text}`ex_jmax`'s index, the
# largest). For one lightly damped mode under rate feedback the control energy is fixed by the
# damping it is given: a mode with frequency $\omega$ and modal rate gain $g$ decays with
# $\zeta \approx g/(2\omega)$, and its control energy from a unit deflection is about
# $\int u^TRu\,dt \approx R\,g^2\omega^2/(4\zeta\omega) = R\,g\,\omega^2/2$, proportional to $g$
# and hence to $\zeta$. The smallest $\beta$ therefore wants mode {glue:text}`ex_jmax` exactly at
# its floor and little else: its index is nearly fixed by that floor, and the other gain
# directions change $\beta$ very little. The published gain shows how flat the objective is. On
# our model:

# %% tags=["nbval-check-output"]
Dpub = paper.table1("LQDRF")
Jpub = laws.rate_feedback_index(m0.full, Dpub, Q, R, m0.x0, ex.q)  # Eq. (35)
zpub = m0.track(laws.closed_loop_matrix(m0.full, Dpub)).zeta[:6]  # tracked, Eq. (31)
print(f"Table 1 gain: beta = {Jpub.max():.3f} "
      f"({100 * (Jpub.max() / ex.objective - 1):+.2f} % from the exact optimum)")
print(f"  damping of modes 1-6: {np.round(zpub, 4)}")
print(f"  largest gain difference from the exact optimum: "
      f"{np.abs(Dpub - ex.D).max():.4f} lb-s/in.")

# %% tags=["remove-input"]
glue_all({"pub_beta_pct": 100 * (Jpub.max() / ex.objective - 1), "pub_zeta6": zpub[5],
          "pub_ex_dD": np.abs(Dpub - ex.D).max(), "pub_beta_word": "below" if Jpub.max() < ex.objective else "above",
          "pub_z6_word": "a hair under" if zpub[5] < sc.zeta_l else "at or above"})

# %% [markdown]
# The published gain is {glue:text}`pub_beta_pct:.2f` % from the exact optimum in $\beta$ (it
# is {glue:text}`pub_beta_word` it because it sits {glue:text}`pub_z6_word` the floor of
# mode 6, $\zeta_6$ = {glue:text}`pub_zeta6:.4f` on our model), while its gains differ from the
# optimum's by up to {glue:text}`pub_ex_dD:.3f` lb-s/in., about as large as the gains
# themselves. On such a flat objective, the point an optimizer returns depends on how it
# approaches the optimum.
#
# ### The interior-penalty path
#
# An interior penalty method approaches the optimum from inside the feasible region, along the
# path of barrier minimizers $z(r)$. We follow the path on a finer grid of $r$ than the method
# visits: the standard schedule $r_0, 0.1\,r_0, \dots$ from $r_0$ = 0.1/{glue:text}`n_con` =
# {glue:text}`r0:.2e` over {glue:text}`path_cycles` cycles, with {glue:text}`path_more` more
# point(s) in each decade ({func}`ssclib.study.drf.barrier_path`; $r$ is a fraction
# of the objective at the start). {numref}`fig-ch3-path-gains` shows the six gains along it, {numref}`fig-ch3-path-beta`
# how far $\beta$ is from the exact optimum.

# %% tags=["remove-input"]
fine = study.drf.barrier_path(scenario)
r = np.array([c.r for c in fine.path])
c = study.drf.path_closest_to_table1(scenario, "log")
ext_path = study.drf.barrier_path(scenario, penalty="extended")
from ssclib.study.drf import LQDRF_PENALTY_PATHS

per_cycle, cycles = LQDRF_PENALTY_PATHS["log"]
glue_all({"path_cycles": cycles, "path_more": per_cycle - 1,
          "path_every": {1: "", 2: "second", 3: "third", 4: "fourth"}.get(per_cycle, f"{per_cycle}th")})

# %% mystnb={"figure": {"caption": "The six LQDRF gains along the log-barrier path (green), against the penalty multiplier r decreasing to the right: the gains of Table 1 (black dashed) are passed closest at the grey dotted line, and the path then runs on to the exact optimum (green dotted).", "name": "fig-ch3-path-gains"}} tags=["hide-input"]
fig, axes = plt.subplots(2, 3, figsize=style.figsize(4.6), sharex=True)
plots.plot_barrier_path(r, [upper(x.D) for x in fine.path], reference=upper(Dpub),
                        exact=upper(ex.D), closest=c.r, axes=axes.ravel(),
                        entry_labels=[f"{e} (lb-s/in.)" for e in ENTRIES])
for ax in axes[1]:
    ax.set_xlabel("r")
handles, labels = axes[0, 0].get_legend_handles_labels()
fig.legend(handles, labels, loc="lower center", ncol=4, frameon=False)
fig.tight_layout(rect=(0, 0.07, 1, 1))
plt.show()

# %% mystnb={"figure": {"caption": "How far the objective beta of the interior-penalty paths is above the exact optimum, against the penalty multiplier r (both axes logarithmic): the log barrier (filled diamonds) and NEWSUMT-A's extended penalty (open squares, a shorter path). A slope of 1 on these axes means beta approaches the optimum in proportion to r, a slope of 1/2 in proportion to its square root. Grey dotted: the log barrier's cycle closest to Table 1.", "name": "fig-ch3-path-beta"}} tags=["hide-input"]
fig, ax = plt.subplots(figsize=style.figsize(3.4))
ext = ([x.r for x in ext_path.path], [x.beta for x in ext_path.path])
plots.plot_path_objective({"log barrier": (r, [x.beta for x in fine.path]),
                           "extended penalty (NEWSUMT-A)": ext},
                          ex.objective, ax=ax, closest=c.r)
plt.show()

# %% [markdown]
# The cycle of the path closest to Table 1:

# %% tags=["nbval-check-output"]
print(f"r = {c.r:.1e}: "
      f"beta {100 * (c.beta / ex.objective - 1):.2f} % above the exact optimum")
print(f"largest gain difference from Table 1: "
      f"{np.abs(c.D - Dpub).max():.4f} lb-s/in.")
table2 = published.table(2, wide=True)["LQDRF"].to_numpy()
closest = pd.DataFrame({"mode": range(1, 7), "path": c.zeta, "paper": table2})
show(closest,
     {"mode": "mode", "path": "damping at that cycle", "paper": "Table 2, LQDRF"},
     index="mode")

# %% tags=["remove-input"]
ratio = np.asarray(c.zeta) / sc.zeta_l - 1  # distance of each mode from its floor at that cycle
jmax_path = sorted({int(np.argmax(x.J)) + 1 for x in fine.path})
glue_all({"path_r": f"{c.r:.1e}", "path_dist": study.drf.gain_distance(c.D),
          "path_beta_pct": 100 * (c.beta / ex.objective - 1), "path_far": int(np.argmax(ratio)) + 1,
          "path_near": int(np.argmin(ratio)) + 1, "path_z_near": c.zeta[int(np.argmin(ratio))],
          "path_jmax": mode_numbers_text(jmax_path), "n_path": len(fine.path),
          "ext_inside": "above" if all(b.beta > a.beta for a in fine.path for b in ext_path.path
                                       if a.r == b.r) else "not always above"})


def slope(path):  # d log(beta - beta*) / d log r, least squares over the path
    x = np.log([p.r for p in path])
    return np.polyfit(x, np.log([p.beta / ex.objective - 1 for p in path]), 1)[0]


glue_all({"slope_log": slope(fine.path), "slope_ext": slope(ext_path.path)})

# %% [markdown]
# Along the path every constrained mode but one is kept away from its floor by the barrier, mode
# {glue:text}`path_far` most (it is cheap to damp); mode {glue:text}`path_near`, whose index
# sets $\beta$ (the largest index is mode {glue:text}`path_jmax`'s at every one of the
# {glue:text}`n_path` cycles), is pressed closest to its floor ($\zeta$ =
# {glue:text}`path_z_near:.4f` at the closest cycle). The gains then shrink towards the exact
# optimum as $r \to 0$. At $r$ = {glue:text}`path_r` (dotted line) the path passes within
# {glue:text}`path_dist:.3f` lb-s/in. of every published gain, with $\beta$
# {glue:text}`path_beta_pct:.2f` % above the exact optimum and the damping ratios above
# (compare Table 2's LQDRF column). The published point itself is not on the path (its $\beta$
# is {glue:text}`pub_beta_pct:.2f` % from the optimum), but it has the path's character: the
# floors of the other modes far inside, a point a penalty method returns when stopped early on a
# flat objective, not the exact optimum of Eq. (34).
#
# Where does a SUMT stopping rule end this path? The standard schedule ($r_0 = 0.1/m$, factor
# 0.1) visits every {glue:text}`path_every` point of the path; the table gives the cycle at which the rule
# "relative change of $\beta$ at most tol" stops, for several tolerances
# ({func}`ssclib.study.drf.stopping_sensitivity`):

# %% tags=["nbval-check-output"]
cols = {"tol": "tol", "cycle": "stops at cycle", "r": "r", "beta": "β (in.² cs)",
        "max |D - D_Table1|": "max |D - D_Table 1| (lb-s/in.)",
        **{f"zeta {k}": f"ζ{k}" for k in range(1, 7)}}
show(study.drf.stopping_sensitivity(scenario), cols,
     digits={"tol": "g1", "stops at cycle": 0, "r": "g2", "β (in.² cs)": 3})

# %% [markdown]
# The design itself runs the method with the standard tolerance: its own cycles, started each
# from the previous one, are the path's points at the same $r$ (a barrier minimizer depends on
# $r$ alone; {func}`ssclib.study.drf.path_schedule_agreement` measures it).

# %% tags=["nbval-check-output"]
lq = study.drf.design(scenario, Design.LQDRF)
agree = study.drf.path_schedule_agreement(scenario)
print(f"{len(lq.path)} cycles, stopped at r = {lq.info['r']:.1e}; q = {lq.q:g}")
print(f"beta = {lq.objective:.3f} "
      f"({100 * (lq.objective / ex.objective - 1):.3f} % above the exact optimum)")
print(f"largest gain difference from the path: {below(agree['gain'], 1e-5)} lb-s/in.")
print(lq.fallback_summary())
show(study.drf.evidence(scenario, Design.LQDRF))

# %% tags=["remove-input"]
glue_all({"lq_dD": study.drf.gain_distance(lq.D), "lq_beta_pct": 100 * (lq.objective / ex.objective - 1),
          "lq_ex_dD": np.abs(lq.D - ex.D).max(), "lq_trials": lq.info["unstable_trials"],
          "lq_ncycles": len(lq.path), "lq_active": study.drf.active_text(scenario, Design.LQDRF)})

# %% [markdown]
# The interior point is strictly feasible: its only active constraint is {glue:text}`lq_active`,
# where the method fixes $q$, so the active-set KKT test does not apply. Its evidence is the
# perturbed KKT condition $\nabla\beta = \sum_j (r/g_j)\nabla g_j$, met to the residual above,
# and the last decrement (the predicted decrease of the barrier function by one more
# quasi-Newton step). The neighbourhood check, asked of this point, does find better feasible
# points nearby: the exact optimum is one of them. On the way, {glue:text}`lq_trials` trial
# points of the line searches made the loop unstable (they leave $D > 0$); each got the
# substitute index $10^3\beta_0$, a value the line search steps back from, as it does from any
# point where the barrier is infinite.
#
# ### The paper's penalty function
#
# NEWSUMT-A does not use the log barrier but the quadratic extended interior penalty
# ({func}`ssclib.optim.sumt.extended_penalty`): $p(g) = 1/g$ above a transition
# $g_0 = c\sqrt{r}$ and a quadratic below it, so that Newton steps may leave the feasible
# region. Its multipliers are $\mu_j = r/g_j^2$: a constraint approaches its bound only as
# $\sqrt r$, and the path runs further inside than the log barrier's: in
# {numref}`fig-ch3-path-beta` its $\beta$ is {glue:text}`ext_inside` the log barrier's at every
# common $r$, and the excess of $\beta$ over the optimum falls with a slope of
# {glue:text}`slope_ext:.2f` against $r$, the log barrier's with {glue:text}`slope_log:.2f`.
# Where each path comes closest to Table 1, and where each
# method stops with the same standard settings
# ({func}`ssclib.study.drf.penalty_comparison`; $\beta$ against the exact optimum,
# gains against Table 1, damping of modes 1-6 against Table 2):

# %% tags=["nbval-check-output"]
pen = study.drf.penalty_comparison(scenario)
show(pen, {"penalty": "penalty", "point": "point", "r": "r", "cycles": "cycles",
           "beta above optimum %": "β above the optimum (%)",
           "max |D - D_Table1|": "max |D - D_Table 1| (lb-s/in.)",
           "max |zeta - zeta_Table2|": "max |ζ - ζ_Table 2|"},
     digits={"r": "g2", "cycles": 0, "β above the optimum (%)": 3})

# %% tags=["remove-input"]
pc = pen.set_index(["penalty", "point"])
ext_c, log_c = pc.loc[("extended", "closest to Table 1")], pc.loc[("log", "closest to Table 1")]
glue_all({"pen_ext_dist": ext_c["max |D - D_Table1|"], "pen_ext_dz": ext_c["max |zeta - zeta_Table2|"],
          "pen_ext_beta": ext_c["beta above optimum %"],
          "pen_ext_std": pc.loc[("extended", "standard stop"), "max |D - D_Table1|"],
          "pen_closer": "closer to" if ext_c["max |D - D_Table1|"] < log_c["max |D - D_Table1|"] else "no closer to"})

# %% [markdown]
# The paper's penalty function passes {glue:text}`pen_closer` the published gain, within
# {glue:text}`pen_ext_dist:.4f` lb-s/in. of every entry and {glue:text}`pen_ext_dz:.4f` of every
# Table 2 damping ratio, but at a point where $\beta$ is still {glue:text}`pen_ext_beta:.1f` %
# above the optimum, while the published gain's $\beta$ is {glue:text}`pub_beta_pct:.2f` % from
# it. The published point is therefore not a point of either path: it has mode 6's floor
# converged and the other floors left far inside, which is what a penalty method stopped early on
# a flat valley returns, with settings the paper does not give. With the same standard settings
# both penalty functions run on to the exact optimum ({glue:text}`pen_ext_std:.4f` lb-s/in. from
# Table 1).
#
# **The result depends on the stopping tolerance, and we do not tune it.** With the standard
# tolerance the method runs to within {glue:text}`lq_beta_pct:.3f` % of the exact optimum, and
# its gains are those of the exact optimum (within {glue:text}`lq_ex_dD:.4f` lb-s/in.; up to
# {glue:text}`lq_dD:.3f` lb-s/in. from Table 1). Only the loosest tolerance of the table (first
# row) stops at the cycle closest to the published gains ({numref}`ex-ch3-stop` tries it). The
# project's `LQDRF` design is the interior-penalty solution with the standard settings; the
# tables also carry `LQDRF (exact optimum)` and the Table 1 gain on our model, and the comparisons
# below keep the three apart. Since the interior solution and the exact optimum nearly coincide
# here, the differences from the paper's LQDRF columns are differences of the optimizer's
# stopping point, not of the model: the Table 1 gain reproduces the paper's LQDRF damping and
# roots closely on our model (Tables 2 and 4 below).
#
# **Self-check.** (1) Why can two LQDRF gains that differ by as much as the gains themselves
# have nearly the same $\beta$? (2) Why does an interior-penalty method stopped early return a
# point whose damping ratios lie above their floors?
#
# ```{dropdown} Answers
# (1) $\beta$ is nearly pure control effort and is set by one mode's damping floor; the other
# gain directions hardly change it, so the objective is flat along them.
# (2) The barrier term $-r\sum\log g_j$ keeps every constraint away from its bound by an amount
# that shrinks with $r$; stopped at a large $r$, every floor is still well inside.
# ```
#
# ## Table 1: the gains
#
# The free entries of the symmetric gains, in lb-s/in. ({numref}`fig-ch3-gains`; $d_{57}$ is
# the gain from the sensor at grid point 7 to the actuator at grid point 5). `model` is the
# project's design (MFDRF: SLSQP; LQDRF: interior penalty):

# %% tags=["nbval-check-output"]
gains = {"MFDRF paper": paper.table1("MFDRF"), "MFDRF model": mf.D, "LQDRF paper": Dpub,
         "LQDRF model": lq.D, "LQDRF exact optimum": ex.D}
t1 = pd.DataFrame({"entry": ENTRIES, **{k: upper(v) for k, v in gains.items()}})
show(t1, {"entry": "entry", **{k: f"{k} (lb-s/in.)" for k in gains}}, index="entry")

# %% mystnb={"figure": {"caption": "The six free entries of the MFDRF and LQDRF gains against Table 1 (black crosses). MFDRF (blue circles) sits on the published gains; the LQDRF design (green diamonds) and its exact optimum (open diamonds, on top of it) differ from them by about as much as the gains themselves, while the cycle of the interior-penalty path closest to Table 1 (green triangles) comes near them.", "name": "fig-ch3-gains"}} tags=["hide-input"]
fig, axes = plt.subplots(1, 2, figsize=style.figsize(4.0), sharey=True)
CLOSEST = "LQDRF path, closest to Table 1"
panels = {"MFDRF": {"MFDRF": upper(mf.D), "paper": upper(paper.table1("MFDRF"))},
          "LQDRF": {"LQDRF": upper(lq.D), "LQDRF (exact optimum)": upper(ex.D),
                    CLOSEST: upper(c.D), "paper": upper(Dpub)}}
plots.plot_drf_gains(panels, ENTRIES, axes=axes,
                     styles={CLOSEST: {"marker": "^", "mfc": "none"}})
fig.tight_layout()
plt.show()

# %% [markdown]
# The paper finds the LQDRF gains "substantially larger than for the MFDRF design". The size of
# each gain: its norm and its largest actuator force ratio $\max_i \sum_j |d_{ij}|$:

# %% tags=["nbval-check-output", "hide-output"]
sizes = pd.DataFrame([(k, np.linalg.norm(D), np.abs(D).sum(1).max(), D[0, 0])
                      for k, D in gains.items()],
                     columns=["gain", "norm", "force", "d55"])
show(sizes, {"gain": "gain", "norm": "norm of D (lb-s/in.)",
             "force": "largest row sum of |D| (lb-s/in.)", "d55": "d55 (lb-s/in.)"})

# %% tags=["remove-input"]
sz = sizes.set_index("gain")
g_mf = np.abs(mf.D - paper.table1("MFDRF")).max()
glue_all({"mf_dD": g_mf,
          "size_norm": "larger" if sz.loc["LQDRF model", "norm"] > sz.loc["MFDRF model", "norm"] else "smaller",
          "size_force": "larger" if sz.loc["LQDRF model", "force"] > sz.loc["MFDRF model", "force"] else "smaller",
          "size_ratio_model": sz.loc["LQDRF model", "norm"] / sz.loc["MFDRF model", "norm"],
          "size_ratio_paper": sz.loc["LQDRF paper", "norm"] / sz.loc["MFDRF paper", "norm"],
          "size_d55": "smaller" if sz.loc["LQDRF model", "d55"] < sz.loc["MFDRF model", "d55"] else "larger"})

# %% [markdown]
# The MFDRF gains agree with Table 1 within {glue:text}`mf_dD:.4f` lb-s/in. Our LQDRF gain is
# {glue:text}`size_norm` in norm ({glue:text}`size_ratio_model:.2f` times MFDRF's; Table 1:
# {glue:text}`size_ratio_paper:.2f` times) and {glue:text}`size_force` in the largest actuator
# force, and its gain at grid point 5 is {glue:text}`size_d55` than MFDRF's: the exact optimum
# spends only what mode 6's floor demands.
#
# ## The guarantee on all 19 modes
#
# With no damping in modes 7-19 (the paper's model), the largest real part of the 19 modes of
# each loop, and of loops with random positive definite gains of the same size:

# %% tags=["nbval-check-output"]
rng = np.random.default_rng(3)
random_D = [X @ X.T + 1e-3 * np.eye(3) for X in 0.05 * rng.standard_normal((200, 3, 3))]
rp = [np.linalg.eigvals(laws.closed_loop_matrix(m0.full, D)).real.max()
      / TIME_UNIT_CS for D in random_D]
stable = study.drf.stability_table(scenario)
stable.loc[len(stable)] = (f"{len(random_D)} random gains D > 0", max(rp), np.nan,
                           max(rp) < 0)
show(stable, {"gain": "gain", "largest real part": "largest real part (1/s)",
              "mode": "its mode", "stable": "stable"},
     digits={"largest real part (1/s)": "g3", "its mode": 0},
     highlight={"largest real part (1/s)": lambda v: v >= 0})

# %% [markdown]
# {numref}`fig-ch3-margins` puts the stability margins $-\mathrm{Re}\,\lambda$ of the 19 modes
# of the two designs beside those of the reduced-model LQG of chapter 2 (same zero damping in
# modes 7-19).

# %% mystnb={"figure": {"caption": "Stability margins of the 19 modes with no damping in modes 7-19: MFDRF (blue circles), the LQDRF design (green diamonds), the Table 1 LQDRF gain on the model (open green diamonds) and the reduced-model LQG of chapter 2 (red triangles). Rate feedback keeps every unmodelled mode (right of the dotted line) well damped; the LQG leaves them near the imaginary axis, and a negative margin (shaded) is an unstable mode. The vertical axis is logarithmic above 0.001 1/s and linear below.", "name": "fig-ch3-margins"}} tags=["hide-input"]
def real_parts(D):  # 1/s, of the 19 tracked modes under u = -D y (Eq. 31)
    return m0.track(laws.closed_loop_matrix(m0.full, D)).roots.real / TIME_UNIT_CS


margins = {"MFDRF": real_parts(mf.D), "LQDRF": real_parts(lq.D),
           "LQDRF (Table 1 gain)": real_parts(Dpub),
           "LQG (reduced model, 3 sensors)":
               study.lq.loop(scenario, Design.LQG).roots.real}
fig, ax = plt.subplots(figsize=style.figsize(4.0))
plots.plot_stability_margins(margins, ax=ax, linthresh=1e-3,
                             styles={"LQDRF (Table 1 gain)": {"mfc": "none"}})
fig.tight_layout()
plt.show()

# %% tags=["remove-input"]
drf_hi = {k: -margins[k][6:] for k in ("MFDRF", "LQDRF")}
weakest = min(drf_hi, key=lambda k: drf_hi[k].min())
n_comparable = {k: int(np.sum(drf_hi[k] >= (-margins[k][:6]).min())) for k in drf_hi}
lqg_hi = margins["LQG (reduced model, 3 sensors)"][6:]
glue_all({"min_margin": drf_hi[weakest].min(), "min_margin_mode": int(7 + np.argmin(drf_hi[weakest])),
          "min_margin_design": weakest, "n_comp_mf": n_comparable["MFDRF"], "n_comp_lq": n_comparable["LQDRF"],
          "lqg_small": np.abs(lqg_hi[4:]).max(),
          "lqg_unstable": mode_numbers_text([7 + i for i in np.flatnonzero(lqg_hi > 0)]),
          "all_stable": "every loop is stable" if stable["stable"].all() else "not every loop is stable",
          "n_random": len(random_D)})

# %% [markdown]
# With either design and with the Table 1 gains, {glue:text}`all_stable`, and so are the
# {glue:text}`n_random` loops with random positive definite gains: the guarantee. Rate feedback
# gives every unmodelled mode a margin of at least {glue:text}`min_margin:.2f` 1/s (the smallest
# in mode {glue:text}`min_margin_mode`, {glue:text}`min_margin_design`);
# {glue:text}`n_comp_mf` unmodelled modes of MFDRF and {glue:text}`n_comp_lq` of LQDRF have a
# margin at least that of the least damped controlled mode. The reduced LQG leaves modes 11-19
# within {glue:text}`lqg_small:.3f` 1/s of the imaginary axis and destabilizes modes
# {glue:text}`lqg_unstable`.
#
# ## Table 2: closed-loop damping
#
# Damping ratios of modes 1-6 (dimensionless; no damping in modes 7-19). The columns `Table 1 D` are the
# published gains on our model, beside the paper's values for the same gains, so that model
# minus paper is the difference of the models alone:

# %% tags=["nbval-check-output"]
show(study.drf.comparison(scenario, 2), index="mode")

# %% tags=["remove-input"]
def max_abs_diff(df, design):
    x = df[df.design == design]
    return float((x.model - x.paper).abs().max())


t2 = study.drf.table2(scenario)
glue_all({"t2_mf": max_abs_diff(t2, "MFDRF"), "t2_lq": max_abs_diff(t2, "LQDRF"),
          "t2_mfp": max_abs_diff(t2, "MFDRF (published D)"), "t2_lqp": max_abs_diff(t2, "LQDRF (published D)"),
          "t2_lq_mode": int(t2[t2.design == "LQDRF"].assign(d=lambda x: (x.model - x.paper).abs())
                            .sort_values("d")["mode"].iloc[-1]),
          "t2_lq_floor": mode_numbers_text([k + 1 for k, z in enumerate(study.drf.tracking(scenario, lq.D).zeta[:6])
                                            if z < 1.05 * sc.zeta_l]),
          "pub_above": mode_numbers_text([k + 1 for k, z in enumerate(zpub) if z > 1.25 * sc.zeta_l])})

# %% [markdown]
# MFDRF damping agrees within {glue:text}`t2_mf:.4f` (the Table 1 gain within
# {glue:text}`t2_mfp:.4f`). The LQDRF design does not reproduce the paper's column (up to
# {glue:text}`t2_lq:.2f` off, in mode {glue:text}`t2_lq_mode`): it keeps modes
# {glue:text}`t2_lq_floor` within 5 % of their floors, where the paper's gain keeps modes
# {glue:text}`pub_above` more than 25 % above theirs. The published LQDRF gain on our model reproduces the column within
# {glue:text}`t2_lqp:.4f`: the model is not the cause.
#
# ## Table 3: performance indices
#
# Evaluated as the paper did for its Table 3: $Q = I$, $R = 0.22\,I$ and $q = 1$ (not the
# design's $q$), with damping {glue:text}`z3` added to modes 7-19 (indices in in.² cs):

# %% tags=["nbval-check-output"]
show(study.drf.comparison(scenario, 3, unit="in.² cs"), digits=1, index="mode")

# %% tags=["remove-input"]
t3 = study.drf.table3(scenario)
J3 = t3.pivot(index="mode", columns="design", values="model")
lq3 = study.lq.table3(scenario)
lqg_label = [d for d in lq3.design.unique() if d.startswith("LQG (higher")][0]
Jlqg = lq3[lq3.design == lqg_label].model.to_numpy()
t3p = published.table(3, wide=True)
paper_ok = [k for k in (1, 2, 3, 4, 6) if t3p.loc[k, "LQDRF"] <= t3p.loc[k, "MFDRF"]]


def not_above(d, base):
    return [k for k in (1, 2, 3, 4, 6) if J3.loc[k, d] <= J3.loc[k, base]]


e_pub = t3[t3.design.str.endswith("(published D)") & t3["mode"].isin([4, 5, 6])]["error %"]
glue_all({"z3": sc.higher_mode_damping_table3, "j3_paper_ok": mode_numbers_text(paper_ok),
          "j3_lq_ok": mode_numbers_text(not_above("LQDRF", "MFDRF")),
          "j3_ex_ok": mode_numbers_text(not_above("LQDRF (exact optimum)", "MFDRF")),
          "j3_pub_ok": mode_numbers_text(not_above("LQDRF (published D)", "MFDRF (published D)")),
          "j3_lq2_margin": 100 * (1 - J3.loc[2, "LQDRF"] / J3.loc[2, "MFDRF"]),
          "j3_ex2": 100 * (J3.loc[2, "LQDRF (exact optimum)"] / J3.loc[2, "MFDRF"] - 1),
          "j3_lq_max": J3["LQDRF"].max(), "j3_lqg_max": Jlqg.max(), "j3_lq2": J3.loc[2, "LQDRF"],
          "j3_lqp2": J3.loc[2, "LQDRF (published D)"], "j3_paper2": t3p.loc[2, "LQDRF"],
          "j3_lq_vs_lqg": "below" if J3["LQDRF"].max() < Jlqg.max() else "above",
          "j3_lqg_damping": study.lq.table3_lqg_damping(scenario), "j3_pub_lo": e_pub.min(),
          "j3_pub_hi": e_pub.max()})

# %% [markdown]
# The paper finds LQDRF better than MFDRF in modes {glue:text}`j3_paper_ok`. Measured with
# $q = 1$, the flat directions of the design problem are no longer flat: the published gain,
# which damps modes {glue:text}`pub_above` well above their floors, has a mode 2 index of
# {glue:text}`j3_lqp2:.0f` (paper {glue:text}`j3_paper2:.0f`), our LQDRF design
# {glue:text}`j3_lq2:.0f`. Our design is not above MFDRF in modes {glue:text}`j3_lq_ok` (in mode
# 2 by a margin of {glue:text}`j3_lq2_margin:.1f` %; the exact optimum is not above it in modes
# {glue:text}`j3_ex_ok`, and is {glue:text}`j3_ex2:.1f` % from it in mode 2); the Table 1 gains
# on our model keep the paper's order in modes {glue:text}`j3_pub_ok`. The largest LQDRF index,
# {glue:text}`j3_lq_max:.0f`, is {glue:text}`j3_lq_vs_lqg` the largest index of the LQG of our
# model ({glue:text}`j3_lqg_max:.0f`; chapter 2 explains why it needs damping
# {glue:text}`j3_lqg_damping:.3f` in modes 7-19). The model differences show in the Table 1 gain
# columns: in modes 4-6 both are {glue:text}`j3_pub_lo:.0f` to {glue:text}`j3_pub_hi:.0f` % from
# the paper, as the LQ indices of chapter 2 are.
#
# ## Table 4: roots of the 19 modes
#
# Real parts in 1/s (no damping in modes 7-19):

# %% tags=["nbval-check-output"]
show(study.drf.comparison(scenario, 4, exact=False, unit="1/s"), digits="g3",
     index="mode")

# %% [markdown]
# The errors of the real parts against Table 4, gain by gain:

# %% tags=["nbval-check-output", "hide-output"]
errors = study.drf.root_errors(scenario)
show(errors, {"gain": "gain", "median 1-6": "median |error|, modes 1-6 (%)",
              "largest 1-6": "largest |error|, modes 1-6 (%)",
              "median 7-19": "median |error|, modes 7-19 (%)",
              "stable": "all stable"}, digits=1)

# %% tags=["remove-input"]
er = errors.set_index("gain")
glue_all({"t4_mf_max": er.loc["MFDRF", "largest 1-6"], "t4_hi_lo": er["median 7-19"].min(),
          "t4_hi_hi": er["median 7-19"].max(),
          "t4_stable": "every root of every DRF loop of the table is stable" if errors["stable"].all()
          else "some root of a DRF loop of the table is unstable"})

# %% [markdown]
# The MFDRF roots of modes 1-6 agree within {glue:text}`t4_mf_max:.1f` %. For modes 7-19 a
# root's real part depends on the mode's shape at the three pairs, which chapter 1's
# reconstruction fitted only through frequencies, so the median errors are
# {glue:text}`t4_hi_lo:.0f` to {glue:text}`t4_hi_hi:.0f` % for the designs and the Table 1 gains
# alike: a model difference. And {glue:text}`t4_stable`.
#
# ## The number of initial conditions
#
# The paper repeated the LQDRF design with $n_f = 3$ and 9 and found "only small variations in
# the damping ratios and performance indices". The exact optima for the three $n_f$
# ({func}`ssclib.study.drf.nf_sensitivity`; for $n_f = 3$ and 9, SLSQP started from
# the design's gain), beside the design itself (interior penalty, $n_f$ = {glue:text}`n_f`);
# $\beta$ and the damping:

# %% tags=["nbval-check-output"]
design_row = study.drf.nf_sensitivity(scenario, ["interior penalty"],
                                      n_f_values=[sc.lqdrf_n_f])
nf = pd.concat([design_row, study.drf.nf_sensitivity(scenario, ["exact optimum"])])
show(nf, {"n_f": "n_f", "method": "method", "beta": "β (in.² cs)",
          **{f"zeta {k}": f"ζ{k}" for k in range(1, 7)}}, digits={"β (in.² cs)": 3})

# %% [markdown]
# and the Table 3 indices of modes 1-6 ($q = 1$, in.² cs):

# %% tags=["nbval-check-output", "hide-output"]
show(nf, {"n_f": "n_f", "method": "method",
          **{f"J {k}": f"J{k} (in.² cs)" for k in range(1, 7)}}, digits=1)

# %% tags=["remove-input"]
ip = nf[nf.method == "interior penalty"].set_index("n_f")
exn = nf[nf.method == "exact optimum"].set_index("n_f")
n6 = sc.lqdrf_n_f
glue_all({"nf_agree": 100 * abs(ip.loc[n6, "beta"] / exn.loc[n6, "beta"] - 1),
          "nf_z1_3": exn.loc[3, "zeta 1"], "nf_z1_9": exn.loc[9, "zeta 1"], "nf_j2_6": exn.loc[n6, "J 2"],
          "nf_j2_9": exn.loc[9, "J 2"], "nf_j2_word": "improves" if exn.loc[9, "J 2"] < exn.loc[n6, "J 2"] else "worsens"})

# %% [markdown]
# For $n_f$ = {glue:text}`n_f` the design and the exact optimum differ in $\beta$ by
# {glue:text}`nf_agree:.3f` %, within the stopping tolerance (`study.drf.nf_sensitivity(scenario)`
# computes the interior-penalty designs for the other $n_f$ too). $\beta$ is the largest index
# over the design's own initial conditions, so it is not comparable between rows; with
# $n_f = 9$ the high modes 7-9 enter and their control effort shapes the gains: mode 1's damping
# is {glue:text}`nf_z1_3:.2f` with $n_f = 3$ and {glue:text}`nf_z1_9:.2f` with $n_f = 9$, and
# the mode 2 index {glue:text}`nf_j2_word` ({glue:text}`nf_j2_6:.0f` with $n_f = 6$,
# {glue:text}`nf_j2_9:.0f` with $n_f = 9$). These variations are larger than the paper's
# "small", which fits the degeneracy above: a different $n_f$ moves the optimum along
# directions the objective hardly sees.
#
# ## Table 5: the energy weight
#
# The LQDRF design evaluated with the $Q$ of Eq. (36) and $R = rI$ with the $r$ of the 3 % rule
# for that $Q$ (the reading chapter 2 uses for Table 5: {glue:text}`t5_reading`), $q = 1$,
# indices in in.² cs:

# %% tags=["nbval-check-output"]
show(study.drf.comparison(scenario, 5, unit="in.² cs"), digits=1, index="mode")

# %% tags=["remove-input"]
t5 = study.drf.table5(scenario)
e5 = t5.set_index(["design", "mode"])["error %"]
t5p = published.table(5, wide=True)
lqr5 = study.lq.table5(scenario).query("design == 'LQR'").set_index("mode")["model"]
pub5 = t5[t5.design == "LQDRF (published D)"].set_index("mode")["model"]
glue_all({"t5_pub_lo": e5["LQDRF (published D)"].abs().min(), "t5_pub_hi": e5["LQDRF (published D)"].abs().max(),
          "t5_lq_lo": e5["LQDRF"].abs().min(), "t5_lq_hi": e5["LQDRF"].abs().max(),
          "t5_lq_mode": int(e5["LQDRF"].abs().idxmax()),
          "t5_paper_loss": 100 * (t5p["LQDRF"] / t5p["LQR"] - 1).abs().max(),
          "t5_pub_loss": 100 * (pub5 / lqr5 - 1).max(), "t5_reading": scenario.describe("table5_r")})

# %% [markdown]
# Against the paper's LQDRF column, the Table 1 gain on our model is off by
# {glue:text}`t5_pub_lo:.0f` to {glue:text}`t5_pub_hi:.0f` %, our design by
# {glue:text}`t5_lq_lo:.0f` to {glue:text}`t5_lq_hi:.0f` % (largest in mode
# {glue:text}`t5_lq_mode`, for the same reason as in Table 3). The last column evaluates our
# design with the other reading of $R$. The paper does not state how its Table 5 LQDRF column was
# obtained (the gain of Table 1, designed with $Q = I$, or a design with the energy $Q$); we
# evaluate the $Q = I$ designs, the project's and the published one. Since the paper's LQDRF
# column is within {glue:text}`t5_paper_loss:.0f` % of its LQR column in every mode, while the
# published $Q = I$ gain on our model is up to {glue:text}`t5_pub_loss:.0f` % above our LQR, a
# redesign with the energy $Q$ is the likelier reading; the paper gives no gain for it.
#
# **Self-check.** (1) Why does the chapter evaluate the published gains on its own model
# beside its own designs? (2) The modes 7-19 roots differ from Table 4 by tens of per cent for
# the designs and the published gains alike: a difference of the model or of the optimizer?
#
# ```{dropdown} Answers
# (1) Model minus paper for the same gain is the difference of the models alone; design minus
# published gain on the same model is the difference of the optimizers.
# (2) Of the model: the published gains show it too, and a root's real part in modes 7-19
# depends on the mode shapes at the pairs, which chapter 1 fitted only through frequencies.
# ```
#
# ## What the optimizers did
#
# Iterations, evaluations, gradients, starts or penalty cycles, and the fallbacks of each
# design (timings are of this machine and not checked):

# %% tags=["hide-output"]
rows = []
for name, d in (("MFDRF (SLSQP)", mf), ("LQDRF (interior penalty)", lq),
                ("LQDRF (exact optimum, SLSQP)", ex)):
    rows.append((name, d.nit, d.nfev, d.njev, len(d.starts) or len(d.path),
                 d.info["failed_starts"], d.info["unstable_trials"], d.wall_time))
runs = pd.DataFrame(rows, columns=["design", "nit", "nfev", "njev", "n", "failed",
                                   "trials", "time"])
show(runs, {"design": "design", "nit": "iterations", "nfev": "evaluations",
            "njev": "gradients", "n": "starts or cycles", "failed": "failed starts",
            "trials": "substitute indices", "time": "time (s)"}, digits=2)

# %% [markdown]
# ### Exact against finite-difference gradients
#
# Both methods spend most of their time in gradients. At the exact optimum, the gradients of the
# six indices and of the six damping ratios with respect to the six free gains, exactly and by
# central differences, which cost two evaluations per gain
# ({func}`ssclib.study.drf.gradient_check`; the times are this machine's and not
# checked):

# %% tags=["hide-output"]
grad = study.drf.gradient_check(scenario)
grad["agreement"] = [below(x, 1e-5) for x in grad["difference"]]
show(grad, {"quantity": "gradient of", "exact (ms)": "exact (ms)",
            "finite differences (ms)": "finite differences (ms)",
            "evaluations": "evaluations (finite differences)",
            "agreement": "largest relative difference"}, digits=1)

# %% tags=["remove-input"]
gg = grad.set_index("quantity")
speed = gg["finite differences (ms)"] / gg["exact (ms)"]
glue_all({"fd_ratio_J": f"{speed.iloc[0]:.0f}", "fd_ratio_z": f"{speed.iloc[1]:.0f}",
          "fd_evals": int(gg["evaluations"].iloc[0]), "n_f_grad": sc.lqdrf_n_f})

# %% [markdown]
# The two agree to the truncation error of the differences. The exact gradient of a damping
# ratio comes with the eigendecomposition that the constraint needs anyway (left
# eigenvectors): on this run it was about {glue:text}`fd_ratio_z` times faster than the
# {glue:text}`fd_evals` evaluations of the differences. That of the indices costs one more
# Lyapunov solve per initial condition ({glue:text}`n_f_grad` here), while the differences need
# only one per evaluation (for all initial conditions at once): on this run it was about
# {glue:text}`fd_ratio_J` times faster. Whole designs run both ways with
# `DRFOptions(gradient="fd")` ({class}`ssclib.laws.DRFOptions`).

# %% [markdown]
# (sec-ch3-try-it)=
# ## Try it
#
# Every setting of the table at the top of the chapter is a field of the scenario, and
# `scenario.replace(...)` gives a new scenario with a changed one, whose designs and tables are
# computed afresh (each scenario has its own results in the cache); `scenario.describe(name)`
# says where a setting comes from. For this chapter:
#
# * `zeta_l` and `n_m` (paper): the damping floor and the number of constrained modes, e.g.
#   `study.drf.design(scenario.replace(zeta_l=0.04), Design.MFDRF)` ({numref}`ex-ch3-floor`);
# * `lqdrf_n_f` (paper) and `lqdrf_n_f_checks`: the initial conditions of LQDRF;
# * `lqdrf_q_lower` (paper), `lqdrf_q_upper` (choice): the range searched for $q$ (the paper's
#   0.0001 is read as the lower bound; {numref}`ex-ch3-q`);
# * `mfdrf_starts` (choice): the number of MFDRF starts (fewer than 10 may miss the better
#   optimum);
# * `lqdrf_sumt` (choice): the interior-penalty settings, a
#   {class}`ssclib.optim.sumt.SUMTOptions`: `tol` (the stopping rule), `factor`, `r0`,
#   `penalty="extended"` (NEWSUMT-A's penalty; {numref}`ex-ch3-stop`);
# * `lab` (fitted): the structure itself (chapter 1).
#
# The design functions can also be called directly, with the options of
# {class}`ssclib.laws.DRFOptions` (starts, seed, tolerances, `symmetric=False` for a full
# gain, `gradient="fd"`, `method`): `laws.mfdrf(m0.full, m0.modes.Phi, 0.03, range(6),
# M=m0.structure.M, options=DRFOptions(n_starts=10))`, with `m0 = study.lab.models(scenario, 0.0)`.
#
# ## Exercises
#
# ```{exercise} An indefinite gain
# :label: ex-ch3-indefinite
#
# The guarantee needs $D > 0$. Take the diagonal gain $D = \mathrm{diag}(0.05, 0.036, -0.005)$
# lb-s/in.: the actuator at grid point 9 now pushes *with* the velocity there. Before computing:
# is the loop stable, and if not, which kind of mode do you expect to go unstable, the controlled
# modes 1-6, which the two other pairs damp strongly, or some of the undamped modes 7-19? Then
# compute the real parts of the 19 modes with
# `m0.track(laws.closed_loop_matrix(m0.full, D))`.
# ```
#
# ```{solution-start} ex-ch3-indefinite
# :class: dropdown
# ```
#
# The energy balance now has a positive term $0.005\,\dot q_9^2$. A mode is destabilized where
# it moves much at grid point 9 and little at the two other pairs, and has no damping of its own
# to absorb the difference: that is an undamped high mode.

# %%
D = np.diag([0.05, 0.036, -0.005])
rp = m0.track(laws.closed_loop_matrix(m0.full, D)).roots.real / TIME_UNIT_CS
print("eigenvalues of D:", np.linalg.eigvalsh(D))
print("unstable modes:", [int(k) + 1 for k in np.flatnonzero(rp > 0)])
print(f"largest real part: {rp.max():.3f} 1/s")

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} A higher damping floor
# :label: ex-ch3-floor
#
# Raise the floor $\zeta_L$ from 0.03 to 0.04. For a lightly damped mode the added damping is
# about proportional to the gain ($\zeta \approx g/2\omega$): predict the new gain as the MFDRF
# gain scaled by 4/3, and its $\gamma$. Then let SLSQP correct the prediction: call
# {func}`ssclib.laws.drf.mfdrf` with `DRFOptions(start=..., n_starts=1)`, one start at the
# predicted gain (`study.drf.design(scenario.replace(zeta_l=0.04), Design.MFDRF)` runs the whole
# multistart). Are the active constraints the same?
# ```
#
# ```{solution-start} ex-ch3-floor
# :class: dropdown
# ```
#
# The linear estimate is $\gamma \times 4/3$. The optimum needs more: the damping of the
# constrained modes does not grow linearly at these gains, and the modes share the actuators.

# %%
guess = mf.D * 0.04 / sc.zeta_l
high = laws.mfdrf(m0.full, Phi, 0.04, MODES, M=M,
                  options=DRFOptions(start=guess, n_starts=1, local_samples=0))
print(f"gamma {high.gamma:.4f} lb-s/in. = {high.gamma / mf.gamma:.2f} x {mf.gamma:.4f} "
      f"(prediction {np.abs(guess).sum(1).max():.4f})")
print(f"largest change of a gain from the prediction: "
      f"{np.abs(high.D - guess).max():.4f} lb-s/in.")
print("active:", ", ".join(high.active))

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} Stop the interior-penalty method early
# :label: ex-ch3-stop
#
# The stopping-rule table says that with the tolerance 0.1 the interior-penalty method stops at
# its second cycle. Run the LQDRF design with `lqdrf_sumt=SUMTOptions(tol=0.1)` (from
# `ssclib.optim.sumt`) and compare its gains and damping ratios with Table 1 and Table 2. What
# does this say about the published LQDRF gain, and about reporting the result of an
# optimization without its stopping rule?
# ```
#
# ```{solution-start} ex-ch3-stop
# :class: dropdown
# ```
#
# It stops at the path's point near the published gain: the published gain has the signature of
# a penalty method stopped early on a flat objective. An optimizer's result on such a problem is
# only reproducible with its stopping rule.

# %%
from ssclib.optim.sumt import SUMTOptions

coarse = scenario.replace(lqdrf_sumt=SUMTOptions(tol=0.1))
early = study.drf.design(coarse, Design.LQDRF)
print(f"{len(early.path)} cycles; largest gain difference from Table 1: "
      f"{study.drf.gain_distance(early.D):.4f} lb-s/in.")
print("damping of modes 1-6:", np.round(early.zeta, 4))
print("Table 2, LQDRF:      ", published.table(2, wide=True)["LQDRF"].to_numpy())

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} The lower bound of q
# :label: ex-ch3-q
#
# Move the lower bound of the search for $q$ from $10^{-4}$ to $10^{-3}$. Predict where the
# optimum $q$ ends, how $\beta$ changes, and how much the gains change (recall the share of
# $q\,x^TQx$ in $\beta$). Then compute the exact optimum with {func}`ssclib.laws.drf.lqdrf`,
# `q_bounds=(1e-3, 100)` and one start at the present exact optimum (or the whole design with
# `scenario.replace(lqdrf_q_lower=1e-3)`).
# ```
#
# ```{solution-start} ex-ch3-q
# :class: dropdown
# ```
#
# Every index grows with $q$, so $q$ ends on the new bound. The state term was a share of about
# {glue:text}`q_share:.1e` of $\beta$; ten times larger it is still small, so $\beta$ rises by
# about that share times nine and the gains hardly move.

# %%
q3 = laws.lqdrf(m0.full, Phi, sc.zeta_l, Q, R, MODES, M=M,
                q_bounds=(1e-3, sc.lqdrf_q_upper),
                options=DRFOptions(start=ex.D, n_starts=1, local_samples=0))
print(f"q = {q3.q:g}; beta {q3.objective:.3f} vs {ex.objective:.3f} "
      f"({100 * (q3.objective / ex.objective - 1):+.2f} %)")
print(f"largest gain change: {np.abs(q3.D - ex.D).max():.5f} lb-s/in.")

# %% [markdown]
# ```{solution-end}
# ```
#
# ## What you learned
#
# * Colocated rate feedback with a positive definite gain only removes energy, so it cannot
#   destabilize the modes a design model leaves out; the reduced LQG of chapter 2 can, and on
#   the undamped model it does.
# * MFDRF is a well-posed problem: its optimum is a KKT point with a few active constraints
#   (damping floors and actuator rows), and our optimum is the paper's ($\gamma$ within
#   {glue:text}`mf_gamma_err:.1f` % of Table 1).
# * LQDRF is degenerate: $q$ goes to its lower bound and $\beta$ is set by one mode's damping
#   floor, so gains that differ as much as the gains themselves give nearly the same $\beta$.
#   On such a problem the point returned depends on the method and its stopping rule: the
#   published gain looks like an interior-penalty method stopped early.
# * A design is reported with its evidence: feasibility, the active set and multipliers, the
#   KKT residual, a sampled neighbourhood, and what the solver did besides converging.

# %% [markdown]
# # LQG control and spillover
#
# The paper's first control law is the standard one: a linear quadratic regulator ({term}`LQR`)
# acting on the state estimated by a Kalman filter, together called linear-quadratic-Gaussian
# ({term}`LQG`) control. A controller of the full 19-degree-of-freedom ({term}`DOF`) model is
# too large for the laboratory hardware, so the LQG controller is designed on a reduced model of
# six modes and then connected to the real structure. This chapter recomputes the paper's linear
# quadratic ({term}`LQ`) results on the structure reconstructed in chapter 1 and shows the price
# of the reduction: the modelled modes are controlled almost as well as by the full-state
# regulator, but the unmodelled modes lose nearly all their stability margin, and some become
# unstable ({term}`spillover`).
#
# None of the LQ numbers below entered the reconstruction of chapter 1: they are its test, and
# they are reported as they come. Where the paper leaves a setting open, the chapter says which
# reading it takes and why before it compares with the paper, and shows the other readings
# beside it.
#
# **In this chapter you will learn**
#
# * how the regulator of Eqs. (9)-(13) is weighted by the paper's rule "just 3 % damping in the
#   first six modes", and what that rule gives on the model;
# * how a Kalman filter with a prescribed stability margin ({term}`alpha shift`) is tuned by the
#   paper's rule "filter three times faster than the regulator", and why its poles then sit near
#   $-2\alpha$;
# * what happens when a controller designed on six modes meets the nineteen of the structure:
#   spillover, and how little inherent damping prevents it;
# * how to read a paper that leaves settings open: a choice stated with its reason, the
#   alternatives computed beside it, then the comparison.
#
# ```{note}
# This page is a notebook. To run it yourself, set up the book as in {doc}`before-you-start`,
# then download the page (the download button at the top) or open `book/02-lqg-spillover.ipynb`.
# ```

# %%
import control
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import scipy.linalg
import scipy.optimize

import ssclib
from ssclib import core, laws, plots, style
from ssclib.core import TIME_UNIT_CS
from ssclib.laws import UnstableLoopError
from ssclib.model import lab, paper
from ssclib.notebook import below, glue, glue_all, mode_numbers_text, show
from ssclib import study
from ssclib.study import LQ_DESIGNS, Design, Scenario
from ssclib.study.lq import paper_beside_model

style.use_book_style()
scenario = Scenario()  # the book's settings (tagged paper / choice / fitted)
print(f"design time unit: {TIME_UNIT_CS} s; "
      f"control weight R = {scenario.lq_r} I")

# %% [markdown]
# ## The settings of this chapter
#
# Every design of the chapter depends on a few settings of the study's scenario
# ({class}`ssclib.study.Scenario`). Each is tagged: `paper` where the paper states it (with its
# sentence), `choice` where the paper is silent and this book chose (with the reason; open the
# table):

# %% tags=["hide-output"]
show(study.lq.settings(scenario))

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
# The paper's LQ designs use the time unit $10^{-2}$ s ({term}`cs`) so that velocities and
# displacements are of the same size. The conversion is explicit
# ({meth}`ssclib.core.statespace.Plant.in_time_unit`): with $t' = t/t_u$ the velocities become
# $t_u\dot q$, so $A' = t_u S A S^{-1}$ and $B' = t_u S B$ with $S = \mathrm{diag}(t_u I, I)$;
# forces stay in lb and displacements in inches; eigenvalues scale as $\lambda' = t_u \lambda$.
# The weights $Q = I$, $R = 0.22\,I$ and the performance indices are in cs; every root in this
# chapter is converted back to 1/s.

# %% tags=["nbval-check-output"]
s0 = lab.damped_lab_structure(0.0)  # measured damping in 1-6, none in 7-19
p = ssclib.plant(s0, lab.PAIRS, lab.PAIRS, TIME_UNIT_CS)  # Eqs. (2)-(5), in cs
p_s = p.in_time_unit(1.0)  # the same plant with the second as time unit
lam = np.linalg.eigvals(p.A)
root = lam[lam.imag > 0][np.argmin(lam[lam.imag > 0].imag)]  # mode 1, 1/cs
print(f"mode 1 open-loop root: {root:.5f} 1/cs")
print(f"                     = {p.per_second(root):.3f} 1/s")
lam_s, lam_cs = (np.abs(np.linalg.eigvals(a)).max() for a in (p_s.A, p.A))
print(f"largest |lambda|: {lam_s:.1f} 1/s = {lam_cs:.2f} 1/cs")
back = p_s.in_time_unit(TIME_UNIT_CS).A - p.A
change = np.abs(back).max() / np.abs(p.A).max()
print(f"cs -> s -> cs, relative change: {below(change, 1e-12)}")

# %% [markdown]
# Every closed loop below is a matrix whose first {glue:text}`n_plant` states are the plant's;
# the helper `track` names the root of each structural mode in it (how, is explained in
# {ref}`ch2-tracking`):

# %%
modes = s0.modes()  # undamped, mass-normalized (rad/s)


def track(A_cl):
    """The closed-loop root of each of the 19 structural modes (1/cs)."""
    w_cs = modes.omega * TIME_UNIT_CS
    return core.track_modes(A_cl, modes.Phi, M=s0.M, omega_open=w_cs)


def plant_with(z, sensors=lab.PAIRS):
    """The plant with damping ratio z in modes 7-19 (cs), for the sweeps."""
    s_z = lab.damped_lab_structure(z)
    return ssclib.plant(s_z, lab.PAIRS, sensors, TIME_UNIT_CS)


print("open-loop frequencies of modes 1-6 (rad/s):",
      np.round(track(p.A).roots.imag[:6] / TIME_UNIT_CS, 1))

# %% tags=["remove-input"]
m0 = study.lab.models(scenario)  # the study's plants: the same matrices
assert np.array_equal(m0.full.A, p.A) and np.array_equal(m0.full.C, p.C)
glue_all({"n_plant": int(p.n_states), "n_ctrl": int(m0.reduced_plant.n_states)})

# %% [markdown]
# ### Linear quadratic regulator (Eqs. 9-13)
#
# The regulator $u = -Fx$ minimizes $J = \int_0^\infty (x^TQx + u^TRu)\,dt$ (Eq. 9); the
# optimum from $x_0$ is $J_{\min} = x_0^T S x_0$ (Eq. 10) with $S$ the solution of the
# algebraic Riccati equation and $F = R^{-1}B^TS$ (Eq. 13). The paper uses $Q = I$ and
# $R = 0.22\,I$, "selected to just achieve 3% damping in the first six vibration modes": a rule,
# of which 0.22 is the paper's outcome. With the paper's $R$ the regulator is two lines of
# scipy, the Riccati equation and Eq. (13); {func}`ssclib.laws.lq.lqr` is the same computation
# with its checks (stabilizable plant, weights of the right kind, a stabilizing result):

# %% tags=["nbval-check-output"]
# Eq. (9), in cs
Q, R = np.eye(p.n_states), scenario.lq_r * np.eye(p.B.shape[1])
S = scipy.linalg.solve_continuous_are(p.A, p.B, Q, R)  # the Riccati equation
F = np.linalg.solve(R, p.B.T @ S)  # Eq. (13): F = R^-1 B^T S
lqr_res = laws.lqr(p, Q, R)
print("laws.lqr against the two lines:",
      below(np.abs(lqr_res.F - F).max() / np.abs(F).max(), 1e-10))
reg_rp = track(p.A - p.B @ F).roots.real / TIME_UNIT_CS  # A - B F, per mode
print(f"regulator real parts, modes 1-6: {np.round(reg_rp[:6], 2)} 1/s")

# %% [markdown]
# The rule is a one-dimensional search on that computation
# ({func}`ssclib.laws.lq.select_control_weight`): the largest $r$ in $R = rI$ for which the
# least damped of modes 1-6 has $\zeta = 0.03$.

# %% tags=["nbval-check-output"]
def zeta_lqr(r):
    """Damping ratios of modes 1-6 under the full-order LQR with R = r I."""
    F_r = laws.lqr(p, Q, r * np.eye(p.B.shape[1])).F
    return track(p.A - p.B @ F_r).zeta[:scenario.n_modelled]


rule = laws.select_control_weight(zeta_lqr, scenario.lq_target_zeta,
                                  r_bounds=(1e-3, 1e3))
print(f"r by the 3 % rule: {rule.r:.4f} (paper: {scenario.lq_r:g})")
print("damping of modes 1-6 at that r:", np.round(rule.zeta, 4))

# %% tags=["remove-input"]
glue_all({"r_rule": rule.r, "r_rule_pct": 100 * (1 - rule.r / scenario.lq_r),
          "r_rule_mode": int(np.argmin(rule.zeta) + 1), "lq_r": scenario.lq_r})

# %% [markdown]
# The rule gives $r$ = {glue:text}`r_rule:.3f` against the paper's {glue:text}`lq_r`, a control
# weight {glue:text}`r_rule_pct:.1f` % smaller: our model needs a little more control effort
# for the same 3 % in mode {glue:text}`r_rule_mode`, the least damped of modes 1-6 and so the
# mode the rule is decided by. **Choice made here:** the tables below use the paper's
# $R = 0.22\,I$, as the paper's tables do, so that they compare like with like; an extra design
# `LQR (rule r)` shows what changes with the rule's $r$.
#
# ### Kalman filter with an alpha shift (Eq. 11), tuned by the three-times rule
#
# The observer $\dot{\hat x} = A\hat x + Bu + K(y - C\hat x)$ (Eq. 11) uses the three velocity
# sensors colocated with the actuators. Its gain is a Kalman filter with an alpha shift: the
# filter Riccati equation is solved for $A + \alpha I$ instead of $A$, so that every pole of
# $A - KC$ lies left of $-\alpha$ ({func}`ssclib.laws.lq.kalman_alpha_shift`). The process
# noise $W$ and the measurement noise $V$ are the other inputs; the paper gives no values.
#
# The paper states how it chose them: "The Kalman filter was designed with an alpha shift and
# noise matrices selected to make the real parts of the filter poles about three times larger
# than the real parts of the regulator poles. The alpha shift dominated the design, whereas the
# noise matrices had an insignificant influence." That is a rule, and the book applies it in code
# ({func}`ssclib.laws.lq.kalman_alpha_for_ratio`), read on the full-order design of Table 4
# ($Q = I$, $R = 0.22\,I$, no damping in modes 7-19):
#
# $$
# \max_j \mathrm{Re}\,\lambda_j(A - KC) = 3\,\min_j \mathrm{Re}\,\lambda_j(A - BF),
# $$
#
# the slowest filter pole three times as far left as the fastest regulator pole, so that the
# estimation error dies out faster than any regulated motion. The filter's poles move with
# $\alpha$, the regulator's do not, and a one-dimensional root search
# (`scipy.optimize.brentq`) finds the $\alpha$ that meets the rule; each step solves the
# shifted filter Riccati equation once ({func}`ssclib.laws.lq.kalman_alpha_shift`) and reads
# the slowest filter root with `track`. The factor three is the
# scenario's `kalman_ratio` (tagged `paper`), and `kalman_alpha = None` means "by the rule". The
# noise is a choice, small and uniform: $W$ = {glue:text}`kalman_w:g` $I$ on every state,
# $V$ = {glue:text}`kalman_v:g` $I$ (`kalman_w`, `kalman_v`). The same $\alpha$ and noise
# serve every filter of the chapter (full model, reduced model with three and with five
# sensors), as in the paper ("the same alpha shift and system and measurement noise matrices").

# %% tags=["nbval-check-output"]
W = scenario.kalman_w * np.eye(p.n_states)
V = scenario.kalman_v * np.eye(p.C.shape[0])
slowest = lambda A_f: track(A_f).roots.real.max()  # noqa: E731 (1/cs)
alpha_cs = laws.kalman_alpha_for_ratio(p, W, V, reg_rp.min() * TIME_UNIT_CS,
                                       scenario.kalman_ratio, slowest=slowest)
kf = laws.kalman_alpha_shift(p, W, V, alpha_cs)  # Eq. (11): poles < -alpha
s = 1 / TIME_UNIT_CS  # 1/cs -> 1/s
alpha, reg = alpha_cs * s, reg_rp
flt = track(p.A - kf.K @ p.C).roots.real * s  # A - K C, per mode
print(f"alpha shift by the rule: {alpha:.2f} 1/s")
print(f"fastest regulator root: {reg.min():.2f} 1/s")
print(f"  (mode {reg.argmin() + 1})")
print(f"filter real parts: {flt.min():.2f} to {flt.max():.2f} 1/s")
print(f"-2 alpha: {-2 * alpha:.2f} 1/s")
print(f"slowest filter / fastest regulator: {flt.max() / reg.min():.3f}")

# %% tags=["remove-input"]
glue_all({"alpha_s": alpha, "alpha_cs": alpha / s, "reg_fast": reg.min(),
          "reg_fast_mode": int(reg.argmin() + 1), "flt_lo": flt.min(), "flt_hi": flt.max(),
          "two_alpha": 2 * alpha, "ratio": study.lq.filter_regulator_ratio(scenario),
          "kalman_ratio": scenario.kalman_ratio, "kalman_w": scenario.kalman_w,
          "kalman_v": scenario.kalman_v, "reg_fast_abs": -reg.min()})

# %% [markdown]
# The rule gives $\alpha$ = {glue:text}`alpha_s:.1f` 1/s ({glue:text}`alpha_cs:.3f` per cs).
# The fastest regulator root is that of mode {glue:text}`reg_fast_mode`
# ({glue:text}`reg_fast:.1f` 1/s), and the filter's real parts all lie between
# {glue:text}`flt_lo:.1f` and {glue:text}`flt_hi:.1f` 1/s, close to $-2\alpha$ =
# -{glue:text}`two_alpha:.1f` 1/s, for every mode alike. Why $-2\alpha$: the shifted plant
# $A + \alpha I$ has the structure's lightly damped poles moved to about $+\alpha \pm j\omega_i$,
# in the right half plane. With little process noise the Kalman filter of a plant does as little
# as it can: it leaves stable poles where they are and reflects unstable ones about the imaginary
# axis, to about $-\alpha \pm j\omega_i$. Shifting back by $-\alpha$ puts the filter poles at
# about $-2\alpha \pm j\omega_i$: the filter mirrors the plant's poles about the line
# $\mathrm{Re}\,s = -\alpha$. The imaginary parts stay the open-loop frequencies.
#
# The paper found that the noise hardly mattered. Scaling the process noise by 100 either way,
# with $\alpha$ re-solved by the rule each time
# ({func}`ssclib.study.lq.kalman_noise_sweep`):

# %% tags=["nbval-check-output"]
noise = study.lq.kalman_noise_sweep(scenario, (1e-2, 1.0, 1e2))
show(noise, digits={"W (times I)": "g2", "alpha (1/s)": 2,
                    "slowest filter RP (1/s)": 2,
                    "fastest filter RP (1/s)": 2,
                    "filter/regulator ratio": 3})

# %% tags=["remove-input"]
a_noise = noise["alpha (1/s)"]
glue_all({"noise_alpha_pct": 100 * (a_noise.max() / a_noise.min() - 1),
          "noise_w_hi": noise["W (times I)"].max(), "noise_fast": noise["fastest filter RP (1/s)"].min()})

# %% [markdown]
# Over four decades of $W$ the rule's $\alpha$ changes by {glue:text}`noise_alpha_pct:.1f` %:
# the alpha shift dominates, as the paper says. More process noise pushes some filter poles
# further left (to {glue:text}`noise_fast:.1f` 1/s at $W$ = {glue:text}`noise_w_hi:g` $I$),
# but not the slowest, which the rule holds at three times the regulator's.
#
# #### Held-out validation: the filter column of Table 4
#
# The paper prints the full-order filter's roots (Table 4, "LQG full design, Filter"). They did
# not set $\alpha$ here, the three-times rule did; so they are a test of the rule and of the
# reconstructed structure. {numref}`fig-ch2-filter` puts them beside the model's.

# %% mystnb={"figure": {"caption": "Real parts of the full-order Kalman filter's roots per mode: the model's (plus signs), with the alpha shift set by the three-times rule, and the paper's Table 4 (crosses). Every filter pole lies left of the dotted line at -alpha; with little process noise the filter mirrors the lightly damped plant poles about it, which puts them near the dashed line at -2 alpha.", "name": "fig-ch2-filter"}} tags=["hide-input"]
pub4 = study.published.table(4, wide=True)
fig, ax = plt.subplots(figsize=style.figsize(3.2))
pflt = pub4["LQG full filter RP"]
plots.plot_filter_real_parts(flt, pflt, alpha, ax=ax)
plt.show()

# %% tags=["nbval-check-output"]
preg = pub4["LQG full regulator RP"]
print(f"paper: filter real parts {pflt.min():.2f} to {pflt.max():.2f}")
print(f"paper: slowest filter / fastest regulator: {pflt.max():.2f} / "
      f"{preg.min():.2f} = {pflt.max() / preg.min():.2f}")
agree = study.lq.table4_agreement(scenario)  # model against paper, per column
show(agree[agree.column == "LQG full filter RP"], digits=1)

# %% tags=["remove-input"]
assert np.array_equal(kf.K, study.lq.kalman(scenario).K)
assert np.array_equal(F, study.lq.regulator(scenario).F)
assert np.isclose(alpha_cs, study.lq.kalman_alpha(scenario), rtol=1e-12)
f_agree = agree[agree.column == "LQG full filter RP"].set_index("modes")
glue_all({"pflt_lo": pflt.min(), "pflt_hi": pflt.max(), "pflt_lo_mode": int(pflt.idxmin()),
          "paper_ratio": pflt.max() / preg.min(), "paper_alpha": -pflt.max() / 2,
          "flt_err6": f_agree["largest |error| (%)"].iloc[0],
          "flt_err19": f_agree["largest |error| (%)"].iloc[1]})

# %% [markdown]
# The model's filter roots lie at about -{glue:text}`two_alpha:.0f` 1/s, the paper's between
# {glue:text}`pflt_hi:.1f` and {glue:text}`pflt_lo:.1f` 1/s (mode
# {glue:text}`pflt_lo_mode`): they agree within {glue:text}`flt_err6:.1f` % in modes 1-6 and
# {glue:text}`flt_err19:.1f` % in modes 7-19. The model's are further left because the rule is
# applied exactly: the filter sits near $-2\alpha$, and $\alpha$ is chosen so that the slowest
# filter pole is exactly {glue:text}`kalman_ratio:g` times the fastest regulator pole. The
# paper's own filter is "about three times" faster: from its Table 4 the slowest filter real
# part over the fastest regulator one is {glue:text}`paper_ratio:.2f`, as an alpha shift near
# {glue:text}`paper_alpha:.0f` 1/s would give. The rule as stated reproduces the paper's filter
# to within that "about".
#
# #### The same regulator and filter in python-control
#
# python-control has both designs. Its names differ from the paper's: `control.lqr` returns the
# regulator gain as `K` (the paper's $F$), `control.lqe` the Kalman gain as `L` (the paper's
# $K$), and the alpha shift is the plant $A + \alpha I$ handed to `lqe` (the notation table of
# {doc}`glossary` has the other names). On the same plant, in the same time unit:

# %% tags=["nbval-check-output"]
N = p.n_states
K_pc, S_pc, _ = control.lqr(p.A, p.B, Q, R, method="scipy")  # the paper's F
L_pc, _, _ = control.lqe(p.A + alpha_cs * np.eye(N), np.eye(N), p.C, W, V,
                         method="scipy")  # L_pc is the paper's K
print("regulator F, ssclib against python-control:",
      below(np.abs(lqr_res.F - K_pc).max() / np.abs(K_pc).max(), 1e-10))
print("Kalman gain K, ssclib against python-control:",
      below(np.abs(kf.K - L_pc).max() / np.abs(L_pc).max(), 1e-10))

# %% [markdown]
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
# {func}`ssclib.laws.lq.lqg_full_matrices` builds Eqs. (15) and (19), closing the plant and the
# error dynamics with {func}`ssclib.core.closedloop.feedback`; the separation is a check:

# %% tags=["nbval-check-output"]
A_bar, Q_bar = laws.lqg_full_matrices(p, F, kf.K, Q, R)  # Eqs. (15), (19)
eig = np.linalg.eigvals
both = np.concatenate([eig(p.A - p.B @ F), eig(p.A - kf.K @ p.C)])
lam_bar = eig(A_bar)
gap = max(np.abs(lam_bar - z).min() for z in both) / np.abs(both).max()
print(f"{lam_bar.size} roots of Ā; each regulator or filter root among them:",
      below(gap, 1e-8))

# %% [markdown]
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
# model misses modes 7-19 while its sensors and actuators still see them. The controller is
# the reduced model's regulator and filter as one system
# ({func}`ssclib.laws.lq.observer_controller`), and the loop is the plant closed with it:

# %% tags=["nbval-check-output"]
zeta_R = lab.lab_damping_ratios()[:scenario.n_modelled]
red = ssclib.reduce_model(s0, lab.REDUCED_DOF, zeta_R)  # Eqs. (6)-(8)
p_R = ssclib.reduced_plant(red, lab.PAIRS, lab.PAIRS, TIME_UNIT_CS)
F_R = laws.lqr(p_R, np.eye(p_R.n_states), R).F  # the same Q = I, R
W_R = scenario.kalman_w * np.eye(p_R.n_states)
K_R = laws.kalman_alpha_shift(p_R, W_R, V, alpha_cs).K  # same alpha, noise
ctrl = laws.observer_controller(p_R, F_R, K_R)  # Eqs. (11)-(12), reduced
A_E = core.feedback(p, ctrl).A  # Eq. (21): full plant, reduced controller
lqg = track(A_E)
print(f"the loop of Eq. (21): {A_E.shape[0]} states, largest real part "
      f"{np.linalg.eigvals(A_E).real.max() / TIME_UNIT_CS:.3f} 1/s")
unstable = np.flatnonzero(lqg.roots.real >= 0) + 1
print("unstable modes:", mode_numbers_text(unstable))

# %% [markdown]
# (ch2-tracking)=
# ### Which root belongs to which mode
#
# A closed loop has {glue:text}`n_plant` plant roots plus {glue:text}`n_ctrl` controller roots
# (or {glue:text}`n_plant` filter roots), and the tables speak of "the root of mode $j$".
# Sorting by frequency fails where roots move and cross.
# {func}`ssclib.core.tracking.track_modes` assigns roots by eigenvector content instead: for
# each closed-loop eigenvector it takes the plant part $(\dot q, q)$, projects it on the
# open-loop mass-normalized modes ($\eta = \Phi^T m q$), measures the share of each mode in its
# kinetic-plus-strain energy, weights that share by the fraction of the eigenvector that lies in
# the plant (so that controller roots, which hardly move the structure, score low), and solves
# the assignment problem so that every mode gets exactly one root. The smallest modal content of
# an assigned root tells how clear the association is:

# %% tags=["nbval-check-output"]
for d in LQ_DESIGNS:
    loop = study.lq.loop(scenario, d)
    n, content = loop.A_cl.shape[0], loop.tracking.min_content
    print(f"{d:13s} {n:3d} states, smallest modal content {content:.2f}")

# %% [markdown]
# ````{admonition} Self-check
# :class: tip
#
# 1. Why does the chapter solve the designs in a time unit of $10^{-2}$ s, and what happens to an eigenvalue when it is converted back?
# 2. python-control's `lqr` returns `K` and its `lqe` returns `L`. Which of the paper's matrices are they?
# 3. Why do the filter's poles sit near $-2\alpha$ rather than near $-\alpha$?
#
# ```{dropdown} Answers
# 1. So that velocities and displacements are of a similar size (the paper's weights $Q = I$, $R = 0.22\,I$ are meant in cs); an eigenvalue per cs is divided by $t_u$, $\lambda = \lambda'/t_u$.
# 2. `K` is the regulator gain $F$ of Eq. (13); `L` is the observer gain $K$ of Eq. (11).
# 3. The shifted plant has its lightly damped poles near $+\alpha \pm j\omega$; a filter with little process noise mirrors them into the left half plane, to $-\alpha \pm j\omega$, and the shift back adds $-\alpha$.
# ```
# ````
#
# ## Closed-loop damping: Table 2
#
# Damping ratios of modes 1-6 (dimensionless; the paper's model, with no damping in modes
# 7-19), the paper's beside the model's; the last column is the LQR with the rule's $r$ instead
# of 0.22:

# %% tags=["nbval-check-output"]
t2 = study.lq.table2(scenario)
show(paper_beside_model(t2, "design"), digits=4, index="mode")

# %% [markdown]
# The errors per design, in one table (open it):

# %% tags=["nbval-check-output", "hide-output"]
pub2 = t2.dropna(subset=["paper"])  # the designs the paper has
e = pub2.assign(e=pub2["error %"].abs())
err2 = e.groupby("design", sort=False)["e"].agg(["max", "median"])
err2 = err2.reset_index()
show(err2, {"design": "design", "max": "largest |error| (%)",
            "median": "median |error| (%)"}, digits=2)

# %% tags=["remove-input"]
z2 = t2.pivot(index="mode", columns="design", values="model")
z2p = t2.pivot(index="mode", columns="design", values="paper")
loss, loss_p = 100 * (1 - z2["LQG"] / z2["LQR"]), 100 * (1 - z2p["LQG"] / z2p["LQR"])
five = 100 * (z2["LQG 5-sensor"] / z2["LQG"] - 1).abs()
five_p = 100 * (z2p["LQG 5-sensor"] / z2p["LQG"] - 1).abs()
up = 100 * (z2["LQR (rule r)"] / z2["LQR"] - 1)
e2 = err2.set_index("design")["max"]
glue_all({
    "t2_lqr_max": e2["LQR"], "t2_lqg_max": e2[["LQG", "LQG 5-sensor"]].max(),
    "t2_n_below": int((pub2.model < pub2.paper).sum()), "t2_n": len(pub2),
    "t2_worst_mode": int(pub2.loc[pub2["error %"].abs().idxmax(), "mode"]),
    "t2_err_lo": pub2["error %"].abs().min(), "t2_err_hi": pub2["error %"].abs().max(),
    "loss_mode": int(loss.idxmax()), "loss_model": loss.max(), "loss_paper": loss_p[loss.idxmax()],
    "loss_paper_mode": int(loss_p.idxmax()), "five_model": five.max(), "five_paper": five_p.max(),
    "up_lo": up.min(), "up_hi": up.max(),
    "n_closer": int(((z2["LQR (rule r)"] - z2p["LQR"]).abs() < (z2["LQR"] - z2p["LQR"]).abs()).sum())})

# %% [markdown]
# The LQR damping agrees within {glue:text}`t2_lqr_max:.1f` %, both reduced LQG designs within
# {glue:text}`t2_lqg_max:.1f` %. The model is *below* the paper in {glue:text}`t2_n_below` of
# the {glue:text}`t2_n` entries (by {glue:text}`t2_err_lo:.1f` % to {glue:text}`t2_err_hi:.1f` %,
# most in mode {glue:text}`t2_worst_mode`): with the same $R$ our structure takes a little less
# damping from the same control weight, which is also why the 3 % rule gives a smaller $r$. The
# paper's observations hold in the model: the reduced-model LQG loses damping against the LQR,
# most in mode {glue:text}`loss_mode` ({glue:text}`loss_model:.1f` % in the model,
# {glue:text}`loss_paper:.1f` % in the paper, whose largest loss is in mode
# {glue:text}`loss_paper_mode`; it says "up to 20% (mode 2)"), and the five-sensor filter
# changes the damping of modes 1-6 by at most {glue:text}`five_model:.1f` % (paper
# {glue:text}`five_paper:.1f` %), so that the loss is due to the model reduction rather than the
# estimator. With the rule's $r$ instead of 0.22 the LQR damping of modes 1-6 rises by
# {glue:text}`up_lo:.1f` % to {glue:text}`up_hi:.1f` %, closer to the paper's in
# {glue:text}`n_closer` of the six modes.
#
# ## Roots and spillover: Table 4
#
# Real parts ({term}`RP`) of the closed-loop roots (1/s, paper's zero damping in modes 7-19):
# the full-order regulator $A - BF$, and the reduced-model LQG on the full structure with three
# and five sensors ($A_E$). The open-loop roots are in chapter 1, the filter's above.

# %% tags=["nbval-check-output"]
t4 = study.lq.table4(scenario)
cols = ["LQG full regulator RP", "LQG RP", "LQG 5-sensor RP"]
t4_wide = paper_beside_model(t4, "column", "1/s", labels=cols)
unstable_rp = {h: (lambda v: v >= 0) for h in t4_wide.columns if h != "mode"}
show(t4_wide, digits="g3", index="mode", highlight=unstable_rp)

# %% [markdown]
# How closely each column agrees, modelled and unmodelled modes apart
# ({func}`ssclib.study.lq.table4_agreement`; open the table):

# %% tags=["nbval-check-output", "hide-output"]
show(agree, digits=1)

# %% [markdown]
# and which modes are unstable ({func}`ssclib.study.lq.spillover_summary`; the
# paper's from the signs of its Table 4 columns):

# %% tags=["nbval-check-output"]
show(study.lq.spillover_summary(scenario), digits=3)

# %% tags=["remove-input"]
assert np.array_equal(A_E, study.lq.loop(scenario, Design.LQG).A_cl)
cls = study.lq.spillover_classification(scenario)  # modes 7-19 of the reduced LQG, 1/s
clearly = cls.index[cls["class"] == "clearly unstable"]
near = cls[cls["class"] == "near the axis"]
shift = study.lq.modelled_mode_shift(scenario).max()  # the largest over modes 1-6
e4 = agree.set_index(["column", "modes"]).loc["LQG full regulator RP"]
n_r = scenario.n_modelled
u3, u5 = (study.lq.loop(scenario, d).unstable_modes for d in ("LQG", "LQG 5-sensor"))
u_p = paper.value("LQG spillover modes")
glue_all({
    "t4_reg6": e4.loc["1-6", "largest |error| (%)"],
    "t4_reg19": e4.loc["7-19", "largest |error| (%)"],
    "t4_reg19med": e4.loc["7-19", "median |error| (%)"],
    "reg_hi_lo": reg[n_r:].min(), "reg_hi_hi": reg[n_r:].max(),
    "near_reg": shift["LQG vs regulator, model (%)"],
    "near_reg_p": shift["LQG vs regulator, paper (%)"],
    "near_red": shift["LQG vs reduced regulator (%)"],
    "clear": cls.attrs["clear"], "clearly": mode_numbers_text(clearly),
    "others": cls.drop(clearly)["largest RP (1/s)"].max(),
    "small": near["largest |RP| (1/s)"].max(), "small_modes": mode_numbers_text(near.index),
    "unstable": mode_numbers_text(u3), "n_unstable": len(u3),
    "unstable5": mode_numbers_text(u5), "unstable_paper": mode_numbers_text(u_p),
    "in_both": mode_numbers_text(sorted(set(u3) & set(u_p)))})

# %% [markdown]
# The regulator roots of modes 1-6 agree within {glue:text}`t4_reg6:.1f` %; those of the
# unmodelled modes 7-19 with a median error of {glue:text}`t4_reg19med:.0f` % and at most
# {glue:text}`t4_reg19:.0f` %. A regulator root of a high mode is set by its mass-normalized
# shape at the three actuators, which the reconstruction fitted only through frequencies: the
# reconstruction is close to the paper's structure, not identical to it.
#
# The reduced-model LQG shows what the paper reports. In modes 1-6 its real parts stay within
# {glue:text}`near_reg:.0f` % of the full-order regulator's (paper:
# {glue:text}`near_reg_p:.0f` %), and within {glue:text}`near_red:.1f` % of those of the
# regulator designed on the reduced model itself
# ({func}`ssclib.study.lq.modelled_mode_shift`): the change in modes 1-6 is the
# reduced design's own (its $Q = I$ weights the {glue:text}`n_ctrl` states of the six-mode
# model, not the {glue:text}`n_plant` of the structure), not an effect of the estimator or of
# the unmodelled modes. In modes 7-19 the real parts collapse from the regulator's
# {glue:text}`reg_hi_lo:.2f` to {glue:text}`reg_hi_hi:.2f` 1/s towards the axis, and some
# cross it. With three sensors the model has {glue:text}`n_unstable` unstable modes,
# {glue:text}`unstable`; the paper names {glue:text}`unstable_paper`; both have
# {glue:text}`in_both`. With five sensors the model's unstable modes are {glue:text}`unstable5`.
# Whether a given mode lands just left or just right of the axis depends on real parts of at
# most {glue:text}`small:.3f` 1/s in magnitude (modes {glue:text}`small_modes`, model and
# paper, both sensor sets), which a small change in the high modes' shapes at the sensors can
# flip. Only modes {glue:text}`clearly` have a real part above {glue:text}`clear:g` 1/s in
# both models and with both sensor sets; no other root of the reduced LQG, in either model,
# exceeds {glue:text}`others:.3f` 1/s
# ({func}`ssclib.study.lq.spillover_classification`). The robust finding is the
# paper's: modes {glue:text}`clearly` clearly unstable, and the rest of the unmodelled modes
# with almost no margin.
#
# {numref}`fig-ch2-splane` shows the spillover in the $s$ plane. The real axis is logarithmic on
# both sides of a narrow linear band around zero, so that roots a thousandth of a 1/s from the
# axis are visible.

# %% mystnb={"figure": {"caption": "Roots of the 19 structural modes with the paper's zero damping in modes 7-19: open loop, full-state LQR, and the reduced-model LQG on the full structure with three and five sensors. The real axis is symmetric-logarithmic (linear within 0.01 1/s of zero); the shaded right half plane is unstable. The modelled modes 1-6 lie below the dotted line: the LQR and both LQG designs move them well left. Above it, the LQR keeps the unmodelled modes well left of the axis, while the reduced LQG pulls them to the axis and some across.", "name": "fig-ch2-splane"}} tags=["hide-input"]
ol = study.lq.open_loop(scenario).roots / TIME_UNIT_CS
roots = {"open loop": ol}
for d in ("LQR", "LQG", "LQG 5-sensor"):
    roots[d] = study.lq.loop(scenario, d).roots
fig, ax = plt.subplots(figsize=style.figsize(4.8))
plots.plot_s_plane_spillover(roots, ax=ax)
ax.axhline(np.sqrt(ol.imag[5] * ol.imag[6]), color="0.5", ls=":", lw=1)
plt.show()

# %% [markdown]
# ## How much damping do the unmodelled modes need?
#
# The paper explains why its predicted instabilities did not occur in the laboratory: the real
# structure has damping in modes 7-19, the model had none. How much is enough? The controller
# stays the one designed on the reduced model: its model contains modes 1-6 with their measured
# damping only, so no damping of the higher modes changes $F_R$ or $K_R$. Only the plant
# changes. A root search (`scipy.optimize.brentq`) finds the uniform damping ratio of modes 7-19
# at which the largest real part of all eigenvalues of $A_E$ crosses zero, for the controller
# above and for its five-sensor variant (the same $F_R$, a filter on five sensors):

# %% tags=["nbval-check-output"]
def worst(z, controller=ctrl, sensors=lab.PAIRS):
    """Largest real part of A_E (1/cs) with damping ratio z in modes 7-19."""
    p_z = plant_with(z, sensors)
    return np.linalg.eigvals(core.feedback(p_z, controller).A).real.max()


sensors5 = lab.PAIRS + lab.EXTRA_SENSORS
p_R5 = ssclib.reduced_plant(red, lab.PAIRS, sensors5, TIME_UNIT_CS)
K_R5 = laws.kalman_alpha_shift(p_R5, W_R, scenario.kalman_v * np.eye(5),
                               alpha_cs).K
ctrl5 = laws.observer_controller(p_R5, F_R, K_R5)
z3 = scipy.optimize.brentq(worst, 0.0, 0.05, xtol=1e-7)
z5 = scipy.optimize.brentq(worst, 0.0, 0.05, xtol=1e-7, args=(ctrl5, sensors5))
z_t3 = scenario.higher_mode_damping_table3
print("smallest damping of modes 7-19 that stabilizes")
print(f"  the 3-sensor LQG: {z3:.5f}")
print(f"  the 5-sensor LQG: {z5:.5f}")
print(f"the paper's Table 3 value: {z_t3:g}")

# %% mystnb={"figure": {"caption": "Largest real part of all roots of the reduced-model LQG loop against the damping ratio given to modes 7-19 of the structure (the controller unchanged). Open circles: the smallest damping that stabilizes each loop; dotted line: the paper's 0.001 of Table 3, which leaves the three-sensor loop unstable in the model.", "name": "fig-ch2-damping"}} tags=["hide-input"]
sweep_z = study.lq.higher_mode_damping_sweep(scenario)
fig, ax = plt.subplots(figsize=style.figsize(3.4))
plots.plot_damping_sweep(sweep_z, {"LQG": z3, "LQG 5-sensor": z5},
                         paper_damping=z_t3, ax=ax)
plt.show()

# %% [markdown]
# {numref}`fig-ch2-damping-roots` shows the same loop root by root: every unmodelled mode's root
# as the damping of modes 7-19 grows from 0 to 1 %, the controller fixed. The plant is rebuilt
# for each damping and closed with the same controller:

# %%
dampings = np.r_[np.linspace(0, 0.002, 9), np.linspace(0.003, 0.01, 8)]
frames = []
for z in dampings:  # only the plant changes: F_R and K_R know modes 1-6 only
    A_Ez = core.feedback(plant_with(z), ctrl).A
    frames.append((z, track(A_Ez).roots / TIME_UNIT_CS))
n_unstable = [int((r.real >= 0).sum()) for _, r in frames]
print("unstable modes at each damping:", n_unstable)

# %% tags=["hide-input"]
anim = plots.lq.animate_damping_roots(frames, n_modelled=scenario.n_modelled)
glue("ch2_damping_roots", anim, display=False)

# %% [markdown]
# ```{glue:figure} ch2_damping_roots
# :name: fig-ch2-damping-roots
#
# Roots of the 19 structural modes under the three-sensor reduced-model LQG as the damping
# ratio of modes 7-19 goes from 0 to 1 % (play, or step with the buttons); the controller is
# the same in every frame. Grey: modes 1-6; blue: unmodelled modes, stable; red crosses:
# unmodelled modes in the right half plane. The real axis is symmetric-logarithmic (linear
# within 0.01 1/s). The unstable roots cross to the left one by one: a damping ratio $\zeta$
# moves a root of frequency $\omega$ left by about $\zeta\omega$, and the controller does not
# change.
# ```

# %% tags=["remove-input"]
assert np.isclose(z3, study.lq.stabilizing_higher_mode_damping(scenario, Design.LQG),
                  rtol=1e-12)
zeta_meas = lab.lab_damping_ratios()[:n_r]
k = int(cls["LQG, model (1/s)"].idxmax())  # the least stable mode
rp_k = cls.loc[k, "LQG, model (1/s)"]
omega_k = m0.modes.omega[k - 1]
glue_all({"z3": z3, "z5": z5, "z_t3": z_t3, "zmeas_lo": zeta_meas.min(),
          "zmeas_lo_mode": int(zeta_meas.argmin() + 1), "zmeas_hi": zeta_meas.max(),
          "n_above": int((zeta_meas > z3).sum()), "k_worst": k, "rp_k": rp_k,
          "rp_k_paper": cls.loc[k, "LQG, paper (1/s)"], "omega_k": omega_k, "shift_k": z_t3 * omega_k,
          "rp_k_t3": study.lq.loop(scenario, Design.LQG, z_t3).roots.real[k - 1],
          "z_pred": rp_k / omega_k,
          "sweep_modes": mode_numbers_text(sorted(set(sweep_z["least stable mode"])))})

# %% [markdown]
# A damping ratio of {glue:text}`z3:.4f` in every unmodelled mode stabilizes the three-sensor
# loop, {glue:text}`z5:.5f` the five-sensor loop ({numref}`fig-ch2-damping`). Both are small:
# the measured damping of modes 1-6 of the same structure lies between
# {glue:text}`zmeas_lo:.4f` (mode {glue:text}`zmeas_lo_mode`) and {glue:text}`zmeas_hi:.4f`,
# and the paper calls its 0.001 "a low estimate of the actual levels of open-loop damping
# present in the test structure". {glue:text}`n_above` of the six measured modes are damped more
# than the three-sensor loop needs: higher modes damped like the lower ones suffice, which is
# consistent with the laboratory observation.
#
# **The paper's 0.001 is not enough for the model's three-sensor loop.** Throughout the sweep
# the least stable root is that of mode {glue:text}`sweep_modes`, and it is more unstable in the
# model than in the paper (+{glue:text}`rp_k:.2f` against +{glue:text}`rp_k_paper:.2f` 1/s at
# zero damping). A damping ratio $\zeta$ moves a root of frequency $\omega$ left by about
# $\zeta\omega$, here {glue:text}`z_t3:g` $\times$ {glue:text}`omega_k:.0f` rad/s =
# {glue:text}`shift_k:.2f` 1/s, which leaves the root at +{glue:text}`rp_k_t3:.3f` 1/s. The
# same estimate predicts the threshold: {glue:text}`rp_k:.3f` / {glue:text}`omega_k:.1f` =
# {glue:text}`z_pred:.4f`. The consequence follows in Table 3.
#
# ````{admonition} Self-check
# :class: tip
#
# 1. The full-state LQR keeps modes 7-19 well left of the axis. Why does the reduced-model LQG, with the same $Q$ and $R$, not?
# 2. Does damping in modes 7-19 change the reduced controller $F_R$, $K_R$?
# 3. An unmodelled mode of frequency $\omega$ has its root at the real part $\sigma > 0$. About how much damping does it need?
#
# ```{dropdown} Answers
# 1. Its controller models modes 1-6 only, but its sensors see and its actuators drive modes 7-19 as well; the coupling terms $K_RC$ and $BF_R$ of Eq. (21) move those roots, which the design never saw.
# 2. No: the reduced model holds modes 1-6 with their measured damping only; only the plant changes.
# 3. About $\sigma/\omega$: a damping ratio $\zeta$ moves a lightly damped root left by about $\zeta\omega$.
# ```
# ````
#
# ## Performance indices: Table 3
#
# Indices from the first six mode shapes, each with a maximum deflection of 1 in.
# ($x_0^T = [0, \phi_i^T]$), with $Q = I$, $R = 0.22\,I$ in cs: Eq. (10) for the LQR, Eqs.
# (22)-(24) for the reduced LQG. The index of an unstable loop is infinite;
# {func}`ssclib.laws.performance.quadratic_index` checks stability first and raises
# {class}`ssclib.laws.performance.UnstableLoopError` instead of returning the meaningless
# number a Lyapunov solver produces. For the LQR the two routes to the index agree: the Riccati
# solution of Eq. (10), and the Lyapunov equation of the closed loop $A - BF$ with the weight
# $Q + F^TRF$ (the form of Eqs. 18 and 23):

# %% tags=["nbval-check-output"]
trans = [i for i, d in enumerate(s0.dof_labels) if d[0] != "t"]  # no rotations
x0 = laws.mode_shape_initial_conditions(modes.Phi, trans, scenario.n_modelled)
J_lqr = np.einsum("ik,ij,jk->k", x0, S, x0)  # Eq. (10): x0^T S x0
A_c, Q_c = p.A - p.B @ F, Q + F.T @ R @ F  # the loop and its weight
P_lqr = scipy.linalg.solve_continuous_lyapunov(A_c.T, -Q_c)
J_lyap = laws.quadratic_form(P_lqr, x0)  # J = x0^T P x0
print("LQR index of modes 1-6 (in²·cs):", np.round(J_lqr, 1))
print("Eq. (10) against the Lyapunov equation:",
      below(np.abs(J_lyap / J_lqr - 1).max(), 1e-8))

# %% [markdown]
# The reduced LQG's index is that of $A_E$ and $Q_E$ from $[x_0; 0]$ (Eqs. 22-24). With the
# paper's zero damping in modes 7-19, and with the paper's 0.001 of Table 3:

# %% tags=["nbval-check-output"]
for z in (0.0, z_t3):  # the reduced LQG: Eqs. (22)-(24)
    A_Ez, Q_E = laws.reduced_lqg_matrices(plant_with(z), p_R, F_R, K_R, Q, R)
    try:
        laws.quadratic_index(A_Ez, Q_E, laws.reduced_lqg_x0(x0, p_R.n_states))
    except UnstableLoopError:
        rp_z = track(A_Ez).roots.real
        unstable = tuple(int(i) + 1 for i in np.flatnonzero(rp_z >= 0))
        print(f"damping {z:g} in modes 7-19: unstable, modes {unstable}")
z_lqg3 = np.ceil(z3 / z_t3) * z_t3
print(f"smallest multiple of {z_t3:g} that stabilizes it: {z_lqg3:g}")

# %% [markdown]
# The paper added $\zeta$ = 0.001 to modes 7-19 for Table 3 because its LQG loop was unstable
# without it. **In the model, Table 3's three-sensor LQG column cannot be computed at the
# paper's 0.001**: the loop is still unstable there, and its index is infinite. The table below
# therefore leaves the model's `LQG` column blank, and adds an extra design `LQG (higher modes
# ...)`, labelled with its damping of modes 7-19, {glue:text}`z_lqg3:g`: the smallest multiple of
# the paper's 0.001 that stabilizes the model's loop
# ({func}`ssclib.study.lq.table3_lqg_damping`). It is not the paper's variant, so it
# has no paper column; it is compared with the paper's `LQG` column below, for reading. The
# other designs use the paper's 0.001. The index is in in²·cs (the state in inches and in./cs,
# time in cs):

# %% tags=["nbval-check-output"]
t3 = study.lq.table3(scenario)
show(paper_beside_model(t3, "design", "in²·cs"), digits=1, index="mode")

# %% tags=["remove-input"]
assert np.array_equal(x0, study.lab.models(scenario).x0)
assert z_lqg3 == study.lq.table3_lqg_damping(scenario)
lqg3 = f"LQG (higher modes {z_lqg3:g})"
J3 = t3.pivot(index="mode", columns="design", values="model")
P3 = t3.pivot(index="mode", columns="design", values="paper")
e3 = t3.loc[t3.design == "LQR"].set_index("mode")["error %"]
e35 = t3.loc[t3.design == "LQG 5-sensor", "error %"].abs()
e3x = 100 * (J3[lqg3] / P3["LQG"] - 1).abs()
top = e3.abs().sort_values(ascending=False).index[:2]
d53, d53p = 100 * (J3["LQG 5-sensor"] / J3[lqg3] - 1), 100 * (P3["LQG 5-sensor"] / P3["LQG"] - 1)
obs_m, obs_p = 100 * (J3[lqg3] / J3["LQR"] - 1), 100 * (P3["LQG"] / P3["LQR"] - 1)
J5s = [study.lq.index(scenario, Design.LQG_5_SENSOR, z) for z in (z_t3, z_lqg3)]
glue_all({
    "z_lqg3": z_lqg3, "t3_lqr_max": e3.abs().max(), "t3_lqr_med": e3.abs().median(),
    "t3_5_max": e35.max(), "t3_5_med": e35.median(), "t3_x_max": e3x.max(), "t3_x_med": e3x.median(),
    "t3_top1": int(top[0]), "t3_top1_err": e3[top[0]], "t3_top2": int(top[1]), "t3_top2_err": e3[top[1]],
    "d53_5": d53[5], "d53p_5": d53p[5], "d53_6": d53[6], "d53p_6": d53p[6],
    "obs_m1": obs_m[1], "obs_p1": obs_p[1], "obs_m_lo": obs_m.loc[2:6].min(), "obs_m_hi": obs_m.loc[2:6].max(),
    "obs_p_lo": obs_p.loc[2:6].min(), "obs_p_hi": obs_p.loc[2:6].max(),
    "obs_top": (f"mode {obs_m.idxmax()} in both" if obs_m.idxmax() == obs_p.idxmax() else
                f"mode {obs_m.idxmax()} in the model and mode {obs_p.idxmax()} in the paper"),
    "j_change": 100 * np.abs(J5s[1] / J5s[0] - 1).max()})

# %% [markdown]
# The LQR indices agree with a median error of {glue:text}`t3_lqr_med:.1f` %; the largest errors
# are {glue:text}`t3_top1_err:+.0f` % in mode {glue:text}`t3_top1` and
# {glue:text}`t3_top2_err:+.0f` % in mode {glue:text}`t3_top2`. The five-sensor LQG agrees with
# a median error of {glue:text}`t3_5_med:.1f` % (largest {glue:text}`t3_5_max:.0f` %), and the
# extra three-sensor design at {glue:text}`z_lqg3:g` lies within a median
# {glue:text}`t3_x_med:.1f` % (largest {glue:text}`t3_x_max:.0f` %) of the paper's LQG at 0.001.
# Once a loop is stable the indices hardly depend on the higher-mode damping (mode-shape initial
# conditions barely excite modes 7-19): those of the five-sensor LQG change by
# {glue:text}`j_change:.1g` % between 0.001 and {glue:text}`z_lqg3:g`.
#
# The pattern between the columns is the paper's. The observer's cost (LQG against LQR) is
# largest in {glue:text}`obs_top` (mode 1: model {glue:text}`obs_m1:+.0f` %, paper
# {glue:text}`obs_p1:+.0f` %), and {glue:text}`obs_m_lo:.0f` to {glue:text}`obs_m_hi:.0f` % in
# modes 2-6 (paper {glue:text}`obs_p_lo:.0f` to {glue:text}`obs_p_hi:.0f` %). The five-sensor
# filter makes mode 5 worse than the three-sensor LQG (model {glue:text}`d53_5:+.0f` %, paper
# {glue:text}`d53p_5:+.0f` %) and mode 6 better (model {glue:text}`d53_6:+.0f` %, paper
# {glue:text}`d53p_6:+.0f` %).
#
# ````{admonition} Self-check
# :class: tip
#
# 1. Why does the chapter refuse to print an index for an unstable loop?
# 2. Two routes give the LQR index. Which?
#
# ```{dropdown} Answers
# 1. The Lyapunov equation has a solution for an unstable $A$ too, but $x_0^TPx_0$ is then not the integral of Eq. (9), which diverges; the index is infinite.
# 2. $x_0^TSx_0$ with the Riccati solution (Eq. 10), or $x_0^TPx_0$ with $P$ from the Lyapunov equation of $A - BF$ and the weight $Q + F^TRF$.
# ```
# ````
#
# ## The energy-based weight: Table 5
#
# The paper repeats the comparison with $Q = \begin{bmatrix}0 & 0\\ 0 & k\end{bmatrix}$
# (Eq. 36), for which $x^TQx$ is twice the strain energy
# ({func}`ssclib.laws.performance.strain_energy_weight`), and compares the LQR, the LQG
# with the filter designed on the full model, the reduced-model LQG and the linear quadratic
# direct rate feedback ({term}`LQDRF`) design of chapter 3 (Table 5).
#
# ### What the paper leaves open, and the reading taken here
#
# The paper states $Q$ and nothing else of this design. Three things must be chosen.
#
# **The control weight $R$.** The paper does not say which $R$ goes with Eq. (36). With
# $Q = I$ it gives $R = 0.22\,I$ as the outcome of a rule, "selected to just achieve 3%
# damping in the first six vibration modes", not as a constant of the method. The natural
# reading is that the same rule chose $R$ for the new $Q$: $R = rI$ with $r$ re-selected so that
# the full-order LQR just gives 3 % damping in the least damped of modes 1-6. The number 0.22
# has no meaning carried over from one $Q$ to another: $Q$ of Eq. (36) weights displacements by
# the stiffness and velocities not at all, so it puts a state cost of a different size against
# the same control cost. The computation below shows it: with $R = 0.22\,I$ the energy design's
# least damped mode has {glue:text}`z022_x:.1f` times the 3 % the rule asks for. This is the scenario's
# `table5_r`:
#
# > {glue:text}`desc_t5r`
#
# The alternative, $R = 0.22\,I$ kept, is computed beside it throughout.
#
# **The reduced model's weight $Q_R$.** The reduced-model design needs a reduced stiffness.
# Eq. (7) gives only $m_R^{-1}k_R$; with mass-normalized modes the reduced mass is
# $m_R = \Phi_R^{-T}\Phi_R^{-1}$ (so that $\Phi_R^Tm_R\Phi_R = I$), hence
#
# $$
# k_R = \Phi_R^{-T}\,\mathrm{diag}(\omega_i^2)\,\Phi_R^{-1}, \qquad \Phi_R^T k_R \Phi_R = \mathrm{diag}(\omega_i^2)
# $$
#
# ({func}`ssclib.core.reduction.reduced_stiffness`): this "modal" $k_R$ is the reduced model's
# own stiffness, which stores the strain energy of the six modes exactly, so we take it. The
# alternatives are the partition $k_{rr}$ of $k$ at the six retained DOF, its Guyan condensation
# $k_{rr} - k_{ro}k_{oo}^{-1}k_{or}$ ({func}`ssclib.core.reduction.retained_stiffness`), or
# $Q_R = I$; they are computed below too. The index of every column is evaluated with the full
# $k$.
#
# **The damping of modes 7-19.** The paper does not say which it used for Table 5:
#
# > {glue:text}`desc_t5z`

# %% tags=["remove-input"]
glue_all({"desc_t5r": scenario.describe("table5_r"),
          "desc_t5z": scenario.describe("table5_higher_modes")})

# %% [markdown]
# The rule's $r$ with the energy weight, and the damping ratios of the full-order LQR under the
# two readings of $R$ beside those of the $Q = I$ design of Table 2:

# %% tags=["nbval-check-output"]
r_e = study.lq.control_weight_rule(scenario, "energy")
print(f"r by the 3 % rule with the energy weight: {r_e.r:.3f}")
lqr_e = {r: study.lq.loop(scenario, Design.LQR, 0.0, "energy", r)
         for r in ("rule", None)}
zeta5 = pd.DataFrame({
    "mode": range(1, 7),
    "Q = I, R = 0.22 I": study.lq.loop(scenario, Design.LQR).zeta[:6],
    f"Eq. 36, r = {r_e.r:.3f}": lqr_e["rule"].zeta[:6],
    "Eq. 36, R = 0.22 I": lqr_e[None].zeta[:6]})
show(zeta5, digits=4, index="mode")

# %% tags=["remove-input"]
glue_all({"r_energy": r_e.r, "r_energy_mode": int(np.argmin(r_e.zeta) + 1),
          "z022_min": zeta5["Eq. 36, R = 0.22 I"].min(),
          "z022_x": zeta5["Eq. 36, R = 0.22 I"].min() / scenario.lq_target_zeta,
          "n_rule_lower": int((zeta5.iloc[:, 2] < zeta5.iloc[:, 1]).sum()),
          "n_022_higher": int((zeta5.iloc[:, 3] > zeta5.iloc[:, 1]).sum())})

# %% [markdown]
# The rule gives $r$ = {glue:text}`r_energy:.2f`, decided by mode {glue:text}`r_energy_mode`.
# With $R = 0.22\,I$ the least damped mode has $\zeta$ = {glue:text}`z022_min:.3f`,
# {glue:text}`z022_x:.1f` times the 3 % the rule asks for. One sentence of the paper points the
# other way, and it belongs here, before any comparison: "The use of the energy-based Q resulted
# in higher damping ratios, higher performance indices, and spillover values about four times as
# large as the LQG design with Q = I." With the rule's $r$ the damping is *lower* than with
# $Q = I$ in {glue:text}`n_rule_lower` of the six modes; with $R = 0.22\,I$ it is higher in
# {glue:text}`n_022_higher`. So the paper's description of its energy design fits the
# $R = 0.22\,I$ reading better, while its stated rule for $R$ gives the other. The book keeps
# the rule (`table5_r = 'rule'`) and shows both.
#
# ### The comparison with the paper
#
# Table 5 with the reading chosen above, the rule's $r$, beside the paper
# ({func}`ssclib.study.lq.table5`, damping {glue:text}`t5_z:g` in modes 7-19).
# With $Q$ of Eq. (36) the index is in lb·in·cs (twice the strain energy in lb·in, integrated
# over time in cs):

# %% tags=["nbval-check-output"]
t5 = study.lq.table5(scenario)
chosen = ["LQR", "LQG full model", "LQG"]
t5_wide = paper_beside_model(t5, "design", "lb·in·cs", labels=chosen)
show(t5_wide, digits=1, index="mode")

# %% [markdown]
# and with the alternative reading, $R = 0.22\,I$ (the same designs; a blank is an unstable
# loop, which has no finite index; open the table):

# %% tags=["nbval-check-output", "hide-output"]
others = [d for d in dict.fromkeys(t5.design) if d not in chosen]
t5_alt = paper_beside_model(t5, "design", "lb·in·cs", labels=others)
show(t5_alt, digits=1, index="mode")

# %% tags=["nbval-check-output"]
t5_pub = study.published.table(5, wide=True)
J5 = t5.pivot(index="mode", columns="design", values="model")
print("LQR index, model / paper:")
for label in ("LQR", "LQR (R = 0.22 I)"):
    ratio = J5[label] / t5_pub["LQR"]
    print(f"  {label:17s} {ratio.min():.2f} to {ratio.max():.2f}, "
          f"median |error| {100 * (ratio - 1).abs().median():.1f} %")
note = t5.loc[t5.design == "LQG (R = 0.22 I)", "note"].iloc[0]
print(f"reduced LQG with R = 0.22 I: {note}")

# %% tags=["remove-input"]
e5 = (100 * (J5["LQR"] / t5_pub["LQR"] - 1)).abs()
loss5 = 100 * (J5["LQG full model"] / J5["LQR"] - 1)
loss5_022 = 100 * (J5["LQG full model (R = 0.22 I)"] / J5["LQR (R = 0.22 I)"] - 1)
det_p = t5_pub["LQG"] / t5_pub["LQR"]
u022 = {z: study.lq.loop(scenario, Design.LQG, z, "energy").unstable_modes
        for z in (0.0, scenario.table5_higher_modes)}
glue_all({
    "t5_z": scenario.table5_higher_modes, "t5_lqr_med": e5.median(), "t5_lqr_max": e5.max(),
    "t5_worst_mode": int(e5.idxmax()), "t5_loss_max": loss5.max(), "t5_loss022_max": loss5_022.max(),
    "t5_ratio6": J5.loc[6, "LQG"] / J5.loc[6, "LQR"], "det_p_lo": 100 * (det_p.loc[3:5].min() - 1),
    "det_p_hi": 100 * (det_p.loc[3:5].max() - 1), "det_p_6": det_p[6],
    "red_full": 100 * (J5["LQG"] / J5["LQG full model"] - 1).abs().max(),
    "r022_lo": (J5["LQR (R = 0.22 I)"] / t5_pub["LQR"]).min(),
    "r022_hi": (J5["LQR (R = 0.22 I)"] / t5_pub["LQR"]).max(),
    "u022_0": mode_numbers_text(u022[0.0]), "u022_t5": mode_numbers_text(u022[scenario.table5_higher_modes]),
    "rule_spill0": study.lq.loop(scenario, Design.LQG, 0.0, "energy", "rule")
    .roots.real[6:].max()})

# %% [markdown]
# With the reading chosen above, the LQR column agrees with a median error of
# {glue:text}`t5_lqr_med:.0f` % (largest {glue:text}`t5_lqr_max:.0f` %, in mode
# {glue:text}`t5_worst_mode`), and the full-model LQG loses at most
# {glue:text}`t5_loss_max:.1f` % against its LQR, as the paper says ("less than a 5% loss"):
# the observer itself costs little. With $R = 0.22\,I$ the LQR indices are only
# {glue:text}`r022_lo:.2f` to {glue:text}`r022_hi:.2f` times the paper's, the full-model LQG
# loses up to {glue:text}`t5_loss022_max:.0f` %, and the reduced LQG is unstable (modes
# {glue:text}`u022_0` with no damping in modes 7-19, mode {glue:text}`u022_t5` with 0.001), so
# it has no finite index to compare.
#
# The paper's main observation about Table 5 is **not** reproduced by either reading. In the paper the
# reduced-model LQG deteriorates strongly against its LQR (by {glue:text}`det_p_lo:.0f` % to
# {glue:text}`det_p_hi:.0f` % in modes 3-5 and by a factor of {glue:text}`det_p_6:.1f` in mode
# 6). With the rule's $r$ it stays within {glue:text}`red_full:.1f` % of the full-model LQG
# (mode 6: {glue:text}`t5_ratio6:.2f` times the LQR): the energy design with the rule's $r$ is
# a gentle one (3 % damping in mode {glue:text}`r_energy_mode`, as with $Q = I$), and the reduced
# controller barely excites the unmodelled modes; even with no damping in modes 7-19 their
# largest real part is {glue:text}`rule_spill0:.1e` 1/s, on the stable side.
#
# The reduced weight $Q_R$ is the other open choice. Each of the four $Q_R$ with each of the two
# readings of $R$ (the same $R$ in the LQR, the reduced design and the indices), with the filter
# as designed and damping {glue:text}`t5_z:g` in modes 7-19
# ({func}`ssclib.study.lq.table5_readings`). The spillover column is the largest real
# part of the roots of modes 7-19, divided by that of the $Q = I$ design of Tables 2-4 with the
# same damping ({glue:text}`t5r_ref:.3f` 1/s, mode {glue:text}`t5r_ref_modes` unstable), so a
# negative ratio means all unmodelled modes are stable:

# %% tags=["nbval-check-output", "hide-output"]
readings = study.lq.table5_readings(scenario)
heads = {"Q_R": "Q_R", "R": "R", "r": "r",
         "LQG/LQR mode 6": "LQG/LQR, mode 6",
         "spillover RP 1/s": "largest RP of 7-19 (1/s)",
         "spillover / Q = I": "spillover / Q = I", "note": "note"}
show(readings, heads, digits={"r": 3, "LQG/LQR, mode 6": 2,
                              "largest RP of 7-19 (1/s)": 3,
                              "spillover / Q = I": 2})

# %% tags=["remove-input"]
stable_r = readings[readings.note == ""]
best_r = stable_r.loc[stable_r["LQG/LQR mode 6"].idxmax()]
larger = readings[readings["spillover / Q = I"] > 1 + 1e-9]  # more spillover than Q = I
ref_loop = study.lq.loop(scenario, Design.LQG, scenario.table5_higher_modes)
glue_all({
    "t5r_n": len(readings), "t5r_n_stable": len(stable_r), "t5r_best": best_r["LQG/LQR mode 6"],
    "t5r_best_qr": str(best_r["Q_R"]), "t5r_best_r": str(best_r["R"]), "t5r_n_larger": len(larger),
    "t5r_larger_all_unstable": "all" if (larger.note != "").all() else "not all",
    "t5r_larger_lo": larger["spillover / Q = I"].min(), "t5r_larger_hi": larger["spillover / Q = I"].max(),
    "t5r_ref": ref_loop.roots.real[scenario.n_modelled:].max(),
    "t5r_ref_modes": mode_numbers_text(ref_loop.unstable_modes)})

# %% [markdown]
# Only {glue:text}`t5r_n_stable` of the {glue:text}`t5r_n` readings give a stable reduced LQG,
# and none of them deteriorates mode 6 by more than a factor {glue:text}`t5r_best:.2f` against
# its LQR (reading $Q_R$ = {glue:text}`t5r_best_qr`, $R$ = {glue:text}`t5r_best_r`; paper
# {glue:text}`det_p_6:.1f`). The {glue:text}`t5r_n_larger` readings with more spillover than the
# $Q = I$ design, as the paper describes ({glue:text}`t5r_larger_lo:.1f` to
# {glue:text}`t5r_larger_hi:.0f` times its largest real part; the paper says "about four"), are
# {glue:text}`t5r_larger_all_unstable` unstable, without a finite index. So no reading of the
# text reproduces both the LQR column and the reduced-LQG column of Table 5 in one model; the
# structure was not adjusted to force one (it is fixed by chapter 1's fit).
#
# ### How large a loss can the reduced LQG show?
#
# Between the two readings of $R$ lies a whole family: the reduced energy LQG (modal $k_R$) is
# unstable at $r$ = 0.22 and stable at the rule's $r$, so at some $r$ in between an unmodelled
# mode crosses into the right half plane. Near that boundary the mode is barely damped, and an
# initial condition that excites it, even slightly, has a large index. With damping
# {glue:text}`t5_z:g` in modes 7-19 as above, and for stability margins (largest real part of
# modes 7-19 equal to minus the margin) from {glue:text}`t5m_mhi:.0e` down to
# {glue:text}`t5m_mlo:.0e` 1/s, {func}`ssclib.study.lq.table5_margin_sweep` finds the
# $r$, the LQR column's median error against the paper (`LQR |error|`), and the ratio of the
# reduced-LQG index to the LQR index for the initial condition in the shape of each mode
# (`mode 1` to `mode 6`):

# %% tags=["nbval-check-output", "hide-output"]
sweep = study.lq.table5_margin_sweep(scenario)
print(f"stability boundary at r = {sweep.attrs['r_boundary']:.4f}")
ratio_cols = {f"LQG/LQR mode {i}": f"mode {i}" for i in range(1, 7)}
heads = {"margin 1/s": "margin (1/s)", "r": "r",
         "LQR median error %": "LQR |error| (%)", **ratio_cols}
digits = {"margin (1/s)": "g1", "r": 4, "LQR |error| (%)": 1,
          **{c: 2 for c in ratio_cols.values()}}
show(sweep, heads, digits=digits)

# %% tags=["remove-input"]
rc = list(ratio_cols)
big6 = sweep[sweep["LQG/LQR mode 6"] >= 3.0]
flat = sweep[sweep[rc].max(axis=1) < 1.25]  # no marked loss yet
last = sweep.iloc[-1]
glue_all({
    "t5m_rb": sweep.attrs["r_boundary"], "t5m_mode": mode_numbers_text(sorted(set(sweep["least stable mode"]))),
    "t5m_margin3": sweep.loc[sweep["LQG/LQR mode 6"] < 3.0, "margin 1/s"].min(),
    "t5m_margin_big": big6.iloc[0]["margin 1/s"],
    "t5m_excited": mode_numbers_text([i + 1 for i, c in enumerate(rc) if last[c] >= 3.0]),
    "t5m_m5": big6.iloc[0]["LQG/LQR mode 5"], "t5m_m6": big6.iloc[0]["LQG/LQR mode 6"],
    "t5m_lqr": sweep["LQR median error %"].min(), "t5m_mhi": sweep["margin 1/s"].max(),
    "t5m_mlo": sweep["margin 1/s"].min(), "t5m_flat_margin": flat["margin 1/s"].min(),
    "t5m_flat": flat[rc].to_numpy().max(),
    "t5m_biggest_ic": int(np.argmax(last[rc].to_numpy()) + 1)})

# %% [markdown]
# The boundary is at $r$ = {glue:text}`t5m_rb:.4f`, where mode {glue:text}`t5m_mode`
# becomes unstable. The ratios stay at or below {glue:text}`t5m_flat:.2f` down to a margin of
# {glue:text}`t5m_flat_margin:.0e` 1/s, then grow without bound as the margin shrinks; a mode-6
# loss of three times the LQR or more needs a margin below {glue:text}`t5m_margin3:.0e` 1/s.
# Even then the pattern is not the paper's: mode 5 loses more than mode 6
# ({glue:text}`t5m_m5:.1f` and {glue:text}`t5m_m6:.1f` times the LQR at a margin of
# {glue:text}`t5m_margin_big:.0e` 1/s), the largest loss is that of initial condition
# {glue:text}`t5m_biggest_ic`, and the LQR column is off by at least {glue:text}`t5m_lqr:.0f` %
# (median) at every $r$ of this range. In this model a large mode-6 loss is the sign of an
# unmodelled mode on the edge of instability that the mode-6 initial condition excites (at the
# smallest margin the initial conditions of modes {glue:text}`t5m_excited` all do); the paper's
# number is very sensitive to that margin, which depends on details of the model (the
# higher-mode shapes and the damping) that the paper does not give.
#
# ## Try it
#
# Two ways in. The cells that call `laws.` and `core.` are the method itself: run them with other
# inputs (`laws.lqr(p, Q, 0.5 * np.eye(3))`, another alpha in `laws.kalman_alpha_shift`, another
# plant from `plant_with(z)`), as the exercises' solutions below do. And every number above
# follows from the study's scenario, and a changed scenario is one call away:
# `scenario.replace(field=value)` is a new scenario (its results computed anew) in which every
# design and table of this chapter is recomputed. The settings of this chapter (the table at the
# top, with their tags):
#
# * `lq_r` (tag `paper`), the control weight $R = rI$ of every $Q = I$ design;
#   `lq_target_zeta` (`paper`), the damping target of the 3 % rule;
# * `kalman_ratio` (`paper`), the filter-to-regulator ratio of the alpha-shift rule, or
#   `kalman_alpha` (per cs) to set the alpha shift directly and bypass the rule;
# * `kalman_w`, `kalman_v` (`choice`), the noise intensities of every Kalman filter;
# * `higher_mode_damping_table3` (`paper`), the damping of modes 7-19 in Table 3;
#   `table5_higher_modes` and `table5_r` (`choice`) for Table 5.
#
# The functions take arguments too: `study.lq.loop(scenario, design, higher_modes, weight, r)`
# is any of the four loops with any damping of modes 7-19, $Q = I$ or Eq. (36)
# (`weight="energy"`) and any $r$ (`"rule"` for the 3 % rule);
# `study.lq.higher_mode_damping_sweep(scenario, dampings)`,
# `study.lq.kalman_noise_sweep(scenario, factors)` and
# `study.lq.table5_margin_sweep(scenario, margins)` repeat the sweeps of this chapter on other
# grids, and `study.lq.spillover_classification(scenario, clear)` sorts the unmodelled modes
# with a wider or narrower band `clear` (1/s) around the axis.
#
# ## Exercises
#
# ```{exercise} A faster filter
# :label: ex-ch2-alpha
#
# Bypass the rule and set the alpha shift to 0.3 per cs (30 1/s):
# `scenario.replace(kalman_alpha=0.3)`. Before computing, predict the real parts of the
# full-order filter's roots and the filter-to-regulator ratio. Then check.
# ```
#
# ```{solution-start} ex-ch2-alpha
# :class: dropdown
# ```
#
# The filter mirrors the lightly damped plant poles about $-\alpha$, so its real parts should
# sit near $-2\alpha$ = -60 1/s; the regulator does not change (its fastest root stays at
# {glue:text}`reg_fast:.1f` 1/s), so the ratio should be about 60 / {glue:text}`reg_fast_abs:.1f`.

# %%
K_fast = laws.kalman_alpha_shift(p, W, V, 0.3).K  # alpha = 0.3 per cs
rp = track(p.A - K_fast @ p.C).roots.real / TIME_UNIT_CS
print(f"filter real parts {rp.min():.1f} to {rp.max():.1f} 1/s")
print(f"filter / regulator: {rp.max() / reg_rp.min():.2f}")

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} Two times instead of three
# :label: ex-ch2-ratio
#
# The paper says "about three times". Apply the rule with a factor of two
# (`scenario.replace(kalman_ratio=2.0)`). Predict the new alpha shift from the $-2\alpha$
# picture, and guess whether the reduced-model LQG (three sensors, no damping in modes 7-19)
# will have more or fewer unstable modes. Then compute both.
# ```
#
# ```{solution-start} ex-ch2-ratio
# :class: dropdown
# ```
#
# The slowest filter real part is about $-2\alpha$ and must be twice the fastest regulator root
# ({glue:text}`reg_fast:.1f` 1/s), so $\alpha$ is about {glue:text}`reg_fast_abs:.1f` 1/s, two
# thirds of the three-times value. A slower filter
# has a smaller gain $K_R$, and it is through $K_R C$ that the unmodelled modes, seen by the
# sensors, drive the controller (Eq. 21): less spillover is to be expected.

# %%
alpha2 = laws.kalman_alpha_for_ratio(p, W, V, reg_rp.min() * TIME_UNIT_CS, 2.0,
                                     slowest=slowest)  # the rule, factor 2
K_R2 = laws.kalman_alpha_shift(p_R, W_R, V, alpha2).K
A_E2 = core.feedback(p, laws.observer_controller(p_R, F_R, K_R2)).A
unstable2 = np.flatnonzero(track(A_E2).roots.real >= 0) + 1
print(f"alpha {alpha2 / TIME_UNIT_CS:.1f} 1/s")
print(f"unstable modes {tuple(unstable2.tolist())}, largest real part "
      f"{np.linalg.eigvals(A_E2).real.max() / TIME_UNIT_CS:.3f} 1/s")

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} The damping one mode needs
# :label: ex-ch2-zeta
#
# A damping ratio $\zeta$ moves a lightly damped root of frequency $\omega$ left by about
# $\zeta\omega$. From the real part and the frequency of the most unstable mode of the
# three-sensor LQG (Table 4), predict the damping of modes 7-19 that makes the loop just stable,
# then compare with `study.lq.stabilizing_higher_mode_damping(scenario, Design.LQG)` and look
# at the roots of `study.lq.loop(scenario, Design.LQG, z)` just below and above it.
# ```
#
# ```{solution-start} ex-ch2-zeta
# :class: dropdown
# ```
#
# The prediction is the real part over the frequency. It is close because the other unmodelled
# modes are less unstable and need less, and because the controller does not change with the
# plant's damping.

# %%
rp0 = lqg.roots.real / TIME_UNIT_CS  # 1/s, three sensors, no damping in 7-19
k = int(np.argmax(rp0))  # the most unstable mode (0-based)
pred = rp0[k] / modes.omega[k]
exact = z3  # the root search above
print(f"mode {k + 1}: predicted {pred:.5f}, exact {exact:.5f}")
for z in (0.95 * exact, 1.05 * exact):
    rp_max = worst(z) / TIME_UNIT_CS
    print(f"damping {z:.5f}: largest real part {rp_max:+.4f} 1/s")

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} A cheaper regulator
# :label: ex-ch2-r
#
# Raise the control weight to $R = 0.5\,I$ (`scenario.replace(lq_r=0.5)`). Predict what
# happens to the damping of modes 1-6, to the alpha shift (which the rule ties to the fastest
# regulator root) and to the spillover of the three-sensor reduced LQG. Then check.
# ```
#
# ```{solution-start} ex-ch2-r
# :class: dropdown
# ```
#
# Control is dearer, so the regulator damps less and its fastest root is slower; the rule then
# gives a smaller $\alpha$, and both the smaller regulator and filter gains excite the
# unmodelled modes less.

# %%
R5 = 0.5 * np.eye(3)
F5 = laws.lqr(p, Q, R5).F
print("damping of modes 1-6:", np.round(track(p.A - p.B @ F5).zeta[:6], 3))
fastest = track(p.A - p.B @ F5).roots.real.min()
a5 = laws.kalman_alpha_for_ratio(p, W, V, fastest, scenario.kalman_ratio,
                                 slowest=slowest)
print(f"alpha {a5 / TIME_UNIT_CS:.1f} 1/s")
ctrl_5 = laws.observer_controller(p_R, laws.lqr(p_R, np.eye(12), R5).F,
                                  laws.kalman_alpha_shift(p_R, W_R, V, a5).K)
unstable = np.flatnonzero(track(core.feedback(p, ctrl_5).A).roots.real >= 0) + 1
print("reduced LQG, unstable modes:", tuple(unstable.tolist()))

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} The other reading of Table 5
# :label: ex-ch2-table5
#
# Make the $R = 0.22\,I$ reading the main one (`scenario.replace(table5_r="0.22")`) and
# recompute Table 5. Which of its columns can have numbers, and why? Compare the LQR column
# with the paper's. Does anything in this chapter decide between the two readings?
# ```
#
# ```{solution-start} ex-ch2-table5
# :class: dropdown
# ```
#
# The reduced LQG of this reading is unstable with damping {glue:text}`t5_z:g` in modes 7-19
# (mode {glue:text}`u022_t5`), so its column is blank, and the LQR column is
# {glue:text}`r022_lo:.2f` to {glue:text}`r022_hi:.2f` times the paper's. The chapter's reason for the
# rule was given before any comparison (the paper states $R$ through a rule, and with
# $R = 0.22\,I$ the energy design overshoots that rule's 3 %); the paper's sentence on "higher
# damping ratios" speaks for this reading. Neither reading reproduces the reduced LQG's loss.

# %%
alt = study.lq.table5(scenario.replace(table5_r="0.22"))
main = alt[alt.design.isin(["LQR", "LQG full model", "LQG"])]
alt_wide = paper_beside_model(main, "design", "lb·in·cs")
show(alt_wide, digits=1, index="mode")

# %% [markdown]
# ```{solution-end}
# ```
#
# ## What you learned
#
# * The regulator of Eqs. (9)-(13) is one Riccati equation, and the paper's $R$ is the outcome
#   of a rule ("just 3 % damping"), which the chapter applies rather than copies: on this model
#   it gives $r$ = {glue:text}`r_rule:.3f` where the paper has 0.22.
# * An alpha-shift Kalman filter with little process noise mirrors the lightly damped poles
#   about $-\alpha$, so its poles sit near $-2\alpha$; the paper's "three times faster" rule
#   then fixes $\alpha$, and the paper's filter column, held out, agrees.
# * ssclib's `laws.lqr` and `laws.kalman_alpha_shift` are python-control's `lqr` and `lqe`
#   under other names: the paper's $F$ is python-control's `K`, the paper's $K$ its `L`.
# * Spillover: a controller designed on six modes, closed on nineteen, drags the unmodelled
#   modes to the imaginary axis and some across it (modes {glue:text}`unstable` here), while the
#   modelled modes are controlled almost as by the full-state regulator. A small inherent
#   damping of the unmodelled modes ({glue:text}`z3:.4f`, less than the measured damping of
#   the lower modes) is enough to stabilize the loop, which is why the laboratory saw no
#   instability.
# * A performance index exists only for a stable loop; for the LQR the Riccati and the
#   Lyapunov routes give the same number.
# * Where the paper leaves a setting open (the $R$ of Table 5, the reduced weight $Q_R$), the
#   chapter states a reading with its reason before comparing, and shows the others beside it;
#   no reading reproduces the reduced LQG's loss in Table 5. Chapter 3 compares these LQ designs
#   with the paper's direct rate feedback ({term}`DRF`) laws.

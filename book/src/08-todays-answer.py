# %% [markdown]
# # Today's answer: margins, certificates and structured H-infinity
#
# The paper's lesson is that a reduced linear-quadratic-Gaussian ({term}`LQG`) controller has no
# margin left in the modes it ignores, while colocated rate feedback keeps every mode stable. A
# control engineer today asks the same question with other tools: **disk margins** (how much
# simultaneous gain and phase change each loop tolerates), **certificates** of robust stability
# against the unmodelled modes (the small-gain theorem and passivity), and controllers of a
# **fixed structure** tuned against an H-infinity objective, as MATLAB's `hinfstruct` and
# `systune` do. This chapter computes each of these on the 19-mode laboratory model, for the
# paper's designs and for the paper's two structures tuned by structured H-infinity synthesis
# ({func}`ssclib.hinfstruct <ssclib.robust.hinfstruct.hinfstruct>`), and puts them in one table.
#
# **In this chapter you will learn**
#
# * what a disk margin is, how it is computed at the plant input, one loop at a time and for all
#   loops at once, and why an unstable loop has none;
# * how the unmodelled modes become an additive uncertainty, what the small-gain test certifies,
#   and how a first-order look at the same numbers predicts the LQG spillover of chapter 2;
# * why colocated rate feedback needs no such test: the plant is passive, for any number of modes;
# * what structured H-infinity tuning of the paper's two structures gains, and what it does not.
#
# ```{note}
# This page is a notebook. To run it yourself, set up the book as in {doc}`before-you-start`,
# then download the page (the download button at the top) or open `book/08-todays-answer.ipynb`.
# ```

# %%
import matplotlib.pyplot as plt
import numpy as np

from ssclib import hinfstruct, plots, study, style
from ssclib.core import TIME_UNIT_CS
from ssclib.notebook import below, glue_all, mode_numbers_text, show
from ssclib.robust import StaticGain, hinfnorm
from ssclib.robust.certificates import modal_velocity_response, passivity_check
from ssclib.robust.certificates import small_gain_test
from ssclib.robust.margins import disk_margins, loop_at_input
from ssclib.study import Design, Scenario
from ssclib.study import robust_designs as rd
from ssclib.study.robust import robust_table, robust_wide

style.use_book_style()
scenario = Scenario()
r = study.robust  # the robustness measures of the book's designs
# 19 modes: rad/s, damping, shapes at the 3 pairs
wn, zeta, b = r.modal_data(scenario, 0.0)
n_r = scenario.n_modelled
print(f"{wn.size} modes, {b.shape[1]} colocated pairs, modes 1-{n_r} modelled")

# %% [markdown]
# ## The loop at the plant input
#
# Break every loop at the plant input $u$. With the plant $y = G(s)\,u$ and a controller
# $u = -K(s)\,y$, the signal that goes round is multiplied by the loop transfer matrix
#
# $$
# L(s) = K(s)\,G(s), \qquad S(s) = \left(I + L(s)\right)^{-1},
# $$
#
# with $S$ the input sensitivity. For the LQR, $K = F$ on the full state; for the reduced LQG, $K$
# is the observer-controller of Eqs. (11)-(12) built on the six-mode model
# ($\dot{\hat x}_R = \tilde A_R \hat x_R + K_R y$, $u = -F_R\hat x_R$, Eq. 21); for MFDRF and
# LQDRF, $K = D$ (Eq. 25). {func}`ssclib.robust.margins.loop_at_input` writes $L$ as one state
# space, in seconds. Closed by $u = -Lu$, it must be the loop of chapter 2 (Eq. 21):

# %% tags=["nbval-check-output"]
# full plant and observer-controller, seconds
(A, B, C), K = r.controller(scenario, Design.LQG)
loop = loop_at_input((A, B, C), K)
ours = np.sort_complex(np.linalg.eigvals(loop.closed_loop_matrix()))
A_E = study.lq.loop(scenario, Design.LQG).A_cl  # Eq. (21), cs
ch2 = np.sort_complex(np.linalg.eigvals(A_E) / TIME_UNIT_CS)
diff = np.abs(ours - ch2).max() / np.abs(ch2).max()
print(f"{loop.A.shape[0]} states; eigenvalues as A_E's (Eq. 21), relative difference "
      f"{below(diff, 1e-12)}")

# %% [markdown]
# ## Disk margins
#
# A disk margin (Seiler, Packard and Gahinet, 2020) asks how large a perturbation of each input
# channel, $u_i \to f_i u_i$, the loop survives when the factor $f_i$ may change gain and phase
# at once. The factors are taken from a disk,
#
# $$
# f = \frac{1 + \tfrac{1-\sigma}{2}\,\delta}{1 - \tfrac{1+\sigma}{2}\,\delta},
# \qquad |\delta| < \alpha ,
# $$
#
# with the skew $\sigma = 0$ here (gain increase and decrease treated alike). At each frequency,
# for a nominally stable loop, the largest safe disk is
#
# $$
# \alpha_i(\omega) = \frac{1}{\left|S_{ii}(j\omega) + \tfrac{\sigma-1}{2}\right|}
# \quad\text{(one loop at a time)}, \qquad
# \alpha(\omega) = \frac{1}{\mu\!\left(S(j\omega) + \tfrac{\sigma-1}{2}I\right)}
# \quad\text{(all loops at once)},
# $$
#
# with $\mu$ the structured singular value for a diagonal complex perturbation, bounded from above
# by SLICOT's AB13MD, so the multiloop $\alpha$ is a guaranteed lower bound. The margin is the
# smallest over frequency; its gain range $[g_\min, g_\max]$ and phase $\pm\varphi$ hold
# *together*. A loop with $\mathrm{Re}\,L \ge 0$ (passive) has $\alpha \ge 2$: every positive gain
# and 90°. The computation is python-control's `disk_margins` (the test suite compares the two),
# on a frequency grid that resolves each lightly damped pole
# ({func}`ssclib.study.robust.grid`):

# %% tags=["nbval-check-output"]
loop = r.input_loop(scenario, Design.MFDRF)
dm = disk_margins(loop, r.grid(scenario, loop))  # sigma = 0
g_lo, g_hi, phi = dm.gain_phase()
print(f"MFDRF, {dm.omega.size} frequencies: multiloop disk {dm.multiloop:.3f}")
print(f"  gain factors {g_lo:.3f} to {g_hi:.2f}, phase +-{phi:.1f} deg, together")
print("  one loop at a time:", np.round(dm.loops, 3))

# %% [markdown]
# The same for every design of the book, on the full plant with the paper's undamped modes 7-19
# ({func}`~ssclib.study.robust.margins`; the LQG also with 0.5 % damping in modes
# 7-19, which chapter 2 found enough to stabilize it):

# %% tags=["nbval-check-output"]
designs = {d: r.margins(scenario, d) for d in ("LQR", "LQG", "MFDRF", "LQDRF")}
designs["LQG (zeta 7-19 = 0.005)"] = r.margins(scenario, Design.LQG, 0.005)
for d, m in designs.items():
    if not m.stable:
        print(f"{d:24s} unstable: no margin")
        continue
    g_lo, g_hi, phi = m.gain_phase()
    print(f"{d:24s} disk {m.multiloop:.2f}  gain {g_lo:.2f}-{g_hi:.2f}  "
          f"phase {phi:.0f} deg")

# %% tags=["remove-input"]
lqr_dm, mf_dm, lq_dm = designs["LQR"], designs["MFDRF"], designs["LQDRF"]
lqg5 = designs["LQG (zeta 7-19 = 0.005)"]
near = int(np.argmin(np.abs(wn - lqg5.multiloop_frequency))) + 1
glue_all({"mf_disk": mf_dm.multiloop, "mf_phase": mf_dm.gain_phase()[2],
          "lqr_disk": lqr_dm.multiloop,
          "lqr_lo": lqr_dm.gain_phase()[0], "lqr_hi": lqr_dm.gain_phase()[1],
          "lqr_phase": lqr_dm.gain_phase()[2],
          "lq_disk_mode": int(np.argmin(np.abs(wn - lq_dm.multiloop_frequency))) + 1,
          "lqg5_disk": lqg5.multiloop, "lqg5_mode": near,
          "mf_loop_min": mf_dm.loops.min()})

# %% [markdown]
# The LQR's multiloop disk is {glue:text}`lqr_disk:.2f`, gains from {glue:text}`lqr_lo:.2f` to
# {glue:text}`lqr_hi:.1f` together with ±{glue:text}`lqr_phase:.0f`°: close to the classical LQR
# guarantee
# ($[1/2, \infty)$ and 60° in each loop), which a multiloop disk does not promise. MFDRF has
# {glue:text}`mf_disk:.2f` and ±{glue:text}`mf_phase:.0f`°. Its loops are not exactly passive:
# the symmetric gain couples the channels, so $DG$ is not positive real and a single channel's
# disk drops to {glue:text}`mf_loop_min:.2f` instead of 2; the stability guarantee of chapter 3
# (any number of modes, any common factor on $D$) is of another kind, below. The reduced LQG
# **has no margin at all**: its nominal loop on the 19-mode structure is unstable (spillover),
# and a margin measures the distance to instability of a stable loop. Damped 0.5 % in modes 7-19
# it is stable, with a disk of {glue:text}`lqg5_disk:.2f` at the frequency of mode
# {glue:text}`lqg5_mode`, an unmodelled mode. {numref}`fig-ch8-disk` shows where each margin is
# decided.

# %% mystnb={"figure": {"caption": "Multiloop disk size against frequency at the plant input of the full 19-mode model, modes 7-19 undamped (the LQG: 0.5 % damping, without which it is unstable and has no margin). Grey lines: the structural modes (solid: modes 1-6 of the design model; dotted: modes 7-19, numbered at the top). Dashed: 2, the disk of a passive loop. The LQG's margin collapses at the unmodelled modes; the rate feedbacks' dips are shallow.", "name": "fig-ch8-disk"}} tags=["hide-input"]
fig, ax = plt.subplots(figsize=style.figsize(3.8))
shown = {k: designs[k] for k in ("LQR", "MFDRF", "LQDRF", "LQG (zeta 7-19 = 0.005)")}
plots.plot_disk_margins(shown, wn, ax=ax)
plt.show()

# %% [markdown]
# ### The sampled loop with its delay
#
# Chapter 4 runs the laws on the PC-1000 with a transport delay of 1.35 sampling periods, the
# zero-order hold and RC filters. The loop broken at the controller output $u_k$ is then a
# discrete system, and the disk margins are evaluated on the unit circle, $z = e^{j\omega T}$, up
# to the Nyquist frequency ({func}`~ssclib.study.robust.sampled_loop`). With undamped
# modes 7-19 no sampled loop of chapter 4 is stable; with the paper's low estimate of their
# damping (0.001, Table 3), the two rate feedbacks are; the LQG needs more (chapter 4):

# %% tags=["nbval-check-output"]
z3 = scenario.higher_mode_damping_table3
sampled = {f"{d} (sampled)": r.sampled_margins(scenario, d, None, z3)
           for d in ("MFDRF", "LQDRF")}
sampled["LQG (sampled, zeta 7-19 = 0.02)"] = r.sampled_margins(scenario, Design.LQG,
                                                               None, 0.02)
for d, m in sampled.items():
    f = int(np.argmin(np.abs(wn - m.multiloop_frequency))) + 1
    print(f"{d:32s} disk {m.multiloop:.3f} near mode {f}")

# %% [markdown]
# The delay costs the rate feedbacks most of their margin: MFDRF's disk shrinks from
# {glue:text}`mf_disk:.2f` to {glue:text}`mf_disk_s:.2f`, decided near mode
# {glue:text}`mf_disk_s_mode`, an unmodelled mode, where the delay's phase lag is large
# ({numref}`fig-ch8-sampled`). Colocation makes the continuous loop passive; a delay is not
# passive, and that, not the number of modes, is what limits a rate gain in practice.

# %% tags=["remove-input"]
ms = sampled["MFDRF (sampled)"]
glue_all({"mf_disk_s": ms.multiloop,
          "mf_disk_s_mode": int(np.argmin(np.abs(wn - ms.multiloop_frequency))) + 1})

# %% mystnb={"figure": {"caption": "Multiloop disk size of the sampled loops of chapter 4 (1.35-period delay, zero-order hold, RC filters) on the unit circle up to the Nyquist frequency, with modes 7-19 damped 0.001 (the LQG: 0.02). Grey lines: the structural modes (dotted: modes 7-19); dashed: the passive loop's 2.", "name": "fig-ch8-sampled"}} tags=["hide-input"]
fig, ax = plt.subplots(figsize=style.figsize(3.4))
plots.plot_disk_margins(sampled, wn, ax=ax, top=2.5)
plt.show()

# %% [markdown]
# **Self-check.** (1) Why does an unstable loop have no disk margin, however large the disk
# would be elsewhere? (2) Why is a multiloop disk never larger than the smallest
# loop-at-a-time one?
#
# ```{dropdown} Answers
# (1) A margin is the size of the smallest perturbation that makes a stable loop unstable; an
# unstable loop needs no perturbation at all, so its margin is zero. (2) Perturbing one channel
# alone is among the perturbations of all channels at once, so the multiloop disk, the worst over
# all of them, is at most the disk of each channel alone.
# ```

# %% [markdown]
# ## Robust stability against the unmodelled modes
#
# ### Modes 7-19 as an additive uncertainty
#
# The structure's damping is modal, so its colocated velocity transfer matrix is exactly a sum
# over modes, which splits into the six of the design model and the thirteen it ignores:
#
# $$
# G(s) = \sum_{k=1}^{19} \frac{b_k b_k^T\, s}{s^2 + 2\zeta_k\omega_k s + \omega_k^2}
# = G_6(s) + \Delta(s),
# $$
#
# with $b_k$ the mass-normalized shape of mode $k$ at the three pairs. $\Delta$, modes 7-19, is
# an **additive** uncertainty on $G_6$ ({func}`ssclib.robust.certificates.modal_velocity_response`).
# The controller seen from $\Delta$ is $M = K(I + G_6K)^{-1}$, and if the nominal loop
# $(G_6, K)$ and $\Delta$ are stable, the small-gain theorem certifies the loop on the full plant
# when
#
# $$
# \bar\sigma\big(\Delta(j\omega)\big)\;\bar\sigma\big(M(j\omega)\big) < 1 \quad\text{for every }\omega,
# $$
#
# that is $\|W\,M\|_\infty < 1$ with the frequency-wise weight $W(\omega) = \bar\sigma(\Delta(j\omega))$.
# An undamped mode makes $\bar\sigma(\Delta)$ infinite at its frequency, so with the paper's
# undamped modes 7-19 no controller that acts at those frequencies is certified. With damping
# $\zeta$ in modes 7-19, the peak of mode $k$ is $|b_k|^2 / (2\zeta\omega_k)$. The test in sight,
# for the reduced LQG with Table 3's $\zeta = 0.001$:

# %% tags=["nbval-check-output"]
w = np.geomspace(1.0, 2e4, 4000)
w = np.unique(np.concatenate([w, wn * (1 + 1e-9)]))  # every mode's peak
zh = np.where(np.arange(19) < 6, zeta, z3)  # modes 7-19 damped 0.001
G6 = modal_velocity_response(w, wn[:6], zh[:6], b[:6])
Delta = modal_velocity_response(w, wn[6:], zh[6:], b[6:])
# M = K (I + G_6 K)^-1, and whether (G_6, K) is stable
M, stable = r.seen_by_delta(scenario, Design.LQG, w)
sg = small_gain_test(Delta, M, w, stable)
print(f"nominal loop (G_6, K) stable: {'yes' if stable else 'no'}")
print(f"peak of sigma(Delta) sigma(M): {sg.peak:.1f} at {sg.peak_frequency:.0f} rad/s")
print(f"certified: {'yes' if sg.certified else 'no'}")

# %% [markdown]
# The same test for every design, and the smallest damping of modes 7-19 from which it would
# certify each ({func}`~ssclib.study.robust.small_gain_threshold`, a bisection):

# %% tags=["nbval-check-output"]
for d in ("LQG", "MFDRF", "LQDRF"):
    t = r.small_gain(scenario, d, z3)
    print(f"{d:6s} peak {t.peak:6.1f}   certified from zeta 7-19 = "
          f"{r.small_gain_threshold(scenario, d):.3f}")

# %% mystnb={"figure": {"caption": "The small-gain product of the largest singular values of the unmodelled modes 7-19 (damped 0.001) and of the controller seen from them, against frequency. It must stay below the dashed level 1 for a certificate; every design exceeds it at the unmodelled modes, most at mode 8.", "name": "fig-ch8-smallgain"}} tags=["hide-input"]
fig, ax = plt.subplots(figsize=style.figsize(3.4))
tests = {d: r.small_gain(scenario, d, z3) for d in ("LQG", "MFDRF", "LQDRF")}
plots.plot_small_gain(tests, wn, ax=ax)
plt.show()

# %% tags=["remove-input"]
th = {d: r.small_gain_threshold(scenario, d) for d in ("LQG", "MFDRF", "LQDRF")}
z_lqg = study.lq.stabilizing_higher_mode_damping(scenario, Design.LQG)
glue_all({"sg_lqg": th["LQG"], "sg_mf": th["MFDRF"], "sg_lq": th["LQDRF"],
          "z_lqg": z_lqg,
          "sg_factor": th["LQG"] / z_lqg, "sg_peak": sg.peak})

# %% [markdown]
# Small gain certifies nothing at Table 3's damping ({numref}`fig-ch8-smallgain`): the LQG
# needs {glue:text}`sg_lqg:.3f` in modes 7-19 for a certificate, MFDRF {glue:text}`sg_mf:.3f`,
# LQDRF {glue:text}`sg_lq:.3f`. The test is sufficient only: it reads magnitudes and allows
# $\Delta$ any phase. The LQG is in fact stable from {glue:text}`z_lqg:.4f` (chapter 2), a
# factor {glue:text}`sg_factor:.0f` below its certificate, and the rate feedbacks need no damping
# at all. What decides is the phase.
#
# ### Mode by mode: the phase decides, and predicts the spillover
#
# A lightly damped mode $k$ under $u = -M(s)\,y$ obeys
# $s^2 + 2\zeta_k\omega_k s + \omega_k^2 + s\,b_k^T M(s)\,b_k = 0$; at $s \approx j\omega_k$ its
# root moves to first order to
#
# $$
# s_k \approx j\omega_k - \zeta_k\omega_k - \tfrac12\, b_k^T M(j\omega_k)\, b_k
# $$
#
# ({func}`ssclib.robust.certificates.first_order_mode_roots`). The mode goes unstable when
# $\mathrm{Re}\,(b_k^T M b_k) < -2\zeta_k\omega_k$: the sign of a real part, where small gain
# asks $|b_k^T M b_k| < 2\zeta_k\omega_k$. For the reduced LQG, beside the roots of chapter 2
# ({func}`~ssclib.study.robust.mode_by_mode`):

# %% tags=["nbval-check-output"]
mm = r.mode_by_mode(scenario, Design.LQG)
show(mm, {"mode": "mode", "omega (rad/s)": "omega (rad/s)", "Re c M b": "Re bMb (1/s)",
          "first-order RP (1/s)": "first order RP (1/s)",
          "closed-loop RP (1/s)": "chapter 2 RP (1/s)"},
     digits={"omega (rad/s)": 0, "Re bMb (1/s)": 3, "first order RP (1/s)": 3,
             "chapter 2 RP (1/s)": 3}, index="mode",
     highlight={"first order RP (1/s)": lambda v: v > 0,
                "chapter 2 RP (1/s)": lambda v: v > 0})

# %% tags=["remove-input"]
pred = mm["mode"][mm["first-order RP (1/s)"] > 0]
err = (mm["first-order RP (1/s)"] - mm["closed-loop RP (1/s)"]).abs().max()
mf_mm = r.mode_by_mode(scenario, Design.MFDRF)
glue_all({"pred_modes": mode_numbers_text(pred),
          "ch2_modes": mode_numbers_text(study.lq.loop(scenario, Design.LQG).unstable_modes),
          "pred_err": err,
          "mf_all_left": "every" if (mf_mm["Re c M b"] > 0).all() else "not every"})

# %% [markdown]
# The first-order roots predict the unstable modes of chapter 2 exactly (modes
# {glue:text}`pred_modes` against {glue:text}`ch2_modes`), with real parts within
# {glue:text}`pred_err:.3f` 1/s. For MFDRF, $\mathrm{Re}\,b_k^TMb_k > 0$ in
# {glue:text}`mf_all_left` unmodelled mode: the rate feedback pushes each of them left.
#
# ### Passivity: why colocated rate feedback is certified for any number of modes
#
# For colocated pairs, each term of the modal sum has a Hermitian part
#
# $$
# G(j\omega) + G(j\omega)^H = \sum_k b_k b_k^T\,
# \frac{4\zeta_k\omega_k\,\omega^2}{|\omega_k^2 - \omega^2 + 2j\zeta_k\omega_k\omega|^2} \succeq 0,
# $$
#
# so $G$ is positive real however many modes it has, and a gain with $D + D^T > 0$ is strictly
# positive real. The passivity theorem then makes the loop stable for every unmodelled mode, with
# $M = (D^{-1} + G_6)^{-1}$ positive real as well (which is why $\mathrm{Re}\,b_k^TMb_k > 0$
# above). Numerically, the smallest eigenvalue of the Hermitian part on a grid
# ({func}`ssclib.robust.certificates.passivity_check`), relative to $2\bar\sigma(G)$, on the lab
# model and on a non-colocated pair (sensors moved to grid points 3, 5, 7):

# %% tags=["nbval-check-output"]
for sensors in (None, ("w3", "w5", "w7")):
    chk = r.passivity(scenario, sensors)
    name = "colocated (5, 7, 9)" if sensors is None else "sensors at 3, 5, 7"
    low = max(chk.relative.min(), 0.0) if chk.passive else chk.relative.min()
    print(f"{name:20s} positive real: {'yes' if chk.passive else 'no '}  "
          f"min eig / 2 sigma: {low:.3f}")

# %% [markdown]
# The same on the flat platform of chapter 6, here at about 2,000 degrees of freedom with its six
# colocated ports, by the modal path: the lowest 100 modes by shift-invert Lanczos and the modal
# sum, no state space.

# %% tags=["nbval-check-output"]
from ssclib.model import grid

platform = grid.space_grid(*grid.bays_for_dof(2000))
ports = list(platform.info["ports"].values())
modes = platform.lowest_modes(100)
bp = modes.Phi[platform.index(ports), :].T  # 100 modes x 6 ports
wp = np.geomspace(0.5 * modes.omega[0], 1.2 * modes.omega[-1], 3000)
Gp = modal_velocity_response(wp, modes.omega, np.full(100, grid.GRID_ZETA), bp)
chk = passivity_check(Gp, wp)
print(f"{len(platform.dof_labels)} DOF, {len(ports)} ports, 100 modes: "
      f"positive real: {'yes' if chk.passive else 'no'}")

# %% [markdown]
# **Self-check.** (1) Why does the small-gain test certify no design with modes 7-19 undamped?
# (2) The passivity argument needs $D + D^T > 0$; what does it not need to know about modes
# 7-19?
#
# ```{dropdown} Answers
# (1) An undamped mode makes $\bar\sigma(\Delta(j\omega))$ infinite at its frequency, so the
# product with any $M$ that is not zero there exceeds 1. (2) Anything: their frequencies, shapes
# and damping enter only through the sum of positive semidefinite terms, each of which is
# positive real for colocated pairs.
# ```

# %% [markdown]
# ## The paper's structures tuned by structured H-infinity
#
# {func}`ssclib.hinfstruct <ssclib.robust.hinfstruct.hinfstruct>` minimizes $\|T_{zw}\|_\infty$
# over a controller of fixed structure
# ($u = Ky$, positive feedback; a stabilization phase first, then nonsmooth BFGS on the exact norm
# from several seeded starts). Both designs below share one performance channel
# ({func}`ssclib.study.robust.performance_channel`), each part a stated choice:
#
# * **disturbance** $w$: a unit modal force on each of modes 1-6 (force distribution $M\Phi_6 w$).
#   Forces at the actuators themselves would be cancelled by a large colocated gain, which would
#   look ideal while it only clamps the structure at three points;
# * **output** $z_k = \omega_k^2\eta_k$: the displacement of mode $k$ in units of its static
#   deflection. Its peak is about $1/(2\zeta_k)$, so $\|T_{zw}\|_\infty \approx 1/(2\min_k\zeta_k)$
#   over modes 1-6: the H-infinity form of the paper's "damping in the first six modes". A rate
#   gain cannot change a static deflection, so an unscaled displacement would be dominated by the
#   static compliance of mode 1.
#
# **(a) The MFDRF structure.** A symmetric $3\times3$ rate gain ($K = -D$) on the full 19-mode
# plant, modes 7-19 undamped, so that all 19 modes must be stable in the optimization
# (spectral abscissa below $-10^{-3}$ 1/s). The optimization takes tens of seconds; the result ships
# with the package ({func}`~ssclib.study.robust.load_tuned`) and is checked here by the
# exact norm of its closed loop ({func}`ssclib.robust.hinfnorm`):

# %% tags=["nbval-check-output"]
P = rd.rate_gain_plant(scenario)  # A, B1, B2, C1, C2, D11, D12, D21 (19 modes)
tuned = r.load_tuned()
D_h = tuned["rate"]["D"]  # lb-s/in.
Acl, Bcl, Ccl, Dcl = (P[0] - P[2] @ D_h @ P[4], P[1], P[3], P[5])
h = hinfnorm(Acl, Bcl, Ccl, Dcl)
print(f"||T_zw|| of the tuned gain: {h.norm:.3f} (stored {tuned['rate']['hinf']:.3f}),"
      f" peak at {h.frequency:.1f} rad/s")
print("D (lb-s/in.):\n", np.round(D_h, 3))
print(f"eigenvalues of D: {np.round(np.linalg.eigvalsh(D_h), 3)}")

# %% tags=["remove-input"]
glue_all({"robust_zeta": tuned["settings"].robust_zeta})

# %% [markdown]
# A smaller version runs in sight: a *diagonal* (decentralized) gain, one start from MFDRF's
# diagonal, a few seconds:

# %% tags=["nbval-check-output"]
diag = StaticGain(3, 3, symmetric=True, mask=np.eye(3, dtype=bool))
start = -np.diag(np.diag(study.drf.gain(scenario, Design.MFDRF)))  # u = K y, K = -D
res = hinfstruct(*P, structure=diag, n_starts=1, init=start, margin=1e-3, maxit=150)
D_d = -res.K
print(f"diagonal gain: ||T_zw|| = {res.hinf:.2f}, "
      f"D = {np.round(np.diag(D_d), 3)} lb-s/in.")
print(f"MFDRF's own gain: ||T_zw|| = {r.performance(scenario, 'MFDRF'):.2f}")

# %% [markdown]
# **(b) The reduced LQG's order.** A 12-state controller tuned on the six-mode model with a
# **robustness channel** for the unmodelled modes ({func}`~ssclib.study.robust_designs.order_plant`):
# an additive uncertainty enters the measured velocities and the controller output is weighted by
#
# $$
# W(s) = w_r\,\frac{s^2}{s^2 + \sqrt2\,\omega_c s + \omega_c^2}\, I ,
# $$
#
# a high-pass with its corner $\omega_c$ between modes 6 and 7, so that $\|WM\|_\infty$ is the
# small-gain condition above the band of modes 1-6. Its level $w_r$ is the largest peak of
# $\bar\sigma(\Delta)$ with modes 7-19 damped {glue:text}`robust_zeta:g` (about what the LQG needs
# with the PC-1000's delay, chapter 4), with 10 % to spare ({func}`~ssclib.study.robust_designs.robust_weight_rule`).
# Table 3's 0.001 would ask a ten times smaller $M$, which this structure does not reach. The two
# channels are stacked and the design starts from the reduced LQG; then it is closed on the full
# plant:

# %% tags=["nbval-check-output"]
wr = rd.robust_weight_rule(scenario, tuned["settings"].robust_zeta)
Pb = rd.order_plant(scenario, wr)
o = tuned["order"]  # Ak, Bk, Ck, Dk (seconds), u = Ck xk + Dk y
hb = hinfnorm(*rd.order_closed_loop(Pb, o))
print(f"w_r = {wr:.1f} (in./s)/lb; stacked norm {hb.norm:.2f} "
      f"(stored {o['hinf']:.2f}); on the full plant: "
      f"{'stable' if r.input_loop(scenario, 'H∞ 12-state').is_stable else 'unstable'}")

# %% [markdown]
# **Self-check.** (1) Why is the performance output the modal displacement scaled by
# $\omega_k^2$, and not the displacement itself? (2) Why is design (a) tuned on the full 19-mode
# plant while design (b) is tuned on the six-mode model with a robustness channel?
#
# ```{dropdown} Answers
# (1) A rate gain cannot change a static deflection; unscaled, the norm would be dominated by
# the static compliance of mode 1, whatever the gain. Scaled, each mode's transfer is 1 at zero
# frequency and about $1/(2\zeta_k)$ at resonance, so the norm reads the least damping.
# (2) A static gain on 19 modes is still a small problem (six parameters) and every mode's
# stability can be asked for directly; a 12-state controller is the reduced LQG's order, and the
# question is whether a controller of that size, built on the six-mode model, can be made safe
# for the modes it does not model, which the robustness channel states.
# ```

# %% [markdown]
# ## Today's table beside the paper's designs
#
# Every design on the full 19-mode model, modes 7-19 undamped unless stated
# ({func}`ssclib.study.robust.robust_table`, also written by `python -m ssclib reproduce` as
# `robust.csv`). Damping ratios and disk sizes are dimensionless (a damping ratio of 1 or more
# is an overdamped mode, a pair of real roots); the performance index is $\|T_{zw}\|_\infty$
# (dimensionless, about
# $1/(2\min\zeta)$ over modes 1-6); the gain (dB) and phase (degrees) margins are those of the
# multiloop disk, "one-loop" the smallest disk of a single channel. "0.001": with
# modes 7-19 damped as Table 3 estimates; "small gain certifies from": the smallest damping of
# modes 7-19 with a certificate; "stable with delay": the sampled loop of chapter 4 (1.35-period
# delay, hold, filters):

# %% tags=["nbval-check-output"]
table = robust_table(scenario)
wide = robust_wide(table)
show(wide.reset_index(), index="quantity",
     highlight={d: (lambda v: v in ("no", "inf")) for d in wide.columns})

# %% tags=["remove-input"]
t = table.set_index(["design", "quantity"])["model"]
ha, hb_, mf = "H∞ rate gain", "H∞ 12-state", "MFDRF"
least, perf = "least damping, modes 1-6", "performance ||T_zw||_inf"
disk, sgz = "multiloop disk margin", "small gain certifies from"
glue_all({
    "ha_zeta": t[(ha, least)], "mf_zeta": t[(mf, least)], "hb_zeta": t[(hb_, least)],
    "ha_perf": t[(ha, perf)], "mf_perf": t[(mf, perf)], "hb_perf": t[(hb_, perf)],
    "ha_gain": np.linalg.norm(D_h, 2) / np.linalg.norm(study.drf.gain(scenario, mf), 2),
    "ha_disk": t[(ha, disk)], "hb_disk": t[(hb_, disk)],
    "ha_sg": t[(ha, sgz)], "hb_sg": t[(hb_, sgz)],
})

# %% [markdown]
# ## The same tuning on ten thousand degrees of freedom
#
# Design (a) carries over to the flat platform of chapter 6 (about $10^4$ DOF, six colocated
# ports) by the modal path: the design model of chapter 6 (its lowest 40 modes and the static
# residual, damped 0.5 % in modes 1-6 and not at all beyond, as in the paper's analysis), the
# same performance channel in modal coordinates (a unit modal force on each of modes 1-6,
# $z_k = \omega_k^2\eta_k$; {func}`ssclib.study.robust_large.platform_performance_plant`), a
# symmetric $6\times6$ gain with every coordinate of the design model stable (spectral abscissa
# below $-10^{-3}$ 1/s), and then the spillover scan of the lowest 200 modes under the tuned gain
# on a model of 250 modes. The starts are stated choices: chapter 6's MFDRF gain, a uniform damper
# of 1 lb-s/in. at each port, and one random perturbation of it. The whole design is one call,
#
# ```python
# from ssclib.study import robust_large as rl
# res = rl.platform_hinf()  # the 9,912-DOF platform, its six ports, three starts
# ```
#
# which takes about a minute on two cores, most of it the BFGS iterations. Its result ships with
# the package (written by `benchmarks/bench_hinf_platform.py`), and here it is read and checked
# in sight:

# %% tags=["nbval-check-output"]
import textwrap

from ssclib.laws import spillover_scan
from ssclib.study import large
from ssclib.study import robust_large as rl

run = rl.stored_platform_hinf()  # rl.platform_hinf() computes it again
v, D_p = run["values"], run["D"].to_numpy()  # lb-s/in., rows and columns the six ports
ports_p = list(run["D"].index)
print(f"{v['dof']:,.0f} DOF, pairs at {', '.join(ports_p)}")
print(f"stored ||T_zw|| = {v['hinf']:.3f} "
      f"(chapter 6's MFDRF gain: {v['mfdrf hinf']:.1f})")
print(f"eigenvalues of D: {np.round(np.linalg.eigvalsh(D_p), 3)} lb-s/in.")

# %% [markdown]
# The check rebuilds the design model from the platform's lowest 50 modes, closes it with the
# stored gain and computes the exact norm, then scans the lowest 40 modes of the 50-mode model:

# %% tags=["nbval-check-output"]
big = grid.space_grid(*grid.bays_for_dof(10_000))
st_p = rl.PlatformHinfSettings().large  # chapter 6's damping and design model
m50 = big.lowest_modes(50)
design_p = large.large_modal_plant(big, m50, ports_p, st_p, st_p.k_design)
Ap, B1p, B2p, C1p, C2p, D11p, *_ = rl.platform_performance_plant(design_p)
h_p = hinfnorm(Ap - B2p @ D_p @ C2p, B1p, C1p, D11p)
print(f"||T_zw|| of the stored gain: {h_p.norm:.3f}, peak at {h_p.frequency:.3f} rad/s")
model50 = large.large_modal_plant(big, m50, ports_p, st_p)  # 50 modes + residual
scans_p = {"open loop": spillover_scan(model50, np.zeros((6, 6)), 40),
           "H∞ rate gain": spillover_scan(model50, D_p, 40)}
print(textwrap.fill(scans_p["H∞ rate gain"].summary(), 88))

# %% mystnb={"figure": {"caption": "Closed-loop damping ratio of the lowest 40 modes of the 9,912-DOF platform under the H-infinity rate gain tuned on its 40-mode design model, against the open loop (0.5 % in modes 1-6, none beyond; symmetric-log axis, linear within 1e-5). Grey band: the six modes of the performance channel. The stored run scans the lowest 200 modes the same way (table below).", "name": "fig-ch8-platform"}} tags=["hide-input"]
fig, ax = plt.subplots(figsize=style.figsize(3.4))
plots.plot_spillover_damping(scans_p, 6, ax=ax)
plt.show()

# %% [markdown]
# What each start of the stored run reached: its norm (dimensionless), the least eigenvalue of
# its gain, the spectral abscissa of its loop on the design model, and its scan of the lowest
# 200 modes on the 250-mode model (how many are unstable, which, and the largest real part):

# %% tags=["nbval-check-output"]
show(run["starts"], {"start": "start", "hinf": "||T_zw||", "D min eigenvalue":
                     "least eig. D (lb-s/in.)", "spectral abscissa": "abscissa (1/s)",
                     "unstable modes": "unstable", "which unstable": "which",
                     "max real part": "max Re (1/s)"},
     digits={"||T_zw||": 3, "least eig. D (lb-s/in.)": 4, "abscissa (1/s)": "g3",
             "max Re (1/s)": "g2"},
     highlight={"unstable": lambda n: n > 0,
                "least eig. D (lb-s/in.)": lambda x: x < 0})

# %% tags=["remove-input"]
sp = run["starts"].set_index("start")
n_u = int(v["unstable modes"])
glue_all({"p_hinf": v["hinf"], "p_mf": v["mfdrf hinf"],
          "p_zeta": v["least zeta modes 1-6"], "p_zeta_u": v["least zeta modes 7-200"],
          "p_lam": v["D min eigenvalue"], "p_rp": v["max real part scanned"],
          "p_sec": v["seconds total"],
          "p_pd": ("positive definite" if v["positive definite"]
                   else "not positive definite"),
          "p_scan": ("every one of the 200 scanned modes is stable" if n_u == 0
                     else f"{n_u} of the 200 scanned modes are unstable"),
          "p_mf_start": sp.loc["MFDRF", "hinf"],
          "p_mf_lam": sp.loc["MFDRF", "D min eigenvalue"],
          "p_mf_u": int(sp.loc["MFDRF", "unstable modes"]),
          "p_mf_which": str(sp.loc["MFDRF", "which unstable"]),
          "p_mf_alpha": sp.loc["MFDRF", "spectral abscissa"]})

# %% [markdown]
# The best start reaches $\|T_{zw}\|_\infty$ = {glue:text}`p_hinf:.2f` against MFDRF's
# {glue:text}`p_mf:.1f`: the least damping of modes 1-6 rises from 3 % to
# {glue:text}`p_zeta:.2f`. Its gain is {glue:text}`p_pd` (least eigenvalue
# {glue:text}`p_lam:.3f` lb-s/in.), and {glue:text}`p_scan` (largest real part
# {glue:text}`p_rp:.1e` 1/s, least damping of modes 7-200 {glue:text}`p_zeta_u:.1e`): the
# guarantee of chapter 3 holds for this gain, whatever lies above the 200 modes. That is a
# property of where the optimizer stopped, not of the tuning. The start from MFDRF's gain ends at
# a nonsmooth local minimum, {glue:text}`p_mf_start:.1f`, with the spectral abscissa on its bound
# ({glue:text}`p_mf_alpha:.3g` 1/s) and an **indefinite** gain (least eigenvalue
# {glue:text}`p_mf_lam:.4f` lb-s/in.), and that gain destabilizes {glue:text}`p_mf_u` of the 200
# scanned modes (mode {glue:text}`p_mf_which`), far above its design model of 40: a rate feedback
# can spill over as soon as $D$ is not positive definite. The H-infinity objective
# sees only the 40 modes it is tuned on; the positive definite $D$ that protects the others must
# be checked (or imposed, {numref}`ex-ch8-platform`), as MFDRF's Eq. (27) does by
# construction. The stored run took {glue:text}`p_sec:.0f` s.
#
# **Self-check.** (1) Why does the check above need only 50 modes of the platform to reproduce
# the stored norm? (2) Why can the start from MFDRF's gain stop with its spectral abscissa
# exactly on the bound $-10^{-3}$ 1/s?
#
# ```{dropdown} Answers
# (1) The norm is that of the design model, 40 modes and the static residual of the rest; the
# residual shapes depend only on the retained modes and $K$, so any basis that holds the lowest 40
# modes gives the same model. (2) Its small gain damps modes 7-40 only a little; lowering the norm
# asks more of some direction of $D$ than those modes allow, and the optimizer stops where the
# constraint $\alpha(A_{cl}) < -10^{-3}$ becomes active: a kink of the feasible set, a nonsmooth
# local minimum.
# ```

# %% [markdown]
# ## What the modern tools change, and what they do not
#
# **They change the achievable performance and make the margins explicit.** The tuned rate gain
# (a), the paper's MFDRF structure, damps the least damped of modes 1-6 by
# {glue:text}`ha_zeta:.3f` against MFDRF's {glue:text}`mf_zeta:.3f` (index
# {glue:text}`ha_perf:.1f` against {glue:text}`mf_perf:.1f`), with every one of the 19 modes
# stable, using a gain about {glue:text}`ha_gain:.0f` times larger. The tuned 12-state controller
# (b), the reduced LQG's order and information, keeps all 19 modes stable where the reduced LQG
# does not, and damps modes 1-6 by at least {glue:text}`hb_zeta:.3f`: tuned against the unmodelled
# modes, a low-order controller behaves like a rate feedback above mode 6 (every
# $\mathrm{Re}\,b_k^TMb_k$ of modes 7-19 is positive, exercise below). Disk margins say how much
# each loop tolerates, not only whether it is stable, and the table reads them in one place.
#
# **They do not change the paper's verdict.** What keeps the unmodelled modes stable is still
# colocation and the phase it gives, not a certificate about magnitudes: small gain certifies
# neither tuned design below {glue:text}`ha_sg:.2f` / {glue:text}`hb_sg:.2f` damping in modes 7-19,
# and certifies no design at the damping the paper estimated. And the price of performance is
# margin: the tuned loops have disks of {glue:text}`ha_disk:.2f` and {glue:text}`hb_disk:.2f`
# against MFDRF's {glue:text}`mf_disk:.2f`, and **neither survives the PC-1000's 1.35-period
# delay** with Table 3's damping, while MFDRF and LQDRF do. The paper's modest rate gains were
# the robust choice for its hardware; a modern tuning that knows the delay would have to include
# it in the model it tunes on (exercise below).
#
# ## What you learned
#
# * A disk margin is a simultaneous gain-and-phase margin; at the plant input it is $1/|S_{ii} -
#   1/2|$ one loop at a time and $1/\mu(S - I/2)$ for all loops at once, and an unstable loop has
#   none: the reduced LQG's margin is zero because spillover makes its nominal loop unstable.
# * Unmodelled modes are an additive uncertainty known exactly here. The small-gain test against
#   them is safe but blind to phase, and undamped modes defeat it; the first-order root shift
#   $-\tfrac12 b_k^TM(j\omega_k)b_k$ uses the phase and predicts the spillover of chapter 2.
# * Colocated velocity feedback is certified by passivity, for any number of modes, on the lab
#   model and on a structure of thousands of DOF alike; a delay breaks passivity, and the margins
#   of the sampled loops show by how much.
# * Structured H-infinity tuning of the paper's structures buys damping with gain, and gain costs
#   margin: the paper's preference for modest colocated rate feedback stands on its hardware.
# * The same tuning runs on a platform of ten thousand degrees of freedom by the modal path, in
#   about a minute; its best gain is positive definite and keeps the 200 scanned modes stable, but
#   nothing in the objective asks for that: a local minimum with an indefinite gain spills over.
#
# ## Exercises
#
# ```{exercise} A decentralized gain
# :label: ex-ch8-diagonal
#
# The diagonal gain tuned above has three parameters against six. How much of the symmetric gain's
# performance does it keep? Compute its disk margins and whether its sampled loop survives the delay
# (build the loop with `loop_at_input((A, B, C), D)` from `r.controller(scenario, Design.MFDRF)[0]`).
# ```
#
# ```{solution-start} ex-ch8-diagonal
# :class: dropdown
# ```

# %%
(A, B, C), _ = r.controller(scenario, Design.MFDRF)
loop_d = loop_at_input((A, B, C), D_d)
dm_d = disk_margins(loop_d, r.grid(scenario, loop_d))
print(f"diagonal: ||T_zw|| {res.hinf:.2f}, disk {dm_d.multiloop:.2f},"
      f" loops {np.round(dm_d.loops, 2)}")

# %% [markdown]
# A diagonal positive gain makes each loop passive: every loop-at-a-time disk is at least 2.
#
# ```{solution-end}
# ```
#
# ```{exercise} The 12-state controller above mode 6
# :label: ex-ch8-order
#
# Show with `r.mode_by_mode(scenario, "H∞ 12-state")` that the tuned 12-state controller moves every
# unmodelled mode to the left, like a rate feedback, and compare $|b_k^TMb_k|$ with the reduced
# LQG's. Why does the small-gain test still not certify it?
# ```
#
# ```{solution-start} ex-ch8-order
# :class: dropdown
# ```

# %%
mo = r.mode_by_mode(scenario, "H∞ 12-state")
print("every Re bMb > 0:", bool((mo["Re c M b"] > 0).all()))
print("largest |bMb|, tuned vs LQG:", round(mo["|c M b|"].max(), 1),
      round(r.mode_by_mode(scenario, Design.LQG)["|c M b|"].max(), 1))

# %% [markdown]
# Its $|b_k^TMb_k|$ is larger than the LQG's: it acts strongly on the unmodelled modes, with the
# right phase. Small gain sees only the size.
#
# ```{solution-end}
# ```
#
# ```{exercise} The tuned rate gain beyond the laboratory
# :label: ex-ch8-platform
#
# Tune a symmetric $6\times6$ rate gain for the six ports of the platform above by the same
# objective (unit modal forces on modes 1-6, $z_k = \omega_k^2\eta_k$), on a modal design model
# of its lowest 24 modes, then scan the lowest 200 modes of the platform under it
# ({func}`ssclib.laws.spillover_scan` on {func}`ssclib.laws.modal_plant`). Is the tuned $D$
# positive definite, and what does the answer mean for the guarantee?
# ```
#
# ```{solution-start} ex-ch8-platform
# :class: dropdown
# ```

# %%
from ssclib.laws import modal_plant, spillover_scan
from ssclib.robust.certificates import modal_velocity_system

big = platform.lowest_modes(200)
k, bk = 24, big.Phi[platform.index(ports), :24].T
Ap, Bp, Cp = modal_velocity_system(big.omega[:k], np.full(k, grid.GRID_ZETA), bk)
B1p = np.vstack([np.eye(k)[:, :6], np.zeros((k, 6))])
C1p = np.hstack([np.zeros((6, k)), np.diag(big.omega[:6] ** 2) @ np.eye(k)[:6]])
sym6 = StaticGain(6, 6, symmetric=True)
rp = hinfstruct(Ap, B1p, Bp, C1p, Cp, None, None, None, n_starts=1, maxit=150,
                structure=sym6, init=-0.05 * np.eye(6), margin=1e-4)
mp = modal_plant(platform, big, ports, ports, grid.GRID_ZETA)  # 200 modes + residual
scan = spillover_scan(mp, -rp.K, 200)
lam = np.linalg.eigvalsh(-rp.K)
print(f"||T_zw|| = {rp.hinf:.2f}; eigenvalues of D: {np.round(lam, 2)}")
print(f"200 modes stable: {'yes' if (scan.roots.real < 0).all() else 'no'}")

# %% tags=["remove-input"]
lam_min = lam.min()
glue_all({"plat_pd": ("positive definite" if lam_min > 0 else
                      f"indefinite (smallest eigenvalue {lam_min:.3f} lb-s/in.)"),
          "plat_scan": "stable" if (scan.roots.real < 0).all() else "not all stable"})

# %% [markdown]
# The tuned gain is {glue:text}`plat_pd`, and the 200 modes of the scan are
# {glue:text}`plat_scan`. The optimizer is free to make $D$ indefinite where no mode of its
# design model objects; the passivity certificate, for every mode beyond the design model,
# needs $D + D^T > 0$, which a constraint on the smallest eigenvalue of $D$ (as in MFDRF,
# Eq. 27) or the parameterization $D = LL^T$ restores.
#
# ```{solution-end}
# ```
#
# ```{exercise} Tune with the delay in the model
# :label: ex-ch8-delay
#
# Add a first-order Padé approximation of the 1.35-period delay (at 2000 samples/s) in series with
# the actuators of `rd.rate_gain_plant(scenario)` and retune the symmetric rate gain with
# `hinfstruct`. Does the new gain survive the sampled loop (build it with
# {func}`ssclib.digital.sampled.sampled_closed_loop` and
# {meth}`ssclib.digital.pc1000.PC1000.from_rate_gain`, as chapter 4 does)? What happens to the
# damping of modes 1-6?
# ```

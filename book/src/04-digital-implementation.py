# %% [markdown]
# # Digital implementation
#
# The experiments ran all three control laws on a digital controller, the Systolic Systems
# PC-1000 ({term}`PC-1000`). This chapter programs an emulated PC-1000 with the paper's laws: the
# two direct rate feedback ({term}`DRF`) laws, minimized maximum force DRF ({term}`MFDRF`) and
# linear quadratic DRF ({term}`LQDRF`), and the reduced-model linear-quadratic-Gaussian
# ({term}`LQG`) controller. It repeats the paper's discretization of the LQG controller and its
# check, and then closes the sampled-data loop around the full structure with everything the
# paper's analysis left out: the zero-order hold ({term}`ZOH`) of the digital-to-analog converter
# ({term}`DAC`), the controller's delay, the resistor-capacitor ({term}`RC <RC filter>`) low-pass
# filters on the sensor and control signals, the sampling rate and the modes above the Nyquist
# frequency.
#
# **In this chapter you will learn**
#
# * how one matrix product per sampling period (the paper's Eq. 37) holds both a rate feedback
#   law and a discretized observer-controller;
# * when the paper's {glue:text}`n_terms`-term series for the matrix exponential is accurate,
#   why it fails for large steps, and how scaling and squaring repairs it;
# * why the paper's check of its discretization (Eq. 42) is a weak one;
# * what the delay, the hold and the filters do to a sampled-data loop, and a phase-lag rule
#   that predicts which modes a digital rate feedback destabilizes;
# * how much inherent damping the higher modes need to keep each digital loop stable, and how
#   the sensor filter corner and the sampling rate change the controlled modes.
#
# ```{note}
# This page is a notebook. To run it yourself, set up the book as in {doc}`before-you-start`,
# then download the page (the download button at the top) or open
# `book/04-digital-implementation.ipynb`.
# ```

# %%
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from scipy.linalg import expm
from scipy.signal import cont2discrete

from ssclib import digital, plots, study, style
from ssclib.core import TIME_UNIT_CS
from ssclib.model import paper
from ssclib.notebook import below, glue_all, mode_numbers_text, show
from ssclib.study import DIGITAL_DESIGNS, DRF_DESIGNS, Scenario

style.use_book_style()
scenario = Scenario()  # the book's settings; every result is a function of them
sc = scenario  # short name for reading the settings
models = study.lab.models(scenario)  # chapter 1's structure, modes 7-19 undamped
D = {d: study.drf.gain(scenario, d) for d in DRF_DESIGNS}  # chapter 3's gains, lb-s/in.
lqg = study.digital.lqg_controller(scenario)  # chapter 2's reduced LQG, cs units


def rel_diff(X, Y):  # relative difference of two matrices (Frobenius norm)
    return np.linalg.norm(X - Y) / np.linalg.norm(Y)


print(f"{models.structure.n} modes; rate gains {', '.join(D)}; "
      f"LQG observer of {lqg.reduced_plant.n_states} states")

# %% [markdown]
# The chapter reads these settings of the study's scenario, each tagged with where it comes from
# (`paper`: stated in the paper; `choice`: this book's choice where the paper is silent):

# %% tags=["hide-output"]
used = ["drf_rate_hz", "lqg_dt", "series_terms", "pc1000_delay_steps",
        "sensor_amplifier", "output_filter_hz", "sensor_filter_hz"]
settings = sc.table().set_index("name").loc[used].reset_index()
settings["value"] = settings["value"].map("{:g}".format)
show(settings, {"name": "setting", "value": "value", "unit": "unit",
                "source": "source",
                "note": "the paper's words, or the reason for the choice"})

# %% tags=["remove-input"]
from ssclib.model.lab import grid_points
from ssclib.study.digital_roots import HOLD_LAG_STEPS

n6, steps = sc.n_modelled, sc.pc1000_delay_steps
glue_all({
    "drf_rate": sc.drf_rate_hz, "lqg_dt": sc.lqg_dt, "lqg_rate": 1 / sc.lqg_dt, "n_terms": sc.series_terms,
    "delay_steps": steps, "delay_whole": int(np.floor(steps)), "delay_rest": steps - np.floor(steps),
    "delay_alt": steps - HOLD_LAG_STEPS, "hold_steps": HOLD_LAG_STEPS, "lag_steps": steps + HOLD_LAG_STEPS,
    "fo": sc.output_filter_hz, "fc": sc.sensor_filter_hz, "fc_source": sc.source("sensor_filter_hz"),
    "n_in": digital.PC1000_INPUTS, "n_out": digital.PC1000_OUTPUTS, "n_slots": digital.PC1000_STATES,
    "n_matrix": digital.PC1000_INPUTS + digital.PC1000_STATES, "n_pairs": len(models.full.actuators),
    "pair_points": mode_numbers_text(grid_points(models.full.actuators)),
    "amp_gain": sc.sensor_amplifier, "cs": TIME_UNIT_CS, "n_dof": models.structure.n, "n_ctrl": n6,
    "first_unmod": n6 + 1, "kalman_ratio": sc.kalman_ratio, "alpha_s": study.lq.kalman_alpha(scenario) / TIME_UNIT_CS,
    "alpha_source": sc.source("kalman_alpha"),
})

# %% [markdown]
# The paper's facts about the controller: it does one thing, once per sampling period it
# multiplies a constant {glue:text}`n_matrix` x {glue:text}`n_matrix` matrix by a
# {glue:text}`n_matrix`-vector (Eq. 37). The DRF laws ran at the controller's maximum of
# {glue:text}`drf_rate:.0f` samples/s; the reduced-model LQG controller was discretized at
# $\Delta t$ = {glue:text}`lqg_dt:g` s with a {glue:text}`n_terms`-term series for the matrix
# exponential (Eqs. 38-41), and the discretization was checked by mapping the discrete poles
# back to the s plane with $z = e^{s\Delta t}$ (Eq. 42). The discretization ignored the
# controller's measured delay of {glue:text}`delay_steps:.2f` $\Delta t$, and the analysis also
# left out the RC filters on the sensor signals and the {glue:text}`fo:.0f` Hz smoothing filters
# on the control signals. The paper names the sensor filters' corner $f_c$ without a value: the
# {glue:text}`fc:.0f` Hz used here is a {glue:text}`fc_source`, and its effect is studied below.
#
# ## The PC-1000 and its coefficient matrix
#
# The controller's array processor computes, every sampling period,
#
# $$
# \begin{bmatrix} u_k \\ \hat x_{k+1} \end{bmatrix} =
# \begin{bmatrix} F_{11} & F_{12} \\ F_{21} & F_{22} \end{bmatrix}
# \begin{bmatrix} y_k \\ \hat x_k \end{bmatrix} \qquad (37)
# $$
#
# with {glue:text}`n_in` input channels $y_k$ (here the sensor velocities in in./s),
# {glue:text}`n_out` output channels $u_k$ (actuator forces in lb) and {glue:text}`n_slots`
# internal state slots $\hat x_k$. The emulator {class}`ssclib.digital.pc1000.PC1000` holds that
# matrix, steps it, writes it to a file and returns its poles. For MFDRF and LQDRF "a 3 x 3
# submatrix of F11 represented the matrix D of Eq. (25), and all other elements of the 48 x 48
# coefficient matrix were zero": $F_{11} = -D$ in the corner of channels
# 1-{glue:text}`n_pairs` (grid points {glue:text}`pair_points`), built by
# {meth}`ssclib.digital.pc1000.PC1000.from_rate_gain`.
# {func}`ssclib.study.digital.pc1000` programs the three laws:

# %%
controllers = {d: study.digital.pc1000(scenario, d) for d in DIGITAL_DESIGNS}
show(study.digital.controllers_table(scenario),
     {"design": "design", "law": "program", "rate": "rate (samples/s)",
      "inputs": "inputs used", "outputs": "outputs used",
      "states": "state slots used", "nonzero": "non-zero entries"}, digits=0)

# %% [markdown]
# Eq. (37) for a rate gain, built in sight ({meth}`ssclib.digital.pc1000.PC1000.from_rate_gain`)
# and checked entry by entry:

# %% tags=["nbval-check-output"]
def yes(b):
    return "yes" if b else "no"


for d in DRF_DESIGNS:
    pc = digital.PC1000.from_rate_gain(D[d], sc.drf_rate_hz)  # Eq. (37)
    rest = pc.matrix.copy()
    rest[:3, :3] = 0
    print(f"{d}: F11[:3, :3] = -D: {yes(np.array_equal(-pc.F11[:3, :3], D[d]))}; "
          f"every other entry zero: {yes(not rest.any())}; "
          f"the study's: {yes(np.array_equal(pc.matrix, controllers[d].matrix))}")

# %% [markdown]
# Units at the matrix boundary are physical: $y$ in in./s, $u$ in lb. The real chain had a sensor
# amplifier with a gain of {glue:text}`amp_gain:.0f`, the RC filters, the converters, a current
# amplifier and the coil constants; the paper gives no other conversion factor. In this chapter
# the chain is taken as calibrated, with unit overall gain from the structure's velocity to the
# controller's $y$ (in./s) and from the controller's $u$ (lb) to the force on the structure, so
# that the matrix holds the design gains themselves.
#
# The DRF laws run with this book's optimum gains of chapter 3
# ({func}`ssclib.study.drf.design`), which are the gains written into the controller
# files; the published gains of Table 1 are shown beside them (rows: actuators; columns:
# sensors, by grid point), and used where the difference matters:

# %% tags=["hide-output"]
pts = [a[1:] for a in models.full.actuators]  # grid points 5, 7, 9
rows = [(d, g, *D[d][i], *paper.table1(d)[i])
        for d in DRF_DESIGNS for i, g in enumerate(pts)]
gains = pd.DataFrame(rows, columns=["design", "actuator", *[f"book {g}" for g in pts],
                                    *[f"Table 1 {g}" for g in pts]])
entries = gains.columns[2:]  # "book 5", ..., "Table 1 9"
gains[entries] = gains[entries].round(4) + 0.0  # + 0.0: no "-0.0000"
heads = {"design": "design", "actuator": "actuator at grid point"}
heads |= {c: f"{c[:-2]}, sensor {c[-1]} (lb-s/in.)" for c in entries}
show(gains, heads, digits=4)

# %% tags=["remove-input"]
glue_all({f"gain_ratio_{d}": study.digital.gain_norm_ratio(scenario, d) for d in DRF_DESIGNS})
glue_all({"n_obs": controllers["LQG"].n_states})

# %% [markdown]
# The largest singular value of the book's gain is {glue:text}`gain_ratio_MFDRF:.2f` times that
# of the published one for MFDRF and {glue:text}`gain_ratio_LQDRF:.2f` times for LQDRF (chapter 3
# discusses the difference).
#
# ## Discretizing the reduced LQG controller (Eqs. 38-41)
#
# The reduced LQG controller of chapter 2 is the observer of Eq. (11) on the reduced model with
# the regulator of Eq. (12): $\dot{\hat x}_R = \tilde A_R \hat x_R + K_R y$,
# $u = -F_R \hat x_R$, with
#
# $$
# \tilde A_R = A_R - B_R F_R - K_R C_R . \tag{41}
# $$
#
# Its Kalman filter has the alpha shift ({term}`alpha shift`) of the paper's rule, the real
# parts of the filter poles {glue:text}`kalman_ratio:g` times those of the regulator poles:
# $\alpha$ = {glue:text}`alpha_s:.1f` 1/s (a setting tagged {glue:text}`alpha_source`; chapter 2
# derives it). Integrating the controller over one step with $y$ held constant gives the blocks
# of Eq. (37):
#
# $$
# F_{12} = -F_R \tag{38}
# $$
#
# $$
# F_{21} = \left(e^{\tilde A_R \Delta t} - I\right)\tilde A_R^{-1} K_R \tag{39}
# $$
#
# $$
# F_{22} = e^{\tilde A_R \Delta t} \tag{40}
# $$
#
# and $F_{11} = 0$: the control sent at step $k$ uses the estimate built from the measurements
# up to step $k-1$, so the discrete controller itself lags the measurements by one step. The
# design is in the paper's time unit ({term}`cs`, {glue:text}`cs:g` s);
# {meth}`ssclib.digital.pc1000.PC1000.from_lqg` steps it by $h = \Delta t$ / ({glue:text}`cs:g` s)
# and scales $F_{21}$ so that $y$ enters in in./s. The observer fills the first
# {glue:text}`n_obs` of the {glue:text}`n_slots` state slots. Eqs. (38)-(41) in sight, against
# the programmed controller:

# %%
Rp = lqg.reduced_plant  # A_R, B_R, C_R in cs
At = Rp.A - Rp.B @ lqg.F - lqg.K @ Rp.C  # Eq. (41)
h = sc.lqg_dt / TIME_UNIT_CS  # the step in the design unit
F22 = digital.expm_series(At * h, sc.series_terms)  # Eq. (40), the paper's series
F21 = (F22 - np.eye(len(At))) @ np.linalg.solve(At, lqg.K) * TIME_UNIT_CS  # Eq. (39)
pc = controllers["LQG"]
_, F12_pc, F21_pc, F22_pc = pc.used_blocks()  # the blocks of the observer's slots
for name, X, Y in (("F22", F22, F22_pc), ("F21", F21, F21_pc), ("F12", -lqg.F, F12_pc)):
    print(f"{name}: largest relative difference {below(rel_diff(X, Y), 1e-12)}")
print(f"F22 against scipy.linalg.expm: {below(rel_diff(F22, expm(At * h)), 1e-12)}")

# %% [markdown]
# ### The truncated series
#
# The paper evaluated $e^{\tilde A_R \Delta t}$ with a Taylor series of $N$ =
# {glue:text}`n_terms` terms, $\sum_{k=0}^{N-1} (\tilde A_R \Delta t)^k / k!$
# ({func}`ssclib.digital.series.expm_series`). {numref}`fig-ch4-series` compares it with
# {func}`scipy.linalg.expm` over a range of steps, for the controller matrix $\tilde A_R$ and
# for the state matrix $A$ of the full structure (which the exact zero-order-hold model of the
# structure needs), and beside it the series with scaling and squaring
# ({func}`ssclib.digital.series.expm_series_scaled`). The two matrices, and the series against {func}`scipy.linalg.expm` at the paper's step, plain
# and with scaling and squaring:

# %%
mats = {r"controller $\tilde{A}_R$ (Eq. 41)": At / TIME_UNIT_CS,  # 1/s
        "structure $A$ (Eq. 3)": models.full.in_time_unit(1.0).A}
for name, A in mats.items():
    X = A * sc.lqg_dt
    plain = rel_diff(digital.expm_series(X, sc.series_terms, warn_tol=None), expm(X))
    scaled = rel_diff(digital.expm_series_scaled(X, sc.series_terms), expm(X))
    print(f"{name.split()[0]}: relative error (Frobenius norm) plain "
          f"{below(plain, 1e-12)}, scaled {below(scaled, 1e-12)}")

# %% [markdown]
# The 1-norms of the terms $(A\Delta t)^k/k!$ of the structure's series at three steps, for
# the right panel of {numref}`fig-ch4-series`:

# %%
A_s = mats["structure $A$ (Eq. 3)"]
terms = {}
for dt in (sc.lqg_dt, 10 * sc.lqg_dt, 30 * sc.lqg_dt):
    T = [np.eye(len(A_s))]
    for k in range(1, 40):
        T.append(T[-1] @ (A_s * dt) / k)  # the k-th term
    terms[f"structure, Δt = {dt:g} s"] = [np.linalg.norm(t, 1) for t in T]
print("largest term:", ", ".join(f"{max(v):.3g} (k = {int(np.argmax(v))})"
                                 for v in terms.values()))

# %% mystnb={"figure": {"caption": "Left: relative error of the paper's truncated series for the matrix exponential against scipy.linalg.expm, for the LQG controller matrix (brown) and the structure's state matrix (cyan), plain (solid) and with scaling and squaring (dashed); errors at the level of exact agreement are drawn at the bottom of the axis. The plain series breaks down once the step is large for the matrix; the scaled one does not. Right: the 1-norms of the terms of the series for the structure's matrix at three steps (darker: smaller step); the terms grow before they fall, and the dotted line marks the last term the paper's series keeps.", "name": "fig-ch4-series"}} tags=["hide-input"]
DT = np.logspace(-5, 0, 41)  # s
errors = {k: digital.series_error(A, DT, sc.series_terms) for k, A in mats.items()}
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=style.figsize(4.4), layout="constrained")
plots.plot_series_error(errors, ax=ax1, marks={f"paper: {sc.lqg_dt:g} s": sc.lqg_dt},
                        legend=False)
plots.plot_series_terms(terms, sc.series_terms, ax=ax2)
fig.legend(*ax1.get_legend_handles_labels(), loc="outside lower center", ncol=2,
           fontsize=8, frameon=False)
plt.show()

# %% [markdown]
# The numbers behind the figure: where the plain series first misses by more than $10^{-10}$,
# and how far the scaled series is from `expm` at worst (a bound: beyond it is rounding), then
# both matrices at the paper's step:

# %% tags=["nbval-check-output"]
at_dt = {k: digital.series_error(A, [sc.lqg_dt], sc.series_terms)
         for k, A in mats.items()}
h = f"at Δt = {sc.lqg_dt:g} s"
PLAIN = dict(zip(mats, ["controller Ãᵣ (Eq. 41)", "structure A (Eq. 3)"]))
series_tab = pd.DataFrame({PLAIN[k]: {
    "plain series off by > 1e-10 from Δt (s)": f"{e.dt[e.plain > 1e-10].min():.2g}",
    "‖A Δt‖₁ at that step": f"{e.breakdown_norm(1e-10):.3g}",
    "scaled series, largest error": below(e.scaled.max(), 1e-9),
    f"‖A Δt‖₁ {h}": f"{at_dt[k].norm[0]:.3g}",
    f"spectral radius of A Δt {h}": f"{at_dt[k].radius[0]:.3g}",
    f"plain series error {h}": below(at_dt[k].plain[0], 1e-12),
} for k, e in errors.items()})
show(series_tab.rename_axis("quantity").reset_index(), index="quantity")

# %% tags=["remove-input"]
ctrl, plant_ = (at_dt[k] for k in errors)
brk = {k.split()[0]: e.dt[e.plain > 1e-10].min() for k, e in errors.items()}
glue_all({"break_dt_controller": brk["controller"], "break_dt_structure": brk["structure"],
          "ctrl_norm": ctrl.norm[0], "ctrl_radius": ctrl.radius[0], "plant_radius": plant_.radius[0],
          "plant_norm": plant_.norm[0], "plant_err": plant_.plain[0], "w_top": models.modes.omega[-1],
          "ctrl_peak": int(np.argmax(study.digital.series_term_norms(scenario, sc.lqg_dt, sc.series_terms, "controller")))})

# %% [markdown]
# At the paper's step the series is as good as the exponential can be for the controller:
# $\tilde A_R \Delta t$ has a spectral radius of {glue:text}`ctrl_radius:.3f` (its 1-norm,
# {glue:text}`ctrl_norm:.1f`, is inflated by the mixed units of the state), the 1-norms of the
# terms fall from term {glue:text}`ctrl_peak` on, and {glue:text}`n_terms` of them leave nothing
# but rounding. The plain series
# fails once the step grows: from about {glue:text}`break_dt_controller:.2g` s for the controller
# and already from {glue:text}`break_dt_structure:.2g` s for the structure, whose highest mode
# ({glue:text}`w_top:.0f` rad/s) gives $\Delta t$ = {glue:text}`lqg_dt:g` s a spectral radius of
# {glue:text}`plant_radius:.1f` (and a 1-norm of {glue:text}`plant_norm:.2g`): its relative error
# there is {glue:text}`plant_err:.0e`. The right panel of {numref}`fig-ch4-series` shows why. The
# terms $\|A\Delta t\|^k/k!$ first grow, up to $k \approx \|A\Delta t\|$, so a fixed number of
# terms stops before the tail is negligible; and for a stable matrix the large terms of
# alternating sign cancel to a small $e^{A \Delta t}$, leaving rounding errors of the size of the
# largest term. Scaling and squaring removes both: with $s$ chosen so that
# $\|A\Delta t / 2^s\| \le 1/2$, the series of the scaled matrix converges from the first term,
# and $s$ squarings restore $e^{A\Delta t} = (e^{A\Delta t/2^s})^{2^s}$. The paper's choice was
# safe for its controller; the same series could not have produced the zero-order-hold model of
# the structure used below, which is computed with {func}`scipy.linalg.expm`.
#
# ### The paper's check (Eq. 42)
#
# "This discretization process was checked by determining the roots of the discrete system at a
# sampling rate of 1000 samples/s in the z plane, transforming them to the s plane with the
# transformation $z = e^{s \Delta t}$ (42). The poles of the discrete system matched the poles of
# the continuous system to three significant digits or more." The {glue:text}`n_obs`
# eigenvalues of $F_{22}$, mapped by $s = \ln z / \Delta t$
# ({func}`ssclib.digital.discretize.pole_check`), against the eigenvalues of $\tilde A_R$, one row
# per complex pair (real part {term}`RP`, imaginary part {term}`IP`; the digits are capped at
# {glue:text}`digit_cap`, beyond which two doubles agree only to rounding):

# %% tags=["nbval-check-output"]
CAP = 10  # digits: beyond this two doubles agree only to rounding
chk = digital.pole_check(np.linalg.eigvals(At) / TIME_UNIT_CS,  # 1/s
                         np.linalg.eigvals(F22_pc), sc.lqg_dt)  # Eq. (42)
up = chk.continuous.imag >= 0  # one row per pair
poles = pd.DataFrame({
    "continuous RP": chk.continuous.real[up], "continuous IP": chk.continuous.imag[up],
    "discrete RP": chk.discrete_s.real[up], "discrete IP": chk.discrete_s.imag[up],
    "digits RP": np.minimum(np.floor(chk.digits_real[up]), CAP),
    "digits IP": np.minimum(np.floor(chk.digits_imag[up]), CAP)})
unit = {"RP": "1/s", "IP": "rad/s"}
heads = {c: f"{c} ({unit[c[-2:]]})" for c in poles.columns[:4]}
heads |= {"digits RP": "digits RP", "digits IP": "digits IP"}
digits = {h: 3 for h in heads.values()} | {"digits RP": 0, "digits IP": 0}
show(poles, heads, digits=digits)

# %% tags=["remove-input"]
chk, chk_expm = study.digital.pole_check(scenario), study.digital.pole_check(scenario, method="expm")
glue_all({"check_digits": int(np.floor(min(chk.min_digits_parts, CAP))),
          "check_digits_expm": int(np.floor(min(chk_expm.min_digits_parts, CAP))), "digit_cap": CAP,
          "check_paper": paper.value("discrete pole agreement"), "check_rad": np.abs(chk.continuous).max(),
          "nyq_lqg": np.pi / sc.lqg_dt, "nyq_ratio": np.pi / sc.lqg_dt / np.abs(chk.continuous).max()})

# %% [markdown]
# The check is met with room to spare: at least {glue:text}`check_digits` significant digits in
# every real and imaginary part (also {glue:text}`check_digits_expm` with
# {func}`scipy.linalg.expm` in place of the series) where the paper asks for
# {glue:text}`check_paper`. It is also a weak check. With $F_{22} = e^{\tilde A_R \Delta t}$ the
# map back is the exact inverse for any exact exponential, so the digits only measure the
# accuracy of the exponential; $F_{21}$ and $F_{12}$ do not enter it at all, and it says nothing
# about what sampling does to the closed loop, which needs the structure in the loop
# ({numref}`ex-ch4-weak-check` makes the point). The controller poles reach
# {glue:text}`check_rad:.0f` 1/s, {glue:text}`nyq_ratio:.0f` times below the Nyquist frequency
# of {glue:text}`nyq_lqg:.0f` rad/s, so the logarithm's branch is not in question here.
#
# **Self-check.** (1) Why does a fixed number of series terms fail for a large step, even
# though the series converges for every matrix? (2) Why can the pole check of Eq. (42) not
# detect an error in $F_{21}$?
#
# ```{dropdown} Answers
# (1) The terms $\|A\Delta t\|^k/k!$ grow until $k \approx \|A\Delta t\|$ before they fall,
# so a fixed $N$ stops before the tail is small, and large terms of alternating sign leave
# rounding errors of their own size. (2) It maps only the eigenvalues of
# $F_{22} = e^{\tilde A_R\Delta t}$ back to the s plane; $F_{21}$ does not enter it.
# ```
#
# ## The sampled-data loop
#
# {func}`ssclib.digital.sampled.sampled_closed_loop` builds the exact discrete model of the loop
# of the paper's Fig. 4:
#
# * the full {glue:text}`n_dof`-degree-of-freedom ({term}`DOF`) structure (inherent damping in
#   modes 1-{glue:text}`n_ctrl` only, as in the paper's analysis), with the colocated velocity
#   sensors and force actuators at grid points {glue:text}`pair_points`;
# * a single-stage RC low-pass filter on each sensor signal before sampling, corner $f_c$;
# * the PC-1000 (Eq. 37) at the sampling period $\Delta t$;
# * the delay of {glue:text}`delay_steps:.2f` $\Delta t$ and the converter's zero-order hold;
# * a {glue:text}`fo:.0f` Hz single-stage RC smoothing filter on each control signal.
#
# Structure and filters form one continuous system driven by the held signal; it is discretized
# exactly ({func}`ssclib.digital.discretize.zoh_with_delay`): the {glue:text}`delay_whole`
# whole step of the delay becomes a register of one past output, the remaining
# {glue:text}`delay_rest:.2f` $\Delta t$ splits the hold integral. The closed-loop eigenvalues
# $z$ are assigned to the {glue:text}`n_dof` structural modes by their eigenvectors
# ({func}`ssclib.core.tracking.associate_roots`) and mapped to the s plane on the branch of
# $\ln z / \Delta t$ nearest each mode's continuous root; the real part $\ln|z|/\Delta t$ does
# not depend on the branch. {func}`ssclib.study.digital.loop` assembles this loop
# for each law and returns the root of every mode ({class}`ssclib.study.digital_roots.DigitalRoots`).
#
# The hold first, in sight: {func}`ssclib.digital.discretize.zoh` against
# {func}`scipy.signal.cont2discrete`, and the two input blocks of the delayed hold
# ($B_1 = \Gamma(\Delta t - f)B$, $B_0 = e^{A(\Delta t - f)}\Gamma(f)B$ for a delay of
# $m\,\Delta t + f$) against the exponential of the augmented matrix
# $\left[\begin{smallmatrix}A & B\\ 0 & 0\end{smallmatrix}\right]$:

# %%
ps = models.full.in_time_unit(1.0)  # the structure in seconds
dt = 1 / sc.drf_rate_hz
Ad, Bd = digital.zoh(ps.A, ps.B, dt)
Ad_s, Bd_s, *_ = cont2discrete((ps.A, ps.B, ps.C, np.zeros((3, 3))), dt, method="zoh")
err = max(rel_diff(Ad, Ad_s), rel_diff(Bd, Bd_s))
print(f"zoh against cont2discrete: {below(err, 1e-12)}")
dz = digital.zoh_with_delay(ps.A, ps.B, dt, sc.pc1000_delay_steps * dt)
n, p = ps.B.shape
aug = np.block([[ps.A, ps.B], [np.zeros((p, n + p))]])
E1, E0 = expm(aug * (dt - dz.frac)), expm(aug * dz.frac)
err = max(rel_diff(dz.B1, E1[:n, n:]), rel_diff(dz.B0, E1[:n, :n] @ E0[:n, n:]))
print(f"delay = {dz.m} period(s) + {dz.frac / dt:.2f} Δt; "
      f"B1 and B0 against expm: {below(err, 1e-10)}")

# %% [markdown]
# Then the whole loop for MFDRF ({func}`ssclib.digital.sampled.sampled_closed_loop`): the
# structure, both filters ({func}`ssclib.digital.pc1000.first_order_lowpass`), the PC-1000, the
# delay and the hold, and its eigenvalues $z$; the loop is stable when every $|z| < 1$:

# %%
lp = digital.first_order_lowpass
loop = digital.sampled_closed_loop(ps, controllers["MFDRF"], dt,
                                   delay=sc.pc1000_delay_steps * dt,
                                   sensor_filter=lp(sc.sensor_filter_hz, 3),
                                   output_filter=lp(sc.output_filter_hz, 3))
z = np.linalg.eigvals(loop.Phi_cl)
print(f"{z.size} states; largest |z| = {np.abs(z).max():.5f}, "
      f"ln|z|/Δt = {np.log(np.abs(z).max()) / dt:.2f} 1/s; "
      f"{np.sum(np.abs(z) > 1) // 2} pairs outside the unit circle")

# %% tags=["remove-input"]
f6 = models.modes.hz[n6 - 1]
F_RF = 1e4  # a radio frequency at which the sensor filter's attenuation is quoted, Hz
glue_all({"f6hz": f6, "fc_ratio": sc.sensor_filter_hz / f6, "lag6_fc": np.degrees(np.arctan(f6 / sc.sensor_filter_hz)),
          "att_rf": np.hypot(1.0, F_RF / sc.sensor_filter_hz), "f_rf_khz": F_RF / 1e3})

# %% [markdown]
# **The delay.** The {glue:text}`delay_steps:.2f` $\Delta t$ is read as a pure transport delay
# from the sampling instant to the converter update; the zero-order hold then adds its own
# average lag of {glue:text}`hold_steps:g` $\Delta t$, for a total equivalent lag of
# {glue:text}`lag_steps:.2f` $\Delta t$. The other reading, {glue:text}`delay_steps:.2f`
# $\Delta t$ as the total equivalent lag including the hold (a transport delay of
# {glue:text}`delay_alt:.2f` $\Delta t$), is shown as a sensitivity.
#
# **The sensor filter corner.** The filters had to pass the structural band (the highest
# controlled mode, mode {glue:text}`n_ctrl`, is at {glue:text}`f6hz:.1f` Hz) and cut the
# radio-frequency interference of the controller and its host computer. $f_c$ =
# {glue:text}`fc:.0f` Hz is {glue:text}`fc_ratio:.1f` times the highest controlled mode, a lag
# of {glue:text}`lag6_fc:.0f` degrees there, and an attenuation by a factor of
# {glue:text}`att_rf:.0f` at {glue:text}`f_rf_khz:.0f` kHz; a later section varies it.
#
# First the loop the paper's discretization describes, without delay and filters: the LQG
# controller at {glue:text}`lqg_dt:g` s closed around the zero-order-hold model of the
# structure, against the continuous reduced LQG of chapter 2 and the paper's Table 4:

# %% tags=["nbval-check-output"]
ideal_lqg = study.digital.ideal_lqg_table(scenario)
show(ideal_lqg, {"mode": "mode", "paper RP": "Table 4 RP (1/s)",
                 "continuous RP": "continuous RP (1/s)",
                 "sampled RP": "sampled RP (1/s)",
                 "continuous IP": "continuous IP (rad/s)",
                 "sampled IP": "sampled IP (rad/s)",
                 "vs continuous %": "sampled vs continuous (%)",
                 "vs paper %": "sampled vs Table 4 (%)"}, digits=2, index="mode")

# %% tags=["remove-input"]
glue_all({"lqg6_c": ideal_lqg["vs continuous %"].abs().max(), "lqg6_p": ideal_lqg["vs paper %"].abs().max()})

# %% [markdown]
# The sampled loop keeps the {glue:text}`n_ctrl` controlled modes within
# {glue:text}`lqg6_c:.1f` % of the continuous design's real parts (and within
# {glue:text}`lqg6_p:.1f` % of the published Table 4). At these frequencies
# {glue:text}`lqg_dt:g` s is, as the paper says, close to continuous time.
#
# ## What the delay and the filters do
#
# {func}`ssclib.study.digital.roots_wide` gives the real part of the root of every
# mode for one law: the continuous loop (the paper's Table 4 column beside it), the ideal sampled
# loop, the loop with the {glue:text}`delay_steps:.2f` $\Delta t$ delay, with the alternative
# reading of {glue:text}`delay_alt:.2f` $\Delta t$, and each delay with the sensor filters
# ({glue:text}`fc:.0f` Hz) and the {glue:text}`fo:.0f` Hz output filters. The DRF laws run at
# {glue:text}`drf_rate:.0f` samples/s, LQG at {glue:text}`lqg_rate:.0f`. The paper's column
# belongs to the published gains; the book's LQDRF gain differs from it, so its continuous roots
# do too. The three tables open on a click (unstable roots in bold red); the table after them
# sums them up:

# %% tags=["hide-output"]
root_cols = {"mode": "mode", "paper": "Table 4 (1/s)"}
root_cols |= {c: f"{c} (1/s)" for c in ["continuous", *study.digital.cases(scenario)]}
red = {h: (lambda v: v >= 0) for h in list(root_cols.values())[1:]}
for d in DIGITAL_DESIGNS:
    display(show(study.digital.roots_wide(scenario, d), root_cols, digits=3,
                 index="mode", highlight=red))

# %% [markdown]
# (A root with a real part of zero or more is unstable.) The unstable modes of each loop, with modes {glue:text}`first_unmod`-{glue:text}`n_dof` undamped as in the paper's
# analysis:

# %% tags=["nbval-check-output"]
unstable = study.digital.unstable_modes(scenario)
show(unstable.map(mode_numbers_text).reset_index(), index="design")

# %% tags=["remove-input"]
cases = ["continuous", *study.digital.cases(scenario)]
wide = {d: study.digital.roots_wide(scenario, d).set_index("mode") for d in DIGITAL_DESIGNS}
key = {c: c.replace(" + ", "_").replace(" ", "").replace(".", "") for c in cases}
glue_all({f"unst_{d}_{key[c]}": mode_numbers_text(unstable.loc[d, c]) for d in DIGITAL_DESIGNS for c in cases})
chg = {d: (100 * (wide[d]["delay + filters"] / wide[d]["continuous"] - 1)).abs().iloc[:n6] for d in DIGITAL_DESIGNS}
glue_all({f"chg6_{d}": chg[d].max() for d in DIGITAL_DESIGNS})
glue_all({f"chg6_mode_{d}": int(chg[d].idxmax()) for d in DIGITAL_DESIGNS})
glue_all({"stable_cases": ", ".join(f"{d} {c}" for d in DIGITAL_DESIGNS for c in cases if not unstable.loc[d, c])})

# %% [markdown]
# Of the loops in the table only these have every mode stable: {glue:text}`stable_cases`. The
# lag of the chain changes the decay rates of the controlled modes by at most
# {glue:text}`chg6_MFDRF:.0f` % (MFDRF, most in mode {glue:text}`chg6_mode_MFDRF`),
# {glue:text}`chg6_LQDRF:.0f` % (LQDRF, mode {glue:text}`chg6_mode_LQDRF`) and
# {glue:text}`chg6_LQG:.0f` % (LQG, mode {glue:text}`chg6_mode_LQG`), and it costs the high modes
# their stability.
#
# ### A lag rule for rate feedback
#
# For the DRF laws a simple rule explains which modes are lost. A lag $\varphi$ of the chain at a
# mode's frequency ({func}`ssclib.study.digital.phase_lag_deg`: the delay, the
# hold's half step and the filters) turns the rate feedback's damping force into one scaled by
# about $\cos\varphi$ (plus a stiffness-like part), so the feedback removes energy from a mode
# where the lag is below 90 degrees and feeds energy into it where the lag lies between 90 and
# 270 degrees ({func}`ssclib.study.digital.rate_feedback_destabilized`). The lag
# at each mode at {glue:text}`drf_rate:.0f` samples/s, in sight:

# %%
f_hz = models.modes.hz
lag_deg = 360 * f_hz * (sc.pc1000_delay_steps + 0.5) * dt  # delay, hold's half step
lag_deg += np.degrees(np.arctan(f_hz / sc.sensor_filter_hz)
                      + np.arctan(f_hz / sc.output_filter_hz))  # the two RC filters
band = (lag_deg % 360 > 90) & (lag_deg % 360 < 270)  # the feedback feeds energy in
print("modes the rule gives up:", mode_numbers_text(np.flatnonzero(band) + 1))

# %% [markdown]
# The same lag from {func}`~ssclib.study.digital.phase_lag_deg`, with the delay
# alone and with the filters:

# %% tags=["hide-output"]
lag = study.digital.lag_table(scenario)
show(lag, {"mode": "mode", "frequency": "frequency (Hz)",
           "lag delay": "lag, delay and hold (degrees)",
           "lag filters": "lag, with the filters (degrees)",
           "rule": "rate feedback (rule, with filters)"},
     digits={"frequency (Hz)": 1, "lag, delay and hold (degrees)": 0,
             "lag, with the filters (degrees)": 0}, index="mode")

# %% [markdown]
# The rule against the eigenvalues of the sampled DRF loops, configuration by configuration:

# %% tags=["nbval-check-output"]
rule = study.digital.lag_rule_check(scenario)
modes = ("lag rule", "MFDRF", "LQDRF")
show(rule.assign(**{c: rule[c].map(mode_numbers_text) for c in modes}),
     {"case": "configuration", "lag rule": "lag rule: unstable",
      "MFDRF": "MFDRF loop: unstable", "LQDRF": "LQDRF loop: unstable",
      "agree": "rule = both loops"})

# %% tags=["remove-input"]
dt_drf, omega = study.digital.dt(scenario, "MFDRF"), models.modes.omega
corners = (sc.sensor_filter_hz, sc.output_filter_hz)
m_d = min(unstable.loc["MFDRF", "delay"])  # lowest mode lost to the delay alone
glue_all({"lag_ms": 1e3 * (steps + HOLD_LAG_STEPS) * dt_drf, "f90": study.digital.lag_crossing_hz(scenario, dt_drf, 90),
          "f90_filt": study.digital.lag_crossing_hz(scenario, dt_drf, 90, corners_hz=corners),
          "f270_filt": study.digital.lag_crossing_hz(scenario, dt_drf, 270, corners_hz=corners), "m_d": m_d,
          "w_md": omega[m_d - 1], "lag_md": study.digital.phase_lag_deg(scenario, omega[m_d - 1], dt_drf),
          "n_match": int(rule["agree"].sum()), "n_cases": len(rule),
          "beyond_modes": mode_numbers_text(lag.loc[lag["lag filters"] > 270, "mode"])})

# %% [markdown]
# The {glue:text}`delay_steps:.2f` $\Delta t$ delay and the hold's half step together lag
# {glue:text}`lag_ms:.3f` ms. With the delay alone the lag passes 90 degrees at
# {glue:text}`f90:.0f` Hz, and modes {glue:text}`unst_MFDRF_delay` turn unstable under MFDRF
# (LQDRF: {glue:text}`unst_LQDRF_delay`); the lowest of them, mode {glue:text}`m_d`
# ({glue:text}`w_md:.0f` rad/s), sees a lag of {glue:text}`lag_md:.0f` degrees. The filters
# shift the band down: with the {glue:text}`fc:.0f` Hz sensor filters and the
# {glue:text}`fo:.0f` Hz smoothing filters the lag passes 90 degrees at
# {glue:text}`f90_filt:.0f` Hz and 270 degrees at {glue:text}`f270_filt:.0f` Hz, so modes
# {glue:text}`unst_MFDRF_delay_filters` turn unstable (LQDRF:
# {glue:text}`unst_LQDRF_delay_filters`), while modes {glue:text}`beyond_modes` lie beyond 270
# degrees, where the feedback damps again (weakly: the filters attenuate it). The rule names
# exactly the unstable modes of both DRF loops in {glue:text}`n_match` of the
# {glue:text}`n_cases` configurations. The guarantee of the DRF laws, "stable for any positive
# definite D", holds for the continuous loop; the digital loop keeps it only for the modes whose
# lag stays below 90 degrees.
#
# **Self-check.** (1) A mode's lag through the chain is 180 degrees. Does rate feedback damp it
# or drive it? (2) Why does lowering the sampling rate with the delay fixed in periods move the
# band of lost modes down?
#
# ```{dropdown} Answers
# (1) It drives it: the damping force is scaled by about $\cos\varphi = -1$, so the feedback
# feeds energy into the mode. (2) The lag of the delay and the hold is
# $\omega (d + 1/2)\Delta t$; a longer $\Delta t$ reaches 90 degrees at a lower frequency.
# ```

# %% tags=["remove-input"]
t4 = study.published.table(4, wide=True)
t4_unst = np.flatnonzero(t4["LQG RP"].to_numpy(float) > 0) + 1
u = {c: set(unstable.loc["LQG", c]) for c in cases}
by_sampling = sorted(u["ideal"] - u["continuous"])
by_delay = sorted((u["delay"] & u["delay + filters"]) - u["ideal"] - u["continuous"])
glue_all({"t4_unst_LQG": mode_numbers_text(t4_unst), "lqg_by_sampling": mode_numbers_text(by_sampling),
          "lqg_by_delay": mode_numbers_text(by_delay),
          "lqg_stabilized_by_sampling": mode_numbers_text(sorted(u["continuous"] - u["ideal"]))})

# %% [markdown]
# For LQG the picture differs. Its controller is tuned to the reduced model, and the unmodelled
# modes sat at the edge of stability already in the continuous analysis (unstable: modes
# {glue:text}`t4_unst_LQG` in the paper's Table 4, modes {glue:text}`unst_LQG_continuous` in this
# model, chapter 2). Sampling alone (the ideal loop, whose controller lags one step by
# construction) turns modes {glue:text}`lqg_by_sampling` unstable as well and modes
# {glue:text}`lqg_stabilized_by_sampling` stable; the delay then destabilizes modes
# {glue:text}`lqg_by_delay`, which both the continuous and the ideal sampled loop damped.
#
# ### The damping the higher modes need
#
# The structure in the laboratory was stable under all three laws. The uncontrolled modes had
# some inherent damping, which the analysis left out because it could not be measured. The
# smallest uniform damping ratio of modes {glue:text}`first_unmod`-{glue:text}`n_dof` that makes
# each loop stable ({func}`ssclib.study.digital.stabilizing_higher_mode_damping`,
# bisection on $\max|z| = 1$; the continuous LQG value is chapter 2's):

# %% tags=["nbval-check-output"]
need_tab = study.digital.stabilizing_damping_table(scenario)
show(need_tab.reset_index(), digits="g2", index="design")

# %% tags=["remove-input"]
zeta_t3 = sc.higher_mode_damping_table3
z_df = need_tab["delay + filters"]
drf_max = z_df[list(DRF_DESIGNS)].max()
last = {d: study.digital.last_modes_to_stabilize(scenario, d) for d in DIGITAL_DESIGNS}
filters_effect = need_tab["delay + filters"] - need_tab["delay"]
half_step_effect = need_tab["delay + filters"] - need_tab["delay 0.85 + filters"]
glue_all({f"zeta_{d}": z_df[d] for d in DIGITAL_DESIGNS})
glue_all({f"zeta85_{d}": need_tab.loc[d, "delay 0.85 + filters"] for d in DIGITAL_DESIGNS})
glue_all({f"last_{d}": mode_numbers_text(last[d]) for d in DIGITAL_DESIGNS})
glue_all({
    "zeta_t3": zeta_t3, "zeta_ratio": z_df["LQG"] / drf_max, "zeta_LQG_pct": 100 * z_df["LQG"],
    "zeta_LQG_ideal": need_tab.loc["LQG", "ideal"], "zeta_LQG_cont": need_tab.loc["LQG", "continuous"],
    "zeta_drf_max": drf_max,
    "re_last_LQG": max(wide["LQG"].loc[m, "delay + filters"] for m in last["LQG"]),
    "drf_vs_t3": (f"below the paper's low estimate of {zeta_t3:g}, so a structure damped as that estimate keeps "
                  "both DRF loops stable, as observed") if drf_max < zeta_t3 else
                 f"above the paper's low estimate of {zeta_t3:g}",
    "what_matters": ("the filters matter more than the last half step of delay"
                     if (filters_effect > half_step_effect).all() else
                     "the last half step of delay matters as much as the filters"),
})

# %% [markdown]
# With the delay and the filters, MFDRF needs a damping ratio of {glue:text}`zeta_MFDRF:.2g` in
# the higher modes and LQDRF {glue:text}`zeta_LQDRF:.2g`, both {glue:text}`drf_vs_t3` (Table 3).
# The LQG loop needs {glue:text}`zeta_LQG:.2g`, {glue:text}`zeta_ratio:.0f` times what the DRF
# laws need; the last mode it has to stabilize is mode {glue:text}`last_LQG`, whose real part the
# delay and the filters raise to {glue:text}`re_last_LQG:.2f` 1/s. If the model is right, that the
# LQG experiment stayed stable says the real structure's higher modes were damped by about
# {glue:text}`zeta_LQG_pct:.1f` % or more; the paper's analysis, which ignored the delay and the
# filters, would have predicted that {glue:text}`zeta_ratio_cont_text` was needed
# ({glue:text}`zeta_LQG_cont:.2g` for the continuous loop, {glue:text}`zeta_LQG_ideal:.2g` for
# the ideal sampled one). Under the other reading of the delay ({glue:text}`delay_alt:.2f`
# $\Delta t$ of transport) the numbers are {glue:text}`zeta85_MFDRF:.2g`,
# {glue:text}`zeta85_LQDRF:.2g` and {glue:text}`zeta85_LQG:.2g`, and the unstable modes are
# {glue:text}`unst_MFDRF_delay085_filters` (MFDRF) and {glue:text}`unst_LQG_delay085_filters`
# (LQG) instead of {glue:text}`unst_MFDRF_delay_filters` and
# {glue:text}`unst_LQG_delay_filters`: {glue:text}`what_matters`.
#
# How much of this depends on the DRF gain? The same loops with the published gains of Table 1
# (the change is the largest change of the real parts of modes 1-{glue:text}`n_ctrl` against
# the continuous loop):

# %% tags=["nbval-check-output"]
cmp_df = study.digital.drf_source_comparison(scenario)
show(cmp_df.assign(unstable=cmp_df["unstable"].map(mode_numbers_text)),
     {"design": "design", "D": "gain", "unstable": "unstable (delay + filters)",
      "change": f"change of modes 1-{sc.n_modelled} (%)",
      "damping needed": "damping needed"},
     digits={f"change of modes 1-{sc.n_modelled} (%)": 0, "damping needed": "g2"})

# %% tags=["remove-input"]
c = cmp_df.set_index(["design", "D"])
glue_all({f"cmp_{k}_{d}_{s}": c.loc[(d, s), col] for d, s in c.index
          for k, col in (("need", "damping needed"), ("chg", "change"))})
glue_all({f"cmp_unst_{d}_{s}": mode_numbers_text(c.loc[(d, s), "unstable"]) for d, s in c.index})
same = all(c.loc[(d, "model"), "unstable"] == c.loc[(d, "paper"), "unstable"] for d in DRF_DESIGNS)
lq_more = c.loc[("LQDRF", "paper"), "damping needed"] > c.loc[("LQDRF", "model"), "damping needed"]
glue_all({"cmp_same": ("the same modes as with the book's gains: which modes are lost is set by the chain's lag, "
                       "not by the gain") if same else "other modes than with the book's gains",
          "cmp_lqdrf_need": "more" if lq_more else "less",
          "zeta_ratio_cont_text": f"{z_df['LQG'] / need_tab.loc['LQG', 'continuous']:.0f} times less"})

# %% [markdown]
# With the published gains the rate-feedback loops lose modes {glue:text}`cmp_unst_MFDRF_paper`
# (MFDRF) and {glue:text}`cmp_unst_LQDRF_paper` (LQDRF), {glue:text}`cmp_same`. The gain sets how
# far they are pushed: the published LQDRF gain, larger than the book's, needs
# {glue:text}`cmp_lqdrf_need` damping in the higher modes ({glue:text}`cmp_need_LQDRF_paper:.2g`
# against {glue:text}`cmp_need_LQDRF_model:.2g`), and its controlled modes change by up to
# {glue:text}`cmp_chg_LQDRF_paper:.0f` % instead of {glue:text}`cmp_chg_LQDRF_model:.0f` %.
#
# {numref}`fig-ch4-migration` follows the roots of all {glue:text}`n_dof` modes of each law from
# the continuous loop through the ideal sampled loop and the delay to delay and filters.

# %% mystnb={"figure": {"caption": "Roots of all the structure's modes in each digital loop (the book's DRF gains), one panel per law in its colour (MFDRF blue, LQDRF green, LQG vermilion): continuous loop (open circle), ideal sampled loop (plus), with the measured delay (cross), with the delay and the filters (filled marker of the law); a grey line joins each mode's roots from stage to stage, the dashed line is the Nyquist frequency, the shaded half plane is unstable. The real axis is linear near zero (the width is given under each panel; narrower for LQG, whose unmodelled modes stay close to the imaginary axis) and logarithmic beyond.", "name": "fig-ch4-migration"}} tags=["hide-input"]
LINTHRESH = {"MFDRF": 0.1, "LQDRF": 0.1, "LQG": 0.01}  # 1/s: linear part of real axis
fig, axes = plt.subplots(3, 1, figsize=style.figsize(8.4), sharey=True)
for ax, d in zip(axes, DIGITAL_DESIGNS):
    s, dt_d = style.design_style(d), study.digital.dt(scenario, d)
    plots.plot_root_migration(
        study.digital.migration_stages(scenario, d), ax=ax, linthresh=LINTHRESH[d],
        title=f"{d} at {1 / dt_d:.0f} samples/s", nyquist=np.pi / dt_d,
        color=s["color"], marker=s["marker"])
axes[0].set_ylim(8, 1.3 * np.pi / study.digital.dt(scenario, "MFDRF"))
fig.tight_layout()
plt.show()

# %% [markdown]
# ## The sensor filter corner
#
# {numref}`fig-ch4-filter` gives the decay rates of modes 1-{glue:text}`n_ctrl` and the damping
# the higher modes need for stability against the sensor filter corner, with the
# {glue:text}`delay_steps:.2f` $\Delta t$ delay and the {glue:text}`fo:.0f` Hz output filters
# ({func}`ssclib.study.digital.sensor_filter_decay` and
# {func}`~ssclib.study.digital.stabilizing_damping_vs_sensor_filter`).

# %% mystnb={"figure": {"caption": "Top two rows: the decay rate of each controlled mode as a share of the continuous loop's (100 %, dash-dotted line; 0 % is the stability limit) against the sensor filter corner, one line per law in its colour, marker and line style (MFDRF blue circles, LQDRF green diamonds, LQG vermilion triangles, dashed). Bottom: the damping ratio the unmodelled modes need for a stable loop, with the paper's low estimate of Table 3 (dashed grey). The dotted vertical line is the corner used in the rest of the chapter.", "name": "fig-ch4-filter"}} tags=["hide-input"]
FC_SWEEP = np.array([20.0, 30.0, 50.0, 100.0, 200.0, 500.0])  # sensor corners, Hz
decay_fc = study.digital.sensor_filter_decay(scenario, FC_SWEEP)
need_fc = study.digital.stabilizing_damping_vs_sensor_filter(scenario, FC_SWEEP)
fc, z3 = sc.sensor_filter_hz, sc.higher_mode_damping_table3
chosen = dict(chosen=fc, chosen_label=f"corner used: {fc:g} Hz")
fig = plt.figure(figsize=style.figsize(8.0), layout="constrained")
top, bottom = fig.subfigures(2, 1, height_ratios=(2, 1))
handles, labels = plots.plot_decay_panels(
    decay_fc, "fc", top.subplots(2, 3, sharex=True, sharey=True),
    ticks=(20, 50, 100, 200, 500), **chosen)
top.supylabel("decay rate (% of continuous)", fontsize=10)
top.supxlabel("sensor filter corner $f_c$ (Hz)", fontsize=10)
top.legend(handles, labels, loc="outside upper center", ncol=3, fontsize=8,
           frameon=False)
plots.plot_damping_needed(
    need_fc, ax=bottom.subplots(), reference=z3,
    xlabel="sensor filter corner $f_c$ (Hz)",
    ylabel=f"damping ratio of modes {sc.n_modelled + 1}-{models.structure.n}",
    reference_label=f"Table 3 low estimate {z3:g}", **chosen)
plt.show()

# %% [markdown]
# The damping the higher modes need, and the decay-rate loss of modes 1-{glue:text}`n_ctrl`
# (100 % minus the share of {numref}`fig-ch4-filter`; negative: the mode decays faster than in
# the continuous loop) at the lowest corner and at the corner used (open on a click):

# %% tags=["nbval-check-output", "hide-output"]
need = need_fc.reset_index().astype({"fc": int})
show(need.rename(columns={"fc": "sensor filter corner (Hz)"}), digits="g2",
     index="sensor filter corner (Hz)")

# %% tags=["nbval-check-output", "hide-output"]
shown = (FC_SWEEP[0], sc.sensor_filter_hz)
loss = decay_fc.query("fc in @shown").assign(loss=lambda t: 100 - t["percent"])
loss = loss.pivot_table(index="mode", columns=["design", "fc"], values="loss")
loss = loss[list(DIGITAL_DESIGNS)]  # the book's order of the laws
loss.columns = [f"{d}, {f:g} Hz (%)" for d, f in loss.columns]
show((loss.round(0) + 0.0).reset_index(), digits=0, index="mode")

# %% tags=["remove-input"]
LOSS_MARK = 100 / 3  # %: "a third of its decay rate"
lo, fcv, hi = FC_SWEEP[0], sc.sensor_filter_hz, FC_SWEEP[-1]
share = decay_fc.pivot_table(index=["design", "mode"], columns="fc", values="percent")
up = {d: (100 * (share.loc[d][hi] / share.loc[d][fcv] - 1)).abs().max() for d in DIGITAL_DESIGNS}
f90_lo = study.digital.lag_crossing_hz(scenario, dt_drf, 90, corners_hz=(lo, sc.output_filter_hz))
k90 = int(np.searchsorted(omega, 2 * np.pi * f90_lo))  # modes 1..k90 lie below the 90-degree frequency
drf_need_max, lqg_need_min = need_fc[list(DRF_DESIGNS)].max().max(), need_fc["LQG"].min()
glue_all({f"loss6_lo_{d}": 100 - share.loc[(d, n6), lo] for d in DIGITAL_DESIGNS})
glue_all({f"loss6_fc_{d}": 100 - share.loc[(d, n6), fcv] for d in DIGITAL_DESIGNS})
glue_all({f"loss_modes_{d}": mode_numbers_text([m for m in range(1, n6 + 1) if 100 - share.loc[(d, m), lo] > LOSS_MARK])
          for d in DIGITAL_DESIGNS})

# %% tags=["remove-input"]
glue_all({
    "fc_lo": lo, "fc_hi": hi, "lag6_lo": np.degrees(np.arctan(f6 / lo)), "f90_lo": f90_lo, "k90": k90, "k90p": k90 + 1,
    "fc_up_DRF": max(up[d] for d in DRF_DESIGNS), "fc_up_LQG": up["LQG"],
    "need_lo_LQG": need_fc.loc[lo, "LQG"], "need_fc_LQG": need_fc.loc[fcv, "LQG"],
    "need_lo_MFDRF": need_fc.loc[lo, "MFDRF"], "need_fc_MFDRF": need_fc.loc[fcv, "MFDRF"],
    "need_lo_LQDRF": need_fc.loc[lo, "LQDRF"], "need_fc_LQDRF": need_fc.loc[fcv, "LQDRF"],
    "lo_word_LQG": "drops" if need_fc.loc[lo, "LQG"] < need_fc.loc[fcv, "LQG"] else "grows",
    "need_hi_MFDRF": need_fc.loc[hi, "MFDRF"], "need_hi_LQG": need_fc.loc[hi, "LQG"],
    "hi_word": ("lowers" if (need_fc.loc[hi] < need_fc.loc[fcv]).all() else
                "raises" if (need_fc.loc[hi] > need_fc.loc[fcv]).all() else "changes"),
    "need_max_DRF": drf_need_max, "need_min_LQG": lqg_need_min,
    "fc_conclusion": ("at every corner the LQG loop needs more damping in the higher modes than either DRF loop, "
                      "so the comparison of the laws does not depend on the choice of f_c") if drf_need_max < lqg_need_min
    else "the ranking of the laws depends on the corner",
})

# %% [markdown]
# A corner too close to the structural band costs the controlled modes their damping: at $f_c$ =
# {glue:text}`fc_lo:.0f` Hz the sixth mode ({glue:text}`f6hz:.1f` Hz) sees a lag of
# {glue:text}`lag6_lo:.0f` degrees in the sensor filter alone and loses
# {glue:text}`loss6_lo_MFDRF:.0f` % of its decay rate under MFDRF,
# {glue:text}`loss6_lo_LQDRF:.0f` % under LQDRF and {glue:text}`loss6_lo_LQG:.0f` % under LQG;
# under MFDRF modes {glue:text}`loss_modes_MFDRF` lose more than a third of theirs (LQG: modes
# {glue:text}`loss_modes_LQG`). For the higher modes the low corner has two effects. Its
# attenuation lowers the feedback there, and the damping the LQG loop needs
# {glue:text}`lo_word_LQG` ({glue:text}`need_lo_LQG:.2g` at {glue:text}`fc_lo:.0f` Hz against
# {glue:text}`need_fc_LQG:.2g` at {glue:text}`fc:.0f` Hz; the DRF loops:
# {glue:text}`need_lo_MFDRF:.2g` against {glue:text}`need_fc_MFDRF:.2g` for MFDRF,
# {glue:text}`need_lo_LQDRF:.2g` against {glue:text}`need_fc_LQDRF:.2g` for LQDRF); but the lag
# of the DRF loop now reaches 90 degrees at {glue:text}`f90_lo:.0f` Hz, between modes
# {glue:text}`k90` and {glue:text}`k90p`. At
# {glue:text}`fc:.0f` Hz the sixth mode decays {glue:text}`loss6_fc_MFDRF:.0f` % slower than in
# the continuous design under MFDRF and {glue:text}`loss6_fc_LQG:.0f` % under LQG. Raising the
# corner to {glue:text}`fc_hi:.0f` Hz changes the decay rates of the controlled modes by at most
# {glue:text}`fc_up_DRF:.0f` % under the DRF laws and {glue:text}`fc_up_LQG:.0f` % under LQG, and
# {glue:text}`hi_word` the damping the higher modes need (MFDRF {glue:text}`need_hi_MFDRF:.2g`
# against {glue:text}`need_fc_MFDRF:.2g`, LQG {glue:text}`need_hi_LQG:.2g` against
# {glue:text}`need_fc_LQG:.2g`), while it lets more of the interference through: the trade the
# laboratory had to make. From {glue:text}`fc_lo:.0f` to {glue:text}`fc_hi:.0f` Hz the DRF laws
# need a higher-mode damping of at most {glue:text}`need_max_DRF:.2g` and LQG at least
# {glue:text}`need_min_LQG:.2g`: {glue:text}`fc_conclusion`.
#
# **Self-check.** Why can a lower sensor filter corner make the LQG loop need *less* damping in
# the higher modes, while it costs the controlled modes part of their decay rate?
#
# ```{dropdown} Answer
# The filter attenuates the feedback at the high modes, so less spillover reaches them; but it
# also lags the signal in the structural band, and that lag takes damping from the controlled
# modes.
# ```
#
# ## The sampling rate and the modes above the Nyquist frequency
#
# With the delay scaled to {glue:text}`delay_steps:.2f` sampling periods at every rate and the
# filters in place, {numref}`fig-ch4-rate` gives the decay rates of the controlled modes against
# the rate (the LQG controller rediscretized at each rate by Eqs. 38-41;
# {func}`ssclib.study.digital.sampling_rate_decay`).

# %% mystnb={"figure": {"caption": "The decay rate of each controlled mode as a share of the continuous loop's (100 %, dash-dotted; below 0 % the mode is unstable) against the sampling rate, with the measured delay (in sampling periods) and the filters, one line per law in its colour, marker and line style (MFDRF blue circles, LQDRF green diamonds, LQG vermilion triangles, dashed). The dotted vertical line is the DRF laws' rate; the paper ran LQG at a lower one.", "name": "fig-ch4-rate"}} tags=["hide-input"]
RATES = np.array([250.0, 500.0, 1000.0, 2000.0])  # samples/s
decay_rate = study.digital.sampling_rate_decay(scenario, RATES)
fig, axes = plt.subplots(2, 3, figsize=style.figsize(5.2), sharex=True, sharey=True,
                         layout="constrained")
handles, labels = plots.plot_decay_panels(
    decay_rate, "rate", axes, chosen=sc.drf_rate_hz,
    chosen_label=f"DRF rate {sc.drf_rate_hz:g} samples/s")
fig.supylabel("decay rate (% of continuous)", fontsize=10)
fig.supxlabel("sampling rate (samples/s)", fontsize=10)
fig.legend(handles, labels, loc="outside upper center", ncol=3, fontsize=8,
           frameon=False)
plt.show()

# %% [markdown]
# The modes above the Nyquist frequency $\pi / \Delta t$ at each rate
# ({func}`ssclib.study.digital.aliased_modes`):

# %% tags=["nbval-check-output"]
omega = models.modes.omega  # rad/s
above = [tuple(int(k) + 1 for k in np.flatnonzero(omega > np.pi * r)) for r in RATES]
aliased = pd.DataFrame({"rate": RATES, "nyquist": np.pi * RATES,  # rad/s
                        "modes": above})
show(aliased.assign(modes=aliased["modes"].map(mode_numbers_text)),
     {"rate": "rate (samples/s)", "nyquist": "Nyquist frequency (rad/s)",
      "modes": "modes above it"}, digits=0)

# %% tags=["remove-input"]
r0 = RATES[0]
rs = decay_rate.pivot_table(index=["design", "mode"], columns="rate", values="real")
rate_chg = {d: (100 * (rs.loc[d][RATES[-2]] / rs.loc[d][RATES[-1]] - 1)).abs().max() for d in DIGITAL_DESIGNS}
al = aliased.set_index("rate")["modes"]
al_lqg = np.array(al[1 / sc.lqg_dt], int)
re6_lo = {d: rs.loc[(d, n6), r0] for d in DIGITAL_DESIGNS}
glue_all({f"re6_lo_{d}": re6_lo[d] for d in DIGITAL_DESIGNS})
glue_all({f"re6_cont_{d}": study.digital.continuous_roots(scenario, d).real[n6 - 1] for d in DIGITAL_DESIGNS})
kept = {d: 100 * re6_lo[d] / study.digital.continuous_roots(scenario, d).real[n6 - 1] for d in DIGITAL_DESIGNS}
glue_all({f"kept6_lo_{d}": kept[d] for d in DRF_DESIGNS})
glue_all({"lo_share_word": "most of" if max(kept.values()) < 50 else "part of"})
glue_all({
    "rate_chg_DRF": max(rate_chg[d] for d in DRF_DESIGNS), "rate_chg_LQG": rate_chg["LQG"],
    "rate_lo": r0, "rate_2": RATES[-2], "rate_1": RATES[-1], "delay_lo_ms": 1e3 * steps / r0,
    "hold_lo_ms": 1e3 * HOLD_LAG_STEPS / r0, "nyq_drf": np.pi * sc.drf_rate_hz,
    "lqg6_lo_text": ("where the mode is no longer damped at all" if re6_lo["LQG"] >= 0 else
                     f"which keeps {100 * re6_lo['LQG'] / study.digital.continuous_roots(scenario, 'LQG').real[n6 - 1]:.0f} % of it"),
    "alias_modes": mode_numbers_text(al_lqg),
    "alias_w": " and ".join(f"{w:.0f}" for w in omega[al_lqg - 1]),
    "alias_w_paper": " and ".join(f"{w:.0f}" for w in t4["open loop IP"].to_numpy(float)[al_lqg - 1]),
    "alias_drf_text": ("none does" if not al[sc.drf_rate_hz] else
                       f"modes {mode_numbers_text(al[sc.drf_rate_hz])} do"),
})

# %% [markdown]
# Between {glue:text}`rate_2:.0f` and {glue:text}`rate_1:.0f` samples/s the real parts of the
# controlled modes differ by at most {glue:text}`rate_chg_DRF:.0f` % under the DRF laws and
# {glue:text}`rate_chg_LQG:.0f` % under LQG. At {glue:text}`rate_lo:.0f` samples/s the delay of
# {glue:text}`delay_lo_ms:.1f` ms (plus {glue:text}`hold_lo_ms:.0f` ms of hold) takes
# {glue:text}`lo_share_word` the sixth mode's damping: its real part is {glue:text}`re6_lo_MFDRF:.2f` 1/s under MFDRF
# (continuous {glue:text}`re6_cont_MFDRF:.2f`, so {glue:text}`kept6_lo_MFDRF:.0f` % is kept),
# {glue:text}`re6_lo_LQDRF:.2f` under LQDRF ({glue:text}`re6_cont_LQDRF:.2f`,
# {glue:text}`kept6_lo_LQDRF:.0f` %) and {glue:text}`re6_lo_LQG:.2f` under LQG
# ({glue:text}`re6_cont_LQG:.2f`), {glue:text}`lqg6_lo_text`.
#
# At the LQG's {glue:text}`lqg_rate:.0f` samples/s the Nyquist frequency is
# {glue:text}`nyq_lqg:.0f` rad/s. Modes {glue:text}`alias_modes` ({glue:text}`alias_w` rad/s in
# the model, {glue:text}`alias_w_paper` in the paper) lie above it; at {glue:text}`drf_rate:.0f`
# samples/s ({glue:text}`nyq_drf:.0f` rad/s) {glue:text}`alias_drf_text`. A mode above the
# Nyquist frequency still exists in the sampled loop, but the controller sees it folded to
# $2\pi/\Delta t - \omega$. The top modes under LQG at its rate, and under MFDRF if it were run at
# the same rate (both with the delay and the filters):

# %% tags=["nbval-check-output"]
top = study.digital.aliasing_table(scenario)
heads = {"mode": "mode", "open loop": "open loop (rad/s)",
         "apparent": "seen by the controller (rad/s)", "aliased": "aliased"}
roots = {c: f"{c.replace(' ', ' RP ')} (1/s)" for c in top.columns[4:]}
roots["MFDRF sampled"] = f"MFDRF RP at {1 / sc.lqg_dt:.0f} samples/s (1/s)"
show(top, heads | roots, index="mode",
     digits={"open loop (rad/s)": 0, "seen by the controller (rad/s)": 0}
     | {h: "g2" for h in roots.values()})

# %% tags=["remove-input"]
dl_mf = study.digital.loop(scenario, "MFDRF", dt=sc.lqg_dt)
w_grid = np.logspace(0, 4, 401)  # rad/s
gains_w = study.digital.lqg_controller_gain(scenario, w_grid)
lag_top = study.digital.phase_lag_deg(scenario, top["open loop"].to_numpy(), sc.lqg_dt, corners_hz=corners) % 360
rule_1000 = np.flatnonzero(study.digital.rate_feedback_destabilized(scenario, omega, sc.lqg_dt, corners_hz=corners)) + 1
top_unst = [m for m in dl_mf.unstable_modes if m in set(top["mode"])]
glue_all({
    "lqg_top_re": top["LQG sampled"].abs().max(), "w_fold_min": top["apparent"].min(),
    "fold_ratio": top["apparent"].min() / np.abs(chk.continuous).max(),
    "fold_gain_pct": 100 * study.digital.lqg_controller_gain(scenario, top["apparent"].min())[0] / gains_w.max(),
    "w_gain_peak": w_grid[np.argmax(gains_w)],
    "lqg_top_shift": (top["LQG sampled"] - top["LQG continuous"]).abs().max(),
    "lag_top_min": lag_top.min(), "lag_top_max": lag_top.max(),
    "lag_top_band": ("inside the destabilizing band" if ((lag_top > 90) & (lag_top < 270)).all()
                     else "partly outside the destabilizing band"),
    "rate_ratio": sc.drf_rate_hz * sc.lqg_dt, "mf_top_unst": mode_numbers_text(top_unst),
    "mf_top_re": max(dl_mf.roots.real[m - 1] for m in top_unst) if top_unst else 0.0,
    "mf1000_unst": mode_numbers_text(dl_mf.unstable_modes),
    "rule_1000_text": ("as the lag rule predicts" if tuple(rule_1000) == dl_mf.unstable_modes else
                       f"where the lag rule predicts modes {mode_numbers_text(rule_1000)}"),
})

# %% [markdown]
# For LQG little happens there: the largest controller pole, {glue:text}`check_rad:.0f` 1/s, is
# {glue:text}`fold_ratio:.0f` times below the lowest folded frequency
# ({glue:text}`w_fold_min:.0f` rad/s), where the controller's gain
# ({func}`~ssclib.study.digital.lqg_controller_gain`) is
# {glue:text}`fold_gain_pct:.0f` % of its largest (at {glue:text}`w_gain_peak:.0f` rad/s), and the
# top modes move by at most {glue:text}`lqg_top_shift:.1g` 1/s from their continuous real parts,
# within {glue:text}`lqg_top_re:.1g` 1/s of the imaginary axis. A DRF law run at
# {glue:text}`lqg_rate:.0f` samples/s would see the lag of the delay and the hold
# {glue:text}`rate_ratio:.0f` times as large at every frequency; at the top modes the total lag
# is {glue:text}`lag_top_min:.0f` to {glue:text}`lag_top_max:.0f` degrees after whole turns,
# {glue:text}`lag_top_band`, and modes {glue:text}`mf_top_unst` turn unstable (real parts up to
# {glue:text}`mf_top_re:.2g` 1/s, the last column; in all, modes {glue:text}`mf1000_unst`,
# {glue:text}`rule_1000_text`). At the {glue:text}`drf_rate:.0f` samples/s the paper used for
# the DRF laws no mode folds. In this loop aliasing matters less than the lag: the modes above
# the Nyquist frequency are left nearly where they were, while the modes whose lag lies between
# 90 and 270 degrees (at {glue:text}`drf_rate:.0f` samples/s those between
# {glue:text}`f90_filt:.0f` and {glue:text}`f270_filt:.0f` Hz) are the ones the digital
# implementation destabilizes.
#
# **Self-check.** A mode above the Nyquist frequency is still in the sampled loop. What does the
# controller see of it, and why does it matter little for the LQG controller here?
#
# ```{dropdown} Answer
# It sees the mode folded to $2\pi/\Delta t - \omega$; the LQG controller's gain at those
# folded frequencies is small, far above its own poles, so the folded modes are barely fed back.
# ```
#
# ## The controller files
#
# `python -m ssclib reproduce` writes the three coefficient matrices as comma-separated values
# ({term}`CSV`), `pc1000_MFDRF.csv`, `pc1000_LQDRF.csv` and `pc1000_LQG.csv`
# ({glue:text}`n_matrix` x {glue:text}`n_matrix`, no header; rows $[u_k; \hat x_{k+1}]$, columns
# $[y_k; \hat x_k]$; $y$ in in./s, $u$ in lb; the DRF laws with the book's gains, LQG at
# {glue:text}`lqg_dt:g` s by the {glue:text}`n_terms`-term series). A matrix read back from its
# file programs the same controller (the check opens on a click):

# %% tags=["nbval-check-output", "hide-output"]
files = []
with tempfile.TemporaryDirectory() as tmp:
    for d, pc in controllers.items():
        path = Path(tmp) / f"pc1000_{d}.csv"
        pc.to_csv(path)
        back = digital.PC1000.from_csv(path, pc.rate_hz)
        files.append({
            "file": path.name, "shape": "{} x {}".format(*back.matrix.shape),
            "same": np.array_equal(back.matrix, pc.matrix),
            "used": f"{back.n_inputs}/{back.n_outputs}/{back.n_states}"})
show(pd.DataFrame(files), {"file": "file", "shape": "rows x columns",
                           "same": "read back identical",
                           "used": "inputs/outputs/states used"})

# %% [markdown]
# ## Try it
#
# Every setting of the table at the top of the chapter is a field of `scenario`; a scenario
# with another value is `scenario.replace(sensor_filter_hz=50.0)` (the settings tagged
# `paper` are the paper's, `choice` ones are this book's, see
# {meth}`ssclib.study.scenario.Scenario.describe`). The results of a new scenario are computed
# when first asked for, including chapter 3's DRF optimization (a few seconds);
# `drf_source="paper"` uses the published gains of Table 1 instead and skips it. For a quick look
# the functions of `study.digital` take the settings as arguments of the same loop:
#
# * {func}`~ssclib.study.digital.loop`: `dt` (s), `delay_steps` (sampling
#   periods), `sensor_fc_hz` and `output_fc_hz` (Hz, `None` for no filter), `drf_source`,
#   `higher_modes` (damping ratio of modes {glue:text}`first_unmod`-{glue:text}`n_dof`),
#   `method` (`"series"` or `"expm"` for the LQG exponential); its result has `roots`,
#   `unstable_modes`, `is_stable`, `aliased`;
# * {func}`~ssclib.study.digital.stabilizing_higher_mode_damping` with the same
#   delay and filter arguments;
# * {func}`~ssclib.study.digital.phase_lag_deg`,
#   {func}`~ssclib.study.digital.lag_crossing_hz` and
#   {func}`~ssclib.study.digital.rate_feedback_destabilized` for the lag rule;
# * {func}`ssclib.digital.series.series_error` for the series, with any matrix, steps and
#   number of terms.
#
# ## Exercises
#
# ```{exercise} Where the lag reaches 90 degrees
# :label: ex-ch4-lag90
#
# Without the filters, the chain of the DRF laws lags $\omega (d + 1/2)\Delta t$ radians, with the
# delay $d$ = {glue:text}`delay_steps:.2f` periods and $\Delta t$ = 1/{glue:text}`drf_rate:.0f` s.
# By hand: at which frequency (Hz) does the lag reach 90 degrees, and at
# which 270? Which modes of the structure lie between the two? Check with
# {func}`~ssclib.study.digital.lag_crossing_hz` and the unstable modes of the loop
# with the delay alone.
# ```
#
# ```{solution-start} ex-ch4-lag90
# :class: dropdown
# ```
#
# The lag is $2\pi f \cdot 1.85\,\Delta t$ radians, so $f_{90} = 1 / (4 \cdot 1.85\,\Delta t)$
# and $f_{270} = 3 f_{90}$. The modes with a natural frequency between the two are the ones the
# rule gives up; the loop with the delay alone loses exactly those.

# %%
dt = 1 / sc.drf_rate_hz
f90 = 1 / (4 * (sc.pc1000_delay_steps + 0.5) * dt)  # a quarter turn, Hz
f270 = 3 * f90
hz = models.modes.hz
between = np.flatnonzero((hz > f90) & (hz < f270)) + 1
print(f"90 degrees at {f90:.0f} Hz, 270 at {f270:.0f} Hz")
print("modes between:", mode_numbers_text(between))
alone = study.digital.loop(scenario, "MFDRF", sensor_fc_hz=None, output_fc_hz=None)
print("unstable with the delay alone:", mode_numbers_text(alone.unstable_modes))

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} Is the delay the culprit?
# :label: ex-ch4-no-delay
#
# Keep the two filters but remove the transport delay (`delay_steps=0.0`), so that only the
# hold's half step and the filters lag. Predict with the lag rule whether the DRF loops keep all
# modes stable at {glue:text}`drf_rate:.0f` samples/s, then check with `study.digital.loop(scenario,
# "MFDRF", delay_steps=0.0).unstable_modes`.
# ```
#
# ```{solution-start} ex-ch4-no-delay
# :class: dropdown
# ```
#
# Two single-stage filters approach 180 degrees of lag together at high frequency, and the hold
# adds $\omega\Delta t/2$ on top: the highest modes are pushed into the band from 90 to 270
# degrees even without a delay, so the filters alone cost modes their stability.

# %%
omega = models.modes.omega
corners = (sc.sensor_filter_hz, sc.output_filter_hz)
hit = study.digital.rate_feedback_destabilized(scenario, omega, dt, 0.0, corners)
print("lag rule, no delay:", mode_numbers_text(np.flatnonzero(hit) + 1))
no_delay = study.digital.loop(scenario, "MFDRF", delay_steps=0.0)
print("MFDRF loop, no delay:", mode_numbers_text(no_delay.unstable_modes))

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} A lower sensor corner, through the scenario
# :label: ex-ch4-corner
#
# Make a scenario with a sensor filter corner of 50 Hz, `scenario.replace(sensor_filter_hz=50.0)`,
# and run the MFDRF loop with the published gains (`drf_source="paper"`, which skips the
# optimization). Before computing: does the band of lost modes move up or down, and does the
# damping the higher modes need grow or shrink? Compare with the {glue:text}`fc:.0f` Hz corner.
# ```
#
# ```{solution-start} ex-ch4-corner
# :class: dropdown
# ```
#
# A lower corner adds lag at every frequency, so the 90-degree crossing moves down and lower
# modes are lost; at the top the stronger attenuation weakens the feedback. The damping needed is
# read from {numref}`fig-ch4-filter` as well.

# %%
s50 = scenario.replace(sensor_filter_hz=50.0)
for s in (scenario, s50):
    r = study.digital.loop(s, "MFDRF", drf_source="paper")
    need = study.digital.stabilizing_higher_mode_damping(s, "MFDRF", drf_source="paper")
    print(f"f_c = {s.sensor_filter_hz:g} Hz: unstable modes "
          f"{mode_numbers_text(r.unstable_modes)}, damping needed {need:.2g}")

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} A check that cannot fail
# :label: ex-ch4-weak-check
#
# Spoil the discretization of Eq. (39): replace $F_{21}$ by $\Delta t\,K_R$ (the first term of
# its series only, as a forward-Euler step would give). Does the paper's pole check of Eq. (42)
# notice? What would notice?
# ```
#
# ```{solution} ex-ch4-weak-check
# :class: dropdown
#
# The check maps the eigenvalues of $F_{22}$ only, and $F_{22}$ is unchanged: it passes with the
# same digits. The spoiled $F_{21}$ changes how the measurements enter the observer, which only
# a check with the plant in the loop sees: the roots of the sampled loop
# ({func}`~ssclib.study.digital.loop` with a
# {class}`~ssclib.digital.pc1000.PC1000` built by
# {meth}`~ssclib.digital.pc1000.PC1000.from_blocks`), or a simulated response against the
# continuous controller's.
# ```
#
# ```{exercise} How many terms would have been enough?
# :label: ex-ch4-terms
#
# The paper's {glue:text}`n_terms`-term series misses the structure's $e^{A\Delta t}$ at
# {glue:text}`lqg_dt:g` s by a relative
# {glue:text}`plant_err:.0e`. From the right panel of {numref}`fig-ch4-series`, guess how many
# terms the plain series needs to reach $10^{-10}$ there, then find out with
# {func}`ssclib.digital.series.series_error` for 15, 20, 25 and 30 terms.
# ```
#
# ```{solution-start} ex-ch4-terms
# :class: dropdown
# ```
#
# The terms of the structure's series at {glue:text}`lqg_dt:g` s peak early and then fall roughly like
# $\rho^k/k!$ with the spectral radius $\rho$ = {glue:text}`plant_radius:.1f`: some more terms
# are enough (the printout says how many). A step ten
# times larger would need many more, and rounding of the large terms would set a floor.

# %%
A_s = models.full.in_time_unit(1.0).A  # the structure's A, 1/s
for n in (15, 20, 25, 30):
    err = digital.series_error(A_s, [sc.lqg_dt], n).plain[0]
    print(f"{n} terms: relative error {below(err, 1e-12)}")

# %% [markdown]
# ```{solution-end}
# ```
#
# ## What you learned
#
# * One matrix product per sampling period (Eq. 37) holds both kinds of law: $-D$ in $F_{11}$
#   for rate feedback, the discretized observer-controller (Eqs. 38-41) in the other blocks.
# * A truncated series is a fine exponential while $\|A\Delta t\|$ is small and fails beyond;
#   scaling and squaring repairs it. The paper's pole check (Eq. 42) tests only the exponential.
# * The delay, the hold and the filters add phase lag; colocated rate feedback damps a mode
#   whose lag is below 90 degrees and drives one whose lag lies between 90 and 270 degrees, so
#   the digital DRF loops keep their guarantee only below a frequency set by the chain.
# * The unmodelled modes' own damping decides stability: the digital LQG loop needs
#   {glue:text}`zeta_ratio:.0f` times as much of it as the DRF loops.

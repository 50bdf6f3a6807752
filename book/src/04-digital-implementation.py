# %% [markdown]
# # Digital implementation
#
# The experiments ran all three control laws on a digital controller, a Systolic Systems
# PC-1000. This chapter programs the emulated controller with the paper's three laws, repeats
# the paper's discretization of the LQG controller and its check, and then closes the
# sampled-data loop around the full structure with everything the paper's analysis left out:
# the zero-order hold, the controller's delay, the filters on the sensor and control signals,
# the sampling rate and the modes above the Nyquist frequency.

# %%
import tempfile
import time
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import ssclib
from ssclib.notebook import glue, mode_numbers_text

from ssclib import digital, plots
from ssclib.core import TIME_UNIT_CS
from ssclib.model import paper
from ssclib.study import Study

study = Study()

T_START = time.time()
pd.set_option("display.precision", 3)
pd.set_option("display.width", 160)
DRF_SOURCE = "model"  # DRF gains: the project's optimum of chapter 3 ("paper": Table 1's)
models = study.models()
steps = study.scenario.pc1000_delay_steps
facts = {
    "drf_rate": study.scenario.drf_rate_hz, "lqg_dt": study.scenario.lqg_dt, "lqg_rate": 1 / study.scenario.lqg_dt,
    "n_terms": study.scenario.series_terms, "delay_steps": steps, "delay_whole": np.floor(steps),
    "delay_rest": steps - np.floor(steps), "delay_alt": steps - ssclib.study.digital.HOLD_LAG_STEPS,
    "lag_steps": steps + ssclib.study.digital.HOLD_LAG_STEPS, "fo": study.scenario.output_filter_hz, "fc": study.scenario.sensor_filter_hz,
    "n_in": digital.PC1000_INPUTS, "n_out": digital.PC1000_OUTPUTS, "n_slots": digital.PC1000_STATES,
    "n_matrix": digital.PC1000_INPUTS + digital.PC1000_STATES, "n_pairs": len(ssclib.model.lab.PAIRS),
    "amp_gain": paper.value("sensor amplifier gain"), "cs": TIME_UNIT_CS, "n_dof": models.structure.n,
    "n_ctrl": study.scenario.n_modelled, "first_unmod": study.scenario.n_modelled + 1,
}
for k, v in facts.items():
    glue(k, float(v), display=False)
glue("pair_points", ssclib.study.mode_numbers_text([int(p[1:]) for p in ssclib.model.lab.PAIRS]), display=False)
print(f"ssclib {ssclib.__version__}; DRF gains: {DRF_SOURCE}")

# %% [markdown]
# The paper's facts about the controller: it does one thing, once per sampling period it
# multiplies a constant {glue:text}`n_matrix:.0f` x {glue:text}`n_matrix:.0f` matrix by a
# {glue:text}`n_matrix:.0f`-vector (Eq. 37). The direct rate feedback (DRF) laws ran at the
# controller's maximum of {glue:text}`drf_rate:.0f` samples/s; the reduced-model LQG controller
# was discretized at $\Delta t$ = {glue:text}`lqg_dt:g` s with a {glue:text}`n_terms:.0f`-term
# series for the matrix exponential (Eqs. 38-41), and the discretization was checked by mapping
# the discrete poles back to the s plane with $z = e^{s\Delta t}$ (Eq. 42). The discretization
# ignored the controller's measured delay of {glue:text}`delay_steps:.2f` $\Delta t$, and the
# analysis also left out the RC low-pass filters on the sensor signals and the
# {glue:text}`fo:.0f` Hz smoothing filters on the control signals.
#
# ## The PC-1000 and its coefficient matrix
#
# The controller's array processor computes, every sampling period,
#
# $$
# \begin{bmatrix} u_k \\ \hat x_{k+1} \end{bmatrix} =
# \begin{bmatrix} F_{11} & F_{12} \\ F_{21} & F_{22} \end{bmatrix}
# \begin{bmatrix} y_k \\ \hat x_k \end{bmatrix} \tag{37}
# $$
#
# with {glue:text}`n_in:.0f` input channels $y_k$ (here the sensor velocities in in./s),
# {glue:text}`n_out:.0f` output channels $u_k$ (actuator forces in lb) and
# {glue:text}`n_slots:.0f` internal state slots $\hat x_k$. The emulator
# {class}`ssclib.digital.pc1000.PC1000` holds that matrix, steps it, writes it as CSV and returns its
# poles. For MFDRF and LQDRF "a 3 x 3 submatrix of F11 represented the matrix D of Eq. (25), and
# all other elements of the 48 x 48 coefficient matrix were zero": $F_{11} = -D$ in the corner
# of channels 1-{glue:text}`n_pairs:.0f` (grid points {glue:text}`pair_points`), built by
# {meth}`ssclib.digital.pc1000.PC1000.from_rate_gain`. {meth}`ssclib.study.digital.DigitalDesigns.pc1000` programs
# the three laws of the paper and {meth}`ssclib.study.digital.DigitalDesigns.matrix` returns their matrices.
#
# Units at the matrix boundary are physical: $y$ in in./s, $u$ in lb. The real chain had a
# sensor amplifier with a gain of {glue:text}`amp_gain:.0f`, the RC filters, the converters, a
# current amplifier and the coil constants; the paper gives no other conversion factor. In this
# chapter the chain is taken as calibrated, with unit overall gain from the structure's velocity
# to the controller's $y$ (in./s) and from the controller's $u$ (lb) to the force on the
# structure, so that the matrix holds the design gains themselves.
#
# The DRF laws run with the project's own optimum gains of chapter 3
# ({meth}`ssclib.study.drf.DRFDesigns.design`), the gains written into the controller files; the
# published gains of Table 1 are shown beside them where the difference matters.

# %%
# NBVAL_CHECK_OUTPUT
controllers = {d: study.digital.pc1000(d, drf_source=DRF_SOURCE) for d in ssclib.study.DIGITAL_DESIGNS}
for name, pc in controllers.items():
    print(f"{name:6s} {pc!r}: {np.count_nonzero(pc.matrix)} non-zero entries of {pc.matrix.size}")
for d in ssclib.study.DRF_DESIGNS:
    F = controllers[d].matrix
    rest = F.copy()
    rest[:3, :3] = 0
    same = np.array_equal(-F[:3, :3], study.drf.gain(d, DRF_SOURCE))
    print(f"{d}: F11[:3, :3] == -D ({DRF_SOURCE} D): {same}; all other entries zero: {not rest.any()}")
    both = np.round(np.hstack([study.drf.gain(d, "model"), paper.table1(d)]), 4) + 0.0  # no -0
    cols = pd.MultiIndex.from_product([["model D", "Table 1 D"], ssclib.model.lab.PAIRS])
    print(pd.DataFrame(both, index=ssclib.model.lab.PAIRS, columns=cols).to_string(float_format="{:.4f}".format))
    ratio = np.linalg.norm(study.drf.gain(d, "model"), 2) / np.linalg.norm(paper.table1(d), 2)
    print(f"{d}: ||D model||_2 / ||D Table 1||_2 = {ratio:.3f}")
    glue(f"gain_ratio_{d}", float(ratio), display=False)
glue("n_obs", float(controllers["LQG"].n_states), display=False)

# %% [markdown]
# (Gains in lb-s/in.; rows actuators, columns sensors.) The largest singular value of the
# project's gain is {glue:text}`gain_ratio_MFDRF:.2f` times that of the published one for MFDRF
# and {glue:text}`gain_ratio_LQDRF:.2f` times for LQDRF.
#
# ## Discretizing the reduced LQG controller (Eqs. 38-41)
#
# The reduced LQG controller of chapter 2 is the observer of Eq. (11) on the reduced model with
# the regulator of Eq. (12):
# $\dot{\hat x}_R = \tilde A_R \hat x_R + K_R y$, $u = -F_R \hat x_R$, with
#
# $$
# \tilde A_R = A_R - B_R F_R - K_R C_R . \tag{41}
# $$
#
# Integrating it over one step with $y$ held constant gives the blocks of Eq. (37):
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
# design is in the paper's time unit (cs, {glue:text}`cs:g` s);
# {meth}`ssclib.digital.pc1000.PC1000.from_lqg` steps it by $h = \Delta t$ / ({glue:text}`cs:g` s) and
# scales $F_{21}$ so that $y$ enters in in./s. The observer fills the first
# {glue:text}`n_obs:.0f` of the {glue:text}`n_slots:.0f` state slots.
#
# ### The truncated series
#
# The paper evaluated $e^{\tilde A_R \Delta t}$ with a Taylor series of $N$ =
# {glue:text}`n_terms:.0f` terms, $\sum_{k=0}^{N-1} (\tilde A_R \Delta t)^k / k!$
# ({func}`ssclib.digital.series.expm_series`). The figure compares it with {func}`scipy.linalg.expm`
# over a range of steps, for the controller matrix $\tilde A_R$ and for the state matrix of the
# full structure (which the exact zero-order-hold model of the structure needs), and beside it
# the series with scaling and squaring ({func}`ssclib.digital.series.expm_series_scaled`).

# %%
lqg = study.digital.lqg_controller()
At_s = lqg.controller.A / TIME_UNIT_CS  # controller matrix A~_R = A_R - B_R F_R - K_R C_R in 1/s (Eq. 41)
A_s = models.full.in_time_unit(1.0).A  # full structure, seconds
N = study.scenario.series_terms
err = {
    "controller A~_R (Eq. 41)": digital.series_error(At_s, np.logspace(-5, 0, 41), N),
    "full structure A (Eq. 3)": digital.series_error(A_s, np.logspace(-5, 0, 41), N),
}
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.5))
plots.plot_series_error(err, ax=ax1, marks={f"paper: {study.scenario.lqg_dt:g} s": study.scenario.lqg_dt})
ax1.set_title(f"{N}-term series for $e^{{A\\,dt}}$ against scipy.linalg.expm")
for dt in (study.scenario.lqg_dt, 10 * study.scenario.lqg_dt, 30 * study.scenario.lqg_dt):
    Adt = A_s * dt
    term, norms = np.eye(Adt.shape[0]), [1.0]
    for k in range(1, 40):
        term = term @ Adt / k
        norms.append(np.linalg.norm(term, 1))
    ax2.semilogy(range(40), norms, "o-", ms=3, label=f"structure, dt = {dt:g} s")
ax2.axvline(N - 1, color="k", ls=":", lw=0.8)
ax2.annotate(f"last of {N} terms", (N - 1, 1e-10), xytext=(4, 0), textcoords="offset points", fontsize=8)
ax2.set_xlabel("term k")
ax2.set_ylabel("1-norm of (A dt)^k / k!")
ax2.set_title("Terms of the series for the structure's A")
ax2.legend(fontsize=8)
plt.tight_layout()
plt.show()

# %%
# NBVAL_CHECK_OUTPUT
at_dt = {k: digital.series_error(A, [study.scenario.lqg_dt], N) for k, A in (("ctrl", At_s), ("plant", A_s))}
for k, e in err.items():
    bad = e.dt[e.plain > 1e-10].min()
    print(f"{k}: error of the plain series exceeds 1e-10 from ||A dt||_1 = {e.breakdown_norm(1e-10):.3g}"
          f" (dt = {bad:.2g} s); largest error of the scaled series "
          f"{'< 1e-12' if e.scaled.max() < 1e-12 else f'{e.scaled.max():.1e}'}")
    glue("break_dt_" + k.split()[0], float(bad), display=False)
c, s = at_dt["ctrl"], at_dt["plant"]
print(f"at {study.scenario.lqg_dt:g} s: controller ||A dt||_1 = {c.norm[0]:.2f}, spectral radius {c.radius[0]:.3f}, "
      f"error {'< 1e-13' if c.plain[0] < 1e-13 else f'{c.plain[0]:.0e}'}")
print(f"at {study.scenario.lqg_dt:g} s: structure  ||A dt||_1 = {s.norm[0]:.2f}, spectral radius {s.radius[0]:.2f}, "
      f"error {s.plain[0]:.0e}")
for k, v in {"ctrl_norm": c.norm[0], "ctrl_radius": c.radius[0], "plant_radius": s.radius[0],
             "plant_err": s.plain[0], "w_top": models.modes.omega[-1]}.items():
    glue(k, float(v), display=False)

# %% [markdown]
# At the paper's step the series is as good as the exponential can be for the controller:
# $\tilde A_R \Delta t$ has a spectral radius of {glue:text}`ctrl_radius:.3f` (its 1-norm,
# {glue:text}`ctrl_norm:.1f`, is inflated by the mixed units of the state), the terms fall from
# the first one on, and {glue:text}`n_terms:.0f` of them leave nothing but rounding. The plain
# series fails once the step grows: from about {glue:text}`break_dt_controller:.2g` s for the
# controller and already from {glue:text}`break_dt_full:.2g` s for the structure, whose highest
# mode ({glue:text}`w_top:.0f` rad/s) gives $\Delta t$ = {glue:text}`lqg_dt:g` s a spectral
# radius of {glue:text}`plant_radius:.1f`: its relative error there is
# {glue:text}`plant_err:.0e`. The right panel shows why. The terms $\|A\Delta t\|^k/k!$ first
# grow, up to $k \approx \|A\Delta t\|$, so a fixed number of terms stops before the tail is
# negligible; and for a stable matrix the large terms of alternating sign cancel to a small
# $e^{A \Delta t}$, leaving rounding errors of the size of the largest term. Scaling and
# squaring removes both: with $s$ chosen so that $\|A\Delta t / 2^s\| \le 1/2$, the series of
# the scaled matrix converges from the first term, and $s$ squarings restore
# $e^{A\Delta t} = (e^{A\Delta t/2^s})^{2^s}$. The paper's choice was safe for its controller;
# the same series could not have produced the zero-order-hold model of the structure used
# below, which is computed with {func}`scipy.linalg.expm`.
#
# ### The paper's check (Eq. 42)
#
# "This discretization process was checked by determining the roots of the discrete system at a
# sampling rate of 1000 samples/s in the z plane, transforming them to the s plane with the
# transformation $z = e^{s \Delta t}$ (42). The poles of the discrete system matched the poles of
# the continuous system to three significant digits or more." The {glue:text}`n_obs:.0f`
# eigenvalues of $F_{22}$, mapped by $s = \ln z / \Delta t$ ({func}`ssclib.digital.discretize.pole_check`),
# against the eigenvalues of $\tilde A_R$ (one row per complex pair):

# %%
# NBVAL_CHECK_OUTPUT
CAP = 10  # digits shown: beyond about 10 the agreement of two doubles is rounding noise
chk, chk_expm = study.digital.pole_check(), study.digital.pole_check(method="expm")
up = chk.continuous.imag >= 0
check_df = pd.DataFrame({
    "continuous RP (1/s)": chk.continuous.real[up], "continuous IP (rad/s)": chk.continuous.imag[up],
    "discrete RP (1/s)": chk.discrete_s.real[up], "discrete IP (rad/s)": chk.discrete_s.imag[up],
    "digits RP": np.minimum(np.floor(chk.digits_real[up]), CAP), "digits IP": np.minimum(np.floor(chk.digits_imag[up]), CAP),
})
print(check_df.round(3).to_string(index=False))
print(f"fewest agreeing significant digits: {min(chk.min_digits_parts, CAP):.0f} (series), "
      f"{min(chk_expm.min_digits_parts, CAP):.0f} (scipy expm); paper: {paper.value('discrete pole agreement')} or more")
for k, v in {"check_digits": np.floor(min(chk.min_digits_parts, CAP)), "digit_cap": CAP,
             "check_paper": paper.value("discrete pole agreement"), "check_rad": np.abs(chk.continuous).max(),
             "nyq_lqg": np.pi / study.scenario.lqg_dt}.items():
    glue(k, float(v), display=False)

# %% [markdown]
# The check is met with room to spare: {glue:text}`check_digits:.0f` significant digits in every
# real and imaginary part where the paper asks for {glue:text}`check_paper:.0f` (digits capped
# at {glue:text}`digit_cap:.0f` in the table). It is also a weak check. With
# $F_{22} = e^{\tilde A_R \Delta t}$ the map back is the exact inverse for any exact exponential,
# so the digits only measure the accuracy of the exponential; the check says nothing about what
# sampling does to the closed loop, which needs the structure in the loop. The controller poles
# reach {glue:text}`check_rad:.0f` 1/s, far inside the Nyquist frequency of
# {glue:text}`nyq_lqg:.0f` rad/s, so the logarithm's branch is not in question here.
#
# ## The sampled-data loop
#
# The signal chain of the paper's Fig. 4, with the numbers that set it:

# %%
# NBVAL_CHECK_OUTPUT
fc, f6 = study.scenario.sensor_filter_hz, models.modes.hz[study.scenario.n_modelled - 1]
F_RF = 1e4  # a radio frequency at which the sensor filter's attenuation is quoted, Hz
FC_SWEEP = np.array([20.0, 30.0, 50.0, 100.0, 200.0, 500.0])  # sensor filter corners studied below, Hz
chain = {"f6hz": f6, "fc_ratio": fc / f6, "lag6_fc": np.degrees(np.arctan(f6 / fc)),
         "att_rf": np.hypot(1.0, F_RF / fc), "f_rf_khz": F_RF / 1e3,
         "fc_lo": FC_SWEEP[0], "fc_hi": FC_SWEEP[-1]}
for k, v in chain.items():
    glue(k, float(v), display=False)
print(f"highest controlled mode (mode {study.scenario.n_modelled}): {f6:.1f} Hz; sensor filter corner {fc:g} Hz: "
      f"lag {chain['lag6_fc']:.0f} degrees there, attenuation x{chain['att_rf']:.0f} at {F_RF:g} Hz")
print(f"delay {steps} dt = {np.floor(steps):.0f} whole step + {steps - np.floor(steps):.2f} dt; "
      f"with the hold's {ssclib.study.digital.HOLD_LAG_STEPS} dt: {steps + ssclib.study.digital.HOLD_LAG_STEPS:.2f} dt in all")

# %% [markdown]
# {func}`ssclib.digital.sampled.sampled_closed_loop` builds the exact discrete model of the loop:
#
# * the full {glue:text}`n_dof:.0f`-DOF structure (inherent damping in modes
#   1-{glue:text}`n_ctrl:.0f` only, as in the paper's analysis), with the colocated velocity
#   sensors and force actuators at grid points {glue:text}`pair_points`;
# * a single-stage RC low-pass filter on each sensor signal before sampling, corner $f_c$;
# * the PC-1000 (Eq. 37) at the sampling period $\Delta t$;
# * the delay of {glue:text}`delay_steps:.2f` $\Delta t$ and the converter's zero-order hold;
# * a {glue:text}`fo:.0f` Hz single-stage RC smoothing filter on each control signal.
#
# Structure and filters form one continuous system driven by the held signal; it is discretized
# exactly ({func}`ssclib.digital.discretize.zoh_with_delay`): the {glue:text}`delay_whole:.0f` whole
# step of the delay becomes a register of one past output, the remaining
# {glue:text}`delay_rest:.2f` $\Delta t$ splits the hold integral. The closed-loop eigenvalues
# $z$ are assigned to the {glue:text}`n_dof:.0f` structural modes by their eigenvectors
# ({func}`ssclib.core.tracking.associate_roots`) and mapped to the s plane on the branch of
# $\ln z / \Delta t$ nearest each mode's continuous root; the real part $\ln|z|/\Delta t$ does
# not depend on the branch.
#
# **The delay.** The {glue:text}`delay_steps:.2f` $\Delta t$ is read as a pure transport delay
# from the sampling instant to the converter update; the zero-order hold then adds its own
# average lag of $\Delta t/2$, for a total equivalent lag of {glue:text}`lag_steps:.2f`
# $\Delta t$. The other reading, {glue:text}`delay_steps:.2f` $\Delta t$ as the total equivalent
# lag including the hold (a transport delay of {glue:text}`delay_alt:.2f` $\Delta t$), is shown
# as a sensitivity.
#
# **The sensor filter corner.** The paper names $f_c$ but gives no value. The filters had to pass
# the structural band (the highest controlled mode, mode {glue:text}`n_ctrl:.0f`, is at
# {glue:text}`f6hz:.1f` Hz) and cut the radio-frequency interference of the controller and its
# host computer. This chapter takes $f_c$ = {glue:text}`fc:.0f` Hz:
# {glue:text}`fc_ratio:.1f` times the highest controlled mode, a lag of
# {glue:text}`lag6_fc:.0f` degrees there, and an attenuation by a factor of
# {glue:text}`att_rf:.0f` at {glue:text}`f_rf_khz:.0f` kHz. The sensitivity to this choice is
# shown below for {glue:text}`fc_lo:.0f` to {glue:text}`fc_hi:.0f` Hz.
#
# {meth}`ssclib.study.digital.DigitalDesigns.loop` assembles this loop for each law and returns the root of
# every mode ({class}`ssclib.study.digital.DigitalRoots`).
#
# First the loop the paper's discretization describes, without delay and filters: the LQG
# controller at {glue:text}`lqg_dt:g` s closed around the zero-order-hold model of the
# structure, against the continuous reduced LQG of Table 4.

# %%
# NBVAL_CHECK_OUTPUT
ideal_lqg = study.digital.loop("LQG", delay_steps=0.0, sensor_fc_hz=None, output_fc_hz=None)
cont_lqg = study.digital.continuous_roots("LQG")
t4 = paper.table(4, wide=True)
n6 = study.scenario.n_modelled
df6 = pd.DataFrame({
    "mode": np.arange(1, n6 + 1),
    "paper RP": t4["LQG RP"].to_numpy(float)[:n6],
    "continuous RP": cont_lqg.real[:n6],
    "sampled RP": ideal_lqg.roots.real[:n6],
    "continuous IP": cont_lqg.imag[:n6],
    "sampled IP": ideal_lqg.roots.imag[:n6],
})
df6["vs continuous %"] = 100 * (df6["sampled RP"] / df6["continuous RP"] - 1)
df6["vs paper %"] = 100 * (df6["sampled RP"] / df6["paper RP"] - 1)
print(df6.round(2).to_string(index=False))
worst_c, worst_p = (float(np.abs(df6[c]).max()) for c in ("vs continuous %", "vs paper %"))
print(f"largest difference of the real parts, modes 1-{n6}: {worst_c:.1f} % (continuous model), "
      f"{worst_p:.1f} % (Table 4)")
glue("lqg6_c", worst_c, display=False)
glue("lqg6_p", worst_p, display=False)

# %% [markdown]
# The sampled loop keeps the {glue:text}`n_ctrl:.0f` controlled modes within
# {glue:text}`lqg6_c:.1f` % of the continuous design's real parts (and within {glue:text}`lqg6_p:.1f` % of the published
# Table 4). At these frequencies {glue:text}`lqg_dt:g` s is, as the paper says, close to
# continuous time.
#
# ## What the delay and the filters do
#
# The table ({meth}`ssclib.study.digital.DigitalDesigns.roots_table`) gives the real part of the root of every
# mode for the three laws (1/s): the continuous loop (Table 4's column of the paper beside it),
# the ideal sampled loop, the loop with the {glue:text}`delay_steps:.2f` $\Delta t$ delay, the
# alternative reading of {glue:text}`delay_alt:.2f` $\Delta t$, and each delay with the sensor
# filters ({glue:text}`fc:.0f` Hz) and the {glue:text}`fo:.0f` Hz output filters. The DRF laws
# run at {glue:text}`drf_rate:.0f` samples/s, LQG at {glue:text}`lqg_rate:.0f`. The paper's
# column belongs to the published gains; the project's LQDRF gain differs from it, so its
# continuous roots do too.

# %%
roots_df = study.digital.roots_table(drf_source=DRF_SOURCE)
cases = ["continuous"] + list(study.digital.cases)
wide = roots_df.pivot_table(index="mode", columns=["design", "case"], values="model")
for d in ssclib.study.DIGITAL_DESIGNS:
    t = wide[d][cases].copy()
    t.insert(0, "paper", roots_df.query("design == @d and case == 'continuous'").set_index("mode")["paper"])
    print(f"{d} (real parts, 1/s)")
    print(t.round(3).to_string())
    print()

# %%
# NBVAL_CHECK_OUTPUT
stab = roots_df.groupby(["design", "case"], sort=False)["stable loop"].first().unstack()[cases[1:]]
print(f"loop stable (all |z| < 1), modes {n6 + 1}-{models.structure.n} undamped as in the paper's analysis:")
print(stab.to_string())
unstable = {(d, c): tuple(int(m) for m in np.flatnonzero(wide[d][c].to_numpy() >= 0) + 1)
            for d in ssclib.study.DIGITAL_DESIGNS for c in cases}
for (d, c), u in unstable.items():
    glue(f"unst_{d}_{c.replace(' + ', '_').replace(' ', '').replace('.', '')}", ssclib.study.mode_numbers_text(u),
         display=False)
    if d == "LQG" and c != "continuous":
        print(f"{d:5s} {c:20s} unstable modes: {ssclib.study.mode_numbers_text(u)}")
for d in ssclib.study.DIGITAL_DESIGNS:
    change = np.abs(100 * (wide[d]["delay + filters"] / wide[d]["continuous"] - 1)).to_numpy()[:n6].max()
    glue(f"chg6_{d}", float(change), display=False)
    print(f"{d}: largest change of the real parts of modes 1-{n6} with delay and filters: {change:.0f} %")

# %% [markdown]
# The lag changes the decay rates of the controlled modes by at most
# {glue:text}`chg6_MFDRF:.0f` % (MFDRF), {glue:text}`chg6_LQDRF:.0f` % (LQDRF) and
# {glue:text}`chg6_LQG:.0f` % (LQG, whose heavily damped first mode is the most sensitive), and
# it costs the high modes their stability. For the DRF laws a simple rule explains which modes
# are lost. A lag $\varphi$ of the chain at a mode's frequency
# ({meth}`ssclib.study.digital.DigitalDesigns.phase_lag_deg`: delay, the hold's half step and the filters)
# turns the rate feedback's damping force into one scaled by about $\cos\varphi$ (plus a
# stiffness-like part), so the feedback removes energy from a mode where the lag is below 90
# degrees and feeds energy into it where the lag lies between 90 and 270 degrees
# ({meth}`ssclib.study.digital.DigitalDesigns.rate_feedback_destabilized`). The rule against the eigenvalues of the
# sampled loop, at {glue:text}`drf_rate:.0f` samples/s:

# %%
# NBVAL_CHECK_OUTPUT
dt_drf, omega = study.digital.dt("MFDRF"), models.modes.omega
corners = (study.scenario.sensor_filter_hz, study.scenario.output_filter_hz)
rule = {}
for c, (dsteps, fs, fo) in study.digital.cases.items():
    hit = study.digital.rate_feedback_destabilized(omega, dt_drf, dsteps, [f for f in (fs, fo) if f is not None])
    rule[c] = tuple(int(m) for m in np.flatnonzero(hit) + 1)
    print(f"{c:20s} lag rule: {ssclib.study.mode_numbers_text(rule[c]):8s} sampled loop: MFDRF "
          f"{ssclib.study.mode_numbers_text(unstable[('MFDRF', c)]):8s} LQDRF {ssclib.study.mode_numbers_text(unstable[('LQDRF', c)])}")
n_match = sum(all(rule[c] == unstable[(d, c)] for d in ssclib.study.DRF_DESIGNS) for c in rule)
m_d = min(unstable[("MFDRF", "delay")])  # lowest mode lost to the delay alone
lag_f = study.digital.phase_lag_deg(omega, dt_drf, corners_hz=corners)
beyond = np.flatnonzero(lag_f > 270) + 1  # past the destabilizing band again
lagnum = {"lag_ms": 1e3 * (steps + ssclib.study.digital.HOLD_LAG_STEPS) * dt_drf, "f90": study.digital.lag_crossing_hz(dt_drf, 90),
          "f90_filt": study.digital.lag_crossing_hz(dt_drf, 90, corners_hz=corners),
          "f270_filt": study.digital.lag_crossing_hz(dt_drf, 270, corners_hz=corners), "m_d": m_d,
          "w_md": omega[m_d - 1], "lag_md": study.digital.phase_lag_deg(omega[m_d - 1], dt_drf),
          "n_match": n_match, "n_cases": len(rule)}
for k, v in lagnum.items():
    glue(k, float(v), display=False)
glue("beyond_modes", ssclib.study.mode_numbers_text(beyond), display=False)
print(f"delay + hold: {lagnum['lag_ms']:.3f} ms, 90 degrees at {lagnum['f90']:.0f} Hz; with the filters 90 degrees "
      f"at {lagnum['f90_filt']:.0f} Hz, 270 at {lagnum['f270_filt']:.0f} Hz; lag at mode {m_d} (delay alone): "
      f"{lagnum['lag_md']:.0f} degrees; rule = sampled loop in {n_match} of {len(rule)} cases")
print(f"lag with filters (degrees), modes {n6 + 1}-{len(omega)}: {np.round(lag_f[n6:]).astype(int)}")

# %% [markdown]
# The {glue:text}`delay_steps:.2f` $\Delta t$ delay and the hold's half step together lag
# {glue:text}`lag_ms:.3f` ms. With the delay alone the lag passes 90 degrees at
# {glue:text}`f90:.0f` Hz, and modes {glue:text}`unst_MFDRF_delay` turn unstable under MFDRF
# (LQDRF: {glue:text}`unst_LQDRF_delay`); the lowest of them, mode {glue:text}`m_d:.0f`
# ({glue:text}`w_md:.0f` rad/s), sees a lag of {glue:text}`lag_md:.0f` degrees. The filters
# shift the band down: with the {glue:text}`fc:.0f` Hz sensor filters and the
# {glue:text}`fo:.0f` Hz smoothing filters the lag passes 90 degrees at
# {glue:text}`f90_filt:.0f` Hz and 270 degrees at {glue:text}`f270_filt:.0f` Hz, so modes
# {glue:text}`unst_MFDRF_delay_filters` turn unstable (LQDRF:
# {glue:text}`unst_LQDRF_delay_filters`), while modes {glue:text}`beyond_modes` lie beyond 270
# degrees, where the feedback damps again (weakly: the filters attenuate it). The rule names
# exactly the unstable modes of both DRF loops in {glue:text}`n_match:.0f` of the
# {glue:text}`n_cases:.0f` configurations. The guarantee of the DRF laws, "stable for any
# positive definite D", holds for the continuous loop; the digital loop keeps it only for the
# modes whose lag stays below 90 degrees.
#
# For LQG the picture differs. Its controller is tuned to the reduced model, and the unmodelled
# modes sat at the edge of stability already in the continuous analysis (unstable: modes
# {glue:text}`t4_unst_LQG` in the paper's Table 4, modes {glue:text}`unst_LQG_continuous` in
# this model). Sampling alone (the ideal loop, whose controller lags one step by construction)
# turns modes {glue:text}`lqg_by_sampling` unstable as well; the delay then destabilizes modes
# {glue:text}`lqg_by_delay`, which the continuous design damped.
#
# The structure in the laboratory was stable under all three laws. The uncontrolled modes had
# some inherent damping, which the analysis left out because it could not be measured. The
# smallest uniform damping ratio of modes {glue:text}`first_unmod:.0f`-{glue:text}`n_dof:.0f`
# that makes each digital loop stable
# ({meth}`ssclib.study.digital.DigitalDesigns.stabilizing_higher_mode_damping`, bisection on $\max|z| = 1$),
# and the modes that are the last to become stable as that damping grows:

# %%
# NBVAL_CHECK_OUTPUT
t4_unst = np.flatnonzero(t4["LQG RP"].to_numpy(float) > 0) + 1
glue("t4_unst_LQG", ssclib.study.mode_numbers_text(t4_unst), display=False)
by_sampling = sorted(set(unstable[("LQG", "ideal")]) - set(unstable[("LQG", "continuous")]))
by_delay = sorted(set(unstable[("LQG", "delay")]) & set(unstable[("LQG", "delay + filters")])
                  - set(unstable[("LQG", "ideal")]))
glue("lqg_by_sampling", ssclib.study.mode_numbers_text(by_sampling), display=False)
glue("lqg_by_delay", ssclib.study.mode_numbers_text(by_delay), display=False)
zeta_rows, last = [], {}
for d in ssclib.study.DIGITAL_DESIGNS:
    row = {"design": d, "continuous": study.lq.stabilizing_higher_mode_damping(d) if d == "LQG" else 0.0}
    for label, (dsteps, fs, fo) in study.digital.cases.items():
        row[label] = study.digital.stabilizing_higher_mode_damping(
            d, delay_steps=dsteps, sensor_fc_hz=fs, output_fc_hz=fo, drf_source=DRF_SOURCE, xtol=1e-7)
    zeta_rows.append(row)
    last[d] = study.digital.loop(d, higher_modes=0.98 * row["delay + filters"], drf_source=DRF_SOURCE).unstable_modes
zeta_df = pd.DataFrame(zeta_rows).set_index("design")
print(f"smallest damping ratio of modes {n6 + 1}-{models.structure.n} for a stable loop:")
print(zeta_df.map(lambda v: f"{v:.4f}").to_string())
print(f"Table 4 LQG unstable modes: {tuple(int(m) for m in t4_unst)}; by sampling: {by_sampling}; by the delay: {by_delay}")
print("unstable at 98 % of the delay + filters threshold:", last)
zeta_t3 = paper.value("higher-mode damping Table 3")
for d in ssclib.study.DIGITAL_DESIGNS:
    glue(f"zeta_{d}", float(zeta_df.loc[d, "delay + filters"]), display=False)
    glue(f"zeta85_{d}", float(zeta_df.loc[d, "delay 0.85 + filters"]), display=False)
    glue(f"last_{d}", ssclib.study.mode_numbers_text(last[d]), display=False)
drf_max = zeta_df.loc[list(ssclib.study.DRF_DESIGNS), "delay + filters"].max()
glue("re_last_LQG", float(max(wide["LQG"]["delay + filters"][m] for m in last["LQG"])), display=False)
for k, v in {"zeta_t3": zeta_t3, "zeta_ratio": zeta_df.loc["LQG", "delay + filters"] / drf_max,
             "zeta_LQG_pct": 100 * zeta_df.loc["LQG", "delay + filters"],
             "zeta_LQG_ideal": zeta_df.loc["LQG", "ideal"], "zeta_LQG_cont": zeta_df.loc["LQG", "continuous"],
             "zeta_drf_max": drf_max}.items():
    glue(k, float(v), display=False)

# %% [markdown]
# With the delay and the filters, MFDRF needs a damping ratio of {glue:text}`zeta_MFDRF:.4f` in
# the higher modes and LQDRF {glue:text}`zeta_LQDRF:.4f`, against the paper's "low estimate" of
# {glue:text}`zeta_t3:.3f` (Table 3): a structure damped about as well as that keeps the DRF
# loops stable, as observed. The LQG loop needs
# {glue:text}`zeta_LQG:.4f`, {glue:text}`zeta_ratio:.0f` times more than the DRF laws; the last
# mode it has to stabilize is mode {glue:text}`last_LQG`, whose real part the delay and the
# filters raise to {glue:text}`re_last_LQG:.2f` 1/s. That the LQG experiment stayed stable says the real structure's higher
# modes were damped by about {glue:text}`zeta_LQG_pct:.1f` % or more; the paper's analysis, which
# ignored the delay and the filters, would have predicted that much less was needed
# ({glue:text}`zeta_LQG_cont:.4f` for the continuous loop, {glue:text}`zeta_LQG_ideal:.4f` for
# the ideal sampled one). Under the other reading of the delay ({glue:text}`delay_alt:.2f`
# $\Delta t$ of transport) the numbers are somewhat smaller, {glue:text}`zeta85_MFDRF:.4f`,
# {glue:text}`zeta85_LQDRF:.4f` and {glue:text}`zeta85_LQG:.4f`, and nearly the same modes turn
# unstable (MFDRF: {glue:text}`unst_MFDRF_delay085_filters`, LQG:
# {glue:text}`unst_LQG_delay085_filters`): the filters matter more than the last half step
# of delay.
#
# How much of this depends on the DRF gain? The same loop with the published gains of Table 1:

# %%
# NBVAL_CHECK_OUTPUT
cmp_rows = []
for d in ssclib.study.DRF_DESIGNS:
    for src in ("model", "paper"):
        r, c = study.digital.loop(d, drf_source=src), study.digital.continuous_roots(d, src)
        cmp_rows.append({"design": d, "D": src, "unstable (delay + filters)": ssclib.study.mode_numbers_text(r.unstable_modes),
                         f"change modes 1-{n6} (%)": np.abs(100 * (r.roots.real[:n6] / c.real[:n6] - 1)).max(),
                         "damping needed": study.digital.stabilizing_higher_mode_damping(d, drf_source=src, xtol=1e-7)})
cmp_df = pd.DataFrame(cmp_rows).set_index(["design", "D"])
print(cmp_df.to_string(formatters={f"change modes 1-{n6} (%)": "{:.0f}".format, "damping needed": "{:.4f}".format}))
for (d, src), row in cmp_df.iterrows():
    glue(f"cmp_unst_{d}_{src}", row["unstable (delay + filters)"], display=False)
    glue(f"cmp_need_{d}_{src}", float(row["damping needed"]), display=False)
    glue(f"cmp_chg_{d}_{src}", float(row[f"change modes 1-{n6} (%)"]), display=False)

# %% [markdown]
# With the published gains the rate-feedback loops lose modes
# {glue:text}`cmp_unst_MFDRF_paper` (MFDRF) and {glue:text}`cmp_unst_LQDRF_paper` (LQDRF) and
# need a higher-mode damping of {glue:text}`cmp_need_MFDRF_paper:.4f` and
# {glue:text}`cmp_need_LQDRF_paper:.4f`: which modes are lost is set by the chain's lag, not by
# the gain. The gain sets how far they are pushed: the larger published LQDRF gain needs more
# damping in the higher modes, and its controlled modes change by up to
# {glue:text}`cmp_chg_LQDRF_paper:.0f` % instead of {glue:text}`cmp_chg_LQDRF_model:.0f` %.
#
# The root migration, for each law, from the continuous loop through the ideal sampled loop and
# the delay to delay and filters (roots of all {glue:text}`n_dof:.0f` modes; the real axis is
# logarithmic beyond $\pm${glue:text}`linthresh_drf:g` 1/s for the DRF laws and
# $\pm${glue:text}`linthresh_lqg:g` 1/s for LQG, whose unmodelled modes stay close to the
# imaginary axis; shaded: unstable):

# %%
LINTHRESH = {"MFDRF": 0.1, "LQDRF": 0.1, "LQG": 0.01}  # 1/s: linear part of the real axis
glue("linthresh_drf", LINTHRESH["MFDRF"], display=False)
glue("linthresh_lqg", LINTHRESH["LQG"], display=False)
fig, axes = plt.subplots(1, 3, figsize=(16, 5.5), sharey=True)
for ax, d in zip(axes, ssclib.study.DIGITAL_DESIGNS):
    rr = roots_df.query("design == @d")
    stages = {c: (rr.query("case == @c")["model"] + 1j * rr.query("case == @c")["imag"]).to_numpy()
              for c in ("continuous", "ideal", "delay", "delay + filters")}
    plots.plot_root_migration(stages, ax=ax, title=f"{d} at {1 / study.digital.dt(d):.0f} samples/s",
                              nyquist=np.pi / study.digital.dt(d), linthresh=LINTHRESH[d])
    ax.axvspan(0, ax.get_xlim()[1], color="tab:red", alpha=0.06, lw=0)
axes[0].set_ylim(0.8 * np.abs(roots_df["imag"]).min(), 1.3 * np.pi / study.digital.dt("MFDRF"))
fig.suptitle(f"Roots of the {models.structure.n} modes of the digital loops ({DRF_SOURCE} DRF gains)")
plt.tight_layout()
plt.show()

# %% [markdown]
# ## The sensor filter corner
#
# The real parts of modes 1-{glue:text}`n_ctrl:.0f` and the damping the higher modes need for
# stability, against the sensor filter corner (with the {glue:text}`delay_steps:.2f` $\Delta t$
# delay and the {glue:text}`fo:.0f` Hz output filters; dashed: the corner chosen above):

# %%
sens = study.digital.sensor_filter_sensitivity(FC_SWEEP, drf_source=DRF_SOURCE)
need = pd.DataFrame({d: [study.digital.stabilizing_higher_mode_damping(d, sensor_fc_hz=f, drf_source=DRF_SOURCE,
                                                                         xtol=1e-6) for f in FC_SWEEP]
                     for d in ssclib.study.DIGITAL_DESIGNS}, index=pd.Index(FC_SWEEP, name="fc (Hz)"))
fig, axes = plt.subplots(2, 2, figsize=(12, 8.5))
axes = axes.ravel()
for ax in axes:
    ax.set_xscale("log")
    ax.set_xticks(FC_SWEEP)
    ax.set_xticklabels([f"{f:g}" for f in FC_SWEEP])
    ax.xaxis.set_minor_formatter(plt.NullFormatter())
    ax.axvline(study.scenario.sensor_filter_hz, color="k", lw=0.8, ls="--")
    ax.set_xlabel("sensor filter corner f_c (Hz)")
for ax, d in zip(axes, ssclib.study.DIGITAL_DESIGNS):
    cont = study.digital.continuous_roots(d, DRF_SOURCE)
    for mode in range(1, n6 + 1):
        s = sens.query("design == @d and mode == @mode")
        line, = ax.plot(s["fc"], s["real"], "o-", ms=3, label=f"mode {mode}")
        ax.axhline(cont[mode - 1].real, color=line.get_color(), ls=":", lw=0.8)
    ax.set_ylabel("real part (1/s)")
    ax.set_title(f"{d}: modes 1-{n6} (dotted: continuous)")
axes[0].legend(fontsize=7)
for d in ssclib.study.DIGITAL_DESIGNS:
    axes[3].plot(need.index, need[d], "o-", ms=3, label=d)
axes[3].set_yscale("log")
axes[3].axhline(zeta_t3, color="k", ls=":", lw=0.8, label=f"Table 3's {zeta_t3:g}")
axes[3].set_ylabel(f"damping ratio of modes {n6 + 1}-{models.structure.n}")
axes[3].set_title("Higher-mode damping needed for stability")
axes[3].legend(fontsize=7)
plt.tight_layout()
plt.show()

# %%
# NBVAL_CHECK_OUTPUT
LOSS_MARK = 100 / 3  # %: "a third of its decay rate"
lo, fcv = FC_SWEEP[0], study.scenario.sensor_filter_hz
sens_w = sens.pivot_table(index="mode", columns=["design", "fc"], values="real")
fc_up = {}
for d in ssclib.study.DIGITAL_DESIGNS:
    cont = study.digital.continuous_roots(d, DRF_SOURCE).real[:n6]
    r_lo, r_fc = sens_w[d][lo].to_numpy()[:n6], sens_w[d][fcv].to_numpy()[:n6]
    loss_lo, loss_fc = 100 * (1 - r_lo / cont), 100 * (1 - r_fc / cont)
    print(f"{d:5s} loss of decay rate (%) at f_c = {lo:g} Hz: {np.round(loss_lo).astype(int)}, "
          f"at {fcv:g} Hz: {np.round(loss_fc).astype(int)}")
    glue(f"loss6_lo_{d}", float(loss_lo[-1]), display=False)
    glue(f"loss6_fc_{d}", float(loss_fc[-1]), display=False)
    glue(f"loss_modes_{d}", ssclib.study.mode_numbers_text(np.flatnonzero(loss_lo > LOSS_MARK) + 1), display=False)
    fc_up[d] = 100 * np.abs(sens_w[d][FC_SWEEP[-1]].to_numpy()[:n6] / r_fc - 1).max()  # fc -> highest corner
glue("fc_up_DRF", float(max(fc_up[d] for d in ssclib.study.DRF_DESIGNS)), display=False)
glue("fc_up_LQG", float(fc_up["LQG"]), display=False)
print(f"largest change of the real parts of modes 1-{n6} from f_c = {fcv:g} to {FC_SWEEP[-1]:g} Hz (%): "
      + ", ".join(f"{d} {v:.0f}" for d, v in fc_up.items()))
print("higher-mode damping needed for stability against f_c:")
print(need.map(lambda v: f"{v:.4f}").to_string())
f90_lo = study.digital.lag_crossing_hz(dt_drf, 90, corners_hz=(lo, study.scenario.output_filter_hz))
k90 = int(np.searchsorted(omega, 2 * np.pi * f90_lo))  # modes 1..k90 lie below the 90-degree frequency
print(f"f_c = {lo:g} Hz: the DRF lag reaches 90 degrees at {f90_lo:.0f} Hz, between modes {k90} and {k90 + 1}")
for k, v in {"lag6_lo": np.degrees(np.arctan(f6 / lo)), "f90_lo": f90_lo, "k90": k90, "k90p": k90 + 1,
             "need_lo_LQG": need.loc[lo, "LQG"], "need_fc_LQG": need.loc[fcv, "LQG"],
             "need_hi_MFDRF": need.loc[FC_SWEEP[-1], "MFDRF"], "need_hi_LQG": need.loc[FC_SWEEP[-1], "LQG"],
             "need_fc_MFDRF": need.loc[fcv, "MFDRF"], "need_max_DRF": need[list(ssclib.study.DRF_DESIGNS)].max().max(),
             "need_min_LQG": need["LQG"].min()}.items():
    glue(k, float(v), display=False)

# %% [markdown]
# A corner too close to the structural band costs the controlled modes their damping: at
# $f_c$ = {glue:text}`fc_lo:.0f` Hz the sixth mode ({glue:text}`f6hz:.1f` Hz) sees a lag of
# {glue:text}`lag6_lo:.0f` degrees in the sensor filter alone and loses
# {glue:text}`loss6_lo_MFDRF:.0f` % of its decay rate under MFDRF,
# {glue:text}`loss6_lo_LQDRF:.0f` % under LQDRF and {glue:text}`loss6_lo_LQG:.0f` % under LQG;
# under MFDRF modes {glue:text}`loss_modes_MFDRF` lose more than a third of theirs. It does not
# buy much for the higher modes: the filter's attenuation lowers the feedback there, so the
# damping they need for stability drops (LQG: {glue:text}`need_lo_LQG:.4f` at
# {glue:text}`fc_lo:.0f` Hz against {glue:text}`need_fc_LQG:.4f` at {glue:text}`fc:.0f` Hz),
# but they still need it, and the lag of the DRF loop now reaches 90 degrees at
# {glue:text}`f90_lo:.0f` Hz, between modes {glue:text}`k90:.0f` and {glue:text}`k90p:.0f`.
# At {glue:text}`fc:.0f` Hz the sixth mode decays {glue:text}`loss6_fc_MFDRF:.0f` % slower than
# in the continuous design under MFDRF and {glue:text}`loss6_fc_LQG:.0f` % under LQG. Raising
# the corner to {glue:text}`fc_hi:.0f` Hz changes the real parts of the controlled modes by at
# most {glue:text}`fc_up_DRF:.0f` % under the DRF laws and {glue:text}`fc_up_LQG:.0f` % under
# LQG, and the damping the higher modes need a little (MFDRF {glue:text}`need_hi_MFDRF:.4f`
# against {glue:text}`need_fc_MFDRF:.4f`, LQG {glue:text}`need_hi_LQG:.4f` against
# {glue:text}`need_fc_LQG:.4f`), while it lets more of the interference through: the trade the
# laboratory had to make. At every corner from {glue:text}`fc_lo:.0f` to
# {glue:text}`fc_hi:.0f` Hz the DRF laws need a higher-mode damping of at most
# {glue:text}`need_max_DRF:.4f` and LQG at least {glue:text}`need_min_LQG:.4f`, so the
# comparison of the laws does not depend on the choice of $f_c$.
#
# ## The sampling rate and the modes above the Nyquist frequency
#
# With the delay scaled to {glue:text}`delay_steps:.2f` sampling periods at every rate and the
# filters in place, the real parts of the controlled modes against the rate (the LQG controller
# rediscretized at each rate by Eqs. 38-41):

# %%
# NBVAL_CHECK_OUTPUT
rates = np.array([250.0, 500.0, 1000.0, 2000.0])
sweep = study.digital.sampling_rate_sweep(rates, drf_source=DRF_SOURCE)
tab = sweep.query("mode <= @n6").pivot_table(index="mode", columns=["design", "rate"], values="real")
print(f"real parts of modes 1-{n6} (1/s) with delay and filters:")
print(tab.round(2).to_string())
print("modes above the Nyquist frequency:")
for r in rates:
    al = sweep.query("rate == @r and design == 'LQG' and aliased")["mode"].tolist()
    print(f"  {r:6.0f} samples/s (Nyquist {np.pi * r:6.0f} rad/s): {al if al else 'none'}")
r0 = rates[0]
rate_chg = {d: 100 * np.abs(tab[(d, rates[-2])] / tab[(d, rates[-1])] - 1).max() for d in ssclib.study.DIGITAL_DESIGNS}
print(f"largest change of modes 1-{n6} between {rates[-2]:.0f} and {rates[-1]:.0f} samples/s (%): "
      + ", ".join(f"{d} {v:.0f}" for d, v in rate_chg.items()))
glue("rate_chg_DRF", float(max(rate_chg[d] for d in ssclib.study.DRF_DESIGNS)), display=False)
glue("rate_chg_LQG", float(rate_chg["LQG"]), display=False)
for d in ssclib.study.DIGITAL_DESIGNS:
    glue(f"re6_lo_{d}", float(tab.loc[n6, (d, r0)]), display=False)
    glue(f"re6_cont_{d}", float(study.digital.continuous_roots(d, DRF_SOURCE).real[n6 - 1]), display=False)
lqg_rate = 1 / study.scenario.lqg_dt
al_lqg = sweep.query("rate == @lqg_rate and design == 'LQG' and aliased")["mode"].to_numpy()
t4ip = t4["open loop IP"].to_numpy(float)
for k, v in {"rate_lo": r0, "rate_2": rates[-2], "rate_1": rates[-1], "delay_lo_ms": 1e3 * steps / r0,
             "hold_lo_ms": 1e3 * ssclib.study.digital.HOLD_LAG_STEPS / r0, "nyq_drf": np.pi * study.scenario.drf_rate_hz,
             "rate_ratio": study.scenario.drf_rate_hz * study.scenario.lqg_dt}.items():
    glue(k, float(v), display=False)
glue("alias_modes", ssclib.study.mode_numbers_text(al_lqg), display=False)
glue("alias_w", " and ".join(f"{w:.0f}" for w in models.modes.omega[al_lqg - 1]), display=False)
glue("alias_w_paper", " and ".join(f"{w:.0f}" for w in t4ip[al_lqg - 1]), display=False)

# %% [markdown]
# Between {glue:text}`rate_2:.0f` and {glue:text}`rate_1:.0f` samples/s the real parts of the
# controlled modes differ by at most {glue:text}`rate_chg_DRF:.0f` % under the DRF laws and
# {glue:text}`rate_chg_LQG:.0f` % under LQG. At {glue:text}`rate_lo:.0f` samples/s the delay of {glue:text}`delay_lo_ms:.1f` ms
# (plus {glue:text}`hold_lo_ms:.0f` ms of hold) destroys most of the sixth mode's damping: its
# real part is {glue:text}`re6_lo_MFDRF:.2f` 1/s under MFDRF (continuous
# {glue:text}`re6_cont_MFDRF:.2f`), {glue:text}`re6_lo_LQDRF:.2f` under LQDRF
# ({glue:text}`re6_cont_LQDRF:.2f`) and {glue:text}`re6_lo_LQG:.2f` under LQG
# ({glue:text}`re6_cont_LQG:.2f`), where the mode is no longer damped at all.
#
# At the LQG's {glue:text}`lqg_rate:.0f` samples/s the Nyquist frequency is
# {glue:text}`nyq_lqg:.0f` rad/s. Modes {glue:text}`alias_modes` ({glue:text}`alias_w` rad/s in
# the model, {glue:text}`alias_w_paper` in the paper) lie above it; at
# {glue:text}`drf_rate:.0f` samples/s ({glue:text}`nyq_drf:.0f` rad/s) none does. A mode above
# the Nyquist frequency still exists in the sampled loop, but the controller sees it folded to
# $2\pi/\Delta t - \omega$. The top modes under LQG at its rate, and under MFDRF if it were run
# at the same rate (both with the delay and the filters):

# %%
# NBVAL_CHECK_OUTPUT
top = slice(len(omega) - 3, len(omega))
dl = study.digital.loop("LQG")
dl_mf = study.digital.loop("MFDRF", dt=study.scenario.lqg_dt, drf_source=DRF_SOURCE)
al = pd.DataFrame({
    "mode": np.arange(top.start + 1, top.stop + 1),
    "open loop (rad/s)": omega[top],
    "apparent to the controller (rad/s)": np.abs(dl.apparent.imag[top]),
    "aliased": dl.aliased[top],
    "LQG RP continuous": cont_lqg.real[top],
    "LQG RP sampled": dl.roots.real[top],
    "MFDRF RP continuous": study.digital.continuous_roots("MFDRF", DRF_SOURCE).real[top],
    f"MFDRF RP at {1 / study.scenario.lqg_dt:.0f}/s": dl_mf.roots.real[top],
})
print(al.round(3).to_string(index=False))
lag_top = study.digital.phase_lag_deg(omega[top], study.scenario.lqg_dt, corners_hz=corners) % 360
rule_1000 = np.flatnonzero(study.digital.rate_feedback_destabilized(omega, study.scenario.lqg_dt, corners_hz=corners)) + 1
print(f"MFDRF at {1 / study.scenario.lqg_dt:.0f} samples/s: lag of modes {top.start + 1}-{top.stop} after whole turns "
      f"{np.round(lag_top).astype(int)} degrees; lag rule: modes {ssclib.study.mode_numbers_text(rule_1000)}, "
      f"sampled loop: modes {ssclib.study.mode_numbers_text(dl_mf.unstable_modes)}")
for k, v in {"lqg_top_re": np.abs(dl.roots.real[top]).max(), "w_fold_min": np.abs(dl.apparent.imag[top]).min(),
             "lag_top_min": lag_top.min(), "lag_top_max": lag_top.max()}.items():
    glue(k, float(v), display=False)
glue("mf_top_unst", ssclib.study.mode_numbers_text([m for m in dl_mf.unstable_modes if m > top.start]), display=False)
glue("mf1000_unst", ssclib.study.mode_numbers_text(dl_mf.unstable_modes), display=False)

# %% [markdown]
# For LQG nothing of consequence happens there: its controller rolls off long before the folded
# frequencies (the lowest is {glue:text}`w_fold_min:.0f` rad/s), and the top modes, like their
# continuous counterparts, sit within {glue:text}`lqg_top_re:.3f` 1/s of the imaginary axis. A
# DRF law run at {glue:text}`lqg_rate:.0f` samples/s would see the lag of the delay and the hold
# {glue:text}`rate_ratio:.0f` times as large at every frequency; at the top modes the total
# lag is {glue:text}`lag_top_min:.0f` to {glue:text}`lag_top_max:.0f` degrees after whole
# turns, inside the destabilizing band, and
# modes {glue:text}`mf_top_unst` turn slightly unstable (the last column; in all, modes
# {glue:text}`mf1000_unst`, as the lag rule predicts). At the {glue:text}`drf_rate:.0f`
# samples/s the paper used for the DRF laws no mode folds. Aliasing matters less here than the
# lag: the modes above the Nyquist frequency are left nearly alone, while the modes whose lag
# lies between 90 and 270 degrees (at {glue:text}`drf_rate:.0f` samples/s those between
# {glue:text}`f90_filt:.0f` and {glue:text}`f270_filt:.0f` Hz) are the ones the digital
# implementation destabilizes.
#
# ## The controller files
#
# `python -m ssclib reproduce` writes the three coefficient matrices as `pc1000_MFDRF.csv`,
# `pc1000_LQDRF.csv` and `pc1000_LQG.csv` ({glue:text}`n_matrix:.0f` x
# {glue:text}`n_matrix:.0f`, no header; rows $[u_k; \hat x_{k+1}]$, columns $[y_k; \hat x_k]$;
# $y$ in in./s, $u$ in lb; the DRF laws with the project's gains, LQG at {glue:text}`lqg_dt:g` s
# by the {glue:text}`n_terms:.0f`-term series). A matrix read back from its file programs the
# same controller:

# %%
# NBVAL_CHECK_OUTPUT
with tempfile.TemporaryDirectory() as tmp:
    for d, pc in controllers.items():
        path = Path(tmp) / f"pc1000_{d}.csv"
        pc.to_csv(path)
        back = digital.PC1000.from_csv(path, pc.rate_hz)
        print(f"{path.name}: shape {back.matrix.shape}, identical: {np.array_equal(back.matrix, pc.matrix)}, "
              f"same as designs.pc1000_matrix: {np.array_equal(back.matrix, study.digital.matrix(d))}, "
              f"inputs/outputs/states used: {back.n_inputs}/{back.n_outputs}/{back.n_states}")

# %%
print(f"chapter computed in {time.time() - T_START:.1f} s")

# %% [markdown]
# ## Summary
#
# * The PC-1000 emulator holds the paper's three programs: $-D$ in $F_{11}$ for the DRF laws
#   (here the project's own gains), the discretized reduced LQG (Eqs. 38-41) in $F_{12}$,
#   $F_{21}$, $F_{22}$.
# * The paper's {glue:text}`n_terms:.0f`-term series is accurate for its controller at
#   {glue:text}`lqg_dt:g` s; the plain series fails for larger steps or stiffer matrices (the
#   structure itself), and scaling and squaring fixes it. The pole check of Eq. (42) is met to
#   {glue:text}`check_digits:.0f` digits, but it tests only the exponential.
# * Closed around the exact zero-order-hold model of the structure, the discretized LQG keeps
#   modes 1-{glue:text}`n_ctrl:.0f` within {glue:text}`lqg6_c:.1f` % of the continuous design.
# * The {glue:text}`delay_steps:.2f` $\Delta t$ delay and the filters, which the paper's
#   analysis left out, change the decay rates of the controlled modes by up to
#   {glue:text}`chg6_LQG:.0f` % (LQG), {glue:text}`chg6_MFDRF:.0f` % (MFDRF) and
#   {glue:text}`chg6_LQDRF:.0f` % (LQDRF), remove the DRF
#   laws' stability guarantee for the modes between {glue:text}`f90_filt:.0f` and
#   {glue:text}`f270_filt:.0f` Hz (a lag of 90 to 270 degrees) and push LQG's modes
#   {glue:text}`lqg_by_delay` unstable. The structure's own damping decides: the DRF laws need a
#   damping ratio of at most {glue:text}`zeta_drf_max:.4f` in the higher modes (Table 3's low
#   estimate: {glue:text}`zeta_t3:.3f`), LQG about {glue:text}`zeta_LQG_pct:.1f` %.
# * A sensor filter corner near the structural band ({glue:text}`fc_lo:.0f` Hz) costs the
#   controlled modes much of their damping; {glue:text}`fc:.0f` Hz is a reasonable compromise.
# * At {glue:text}`lqg_rate:.0f` samples/s modes {glue:text}`alias_modes` alias; they stay
#   nearly undisturbed.

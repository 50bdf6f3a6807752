# %% [markdown]
# # The experiment, repeated in a virtual laboratory
#
# The paper tested its three laws on the real structure (Sections IV and V): it measured
# displacement frequency response functions (DFRFs, in./lb) with random excitation for the open
# loop, MFDRF, LQDRF and the reduced LQG, found them in agreement with theory (Fig. 5), and saw
# none of the spillover instabilities its analysis predicted for LQG, which it put down to the
# inherent damping of the higher modes that its model left out.
#
# The structure is not at hand, so this chapter builds a stand-in: a time-domain simulation of
# the full structure under the emulated PC-1000 with the hardware's signal chain. It measures
# DFRFs on it the paper's way and the better way, and then asks the spillover question of the
# virtual lab.

# %%
import time

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from ssclib.notebook import glue, mode_numbers_text

import ssclib
from ssclib import plots
from ssclib.experiment import samples_for_resolution
from ssclib.model import paper
from ssclib.study import Study

study = Study()

pd.set_option("display.precision", 4)
print(f"ssclib {ssclib.__version__}")


# %%
def listing(items):
    """'4, 6 and 8' from ('4', '6', '8')."""
    items = [str(x) for x in items]
    return ", ".join(items[:-1]) + " and " + items[-1] if len(items) > 1 else items[0]


n_dof, n_R = int(paper.value("n")), study.scenario.n_modelled
facts = {
    "probes_gp": listing(p[1:] for p in study.scenario.vlab_probes), "exc_gp": study.scenario.vlab_excitation[1:],
    "pairs_gp": listing(p[1:] for p in ssclib.model.lab.PAIRS), "df": study.scenario.vlab_resolution_hz,
    "n_dof": n_dof, "lo_modes": f"1-{n_R}", "hi_modes": f"{n_R + 1}-{n_dof}",
    "amp": float(paper.value("sensor amplifier gain")), "fs_drf": study.scenario.drf_rate_hz,
    "fs_lqg": 1.0 / study.scenario.lqg_dt, "delay": study.scenario.pc1000_delay_steps, "hold": ssclib.study.digital.HOLD_LAG_STEPS,
    "f_out": study.scenario.output_filter_hz, "zeta_paper": float(paper.value("higher-mode damping Table 3")),
    "spill_modes": listing(paper.value("LQG spillover modes")),
}
for k, v in facts.items():
    glue(k, v, display=False)
print(facts)

# %% [markdown]
# ## The paper's measurement
#
# DFRFs were measured at grid points {glue:text}`probes_gp` with random excitation added to the
# command of the actuator at grid point {glue:text}`exc_gp`. One excitation period gave a
# frequency resolution of {glue:text}`df:.4f` Hz; the FFT of each response was divided by the FFT
# of the excitation, with no window and no averaging.
#
# ## The virtual laboratory
#
# {func}`ssclib.experiment.vlab.virtual_lab` closes the loop of a continuous structure, the signal
# chain and a digital controller, exactly in discrete time ({func}`ssclib.digital.sampled.sampled_closed_loop`),
# and `study.vlab.lab` applies it to the lab:
#
# * the {glue:text}`n_dof:d`-DOF structure with the measured damping of modes
#   {glue:text}`lo_modes` (Table 4) and a damping ratio of modes {glue:text}`hi_modes` that the
#   paper did not know: here {glue:text}`zeta_hi:.3f`, a choice discussed in the last section;
# * velocity sensors at grid points {glue:text}`pairs_gp`, each with the amplifier of gain
#   {glue:text}`amp:.0f` and a single RC low-pass with corner {glue:text}`fc_sensor:.0f` Hz (the
#   paper does not give $f_c$; chapter 4 chose it);
# * the PC-1000 of Eq. (37) with the law's coefficient matrix, at {glue:text}`fs_drf:.0f`
#   samples/s for the DRF laws and the open loop, {glue:text}`fs_lqg:.0f` samples/s for LQG; its
#   output is delayed by {glue:text}`delay:.2f` sampling periods (a transport delay; the
#   converter's zero-order hold adds its own {glue:text}`hold:.1f` period), smoothed by the
#   {glue:text}`f_out:.0f` Hz RC filters and passed to the current amplifiers;
# * the excitation, added to the command of the actuator at grid point {glue:text}`exc_gp`
#   after the converter (it does not pass through the controller's delay), and proximity probes
#   at grid points {glue:text}`probes_gp` reading the displacements at the sampling rate with
#   white noise of {glue:text}`probe_noise_mil:.1f` mil rms.
#
# The chain is calibrated: the PC-1000's matrix works in in./s and lb, so the sensor coil and
# converter scaling undo the amplifier's factor of {glue:text}`amp:.0f` and one pound of command
# gives one pound of force. The gains stay explicit fields of
# {class}`ssclib.experiment.vlab.SignalChain`, whose product is the loop gain; a mis-calibrated lab is
# one field away.

# %%
chain = study.vlab.chain()
glue("zeta_hi", study.scenario.vlab_higher_mode_damping)
glue("fc_sensor", chain.sensor_filter_hz)
glue("probe_noise_mil", study.scenario.vlab_probe_noise_rms * 1e3)
glue("exc_rms", study.scenario.vlab_excitation_rms)
labs = {d: study.vlab.lab(d) for d in ssclib.study.VLAB_DESIGNS}
pd.DataFrame(
    {
        "samples/s": [lab.fs for lab in labs.values()],
        "loop states": [lab.Phi.shape[0] for lab in labs.values()],
        "spectral radius": [round(lab.spectral_radius(), 6) for lab in labs.values()],
    },
    index=list(labs),
)

# %% [markdown]
# The DRF gains are this project's designs of chapter 3 ({meth}`ssclib.study.drf.DRFDesigns.design`;
# `study.scenario.vlab_drf_source` is `'model'`; `'paper'` would run the published Table 1 gains).
# They are close to the published ones, and the last column shows what the difference does to
# the four features of Fig. 5 (theory, MFDRF, grid point 6, in per cent).

# %%
# NBVAL_CHECK_OUTPUT
print(f"DRF gains: {study.scenario.vlab_drf_source!r}")
for d in ssclib.study.DRF_DESIGNS:
    D = study.drf.gain(d, study.scenario.vlab_drf_source)
    print(f"{d} D (lb-s/in.), rows/columns at grid points {facts['pairs_gp']}:\n{np.round(D, 4) + 0.0}")
gain_effect = pd.DataFrame({s: study.vlab.fig5_table(s)["model"] for s in ("model", "paper")})
gain_effect.index = study.vlab.fig5_table()["feature"] + ", " + study.vlab.fig5_table()["quantity"]
gain_effect["model vs paper gains %"] = 100 * (gain_effect["model"] / gain_effect["paper"] - 1)
print(gain_effect.round(4).to_string())

# %% [markdown]
# ## Theory
#
# The theoretical DFRF is that of the continuous full-order closed loop, from the excitation
# force at grid point {glue:text}`exc_gp` to the displacements
# (`ssclib.study.vlab.VirtualLabStudy.dfrf_theory`, {func}`ssclib.experiment.frf.frf_theory`): the plant for the
# open loop, $A - BDC$ for the DRF laws (Eq. 31), and $A_E$ of Eq. (21) for the reduced LQG on the
# full structure,
#
# $$
# H(j\omega) = C_d\,(j\omega I - A_{cl})^{-1} b_9 .
# $$
#
# The theory uses the same higher-mode damping as the virtual lab. Without it (the paper's
# analysis) the LQG loop is unstable and has no frequency response to speak of; for the DRF
# laws it hardly matters in the band of Fig. 5 (MFDRF, grid point 6):

# %%
# NBVAL_CHECK_OUTPUT
f_fine = np.arange(*study.scenario.vlab_band_hz, study.scenario.vlab_feature_step_hz)
H0 = study.vlab.dfrf_theory("MFDRF", f_fine, higher_modes=0.0)[:, 1]
Hz = study.vlab.dfrf_theory("MFDRF", f_fine)[:, 1]
t0 = study.vlab.dfrf_features(f_fine, H0).set_index("feature")
tz = study.vlab.dfrf_features(f_fine, Hz).set_index("feature")
damping_effect = pd.DataFrame({"f (Hz), zeta_hi = 0": t0["frequency"].round(3),
                               "|H|, zeta_hi = 0": t0["magnitude"].round(4),
                               "|H|, virtual lab damping": tz["magnitude"].round(4),
                               "change %": (100 * (tz["magnitude"] / t0["magnitude"] - 1)).round(2) + 0.0})
print(damping_effect.to_string())
glue("max_damping_effect", damping_effect["change %"].abs().max())

# %% [markdown]
# The higher-mode damping changes the MFDRF features by at most
# {glue:text}`max_damping_effect:.2f` %.
#
# ## Measuring the DFRFs the paper's way
#
# {func}`ssclib.experiment.vlab.dfrf_single_period` excites the loop with one period of a
# random-phase multisine ({func}`ssclib.experiment.simulate.band_limited_noise`, `kind='periodic'`):
# every FFT bin from {glue:text}`band_lo:.2f` to {glue:text}`band_hi:.0f` Hz gets the same
# amplitude and a random phase, {glue:text}`exc_rms:.2f` lb rms in all. Its period is
# $N = f_s / \Delta f$ samples, {glue:text}`n_period:d` at {glue:text}`fs_drf:.0f` samples/s for
# $\Delta f$ = {glue:text}`df:.4f` Hz ({glue:text}`t_period:.1f` s). For a periodic excitation
# whose period is the record, once the response is periodic, the ratio of FFTs is exact at every
# excited bin: no leakage, so no window, and nothing to average but the probe noise. This is why
# the paper could use one period. The loop is started in its periodic steady state
# ({meth}`ssclib.experiment.vlab.VirtualLab.periodic_state`), as after a long wait; the effect of
# starting too soon is shown further down.

# %%
glue("band_lo", study.scenario.vlab_band_hz[0])
glue("band_hi", study.scenario.vlab_band_hz[1])
n_period = samples_for_resolution(study.scenario.drf_rate_hz, study.scenario.vlab_resolution_hz)
glue("n_period", int(n_period), display=False)
glue("t_period", n_period / study.scenario.drf_rate_hz)
t_start = time.perf_counter()
single = {d: study.vlab.measurement(d, "single") for d in ssclib.study.VLAB_DESIGNS}
wall = time.perf_counter() - t_start
sim = sum(m.seconds for m in single.values())
print(f"{len(single)} single-period measurements of {n_period} samples, {sim:.1f} s simulated in {wall:.2f} s wall")

# %% [markdown]
# ## Fig. 5 recreated
#
# The magnitude of the DFRF at grid point 6 due to excitation at grid point {glue:text}`exc_gp`,
# in in./lb against frequency in Hz, for the four loops: the simulated measurement on the left
# (a, c, e, g), the full-order theory on the right (b, d, f, h), as the paper's Fig. 5 pairs
# them. The markers in c and d are the MFDRF values the paper quotes from its experiment and its
# theory.

# %%
axes = plots.plot_dfrf_pairs(single, probe_index=study.scenario.vlab_probes.index("w6"))
axes[0, 0].figure.suptitle(f"|DFRF| at grid point 6 due to excitation at grid point {facts['exc_gp']} "
                           "(virtual lab)", y=1.0)
quoted = paper.fig5().pivot(index="feature", columns="quantity", values="paper")
row = list(ssclib.study.VLAB_DESIGNS).index("MFDRF")
for col, quantity in ((0, "experiment magnitude"), (1, "theory magnitude")):
    axes[row, col].plot(quoted["frequency"], quoted[quantity], "o", mfc="none", color="tab:red",
                        label="paper (Sec. V)")
axes[row, 1].legend(fontsize=8)
plt.tight_layout()
plt.show()

# %% [markdown]
# The other two probes, measurement (colour) over theory (black, dashed), all four loops:

# %%
fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
colors = dict(zip(ssclib.study.VLAB_DESIGNS, ["0.5", "tab:blue", "tab:green", "tab:red"]))
for ax, probe in zip(axes, ("w4", "w8")):
    j = study.scenario.vlab_probes.index(probe)
    for d, m in single.items():
        ax.semilogy(m.f, np.abs(m.H[:, j]), color=colors[d], lw=0.9, label=d)
        ax.semilogy(m.f, np.abs(m.theory[:, j]), color="k", lw=0.5, ls="--")
    ax.set_title(f"|DFRF| at grid point {probe[1:]}, excitation at {facts['exc_gp']}")
    ax.set_xlabel("frequency (Hz)")
    ax.grid(True, which="both", lw=0.3)
axes[0].set_ylabel("|DFRF| (in./lb)")
axes[1].legend()
plt.show()

# %% [markdown]
# ## The values quoted for Fig. 5
#
# The paper quotes four features of the MFDRF response at grid point 6. The table puts them
# beside this project's: the frequency and the theory magnitude from the continuous theory (on
# a {glue:text}`f_step:.3f` Hz grid), the experiment magnitude from the simulated single-period
# measurement (on its {glue:text}`df:.4f` Hz grid, the extremum refined by a parabola through
# three bins in dB). This is `fig5.csv` of `python -m ssclib reproduce`
# (`study.vlab.fig5_table`).

# %%
# NBVAL_CHECK_OUTPUT
glue("f_step", study.scenario.vlab_feature_step_hz)
fig5 = study.vlab.fig5_table()
print(fig5.round({"paper": 4, "model": 4, "error %": 1}).to_string(index=False))
for feat, qty, pub, model, err in fig5[["feature", "quantity", "paper", "model", "error %"]].itertuples(index=False):
    key = f"{feat}_{qty}".replace(" ", "_")
    glue(f"fig5_{key}", model)
    glue(f"fig5paper_{key}", pub)
    glue(f"fig5err_{key}", err)

# %% [markdown]
# The acceptance criteria of the reconstruction (`study.vlab.fig5_criteria`): each feature's
# frequency within {glue:text}`tol_f:.0f` % of the paper's; the theory magnitude within
# {glue:text}`tol_th:.0f` % of the paper's (a factor of {glue:text}`tol_th2:.0f` at the second
# peak, see below); the simulated measurement within {glue:text}`tol_meas:.0f` % of this
# project's theory.

# %%
# NBVAL_CHECK_OUTPUT
crit = study.vlab.fig5_criteria()
print(crit.round(3).to_string(index=False))
glue("tol_f", 100 * study.scenario.fig5_frequency_tol)
glue("tol_th", 100 * (dict(study.scenario.fig5_theory_tol)["first peak"] - 1))
glue("tol_th2", dict(study.scenario.fig5_theory_tol)["second peak"])
glue("tol_meas", 100 * study.scenario.fig5_measurement_tol)
glue("max_f_err", crit["frequency error %"].abs().max())
glue("max_th_err", 100 * (crit["theory ratio"].max() - 1))
glue("max_meas_err", crit["measured vs theory %"].abs().max())
print(f"all criteria met: {bool(crit['pass'].all())}")
print(f"largest frequency error at the {crit.loc[crit['frequency error %'].abs().idxmax(), 'feature']}")

# %%
# NBVAL_CHECK_OUTPUT
loop = study.vlab.theory_loop("MFDRF", 0.0)
lam = np.linalg.eigvals(loop.A) / loop.time_unit
lam1 = min(lam[lam.imag > 0], key=abs)  # mode 1 under MFDRF, 1/s
t4 = paper.table(4)
fn1, z1, f1q = abs(lam1) / (2 * np.pi), -lam1.real / abs(lam1), quoted.loc["first peak", "frequency"]
models = study.models()
phi2 = models.modes.Phi[models.structure.index([f"w{g}" for g in range(1, 10)]), 1]
extra = {"rp_model": lam1.real, "rp_paper": t4.query("mode == 1 and column == 'MFDRF RP'")["paper"].iloc[0],
         "fn1": fn1, "z1": z1, "f_peak1": fn1 * np.sqrt(1 - 2 * z1**2),
         "z_req": np.sqrt((1 - (f1q / fn1) ** 2) / 2),
         "node6": 100 * abs(phi2[5]) / np.abs(phi2).max(),
         "paper_exp_vs_th_2": 100 * (quoted.loc["second peak", "experiment magnitude"]
                                     / quoted.loc["second peak", "theory magnitude"] - 1)}
for k, v in extra.items():
    glue(k, v)
print({k: round(float(v), 2) for k, v in extra.items()})

# %% [markdown]
# The reconstructed structure puts the MFDRF loop's first peak at
# {glue:text}`fig5_first_peak_frequency:.2f` Hz against the paper's
# {glue:text}`fig5paper_first_peak_frequency:.2f` ({glue:text}`fig5err_first_peak_frequency:+.1f` %),
# with magnitude {glue:text}`fig5_first_peak_theory_magnitude:.3f` in./lb against
# {glue:text}`fig5paper_first_peak_theory_magnitude:.2f`. Over the four features the frequencies
# agree within {glue:text}`max_f_err:.1f` % and the theory magnitudes within
# {glue:text}`max_th_err:.1f` %, and the simulated measurement is within
# {glue:text}`max_meas_err:.1f` % of the theory: all criteria are met, the theory's with room
# to spare. The first peak's frequency is the largest departure, and the difference lies with
# the paper's quoted value. This project's MFDRF root of mode 1 has the real part
# {glue:text}`rp_model:.2f` 1/s, the paper's Table 4 {glue:text}`rp_paper:.2f` 1/s; a single mode
# with this root (natural frequency {glue:text}`fn1:.2f` Hz, damping ratio {glue:text}`z1:.3f`)
# has its displacement peak at $f_n\sqrt{1 - 2\zeta^2}$ = {glue:text}`f_peak1:.2f` Hz. A peak
# at {glue:text}`fig5paper_first_peak_frequency:.2f` Hz would need a damping ratio of
# {glue:text}`z_req:.2f`. The quoted frequency does not follow from the paper's own eigenvalues,
# and the published gains give the same peak as this project's (gain table above), so this
# difference is not one of the reconstruction.
#
# The second peak (mode 2) is the feature most sensitive to the reconstruction: grid point 6
# lies close to a node of mode 2 (its amplitude there is {glue:text}`node6:.0f` % of the mode's
# largest), so a small shift of the node changes the peak's height a lot. The theory comes out at
# {glue:text}`fig5_second_peak_theory_magnitude:.3f` in./lb against the paper's
# {glue:text}`fig5paper_second_peak_theory_magnitude:.2f`, but the paper's own measurement,
# {glue:text}`fig5paper_second_peak_experiment_magnitude:.2f` in./lb, lies
# {glue:text}`paper_exp_vs_th_2:.0f` % above its theory, which is why the virtual lab's
# measurement ({glue:text}`fig5_second_peak_experiment_magnitude:.3f` in./lb) is
# {glue:text}`fig5err_second_peak_experiment_magnitude:+.0f` % off the paper's experiment while
# it agrees with its own theory: near that node the real structure differed from both models.
#
# ## Where the simulated measurement departs from theory, and why
#
# Three curves take the measurement apart (`study.vlab.feature_comparison`): the
# continuous theory, the *exact* DFRF of the virtual lab (the discrete loop's frequency response,
# {meth}`ssclib.experiment.vlab.VirtualLab.frf`: what a noise-free, settled, perfectly resolved
# measurement gives), and the estimate. Theory to exact is the hardware: hold, delay and filters
# change the loop a little. Exact to estimate is the estimator: the {glue:text}`df:.4f` Hz grid,
# the parabolic refinement of an extremum between bins, and the probe noise.

# %%
# NBVAL_CHECK_OUTPUT
comp = study.vlab.feature_comparison("MFDRF", "w6")
print(comp.drop(columns="kind").round(4).to_string(index=False))
glue("max_meas_vs_theory", comp["measured vs theory %"].abs().max())
glue("max_meas_vs_exact", comp["measured vs exact %"].abs().max())
worst = comp.loc[comp["measured vs exact %"].abs().idxmax(), "feature"]
glue("worst_estimator_feature", str(worst), display=False)
anti = comp.set_index("feature").loc["antiresonance"]
glue("anti_bins", abs(anti["measured f"] - anti["lab exact f"]) / study.scenario.vlab_resolution_hz)
print(f"largest estimator error at the {worst}")

# %% [markdown]
# At every feature the measurement is within {glue:text}`max_meas_vs_theory:.1f` % of the
# theory, and within {glue:text}`max_meas_vs_exact:.1f` % of the exact DFRF of the lab: most of
# the difference to theory is the hardware (the delay and the filters add phase lag to the rate
# feedback, which shifts and reshapes the higher peaks), not the estimator. The estimator's share
# is largest at the {glue:text}`worst_estimator_feature`, where the response, and so the
# signal-to-noise ratio of the probes, is smallest; the antiresonance is also so broad and flat
# that the noise moves its measured minimum {glue:text}`anti_bins:.0f` bins from the exact one,
# while the peaks are located within a bin.
#
# Across the whole band, the error of each estimate per bin (complex, so phase counts) against
# the exact DFRF and against theory, and the error of the magnitude alone against theory:

# %%
# NBVAL_CHECK_OUTPUT
rows = []
for d, m in single.items():
    e_ex, e_th = m.error("exact")[:, 1], m.error("theory")[:, 1]
    e_mag = np.abs(np.abs(m.H[:, 1]) / np.abs(m.theory[:, 1]) - 1)
    rows.append((d, np.median(e_ex) * 100, np.percentile(e_ex, 95) * 100, np.median(e_th) * 100,
                 np.median(e_mag) * 100))
print(pd.DataFrame(rows, columns=["law", "median vs exact %", "95th pct vs exact %",
                                  "median vs theory %", "median |H| vs theory %"]).round(2).to_string(index=False))
f_lag = float(comp.set_index("feature").loc["antiresonance", "theory f"])
for key, dt in (("lag_drf", 1 / study.scenario.drf_rate_hz), ("lag_lqg", study.scenario.lqg_dt)):
    ratio = study.vlab.lab("open loop", dt=dt).frf([f_lag])[0, 1] / study.vlab.dfrf_theory("open loop", [f_lag])[0, 1]
    glue(key, -np.degrees(np.angle(ratio)))
glue("f_lag", f_lag)

# %% [markdown]
# The complex error against theory is mostly phase: the excitation reaches the structure through
# the converter's hold and the {glue:text}`f_out:.0f` Hz smoothing filter, which the continuous
# theory does not have. Their lag, read off the open loop of the virtual lab at the
# antiresonance ({glue:text}`f_lag:.1f` Hz), is {glue:text}`lag_drf:.1f`° at
# {glue:text}`fs_drf:.0f` samples/s and {glue:text}`lag_lqg:.1f`° at {glue:text}`fs_lqg:.0f`
# samples/s (LQG); in the closed loops the controller's delay adds to it. The 95th percentile
# against the exact DFRF comes from the bins of lowest response (antiresonances and the top of
# the band), where the probe noise dominates.
#
# ## The better practice: averaged H1 with a window and coherence
#
# With ordinary random noise (not periodic) a single record leaks, so the usual estimate is
# $H_1 = S_{xy} / S_{xx}$ averaged over windowed segments (Welch's method;
# {func}`ssclib.experiment.frf.frf_h1`, {func}`ssclib.experiment.vlab.dfrf_h1_averaged`), with the
# coherence $\gamma^2 = |S_{xy}|^2 / (S_{xx} S_{yy})$ showing where the estimate can be trusted.
# {glue:text}`h1_n:d` Hann-windowed segments of {glue:text}`df:.4f` Hz resolution with
# {glue:text}`h1_overlap:.0f` % overlap take {glue:text}`h1_seconds:.1f` s of data.

# %%
h1 = study.vlab.measurement("MFDRF", "h1")
glue("h1_seconds", h1.seconds)
glue("h1_n", int(study.scenario.vlab_h1_averages), display=False)
glue("h1_overlap", 100 * study.scenario.vlab_h1_overlap)
m1 = single["MFDRF"]
fig, (ax, axc) = plt.subplots(2, 1, figsize=(9, 6), sharex=True, height_ratios=(3, 1))
ax.semilogy(h1.f, np.abs(h1.H[:, 1]), color="tab:orange", lw=0.9,
            label=f"H1, {study.scenario.vlab_h1_averages} averages, Hann")
ax.semilogy(m1.f, np.abs(m1.H[:, 1]), color="tab:blue", lw=0.9, label="single period, no window")
ax.semilogy(h1.f, np.abs(h1.theory[:, 1]), color="k", lw=0.6, ls="--", label="theory")
ax.set_ylabel("|DFRF| (in./lb)")
ax.set_title("MFDRF, grid point 6: the two estimators")
ax.legend()
ax.grid(True, which="both", lw=0.3)
axc.plot(h1.f, h1.coherence[:, 1], color="tab:orange", lw=0.8)
axc.set_ylabel("coherence")
axc.set_xlabel("frequency (Hz)")
axc.set_ylim(0, 1.05)
plt.show()

# %%
# NBVAL_CHECK_OUTPUT
rows = []
for d in ssclib.study.VLAB_DESIGNS:
    for method in ("single", "h1"):
        m = study.vlab.measurement(d, method)
        e = m.error("exact")[:, 1]
        rows.append((d, method, m.seconds, np.median(e) * 100, np.percentile(e, 95) * 100))
est = pd.DataFrame(rows, columns=["law", "estimator", "record s", "median error %", "95th pct error %"])
print(est.round(2).to_string(index=False))
pick = est.set_index(["law", "estimator"])
glue("h1_median_mfdrf", pick.loc[("MFDRF", "h1"), "median error %"])
glue("single_median_mfdrf", pick.loc[("MFDRF", "single"), "median error %"])
glue("h1_length_ratio", h1.seconds / m1.seconds)
zeta_ol = paper.open_loop_damping()[:n_R]
glue("zeta_ol_min", 100 * zeta_ol.min())
glue("zeta_ol_max", 100 * zeta_ol.max())
sigma1 = float(-paper.open_loop_roots()[0].real)
glue("sigma1", sigma1)
glue("tau1", 1.0 / sigma1)

# %% [markdown]
# Against the exact DFRF of the lab the single period has a median error of
# {glue:text}`single_median_mfdrf:.2f` % (MFDRF, grid point 6), H1 with
# {glue:text}`h1_n:d` averages {glue:text}`h1_median_mfdrf:.2f` %. With periodic excitation and
# a settled structure the paper's single period has no leakage and no window bias at the
# resonances, and its only error is noise, so its typical bin is the more accurate. The H1
# estimate with random noise needs the Hann window against leakage, which biases the lightly
# damped peaks (most of all the open loop's, with damping ratios of
# {glue:text}`zeta_ol_min:.1f`-{glue:text}`zeta_ol_max:.1f` %, where its 95th percentile is
# worst); its averaging beats the noise down at the weak bins, so for the closed loops its 95th
# percentile is the smaller, with a record {glue:text}`h1_length_ratio:.1f` times as long. Its
# coherence marks the antiresonances and the band edges as unreliable, which the single period
# cannot tell. The paper's remark that its single-period DFRFs were "reasonably smooth and
# repeatable" is what the theory of the estimator predicts for periodic random excitation.
#
# The catch is settling. The single period is exact only when the response is periodic; the open
# loop's first mode decays with a time constant of 1/{glue:text}`sigma1:.2f` =
# {glue:text}`tau1:.0f` s (Table 4), so a record started too soon carries the start transient,
# which leaks into every bin:

# %%
# NBVAL_CHECK_OUTPUT
rows = []
for settle in (0, 1, 4):
    m = study.vlab.measurement("open loop", "single", settle_periods=settle)
    e = m.error("exact")[:, 1]
    rows.append((settle, settle * m.seconds, np.median(e) * 100))
m = single["open loop"]
rows.append(("steady state", np.inf, np.median(m.error("exact")[:, 1]) * 100))
print(pd.DataFrame(rows, columns=["settling periods", "settling s", "median error vs exact %"])
      .round(2).to_string(index=False))

# %% [markdown]
# ## Spillover: why the paper's LQG loop stayed stable
#
# The paper's analysis left modes {glue:text}`hi_modes` undamped and found the reduced LQG loop
# unstable in modes {glue:text}`spill_modes` (Table 4); in the laboratory nothing of the kind
# happened, which the paper ascribed to the real structure's damping of these modes. Two
# thresholds tell how much damping it takes: the smallest uniform damping ratio of modes
# {glue:text}`hi_modes` that stabilizes the continuous loop of Eq. (21)
# (`study.lq.stabilizing_higher_mode_damping`), and the same for the virtual lab's sampled
# loop with the delay and the filters (`study.digital.stabilizing_higher_mode_damping`).

# %%
# NBVAL_CHECK_OUTPUT
src = study.scenario.vlab_drf_source
thr = {
    ("LQG", "continuous"): study.lq.stabilizing_higher_mode_damping("LQG"),
    ("LQG", "virtual lab"): study.digital.stabilizing_higher_mode_damping("LQG", drf_source=src),
    ("MFDRF", "virtual lab"): study.digital.stabilizing_higher_mode_damping("MFDRF", drf_source=src),
    ("LQDRF", "virtual lab"): study.digital.stabilizing_higher_mode_damping("LQDRF", drf_source=src),
}
print(pd.Series({f"{k[0]}, {k[1]}": round(v, 5) for k, v in thr.items()}, name="threshold damping ratio").to_string())
for k, v in thr.items():
    glue(f"thr_{k[0]}_{k[1].replace(' ', '_')}", float(v))
    glue(f"thrpct_{k[0]}_{k[1].replace(' ', '_')}", float(100 * v))
drf_thr = [v for k, v in thr.items() if k[0] in ssclib.study.DRF_DESIGNS]
glue("thrpct_drf_min", 100 * min(drf_thr))
glue("thrpct_drf_max", 100 * max(drf_thr))
margin = study.scenario.vlab_higher_mode_damping / max(thr.values())
glue("thr_margin", margin)
print(f"virtual lab damping / largest threshold: {margin:.1f}")

# %% [markdown]
# The continuous LQG loop needs {glue:text}`thr_LQG_continuous:.4f`, close to the paper's
# {glue:text}`zeta_paper:.3f` ("a low estimate of the actual levels"). The digital loop needs
# more, {glue:text}`thr_LQG_virtual_lab:.4f`: the delay of {glue:text}`delay:.2f` sampling
# periods at {glue:text}`fs_lqg:.0f` samples/s, the hold's half period and the sensor filter add
# phase lag that the reduced-model observer does not know about, and it turns the weak spillover
# of the unmodelled modes further towards instability. Even the DRF laws, stable for any
# positive definite gain in continuous time (Sec. III), need a little damping of the higher modes
# once the chain's lag is in the loop ({glue:text}`thr_MFDRF_virtual_lab:.4f` for MFDRF,
# {glue:text}`thr_LQDRF_virtual_lab:.4f` for LQDRF), far less than LQG. The virtual lab's
# {glue:text}`zeta_hi:.3f` (a value chosen for joint and cable-clamp friction of an assembled
# beam; the paper measured {glue:text}`zeta_ol_min:.1f`-{glue:text}`zeta_ol_max:.1f` % for modes
# {glue:text}`lo_modes` and calls its 0.001 for the higher modes a low estimate) is
# {glue:text}`thr_margin:.1f` times the largest of
# these thresholds, and the lab behaves as the paper's did.
#
# The largest real part of the loop against the higher-mode damping, continuous (dashed) and
# virtual lab (solid; where the two DRF laws coincide, LQDRF is the wide line); the markers are
# the thresholds above, the dotted line the virtual lab's damping:

# %%
zetas = np.linspace(0.0, 0.03, 31)
sweep = study.vlab.stability_sweep(zetas)
fig, ax = plt.subplots(figsize=(8, 4.5))
for (d, loop), g in sweep.groupby(["design", "loop"]):
    ax.plot(g["higher_modes"], g["max real"], ls="-" if loop == "virtual lab" else "--",
            lw=2.5 if d == "LQDRF" else 1.2, color=colors[d], label=f"{d}, {loop}")
for (d, loop), z in thr.items():
    ax.plot(z, 0.0, "o" if loop == "virtual lab" else "s", mfc="none", color=colors[d])
ax.axhline(0, color="k", lw=0.8)
ax.axvline(study.scenario.vlab_higher_mode_damping, color="0.5", lw=0.8, ls=":")
ax.set_xlabel(f"damping ratio of modes {facts['hi_modes']}")
ax.set_ylabel("largest real part of the loop (1/s)")
ax.set_title("Spillover margin against the inherent damping of the higher modes")
ax.set_ylim(-6, 4)
ax.legend(fontsize=8, ncol=2)
plt.show()
s0 = sweep.query("design == 'LQG' and loop == 'virtual lab' and higher_modes == 0")["max real"].iloc[0]
glue("lqg_growth", s0)
glue("lqg_tenfold", np.log(10) / s0)

# %% [markdown]
# Finally the LQG loop in the virtual lab itself, struck by a one-sample pulse at grid point
# {glue:text}`exc_gp`: with undamped higher modes the spillover oscillation grows as
# $e^{\sigma t}$ with $\sigma$ = {glue:text}`lqg_growth:.2f` 1/s, tenfold every
# {glue:text}`lqg_tenfold:.2f` s (the real lab would soon have hit the limits of its
# amplifiers); with the lab's damping it decays.

# %%
pulse_lb = 1.0
fig, ax = plt.subplots(figsize=(9, 4))
for z, c in ((0.0, "tab:red"), (study.scenario.vlab_higher_mode_damping, "tab:blue")):
    t, dsp = study.vlab.free_response("LQG", higher_modes=z, seconds=10.0, pulse_lb=pulse_lb)
    ax.semilogy(t, np.abs(dsp[:, 1]), lw=0.4, color=c, label=f"higher-mode damping {z:.3f}")
ax.set_title(f"LQG in the virtual lab after a {pulse_lb:g}-lb pulse at grid point {facts['exc_gp']}")
ax.set_xlabel("time (s)")
ax.set_ylabel("|displacement| at grid point 6 (in.)")
ax.set_ylim(1e-12, 1e6)
ax.legend()
plt.show()

# %%
# NBVAL_CHECK_OUTPUT
for z in (0.0, study.scenario.vlab_higher_mode_damping):
    t, dsp = study.vlab.free_response("LQG", higher_modes=z, seconds=10.0, pulse_lb=pulse_lb)
    n = t.size // 10
    ratio = np.abs(dsp[-n:, 1]).max() / np.abs(dsp[:n, 1]).max()
    print(f"zeta_hi = {z:.3f}: peak |w6| in the last second / in the first second = 10^{np.log10(ratio):.0f}")

# %% [markdown]
# ## Summary
#
# * The virtual lab, the full structure under the emulated PC-1000 with its delay, hold, filters
#   and amplifiers, reproduces the character of Fig. 5 for all four loops. With this project's
#   DRF gains the MFDRF features the paper quotes agree in frequency within
#   {glue:text}`max_f_err:.1f` % and in theory magnitude within {glue:text}`max_th_err:.1f` %,
#   and the simulated measurement is within {glue:text}`max_meas_err:.1f` % of the theory.
# * The paper's single-period estimate is exact for periodic excitation once the structure has
#   settled; in the virtual lab its remaining errors are the probe noise (largest at the
#   antiresonances) and the hardware's small departure from the continuous theory. The averaged,
#   windowed H1 with random noise is the safer general method, but for this lightly damped
#   structure the window costs resolution at the peaks.
# * The spillover instability of the reduced LQG needs only
#   {glue:text}`thrpct_LQG_continuous:.2f` % damping of the higher modes to disappear in
#   continuous time, but {glue:text}`thrpct_LQG_virtual_lab:.2f` % once the digital controller's
#   delay and filters are in the loop; with realistic damping of the assembled structure the LQG
#   loop is stable, as the paper found, while the DRF laws need only
#   {glue:text}`thrpct_drf_min:.2f`-{glue:text}`thrpct_drf_max:.2f` %.

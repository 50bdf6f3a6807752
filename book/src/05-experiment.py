# %% [markdown]
# # The experiment, repeated in a virtual laboratory
#
# The paper tested its three control laws on the real structure (Sections IV and V). It measured
# displacement frequency response functions ({term}`DFRF`s: the displacement at one point per
# unit force at another, in./lb, a kind of frequency response function, {term}`FRF`) with
# random excitation, for the open loop and three closed loops: minimized maximum force direct
# rate feedback ({term}`MFDRF`), linear quadratic direct rate feedback ({term}`LQDRF`) and the
# reduced-model linear-quadratic-Gaussian controller ({term}`LQG`). It found them in agreement
# with its theory (Fig. 5), and it saw none of the spillover instabilities its analysis predicted
# for LQG, which it put down to the inherent damping of the higher modes that its model left out.
#
# The structure is not at hand, so this chapter builds a stand-in: a time-domain simulation of
# the full structure under the emulated PC-1000 controller with the hardware's signal chain. It
# measures DFRFs on it the paper's way and the better way, and then asks the spillover question
# of the virtual lab. One setting of the virtual lab, the damping of the modes the paper could
# not measure, decides that question; it is a choice of this book, and the chapter shows what
# the other choices give before it compares anything with the paper.
#
# **In this chapter you will learn**
#
# * how a virtual laboratory closes the loop of the full structure, the signal chain and a
#   digital controller exactly in discrete time;
# * how to present a setting nobody measured: the reason for the value, and the results of the
#   alternatives beside it;
# * why the paper's single-period DFRF is exact for periodic excitation once the structure has
#   settled, and how it compares with the averaged, windowed $H_1$ estimate;
# * how to take the gap between a measurement and its theory apart into the hardware's share
#   and the estimator's;
# * what the laboratory's stable LQG loop says about the damping of the unmodelled modes.
#
# ```{note}
# This page is a notebook. To run it yourself, set up the book as in {doc}`before-you-start`,
# then download the page (the download button at the top) or open `book/05-experiment.ipynb`.
# ```

# %%
import control
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from myst_nb import glue
from scipy.signal import csd, welch

from ssclib import laws, plots, study, style
from ssclib.core import TIME_UNIT_CS
from ssclib.experiment import (band_limited_noise, dfrf_single_period, frf_error,
                               frf_h1, frf_theory, samples_for_resolution)
from ssclib.model import paper
from ssclib.model.lab import PAIRS, grid_points
from ssclib.notebook import below, glue_all, mode_numbers_text, show
from ssclib.study import DRF_DESIGNS, VLAB_DESIGNS, Design, Scenario

style.use_book_style()
scenario = sc = Scenario()  # the settings (sc for short)
# modes 7-19 damped as in the lab
m_lab = study.lab.models(scenario, sc.vlab_higher_mode_damping)
D = {d: study.drf.gain(scenario, d, sc.vlab_drf_source)  # lb-s/in.
     for d in DRF_DESIGNS}
m0 = study.lab.models(scenario, 0.0)  # the paper's analysis: modes 7-19 undamped
# Eq. (21) on m0: chapter 2's reduced LQG, cs
A_lqg = study.lq.loop(scenario, Design.LQG, 0.0).A_cl
print(f"virtual lab: probes at {', '.join(sc.vlab_probes)}, excitation at "
      f"{sc.vlab_excitation}, modes 7-19 damped {sc.vlab_higher_mode_damping:g}")

# %% tags=["remove-input"]
from ssclib.study.digital_roots import HOLD_LAG_STEPS

n_dof, n_R = int(paper.value("n")), sc.n_modelled
zeta_ol = paper.open_loop_damping()[:n_R]  # measured damping of modes 1-6 (Table 4)
glue_all({
    "probes_gp": mode_numbers_text(grid_points(sc.vlab_probes)), "exc_gp": sc.vlab_excitation[1:],
    "pairs_gp": mode_numbers_text(grid_points(PAIRS)), "df": sc.vlab_resolution_hz,
    "n_dof": n_dof, "lo_modes": f"1-{n_R}", "hi_modes": f"{n_R + 1}-{n_dof}",
    "amp": sc.sensor_amplifier, "fs_drf": sc.drf_rate_hz, "fs_lqg": 1.0 / sc.lqg_dt,
    "delay": sc.pc1000_delay_steps, "hold": HOLD_LAG_STEPS, "f_out": sc.output_filter_hz,
    "fc_sensor": sc.sensor_filter_hz, "zeta_hi": sc.vlab_higher_mode_damping,
    "zeta_t3": sc.higher_mode_damping_table3, "probe_noise_mil": sc.vlab_probe_noise_rms * 1e3,
    "exc_rms": sc.vlab_excitation_rms, "spill_modes": mode_numbers_text(paper.value("LQG spillover modes")),
    "zeta_ol_min": 100 * zeta_ol.min(), "zeta_ol_max": 100 * zeta_ol.max(),
    "band_lo": sc.vlab_band_hz[0], "band_hi": sc.vlab_band_hz[1], "f_step": sc.vlab_feature_step_hz,
    "describe_zeta_hi": sc.describe("vlab_higher_mode_damping"),
    "describe_drf_source": sc.describe("vlab_drf_source"),
})
try_fields = ("vlab_higher_mode_damping", "vlab_drf_source", "vlab_probe_noise_rms",
              "vlab_excitation_rms", "vlab_seed", "vlab_h1_averages", "pc1000_delay_steps",
              "sensor_filter_hz", "output_filter_hz")
glue_all({f"tag_{n}": sc.source(n) for n in try_fields})

# %% [markdown]
# ## The paper's measurement
#
# DFRFs were measured at grid points {glue:text}`probes_gp` with random excitation added to the
# command of the actuator at grid point {glue:text}`exc_gp`. One excitation period gave a
# frequency resolution of {glue:text}`df:.4f` Hz; the fast Fourier transform ({term}`FFT`) of each
# response was divided by the FFT of the excitation, with no window and no averaging.
#
# ## The virtual laboratory
#
# {func}`ssclib.experiment.vlab.virtual_lab` closes the loop of a continuous structure, the signal
# chain and a digital controller, exactly in discrete time
# ({func}`ssclib.digital.sampled.sampled_closed_loop`), and `study.vlab.lab(scenario, design)`
# applies it to the lab:
#
# * the {glue:text}`n_dof`-degree-of-freedom structure of chapter 1 with the measured damping of
#   modes {glue:text}`lo_modes` (Table 4) and a damping ratio of modes {glue:text}`hi_modes` that
#   the paper did not know: {glue:text}`zeta_hi`, a {glue:text}`tag_vlab_higher_mode_damping`
#   of this book (next section);
# * velocity sensors at grid points {glue:text}`pairs_gp`, each with the amplifier of gain
#   {glue:text}`amp:.0f` and a single resistor-capacitor low-pass ({term}`RC filter`) with corner
#   {glue:text}`fc_sensor:.0f` Hz (the paper does not give $f_c$; chapter 4 chose it);
# * the {term}`PC-1000` of Eq. (37) with the law's coefficient matrix, at {glue:text}`fs_drf:.0f`
#   samples/s for the direct rate feedback ({term}`DRF`) laws and the open loop,
#   {glue:text}`fs_lqg:.0f` samples/s for LQG; its output is delayed by {glue:text}`delay:.2f`
#   sampling periods (a transport delay; the converter's zero-order hold, {term}`ZOH`, adds its
#   own {glue:text}`hold:.1f` period on average), smoothed by the {glue:text}`f_out:.0f` Hz RC
#   filters and passed to the current amplifiers;
# * the excitation, added to the command of the actuator at grid point {glue:text}`exc_gp` after
#   the converter (it does not pass through the controller's delay), and proximity probes at grid
#   points {glue:text}`probes_gp` reading the displacements at the sampling rate with white noise
#   of {glue:text}`probe_noise_mil:.1f` mil rms.
#
# The chain is calibrated: the PC-1000's matrix works in in./s and lb, so the sensor coil and
# converter scaling undo the amplifier's factor of {glue:text}`amp:.0f` and one pound of command
# gives one pound of force. The gains stay explicit fields of
# {class}`ssclib.experiment.vlab.SignalChain`, whose product is the loop gain; a mis-calibrated
# lab is one field away. The settings this chapter uses, each with its tag (`paper`: stated in
# the paper; `choice`: this book's, where the paper is silent) and its source or reason:

# %%
used = ["vlab_higher_mode_damping", "vlab_drf_source", "vlab_probes",
        "vlab_excitation", "vlab_resolution_hz", "vlab_band_hz",
        "vlab_excitation_rms", "vlab_probe_noise_rms", "vlab_seed",
        "vlab_h1_averages", "vlab_h1_overlap", "drf_rate_hz", "lqg_dt",
        "pc1000_delay_steps", "sensor_amplifier", "sensor_filter_hz",
        "output_filter_hz"]
settings = sc.table().set_index("name").loc[used].reset_index()
show(settings, {"name": "setting", "value": "value", "unit": "unit",
                "source": "tag", "note": "source or reason"})

# %% [markdown]
# The four loops of the virtual lab with the book's settings: the sampling rate, the number of
# states of the sampled loop (structure, filters, delay and controller), and the largest real
# part of its roots, $\ln(\max|z|)/\Delta t$, negative for a stable loop:

# %% tags=["nbval-check-output"]
labs = {d: study.vlab.lab(scenario, d) for d in VLAB_DESIGNS}
loops = pd.DataFrame({
    "loop": list(labs),
    "samples/s": [lab.fs for lab in labs.values()],
    "states": [lab.Phi.shape[0] for lab in labs.values()],
    "max real": [np.log(lab.spectral_radius()) / lab.dt
                 for lab in labs.values()],
})
show(loops, {"loop": "loop", "samples/s": "samples/s",
             "states": "loop states", "max real": "largest real part (1/s)"},
     digits={"samples/s": 0, "largest real part (1/s)": 3})

# %% [markdown]
# Each lab is a discrete loop $w_{k+1} = \Phi w_k + G e_k$, probes $C w_k$, so its exact DFRF
# is the loop's frequency response $C\,(zI - \Phi)^{-1}G$ at $z = e^{j2\pi f\Delta t}$, in
# sight for MFDRF at three frequencies against {meth}`ssclib.experiment.vlab.VirtualLab.frf`:

# %%
lab = labs["MFDRF"]
f_pts = np.array([2.0, 5.0, 10.0])  # Hz
I = np.eye(lab.Phi.shape[0])
z = np.exp(2j * np.pi * f_pts * lab.dt)
H_z = np.array([lab.C_probe @ np.linalg.solve(zk * I - lab.Phi, lab.G) for zk in z])
H_z = H_z[:, :, 0]  # (frequency, probe)
print("|H| at grid point 6 (in./lb):", np.abs(H_z[:, 1]).round(4))
print(f"against lab.frf: {below(np.abs(H_z - lab.frf(f_pts)).max(), 1e-10)} in./lb")

# %% tags=["remove-input"]
rp_ol = paper.open_loop_roots()[:n_R].real
glue_all({"ol_rp": loops["max real"][0], "ol_rp_paper": rp_ol.max(),
          "ol_mode": int(np.argmax(rp_ol)) + 1})

# %% [markdown]
# The open loop's largest real part, {glue:text}`ol_rp:.3f` 1/s, is the decay rate of its
# least damped mode: mode {glue:text}`ol_mode`, whose real part in Table 4 is
# {glue:text}`ol_rp_paper:.2f` 1/s.
#
# ## The damping of modes 7-19: a choice
#
# The paper included "inherent damping equivalent to the measured open-loop damping for only the
# first six modes", because for the higher modes "actual damping ratios could not be
# determined"; for its Table 3 it added {glue:text}`zeta_t3` to them, which it calls "a low
# estimate of the actual levels". A simulation has to put some value there. The book's:
#
# > {glue:text}`describe_zeta_hi`
#
# Said plainly: {glue:text}`zeta_hi` is {glue:text}`mult_lo:.1f` to {glue:text}`mult_hi:.0f`
# times the damping the paper measured in modes {glue:text}`lo_modes`
# ({glue:text}`zeta_ol_min:.2f` to {glue:text}`zeta_ol_max:.2f` %, from the roots of Table 4).
# It is not an extrapolation of this structure's measured damping. The argument for more damping
# in the higher modes is that they bend the beam between the clamps of the coils and the cables,
# where friction dissipates energy, while the lowest modes mostly swing the beam on its cables
# (chapter 1); it is an argument, not a measurement. And the value was chosen knowing what the
# paper observed, that the LQG loop stayed stable in the laboratory, so the virtual lab cannot
# confirm that observation: it can only say how much damping the observation requires.
#
# The measured damping ratios of modes 1-6 are $-\mathrm{Re}\,\lambda/|\lambda|$ of the
# open-loop roots of Table 4:

# %%
lam = paper.open_loop_roots()[:sc.n_modelled]  # Table 4, 1/s
zeta_ol = -lam.real / np.abs(lam)  # measured, modes 1-6
print("damping ratios of modes 1-6 (%):", (100 * zeta_ol).round(2))
mult = sc.vlab_higher_mode_damping / zeta_ol
print(f"the book's {sc.vlab_higher_mode_damping:g} is {mult.min():.1f} to "
      f"{mult.max():.0f} times these")

# %% [markdown]
# What the choice decides, before anything is compared with the paper: four candidates, the
# paper's analysis (none), its Table 3 value, the damping of the best-damped of modes 1-6
# (modes 7-19 as damped as the lowest modes at best), and the book's choice. For each, the
# value as multiples of the largest and of the smallest measured damping ratio of modes 1-6,
# the largest real part of each law's loop in the virtual lab (1/s), and the laws that are
# unstable:

# %% tags=["nbval-check-output"]
RED = {f"{d} (1/s)": (lambda v: v >= 0) for d in ("MFDRF", "LQDRF", "LQG")}  # unstable
candidates = {"paper's analysis": 0.0,
              "paper's Table 3": sc.higher_mode_damping_table3,
              "best-damped mode 1-6": float(zeta_ol.max()),
              "book's choice": sc.vlab_higher_mode_damping}
alt = study.vlab.stability_by_damping(scenario, list(candidates.values()))
alt.insert(0, "candidate", list(candidates))
show(alt, {"candidate": "candidate", "higher_modes": "damping ratio",
           "least x measured": "x measured (least)",
           "most x measured": "x measured (most)", "MFDRF": "MFDRF (1/s)",
           "LQDRF": "LQDRF (1/s)", "LQG": "LQG (1/s)",
           "unstable": "unstable"},
     digits={"damping ratio": "g3", "x measured (least)": 2,
             "x measured (most)": 2, "MFDRF (1/s)": 3, "LQDRF (1/s)": 3,
             "LQG (1/s)": 3}, index="candidate", highlight=RED)

# %% [markdown]
# The same candidates for the four features of Fig. 5 the paper quotes (MFDRF, response at grid
# point 6): the continuous theory's frequency and magnitude, and the magnitude the virtual lab
# would measure without noise (its exact DFRF, a dash where its loop is unstable and has nothing
# to measure). Frequencies in Hz, magnitudes in in./lb (the table opens on a click):

# %% tags=["nbval-check-output", "hide-output"]
by_zeta = study.vlab.fig5_by_damping(scenario, list(candidates.values()))
heads = {"feature": "feature", "quantity": "quantity", "paper": "paper"}
heads |= {f"{z:g}": f"{name} ({z:.3g})" for name, z in candidates.items()}
show(by_zeta, heads, digits="g4")

# %% tags=["remove-input"]
mult = alt.set_index("candidate").loc["book's choice"]
zcols = [f"{z:g}" for z in candidates.values()]
stable_cols = [c for c in zcols if by_zeta[c].notna().all()]
spread = by_zeta[stable_cols].max(axis=1) / by_zeta[stable_cols].min(axis=1) - 1
lqg_stable = alt.loc[alt["LQG"] < 0, "candidate"].tolist()
glue_all({
    "mult_lo": mult["least x measured"], "mult_hi": mult["most x measured"],
    "fig5_spread": 100 * spread.max(),
    "stable_candidates": ", ".join(n for n, c in zip(candidates, zcols) if c in stable_cols) or "none",
    "drf_unstable_at": ", ".join(alt.loc[alt["unstable"].str.contains("DRF"), "candidate"]) or "none",
    "lqg_stable_candidates": ", ".join(lqg_stable) or "none of them",
    "zeta_best": zeta_ol.max(),
})

# %% [markdown]
# The features the paper quotes do not depend on the choice: among the candidates whose virtual
# lab is stable ({glue:text}`stable_candidates`), no feature changes by more than
# {glue:text}`fig5_spread:.2f` %. So the comparison with Fig. 5 that follows is not tuned by
# the damping of modes 7-19. Two things do depend on it. For the {glue:text}`drf_unstable_at`
# even the virtual lab's DRF loops are unstable, so the lab could
# not measure them at all (the section on spillover explains why). And the LQG loop of the
# virtual lab is stable only for {glue:text}`lqg_stable_candidates`: had the book taken
# modes 7-19 to be as damped as the best-damped measured mode ({glue:text}`zeta_best:.4f`), its
# virtual lab would contradict the paper's observation. The last section turns this around and
# asks how much damping the observation requires.
#
# **Self-check.** (1) Why must a simulation of the laboratory put a value on the damping of
# modes 7-19 although the paper's analysis did not? (2) Why can the virtual lab not confirm
# the paper's stable LQG experiment?
#
# ```{dropdown} Answers
# (1) Every simulated loop contains all 19 modes, and their damping decides whether the LQG
# loop is stable; leaving it out is itself a choice, zero. (2) The book's value was chosen
# knowing that observation; the lab can only say how much damping the observation requires.
# ```
#
# ## The DRF gains
#
# The DRF gains are this book's designs of chapter 3 ({func}`ssclib.study.drf.design`):
#
# > {glue:text}`describe_drf_source`
#
# They are close to the published ones; the table shows what the difference does to the features
# of Fig. 5 (MFDRF, grid point 6; the experiment magnitude is the simulated measurement; the
# gains and the table open on a click).

# %% tags=["nbval-check-output", "hide-output"]
gp = mode_numbers_text(grid_points(PAIRS))
for d in DRF_DESIGNS:
    print(f"{d} D (lb-s/in.), rows and columns at grid points {gp}:")
    print(np.round(D[d], 4) + 0.0)
book = study.vlab.fig5_table(scenario, "model")
table1 = study.vlab.fig5_table(scenario, "paper")
change = 100 * (book["model"] / table1["model"] - 1)
gains = book[["feature", "quantity", "unit"]].assign(
    book=book["model"], table1=table1["model"], change=change.round(2) + 0.0)
show(gains, {"feature": "feature", "quantity": "quantity", "unit": "unit",
             "book": "book's gains", "table1": "Table 1 gains",
             "change": "book's vs Table 1 (%)"},
     digits={"book's gains": "g4", "Table 1 gains": "g4",
             "book's vs Table 1 (%)": 2})

# %% tags=["remove-input"]
glue_all({"gain_effect_max": change.abs().max()})

# %% [markdown]
# ## Theory
#
# The theoretical DFRF is that of the continuous full-order closed loop, from the excitation
# force at grid point {glue:text}`exc_gp` to the displacements
# ({func}`ssclib.study.vlab.dfrf_theory`, {func}`ssclib.experiment.frf.frf_theory`):
# the plant for the open loop, $A - BDC$ for the DRF laws (Eq. 31), and $A_E$ of Eq. (21) for
# the reduced LQG on the full structure,
#
# $$
# H(j\omega) = C_d\,(j\omega I - A_{cl})^{-1} b_9 ,
# $$
#
# with $C_d$ the probes' displacement rows and $b_9$ the column of the actuator at grid point
# {glue:text}`exc_gp`. The theory uses the same damping of modes {glue:text}`hi_modes` as the
# virtual lab (the tables above show how little that matters for the DRF laws). In sight for
# MFDRF, at the three frequencies of the lab's exact DFRF above:

# %%
p = m_lab.full  # the structure, design unit cs
A = laws.closed_loop_matrix(p, D["MFDRF"])  # Eq. (31)
b9 = p.B[:, [p.actuators.index(sc.vlab_excitation)]]
Cd = p.displacement_rows(sc.vlab_probes)
s = 2j * np.pi * f_pts * TIME_UNIT_CS  # j omega in the design unit
I_A = np.eye(len(A))
H_th = np.array([Cd @ np.linalg.solve(sk * I_A - A, b9) for sk in s])[:, :, 0]
ref = frf_theory((A, b9, Cd), f_pts, time_unit=TIME_UNIT_CS)[:, :, 0]
print("|H| theory at grid point 6 (in./lb):", np.abs(H_th[:, 1]).round(4))
print(f"against frf_theory: {below(np.abs(H_th - ref).max(), 1e-10)} in./lb")

# %% [markdown]
#
# ## Measuring the DFRFs the paper's way
#
# {func}`ssclib.experiment.vlab.dfrf_single_period` excites the loop with one period of a
# random-phase multisine ({func}`ssclib.experiment.simulate.band_limited_noise`, `kind='periodic'`):
# every FFT bin from {glue:text}`band_lo:.2f` to {glue:text}`band_hi:.0f` Hz gets the same
# amplitude and a random phase, {glue:text}`exc_rms:.2f` lb rms in all. Its period is
# $N = f_s / \Delta f$ samples, {glue:text}`n_period` at {glue:text}`fs_drf:.0f` samples/s for
# $\Delta f$ = {glue:text}`df:.4f` Hz ({glue:text}`t_period:.1f` s). For a periodic excitation
# whose period is the record, once the response is periodic, the ratio of FFTs is exact at every
# excited bin: no leakage, so no window, and nothing to average but the probe noise. This is why
# the paper could use one period. The loop is started in its periodic steady state
# ({meth}`ssclib.experiment.vlab.VirtualLab.periodic_state`), as after a long wait; the effect of
# starting too soon is shown further down.

# %% tags=["nbval-check-output"]
n_period = samples_for_resolution(sc.drf_rate_hz, sc.vlab_resolution_hz)
single = {d: study.vlab.measurement(scenario, d, "single") for d in VLAB_DESIGNS}
seconds = sum(m.seconds for m in single.values())
print(f"{len(single)} single-period measurements of {n_period} samples: "
      f"{seconds:.1f} s simulated")

# %% [markdown]
# One of them in sight, for MFDRF: the multisine, one settled period of the lab, and the ratio
# of FFTs, no window (the record's own FFT bins), against the study's:

# %%
lab = labs["MFDRF"]
s_exc, s_noise = np.random.SeedSequence(sc.vlab_seed).spawn(2)
e = band_limited_noise(n_period, lab.fs, *sc.vlab_band_hz, sc.vlab_excitation_rms,
                       s_exc)
rec = lab.run(e, sc.vlab_probe_noise_rms, s_noise, x0="periodic")  # one settled period
X, Y = np.fft.rfft(rec.excitation), np.fft.rfft(rec.probes, axis=0)
k = np.abs(X) > 1e-8 * np.abs(X).max()  # the excited bins
H = Y[k] / X[k, None]  # the paper's DFRF, in./lb
print(f"{k.sum()} excited bins of {lab.fs / n_period:.4f} Hz; against the study's "
      f"{below(np.abs(H - single['MFDRF'].H).max(), 1e-12)} in./lb")

# %% tags=["remove-input"]
glue_all({"n_period": int(n_period), "t_period": n_period / sc.drf_rate_hz})

# %% [markdown]
# ## Fig. 5 recreated
#
# {numref}`fig-ch5-fig5` puts the simulated measurement of each loop beside its theory, as the
# paper's Fig. 5 pairs its experiment (a, c, e, g) with its theory (b, d, f, h);
# {numref}`fig-ch5-probes` shows the other two probes.

# %% mystnb={"figure": {"caption": "The paper's Fig. 5 recreated: magnitude of the DFRF at grid point 6 due to excitation at grid point 9 for the four loops, the virtual lab's single-period measurement on the left (a, c, e, g), the full-order continuous theory on the right (b, d, f, h). The crosses in c and d are the four MFDRF values the paper quotes from its experiment and its theory (Sec. V). Each loop has its colour and line style throughout the book.", "name": "fig-ch5-fig5"}} tags=["hide-input"]
quoted = study.published.fig5().pivot(index="feature", columns="quantity",
                                      values="paper")
plots.plot_dfrf_pairs(single, probe_index=sc.vlab_probes.index("w6"),
                      paper_marks={"MFDRF": quoted})
plt.tight_layout()
plt.show()

# %% mystnb={"figure": {"caption": "The DFRFs at grid points 4 and 8 due to excitation at grid point 9: the virtual lab's single-period measurement of each loop (its colour and line style) over the continuous theory (thin black line).", "name": "fig-ch5-probes"}} tags=["hide-input"]
fig, axes = plt.subplots(2, 1, figsize=style.figsize(6.0), sharex=True)
for ax, probe in zip(axes, ("w4", "w8")):
    j = sc.vlab_probes.index(probe)
    for d, m in single.items():
        ax.semilogy(m.f, np.abs(m.theory[:, j]), color="k", lw=0.5)
        ax.semilogy(m.f, np.abs(m.H[:, j]), lw=1.0, label=d,
                    **style.design_style(d, marker=None))
    ax.set_title(f"grid point {probe[1:]}, excitation at grid point 9")
    ax.set_ylabel("|DFRF| (in./lb)")
    ax.grid(True, which="both", lw=0.3)
axes[1].plot([], [], color="k", lw=0.5, label="theory")
axes[1].set_xlabel("frequency (Hz)")
axes[1].legend(ncol=5, fontsize=8, loc="lower left")
plt.tight_layout()
plt.show()

# %% [markdown]
# ## The values quoted for Fig. 5
#
# The paper quotes four features of the MFDRF response at grid point 6. The table puts them
# beside this book's: the frequency and the theory magnitude from the continuous theory (on a
# {glue:text}`f_step:.3f` Hz grid), the experiment magnitude from the simulated single-period
# measurement (on its {glue:text}`df:.4f` Hz grid, the extremum refined by a parabola through
# three bins in dB). This is `fig5.csv` of `python -m ssclib reproduce`
# ({func}`ssclib.study.vlab.fig5_table`).

# %% tags=["nbval-check-output"]
fig5 = book  # the Fig. 5 table with the book's gains, computed above
show(fig5, {"feature": "feature", "quantity": "quantity", "unit": "unit",
            "paper": "paper", "model": "this book",
            "error %": "book vs paper (%)"},
     digits={"paper": "g4", "this book": "g4", "book vs paper (%)": 1})

# %% [markdown]
# The acceptance criteria of the reconstruction
# ({func}`ssclib.study.vlab.fig5_criteria`, in the dropdown): each feature's
# frequency within {glue:text}`tol_f:.0f` % of the paper's; the theory magnitude within a ratio
# of {glue:text}`tol_th` of the paper's ({glue:text}`tol_th2:.0f` at the second peak, see
# below); the simulated measurement within {glue:text}`tol_meas:.0f` % of this book's theory.
# The limits, the feature bands and the grid are settings of the scenario
# ({glue:text}`crit_tags`), fixed as the acceptance of the reconstruction before the
# comparison.

# %% tags=["nbval-check-output", "hide-output", "remove-input"]
crit = study.vlab.fig5_criteria(scenario)
show(crit, {"feature": "feature",
            "frequency error %": "frequency vs paper (%)",
            "theory ratio": "theory magnitude ratio",
            "theory ratio limit": "ratio limit",
            "measured vs theory %": "measured vs theory (%)", "pass": "met"},
     digits={"frequency vs paper (%)": 1, "theory magnitude ratio": 3,
             "ratio limit": 1, "measured vs theory (%)": 1})

# %% tags=["remove-input"]
tol = dict(sc.fig5_theory_tol)
loop1 = study.vlab.theory_loop(scenario, Design.MFDRF, 0.0)
lam = np.linalg.eigvals(loop1.A) / loop1.time_unit
lam1 = min(lam[lam.imag > 0], key=abs)  # mode 1 under MFDRF, 1/s
fn1, z1, f1q = abs(lam1) / (2 * np.pi), -lam1.real / abs(lam1), quoted.loc["first peak", "frequency"]
models = study.lab.models(scenario)
phi2 = models.modes.Phi[models.structure.index([f"w{g}" for g in range(1, 10)]), 1]
t4 = study.published.table(4)
failed = crit.loc[~crit["pass"], "feature"].tolist()
crit_fields = ("fig5_frequency_tol", "fig5_theory_tol", "fig5_measurement_tol", "fig5_bands",
               "vlab_feature_step_hz")
glue_all({
    "crit_tags": "; ".join(f"{n}: {sc.source(n)}" for n in crit_fields),
    "tol_f": 100 * sc.fig5_frequency_tol, "tol_th": tol["first peak"], "tol_th2": tol["second peak"],
    "tol_meas": 100 * sc.fig5_measurement_tol,
    "max_f_err": crit["frequency error %"].abs().max(), "max_th_err": 100 * (crit["theory ratio"].max() - 1),
    "max_meas_err": crit["measured vs theory %"].abs().max(),
    "criteria_text": "all criteria are met" if not failed else f"the criteria fail at the {', '.join(failed)}",
    "largest_f_feature": crit.loc[crit["frequency error %"].abs().idxmax(), "feature"],
    "rp_model": lam1.real, "rp_paper": t4.query("mode == 1 and column == 'MFDRF RP'")["paper"].iloc[0],
    "fn1": fn1, "z1": z1, "f_peak1": fn1 * np.sqrt(1 - 2 * z1**2), "z_req": np.sqrt((1 - (f1q / fn1) ** 2) / 2),
    "node6": 100 * abs(phi2[5]) / np.abs(phi2).max(),
    "paper_exp_vs_th_2": 100 * (quoted.loc["second peak", "experiment magnitude"]
                                / quoted.loc["second peak", "theory magnitude"] - 1),
})
f5 = fig5.set_index(["feature", "quantity"])
p1, p2 = ("first peak", "frequency"), ("first peak", "theory magnitude")
s1, s2 = ("second peak", "theory magnitude"), ("second peak", "experiment magnitude")
glue_all({
    "fig5_first_peak_frequency": f5.loc[p1, "model"], "fig5paper_first_peak_frequency": f5.loc[p1, "paper"],
    "fig5err_first_peak_frequency": f5.loc[p1, "error %"],
    "fig5_first_peak_theory_magnitude": f5.loc[p2, "model"],
    "fig5paper_first_peak_theory_magnitude": f5.loc[p2, "paper"],
    "fig5_second_peak_theory_magnitude": f5.loc[s1, "model"],
    "fig5paper_second_peak_theory_magnitude": f5.loc[s1, "paper"],
    "fig5_second_peak_experiment_magnitude": f5.loc[s2, "model"],
    "fig5paper_second_peak_experiment_magnitude": f5.loc[s2, "paper"],
    "fig5err_second_peak_experiment_magnitude": f5.loc[s2, "error %"],
})

# %% [markdown]
# Over the four features the frequencies agree within {glue:text}`max_f_err:.1f` % and the
# theory magnitudes within {glue:text}`max_th_err:.1f` %, and the simulated measurement is within
# {glue:text}`max_meas_err:.1f` % of the theory: {glue:text}`criteria_text`. The largest
# departure in frequency is at the {glue:text}`largest_f_feature`, where the reconstructed
# structure puts the MFDRF loop's peak at {glue:text}`fig5_first_peak_frequency:.2f` Hz
# against the paper's {glue:text}`fig5paper_first_peak_frequency:.2f`
# ({glue:text}`fig5err_first_peak_frequency:+.1f` %), with magnitude
# {glue:text}`fig5_first_peak_theory_magnitude:.3f` in./lb against
# {glue:text}`fig5paper_first_peak_theory_magnitude:.2f`. The difference lies with the paper's
# quoted value. This book's MFDRF root of mode 1 has the real part {glue:text}`rp_model:.2f` 1/s,
# the paper's Table 4 {glue:text}`rp_paper:.2f` 1/s; a single mode with this root (natural
# frequency {glue:text}`fn1:.2f` Hz, damping ratio {glue:text}`z1:.3f`) has its displacement peak
# at $f_n\sqrt{1 - 2\zeta^2}$ = {glue:text}`f_peak1:.2f` Hz. A peak at
# {glue:text}`fig5paper_first_peak_frequency:.2f` Hz would need a damping ratio of
# {glue:text}`z_req:.2f`. The quoted frequency does not follow from the paper's own eigenvalues,
# and the published gains move the features by at most {glue:text}`gain_effect_max:.1f` % (the
# gain table above), so this difference is not one of the reconstruction.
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
# **Self-check.** Grid point 6 lies near a node of mode 2. Why does that make the second peak
# the feature most sensitive to the reconstructed model?
#
# ```{dropdown} Answer
# The peak's height is proportional to the mode's amplitude at the probe; near a node that
# amplitude is small and changes fast with a small shift of the node, so a small model error
# changes the peak a lot.
# ```
#
# ## Where the simulated measurement departs from theory, and why
#
# Three curves take the measurement apart
# ({func}`ssclib.study.vlab.feature_comparison`): the continuous theory, the
# *exact* DFRF of the virtual lab (the discrete loop's frequency response,
# {meth}`ssclib.experiment.vlab.VirtualLab.frf`: what a noise-free, settled, perfectly resolved
# measurement gives), and the estimate. Theory to exact is the hardware: hold, delay and filters
# change the loop a little. Exact to estimate is the estimator: the {glue:text}`df:.4f` Hz grid,
# the parabolic refinement of an extremum between bins, and the probe noise. Frequencies in Hz,
# magnitudes in in./lb:

# %% tags=["nbval-check-output"]
comp = study.vlab.feature_comparison(scenario, Design.MFDRF, "w6")
hardware = 100 * (comp["lab exact |H|"] / comp["theory |H|"] - 1)
estimator = comp["measured vs exact %"]
shown = comp.assign(hardware=hardware.round(1) + 0.0,  # no "-0.0"
                    estimator=estimator.round(1) + 0.0)
show(shown, {"feature": "feature", "lab exact f": "f exact",
             "measured f": "f measured", "theory |H|": "|H| theory",
             "lab exact |H|": "|H| exact", "measured |H|": "|H| measured",
             "hardware": "exact vs theory (%)",
             "estimator": "measured vs exact (%)"},
     digits={"f exact": 3, "f measured": 3, "|H| theory": 4, "|H| exact": 4,
             "|H| measured": 4, "exact vs theory (%)": 1,
             "measured vs exact (%)": 1})

# %% tags=["remove-input"]
c = comp.set_index("feature")
hw, est = hardware.abs().set_axis(c.index), estimator.abs().set_axis(c.index)
peaks = c[c["kind"] == "max"]
hw_larger = [f for f in c.index if hw[f] > est[f]]
glue_all({
    "max_meas_vs_theory": c["measured vs theory %"].abs().max(),
    "max_meas_vs_exact": c["measured vs exact %"].abs().max(),
    "hardware_features": "every feature" if len(hw_larger) == len(c) else
    ("the " + ", ".join(hw_larger) if hw_larger else "no feature"),
    "worst_estimator_feature": est.idxmax(),
    "anti_bins": abs(c.loc["antiresonance", "measured f"] - c.loc["antiresonance", "lab exact f"]) / sc.vlab_resolution_hz,
    "peak_bins": (peaks["measured f"] - peaks["lab exact f"]).abs().max() / sc.vlab_resolution_hz,
})

# %% [markdown]
# At every feature the measurement is within {glue:text}`max_meas_vs_theory:.1f` % of the
# theory, and within {glue:text}`max_meas_vs_exact:.1f` % of the exact DFRF of the lab. The
# hardware's share (exact vs theory) is the larger at {glue:text}`hardware_features`: the
# delay and the filters add phase lag to the rate feedback, which shifts and reshapes the
# peaks. The estimator's share (measured vs exact) is largest at the
# {glue:text}`worst_estimator_feature`, where the response, and so the signal-to-noise ratio
# of the probes, is smallest; the antiresonance is also so broad and flat that the noise moves
# its measured minimum {glue:text}`anti_bins:.0f` bins from the exact one, while the peaks lie
# within {glue:text}`peak_bins:.1f` bins of theirs.
#
# Across the whole band, per bin: the complex error of each estimate (so phase counts) against
# the exact DFRF (median and 95th percentile) and against theory, and the error of the magnitude
# alone against theory, at grid point 6:

# %% tags=["nbval-check-output"]
errors = study.vlab.estimator_errors(scenario)
heads = {"law": "loop", "median vs exact %": "median vs exact (%)",
         "95th pct vs exact %": "95th percentile vs exact (%)",
         "median vs theory %": "median vs theory (%)",
         "median |H| vs theory %": "median of |H| vs theory (%)"}
show(errors[errors["estimator"] == "single"], heads, digits=1)

# %% tags=["remove-input"]
m = single["MFDRF"]
e = m.error("exact")[:, 1]
worst_bins = e >= np.percentile(e, 95)
f_lag = float(c.loc["antiresonance", "theory f"])
lag = {}
for key, dt in (("lag_drf", 1 / sc.drf_rate_hz), ("lag_lqg", sc.lqg_dt)):
    open_lab = study.vlab.lab(scenario, Design.OPEN_LOOP, dt=dt)
    theory = study.vlab.dfrf_theory(scenario, Design.OPEN_LOOP, [f_lag])
    ratio = open_lab.frf([f_lag])[0, 1] / theory[0, 1]
    lag[key] = -np.degrees(np.angle(ratio))
e_row = errors.set_index(["law", "estimator"]).loc[("MFDRF", "single")]
glue_all({
    **lag, "f_lag": f_lag,
    "phase_mfdrf": np.median(np.abs(np.degrees(np.angle(m.H[:, 1] / m.theory[:, 1])))),
    "complex_mfdrf": e_row["median vs theory %"], "mag_mfdrf": e_row["median |H| vs theory %"],
    "low_response": np.median(np.abs(m.exact[:, 1])) / np.median(np.abs(m.exact[worst_bins, 1])),
})

# %% [markdown]
# The complex error against theory is larger than the magnitude's: for MFDRF its median is
# {glue:text}`complex_mfdrf:.0f` % while the magnitude alone is off by
# {glue:text}`mag_mfdrf:.0f` %; the rest is phase, with a median phase difference of
# {glue:text}`phase_mfdrf:.0f`°.
# The excitation reaches the structure through the converter's hold and the
# {glue:text}`f_out:.0f` Hz smoothing filter, which the continuous theory does not have. Their
# lag, read off the open loop of the virtual lab at the antiresonance ({glue:text}`f_lag:.1f` Hz),
# is {glue:text}`lag_drf:.1f`° at {glue:text}`fs_drf:.0f` samples/s and {glue:text}`lag_lqg:.1f`°
# at {glue:text}`fs_lqg:.0f` samples/s (LQG); in the closed loops the controller's delay adds to
# it. The 95th percentile against the exact DFRF comes from the bins of lowest response: the
# worst 5 % of the MFDRF bins have a median response {glue:text}`low_response:.0f` times below
# that of all bins, so the probe noise dominates there.
#
# ## The better practice: averaged $H_1$ with a window, and coherence
#
# With ordinary random noise (not periodic) a single record leaks, so the usual estimate is the
# $H_1$ estimator ({term}`H1`), $H_1 = S_{xy} / S_{xx}$, averaged over windowed segments
# (Welch's method; {func}`ssclib.experiment.frf.frf_h1`,
# {func}`ssclib.experiment.vlab.dfrf_h1_averaged`), with the coherence
# $\gamma^2 = |S_{xy}|^2 / (S_{xx} S_{yy})$ showing where the estimate can be trusted.
# {glue:text}`h1_n` Hann-windowed segments of {glue:text}`df:.4f` Hz resolution with
# {glue:text}`h1_overlap:.0f` % overlap take {glue:text}`h1_seconds:.1f` s of data
# ({numref}`fig-ch5-h1`).

# %% [markdown]
# The estimator in sight, on a shorter record of the same lab: band-limited Gaussian noise
# (`kind='random'`), a first segment discarded for the start transient, then Welch's averages
# with {func}`scipy.signal.csd` and {func}`scipy.signal.welch` beside
# {func}`ssclib.experiment.frf.frf_h1`:

# %%
N, n_seg = n_period, 4  # segment length (resolution df) and number of segments
e = band_limited_noise(N * (n_seg + 3) // 2, lab.fs, *sc.vlab_band_hz,
                       sc.vlab_excitation_rms, seed=sc.vlab_seed, kind="random")
rec = lab.run(e, sc.vlab_probe_noise_rms, seed=sc.vlab_seed)
x, y = rec.excitation[N:], rec.probes[N:, 1]  # without the first segment
print(f"{x.size / lab.fs:.0f} s of record at grid point 6, {n_seg} Hann segments "
      f"with 50 % overlap")

# %%
kw = dict(fs=lab.fs, window="hann", nperseg=N, noverlap=N // 2)
f, Sxx = welch(x, **kw)
_, Sxy = csd(x, y, **kw)  # E[conj(X) Y]
_, Syy = welch(y, **kw)
H1, coh = Sxy / Sxx, np.abs(Sxy) ** 2 / (Sxx * Syy)  # H1 and the coherence
_, H1_lib, _ = frf_h1(x, y, lab.fs, N, noverlap=N // 2)
band = (f >= sc.vlab_band_hz[0]) & (f <= sc.vlab_band_hz[1])
err = np.median(frf_error(H1[band], lab.frf(f[band])[:, 1]))
print(f"scipy against frf_h1: {below(np.abs(H1 - H1_lib).max(), 1e-12)} in./lb")
print(f"{n_seg} segments: median error {100 * err:.0f} %, "
      f"median coherence {np.median(coh[band]):.2f}")

# %% mystnb={"figure": {"caption": "The two estimators on the MFDRF loop at grid point 6: the paper's single period without a window (MFDRF's colour), the averaged H1 estimate with a Hann window (light blue) and the theory (thin black); below, the coherence of the H1 estimate, low where the estimate cannot be trusted.", "name": "fig-ch5-h1"}} tags=["hide-input"]
# the full record: dfrf_h1_averaged
h1 = study.vlab.measurement(scenario, Design.MFDRF, "h1")
m = single["MFDRF"]
fig, (ax, axc) = plt.subplots(2, 1, figsize=style.figsize(4.8), sharex=True,
                              height_ratios=(3, 1))
h1_color = "#56B4E9"  # a colour no design of the book uses
ax.semilogy(h1.f, np.abs(h1.H[:, 1]), color=h1_color, lw=1.2,
            label=f"H1, {sc.vlab_h1_averages} averages, Hann")
ax.semilogy(m.f, np.abs(m.H[:, 1]), lw=0.9, label="single period, no window",
            **style.design_style("MFDRF", marker=None))
ax.semilogy(h1.f, np.abs(h1.theory[:, 1]), color="k", lw=0.5, label="theory")
ax.set_ylabel("|DFRF| (in./lb)")
ax.legend(fontsize=8)
ax.grid(True, which="both", lw=0.3)
axc.plot(h1.f, h1.coherence[:, 1], color=h1_color, lw=0.8)
axc.set_ylabel("coherence")
axc.set_xlabel("frequency (Hz)")
axc.set_ylim(0, 1.05)
plt.tight_layout()
plt.show()

# %% tags=["remove-input"]
glue_all({"h1_seconds": h1.seconds, "h1_n": int(sc.vlab_h1_averages), "h1_overlap": 100 * sc.vlab_h1_overlap})

# %% [markdown]
# The errors of both estimators against the exact DFRF of the lab, at grid point 6, with the
# length of record each takes:

# %% tags=["nbval-check-output"]
show(errors, {"law": "loop", "estimator": "estimator",
              "record s": "record (s)",
              "median vs exact %": "median vs exact (%)",
              "95th pct vs exact %": "95th percentile (%)"},
     digits={"record (s)": 1, "median vs exact (%)": 2,
             "95th percentile (%)": 1})

# %% tags=["remove-input"]
pick = errors.set_index(["law", "estimator"])
p95 = pick["95th pct vs exact %"].unstack()
h1_better = [d for d in VLAB_DESIGNS if p95.loc[d, "h1"] < p95.loc[d, "single"]]
h1_worse = [d for d in VLAB_DESIGNS if d not in h1_better]
sigma1 = float(-paper.open_loop_roots()[0].real)
glue_all({
    "h1_median_mfdrf": pick.loc[("MFDRF", "h1"), "median vs exact %"],
    "single_median_mfdrf": pick.loc[("MFDRF", "single"), "median vs exact %"],
    "median_word": "smaller" if (pick.xs("single", level=1)["median vs exact %"]
                                 < pick.xs("h1", level=1)["median vs exact %"]).all() else "not always smaller",
    "h1_better_loops": ", ".join(h1_better) or "no loop", "h1_worse_loops": ", ".join(h1_worse) or "no loop",
    "h1_length_ratio": h1.seconds / m.seconds, "sigma1": sigma1, "tau1": 1.0 / sigma1,
})

# %% [markdown]
# The single period's median error is {glue:text}`median_word` than H1's for every loop (MFDRF:
# {glue:text}`single_median_mfdrf:.2f` % against {glue:text}`h1_median_mfdrf:.2f` %). With
# periodic excitation and a settled structure the paper's single period has no leakage and no
# window bias at the resonances; its only error is noise. The H1 estimate with random noise needs
# the Hann window against leakage, which biases the lightly damped peaks, most of all the open
# loop's (damping ratios of {glue:text}`zeta_ol_min:.2f` to {glue:text}`zeta_ol_max:.2f` %); its
# averaging beats the noise down at the weak bins, so its 95th percentile is the smaller for
# {glue:text}`h1_better_loops` (and the larger for {glue:text}`h1_worse_loops`), with a record
# {glue:text}`h1_length_ratio:.1f` times as long. Its coherence marks the antiresonances and the
# band edges as unreliable, which the single period cannot tell. The paper's remark that its
# single-period DFRFs were "reasonably smooth and repeatable" is what the theory of the estimator
# predicts for periodic random excitation.
#
# The catch is settling. The single period is exact only when the response is periodic; the open
# loop's first mode decays with a time constant of $\tau$ = 1/{glue:text}`sigma1:.2f` =
# {glue:text}`tau1:.0f` s (Table 4), so a record started too soon carries the start transient,
# which leaks into every bin. The median error of the open loop's single-period estimate against
# the exact DFRF, for records started some periods after the excitation is switched on:

# %% tags=["nbval-check-output"]
ol, rows = labs["open loop"], []
for k in (0, 1, 4, None):  # settling periods; None: the periodic steady state
    f, H, rec = dfrf_single_period(ol, sc.vlab_resolution_hz, sc.vlab_band_hz,
                                   sc.vlab_excitation_rms, sc.vlab_seed,
                                   sc.vlab_probe_noise_rms, settle_periods=k)
    err = 100 * np.median(frf_error(H[:, 1], ol.frf(f)[:, 1]))  # grid point 6
    t_k = np.nan if k is None else k * rec.t.size / ol.fs
    rows.append(("steady state" if k is None else k, t_k, err))
settling = pd.DataFrame(rows, columns=["settling periods", "settling s",
                                       "median vs exact %"])
show(settling, {"settling periods": "settling periods",
                "settling s": "settling (s)",
                "median vs exact %": "median error (%)"}, digits=1)

# %% tags=["remove-input"]
t_settle = settling["settling s"].iloc[2]
glue_all({"settle_err4": settling["median vs exact %"].iloc[2], "settle_s4": t_settle,
          "settle_decay4": np.exp(-sigma1 * t_settle)})

# %% [markdown]
# Even after {glue:text}`settle_s4:.0f` s of settling the median error is
# {glue:text}`settle_err4:.0f` %: the first mode's start transient has decayed only to
# $e^{-t/\tau}$ = {glue:text}`settle_decay4:.2f` of its size. The paper's single record was
# exact only if its excitation had run long enough before it; the virtual lab's periodic steady
# state is that long wait, computed at once.
#
# **Self-check.** (1) Why does the paper's single period need neither a window nor averaging?
# (2) What does a low coherence at a bin tell you that the single-period estimate cannot?
#
# ```{dropdown} Answers
# (1) The excitation is periodic with the record's length and the response has settled, so
# every excited bin holds the whole response to it: no leakage, and only the probe noise to
# average. (2) That the output there is not explained linearly by the input (noise, leakage or
# nonlinearity), so the estimate at that bin is not to be trusted.
# ```

# %% [markdown]
# ## Spillover: what the laboratory's stable LQG loop says
#
# The paper's analysis left modes {glue:text}`hi_modes` undamped and found the reduced LQG loop
# unstable in modes {glue:text}`spill_modes` (Table 4); in the laboratory nothing of the kind
# happened, which the paper ascribed to the real structure's damping of these modes. The
# observation is an inequality on the damping nobody measured: it must have been at least the
# smallest uniform damping ratio of modes {glue:text}`hi_modes` that stabilizes the loop. The
# thresholds ({func}`ssclib.study.vlab.stability_thresholds`), for the continuous
# loop of Eqs. (21) and (31) and for the virtual lab's sampled loop with the delay and the
# filters, as damping ratios and as multiples of the measured damping of modes
# {glue:text}`lo_modes`:

# %% tags=["nbval-check-output"]
thr = study.vlab.stability_thresholds(scenario)
zetas = np.concatenate([np.linspace(0.0, 1e-3, 6), np.geomspace(1.25e-3, 0.03, 16)])
# largest real parts for the figure below
sweep = study.vlab.stability_sweep(scenario, zetas)
for loop in ("continuous", "virtual lab"):
    x = [study.vlab.damping_multiples(scenario, z) for z in thr[loop]]
    thr[f"{loop} x"] = ["–" if k.max() == 0
                        else f"{k.min():.2f}-{k.max():.2f}" for k in x]
show(thr, {"design": "law", "continuous": "continuous",
           "continuous x": "continuous, x measured",
           "virtual lab": "virtual lab",
           "virtual lab x": "virtual lab, x measured"},
     digits="g3", index="law")

# %% tags=["remove-input"]
t = thr.set_index("design")
lqg_c, lqg_v = t.loc["LQG", "continuous"], t.loc["LQG", "virtual lab"]
drf_v = t.loc[list(DRF_DESIGNS), "virtual lab"]
no_delay = study.digital.stabilizing_higher_mode_damping(scenario, Design.LQG, delay_steps=0.0, drf_source=sc.vlab_drf_source)
no_filter = study.digital.stabilizing_higher_mode_damping(scenario, Design.LQG, sensor_fc_hz=None, drf_source=sc.vlab_drf_source)
mult_v = study.vlab.damping_multiples(scenario, lqg_v)
glue_all({
    "thr_lqg_c": lqg_c, "thr_lqg_v": lqg_v, "thr_mfdrf_v": t.loc["MFDRF", "virtual lab"],
    "thr_lqdrf_v": t.loc["LQDRF", "virtual lab"], "thr_drf_c_max": t.loc[list(DRF_DESIGNS), "continuous"].max(),
    "thr_drf_v_max": drf_v.max(),
    "lqg_c_vs_t3": lqg_c / sc.higher_mode_damping_table3, "lqg_v_vs_drf": lqg_v / drf_v.max(),
    "thr_no_delay": no_delay, "thr_no_filter": no_filter,
    "thr_mult_lo": mult_v.min(), "thr_mult_hi": mult_v.max(),
    "choice_vs_thr": sc.vlab_higher_mode_damping / t["virtual lab"].max(),
    "kalman_alpha_per_s": study.lq.kalman_alpha(scenario) / loop1.time_unit,
})

# %% [markdown]
# In continuous time the reduced LQG loop needs {glue:text}`thr_lqg_c:.4f`. That is
# {glue:text}`lqg_c_vs_t3:.1f` times the paper's {glue:text}`zeta_t3`: on this book's model the
# paper's value, which stabilized its own, is not enough (chapter 2 discusses it; the LQG design
# has the Kalman filter of the paper's three-times rule, alpha shift
# {glue:text}`kalman_alpha_per_s:.1f` 1/s). The digital loop needs more,
# {glue:text}`thr_lqg_v:.4f`: the delay of {glue:text}`delay:.2f` sampling periods at
# {glue:text}`fs_lqg:.0f` samples/s, the hold's half period and the sensor filter add phase lag
# that the reduced-model observer does not know about, and it turns the weak spillover of the
# unmodelled modes further towards instability. Without the delay the threshold would be
# {glue:text}`thr_no_delay:.4f`, without the sensor filter {glue:text}`thr_no_filter:.4f`.
# The DRF laws, stable for any positive definite gain in continuous time (their continuous
# thresholds are {glue:text}`thr_drf_c_max:.0f`), need a little damping of the higher modes
# once the chain's lag is in the loop ({glue:text}`thr_mfdrf_v:.5f` for MFDRF,
# {glue:text}`thr_lqdrf_v:.5f` for LQDRF), {glue:text}`lqg_v_vs_drf:.0f` times less than LQG.
#
# So the paper's stable LQG experiment says, on this model with this hardware chain, that modes
# {glue:text}`hi_modes` had a damping ratio of at least {glue:text}`thr_lqg_v:.4f`,
# {glue:text}`thr_mult_lo:.1f` to {glue:text}`thr_mult_hi:.1f` times the damping measured in
# modes {glue:text}`lo_modes`. The virtual lab's {glue:text}`zeta_hi` is
# {glue:text}`choice_vs_thr:.1f` times the largest threshold, and its LQG loop is stable because
# the value was chosen above it, not as evidence that the real structure was that damped.
# {numref}`fig-ch5-margin` shows how each loop's largest real part falls with the damping.

# %% mystnb={"figure": {"caption": "Largest real part of each loop against the damping ratio of modes 7-19, continuous (left) and in the virtual lab (right); a loop is stable below the black zero line. Each law has its colour and line style; its marker on the zero line is its threshold (the continuous DRF loops are stable without damping and have none). Where MFDRF and LQDRF coincide, LQDRF is the wide pale line. The vertical lines are the candidates of the damping section.", "name": "fig-ch5-margin"}} tags=["hide-input"]
marks = {f"{name} ({z:.3g})": z for name, z in candidates.items() if z > 0}
plots.plot_stability_sweep(sweep, thr, marks=marks)
plt.show()

# %% [markdown]
# Finally the LQG loop in the virtual lab itself, struck by a one-sample pulse at grid point
# {glue:text}`exc_gp`, without damping of modes {glue:text}`hi_modes` and with the virtual lab's
# ({numref}`fig-ch5-pulse`); the ratio of the largest displacement at grid point 6 in the last
# second of the record to that in the first:

# %% tags=["nbval-check-output"]
pulse = {z: study.vlab.free_response(scenario, Design.LQG, higher_modes=z, seconds=10.0)
         for z in (0.0, sc.vlab_higher_mode_damping)}
for z, (t_s, dsp) in pulse.items():
    n = t_s.size // 10  # one second
    ratio = np.abs(dsp[-n:, 1]).max() / np.abs(dsp[:n, 1]).max()
    print(f"damping {z:.3f}: last second / first second "
          f"= 10^{np.log10(ratio):.0f}")

# %% tags=["remove-input"]
s0 = sweep.query("design == 'LQG' and loop == 'virtual lab' and higher_modes == 0")["max real"].iloc[0]
glue_all({"lqg_growth": s0, "lqg_tenfold": np.log(10) / s0})

# %% mystnb={"figure": {"caption": "The LQG loop of the virtual lab after a 1-lb pulse at grid point 9: the envelope of the displacement at grid point 6 (largest value in each 50 ms), with undamped modes 7-19 (dashed), where the spillover oscillation grows, and with the virtual lab's damping (solid), where it decays.", "name": "fig-ch5-pulse"}} tags=["hide-input"]
fig, ax = plt.subplots(figsize=style.figsize(3.2))
lqg = style.design_style("LQG", marker=None)
for (z, (t_s, dsp)), ls in zip(pulse.items(), ("--", "-")):
    w = int(round(0.05 / (t_s[1] - t_s[0])))
    env = np.maximum.reduceat(np.abs(dsp[:, 1]), np.arange(0, t_s.size, w))
    ax.semilogy(t_s[::w], env, color=lqg["color"], ls=ls, lw=1.4,
                label=f"damping of modes 7-19: {z:.3f}")
ax.set_xlabel("time (s)")
ax.set_ylabel("|displacement| at grid point 6 (in.)")
ax.legend(fontsize=8)
plt.show()

# %% [markdown]
# Without damping the spillover oscillation grows as $e^{\sigma t}$ with $\sigma$ =
# {glue:text}`lqg_growth:.2f` 1/s, tenfold every {glue:text}`lqg_tenfold:.2f` s (the real lab
# would soon have hit the limits of its amplifiers); with the virtual lab's damping it decays.
#
# The difference between the laws at one colocated pair, in the paper's continuous analysis
# (modes 7-19 undamped): the velocity at grid point {glue:text}`exc_gp` after an impulse of the
# actuator there, $C_v e^{A_{cl}t} b_9$, under MFDRF ($A - BDC$, Eq. 31) and under the reduced
# LQG ($A_E$, Eq. 21), by python-control's `impulse_response` ({numref}`fig-ch5-impulse`):

# %%
p, k9 = m0.full, m0.full.actuators.index(sc.vlab_excitation)
T = np.linspace(0.0, 3.0, 3001) / TIME_UNIT_CS  # 3 s in the design unit cs
vel = {}
for name, A in (("MFDRF", laws.closed_loop_matrix(p, D["MFDRF"])), ("LQG", A_lqg)):
    n_c = A.shape[0] - p.A.shape[0]  # controller states (none for MFDRF)
    b = np.vstack([p.B[:, [k9]], np.zeros((n_c, 1))])
    c = np.hstack([p.velocity_rows([sc.vlab_excitation]), np.zeros((1, n_c))])
    r = control.impulse_response(control.ss(A, b, c, 0), T)
    vel[name] = np.squeeze(r.outputs) / TIME_UNIT_CS**2  # in./s per lb-s
t_s = T * TIME_UNIT_CS  # s
late = {k: np.abs(v[t_s > 2]).max() / np.abs(v).max() for k, v in vel.items()}
print("largest velocity after 2 s / largest overall:",
      ", ".join(f"{k} {x:.2f}" for k, x in late.items()))

# %%
looks = {k: style.design_style(k, marker=None) for k in vel}
anim = plots.vlab.animate_responses(t_s, vel, ylabel="velocity (in./s)", styles=looks)
glue("anim-ch5-impulse", anim, display=False)

# %% [markdown]
# ```{glue:figure} anim-ch5-impulse
# :name: fig-ch5-impulse
#
# The velocity at the colocated pair at grid point 9 after a 1 lb-s impulse of its actuator,
# MFDRF (top) and the reduced LQG (bottom), modes 7-19 undamped as in the paper's analysis
# (press play: the traces unfold over 3 s). Rate feedback damps every mode that moves at the
# pair; the LQG controller, blind to modes 7-19, leaves them ringing, and the spillover makes
# some of them grow.
# ```
#
# **Self-check.** (1) Why does the paper's stable LQG experiment give a lower bound, not a
# value, for the damping of modes 7-19? (2) In {numref}`fig-ch5-impulse`, why does the MFDRF
# response die out although modes 7-19 have no damping of their own?
#
# ```{dropdown} Answers
# (1) Any damping above the threshold gives a stable loop; the observation only excludes the
# values below it. (2) The rate feedback at the pair gives every mode that moves there damping
# of its own; only a mode with a node at all three pairs would be left undamped.
# ```
#
# ## Try it
#
# Every setting of the table at the top of the chapter is a field of `scenario`;
# `scenario.replace(field=value)` is a new scenario with it changed, on which every function of
# `study.vlab` recomputes (with the designs of chapters 2-4 it needs).
# The ones to try:
#
# * `vlab_higher_mode_damping` ({glue:text}`tag_vlab_higher_mode_damping`): the damping ratio
#   of modes 7-19, `scenario.replace(vlab_higher_mode_damping=0.01)`. Most functions also
#   take `higher_modes=` for one call:
#   `study.vlab.lab(scenario, Design.LQG, higher_modes=0.01).is_stable()`.
# * `vlab_drf_source` ({glue:text}`tag_vlab_drf_source`): `'paper'` runs the published Table 1
#   gains in the lab; most functions take `drf_source=` too.
# * The measurement: `vlab_probe_noise_rms` ({glue:text}`tag_vlab_probe_noise_rms`),
#   `vlab_excitation_rms` ({glue:text}`tag_vlab_excitation_rms`), `vlab_seed`
#   ({glue:text}`tag_vlab_seed`), `vlab_h1_averages` ({glue:text}`tag_vlab_h1_averages`);
#   `study.vlab.measurement(scenario, design, method, probe_noise_rms=..., seed=...,
#   settle_periods=...)` changes them for one measurement.
# * The signal chain: `pc1000_delay_steps` ({glue:text}`tag_pc1000_delay_steps`),
#   `sensor_filter_hz` ({glue:text}`tag_sensor_filter_hz`), `output_filter_hz`
#   ({glue:text}`tag_output_filter_hz`); or, for one lab,
#   `study.vlab.lab(scenario, design, chain=study.vlab.chain(scenario, delay_steps=0.0))`, and
#   `study.vlab.lab(scenario, design, dt=...)` for another sampling period.
#
# ## Exercises
#
# ```{exercise} The resolution and the open-loop peak
# :label: ex-ch5-resolution
#
# The half-power bandwidth of a lightly damped mode is about $2\zeta f_n$. From the open-loop
# roots of Table 4 (`paper.open_loop_roots()`, 1/s), how many bins of the paper's
# {glue:text}`df:.4f` Hz grid fall inside the half-power band of the first mode? What does this
# mean for the height of the open-loop first peak in a single-period measurement, and for a
# windowed estimate at the same resolution?
# ```
#
# ```{solution-start} ex-ch5-resolution
# :class: dropdown
# ```
#
# The band is narrower than one bin: the measured peak is the value at the nearest bin, below the
# true peak by an amount that depends on where the bin falls, and a window, which widens every
# peak by a few bins, flattens it further. The closed loops, damped by the feedback, have peaks
# many bins wide.

# %%
lam1_ol = paper.open_loop_roots()[0]
zeta1, fn1_ol = -lam1_ol.real / abs(lam1_ol), abs(lam1_ol) / (2 * np.pi)
band = 2 * zeta1 * fn1_ol  # Hz
print(f"half-power band of mode 1: {band:.4f} Hz = "
      f"{band / sc.vlab_resolution_hz:.2f} bins")

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} Between the thresholds
# :label: ex-ch5-between
#
# Take a damping ratio of modes 7-19 of 0.008 and one of 0.015. From the threshold table, predict
# for each which of the three laws is stable in the virtual lab. Then check with
# `study.vlab.stability_by_damping(scenario, [0.008, 0.015])`.
# ```
#
# ```{solution-start} ex-ch5-between
# :class: dropdown
# ```
#
# Both values lie above the DRF thresholds of the virtual lab, so MFDRF and LQDRF are stable;
# only 0.015 lies above its LQG threshold, so the LQG loop is unstable at 0.008.

# %%
show(study.vlab.stability_by_damping(scenario, [0.008, 0.015]),
     {"higher_modes": "damping ratio", "MFDRF": "MFDRF (1/s)",
      "LQDRF": "LQDRF (1/s)", "LQG": "LQG (1/s)", "unstable": "unstable"},
     digits=3, highlight=RED)

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} A faster PC-1000 for LQG
# :label: ex-ch5-rate
#
# The paper ran the LQG controller at {glue:text}`fs_lqg:.0f` samples/s; the PC-1000 could do
# {glue:text}`fs_drf:.0f`. At the faster rate the delay of {glue:text}`delay:.2f` sampling
# periods and the hold's lag are halved in time. With a damping ratio of modes 7-19 of 0.008
# (unstable at {glue:text}`fs_lqg:.0f` samples/s, previous exercise), predict
# whether the LQG loop of the virtual lab becomes stable, then check with
# `study.vlab.lab(scenario, Design.LQG, higher_modes=0.008, dt=0.0005)`.
# ```
#
# ```{solution-start} ex-ch5-rate
# :class: dropdown
# ```
#
# Less lag at the unmodelled modes brings the threshold down towards the continuous one of the
# threshold table, which lies below 0.008: the loop becomes stable.

# %%
for dt in (sc.lqg_dt, sc.lqg_dt / 2):
    lab = study.vlab.lab(scenario, Design.LQG, higher_modes=0.008, dt=dt)
    rate = np.log(lab.spectral_radius()) / dt
    print(f"{1 / dt:.0f} samples/s: largest real part {rate:+.2f} 1/s")

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} Noisier probes
# :label: ex-ch5-noise
#
# Raise the probes' noise tenfold, to 1 mil rms. Which of the four Fig. 5 features will the
# single-period measurement get most wrong, and why? Check with
# `study.vlab.feature_comparison(scenario, Design.MFDRF, "w6", probe_noise_rms=1e-3)`.
# ```
#
# ```{solution-start} ex-ch5-noise
# :class: dropdown
# ```
#
# The antiresonance, where the response is smallest and the noise counts most; the peaks, with
# responses many times larger, hardly change.

# %%
noisy = study.vlab.feature_comparison(scenario, Design.MFDRF, "w6",
                                      probe_noise_rms=1e-3)
show(noisy, {"feature": "feature",
             "measured vs exact %": "measured vs exact (%)"}, digits=1)

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} Argue the other choice
# :label: ex-ch5-argue
#
# A reader holds that modes 7-19 of this structure can be no better damped than its best-damped
# measured mode. What does the virtual lab then predict for the paper's LQG experiment, and what
# would the paper's observation imply? Name the settings of the book that could be wrong instead.
# ```
#
# ```{solution} ex-ch5-argue
# :class: dropdown
#
# The damping candidates table answers the first part: with the best-damped measured mode's
# damping the virtual lab's LQG loop is unstable, and the lab would have shown the spillover
# the paper did not see. If the reader is right, something else in the book makes the spillover
# stronger than it was: the reconstructed structure (chapter 1; the unmodelled modes' shapes at
# the sensors decide the spillover), the sensor filter corner `sensor_filter_hz` (a choice:
# without the filter the threshold drops, see the spillover section), or the Kalman filter's
# settings (chapter 2). The paper's own model, with 0.001, was stable in continuous time; the
# book's needs more.
# ```
#
# ## What you learned
#
# * A virtual laboratory closes the full structure, the signal chain and the digital
#   controller exactly in discrete time; it reproduces the character of the paper's Fig. 5 for
#   all four loops, and the features the paper quotes within a few per cent in frequency.
# * With periodic excitation and a settled structure the paper's single-period DFRF is exact
#   but for the probe noise; the averaged, windowed $H_1$ with its coherence is the safer
#   general method, at several times the record length.
# * A setting nobody measured is presented as a choice, with what the alternatives give. Here
#   it decides the spillover question: the paper's stable LQG experiment implies that modes
#   7-19 were damped at least {glue:text}`thr_lqg_v:.4f` (with the digital chain), far more
#   than the rate feedback loops need.

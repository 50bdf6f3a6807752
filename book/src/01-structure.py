# %% [markdown]
# # The laboratory structure and its finite-element model
#
# The paper's test article is a small laboratory model of a large space structure: low,
# closely spaced natural frequencies and very little inherent damping. A vertical steel beam,
# 80 in. long with a 2 x 1/8 in. cross-section, hangs from two cables at its top and is held down
# by two cables at its bottom; a 32-in. aluminium crosspiece with magnets at its ends is clamped
# to it, tuned so that the third and fourth modes are close together. Three colocated pairs of
# velocity sensor and force actuator sit at grid points 5, 7 and 9.
#
# The paper gives the geometry and the element types, and the results of its model: the 19
# natural frequencies (Table 4), the measured damping of the first six modes (Table 4), and the
# closed-loop behaviour of two published direct rate feedback ({term}`DRF`) gains (Tables 1, 2
# and 4). The model itself (its Ref. 15) is not available. This chapter builds the finite
# elements, rebuilds the structure from what the paper states, fits what it does not state, and
# shows how well the reconstruction agrees.
#
# **In this chapter you will learn**
#
# * how a beam, cables in tension and a spring-mass appendage become a 19-degree-of-freedom
#   finite-element model, with the geometric stiffness of the tension;
# * why natural frequencies alone cannot determine a structure's masses, and how the published
#   feedback gains fix them;
# * how to judge a reconstruction: the residuals, the parameters against physical bounds, the
#   sensitivity of the fit to each parameter;
# * what the reduced model of Eqs. (6)-(8) keeps of the full one.
#
# ```{note}
# This page is a notebook. To run it yourself, set up the book as in {doc}`before-you-start`,
# then download the page (the download button at the top) or open `book/01-structure.ipynb`.
# ```

# %%
import dataclasses

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import scipy.linalg

import ssclib
from ssclib import calibration, plots, style
from ssclib.model import lab, paper
from ssclib.notebook import below, glue, glue_all, show
from ssclib import study
from ssclib.study import Scenario

style.use_book_style()
sc = Scenario()  # the book's settings (each tagged paper / choice / fitted)
print(f"ssclib {ssclib.__version__}: inches, pounds, seconds")

# %% [markdown]
# ## The structure
#
# {numref}`fig-ch1-schematic` redraws the paper's Figs. 1 and 2 with the reconstructed
# proportions (the cable lengths and the crosspiece position are fitted below). Grid point 1 is
# the top of the beam, grid point 9 the bottom, 10 in. apart. The model moves out of the plane of
# the drawing: each grid point has a translation $w_i$ and a bending rotation $\theta_i$, and the
# crosspiece has one degree of freedom of its own, its symmetric out-of-plane bending.

# %% mystnb={"figure": {"caption": "The laboratory structure seen from the side, with the reconstructed cable lengths and crosspiece position: the beam (grid points 1 to 9), the four cables, the crosspiece with its end magnets, the three sensor/actuator pairs and the two extra sensors of the five-sensor LQG design.", "name": "fig-ch1-schematic"}} tags=["hide-input"]
fig, ax = plt.subplots(figsize=style.figsize(6.0))
plots.draw_lab_schematic(lab.lab_parameters(), ax=ax)
plt.show()

# %% [markdown]
# ## The elements
#
# **Beam.** Each of the eight 10-in. elements is an Euler-Bernoulli beam with degrees of freedom
# $[w_1, \theta_1, w_2, \theta_2]$, cubic Hermite interpolation, and the consistent mass matrix
#
# $$
# m_e = \frac{\rho A L}{420}\begin{bmatrix}156 & 22L & 54 & -13L\\ 22L & 4L^2 & 13L & -3L^2\\
# 54 & 13L & 156 & -22L\\ -13L & -3L^2 & -22L & 4L^2\end{bmatrix}.
# $$
#
# Its stiffness is the elastic part plus the geometric stiffness of the axial tension $N$ that
# the cables and the hanging weight put in the beam:
#
# $$
# k_e = \frac{EI}{L^3}\begin{bmatrix}12 & 6L & -12 & 6L\\ 6L & 4L^2 & -6L & 2L^2\\
# -12 & -6L & 12 & -6L\\ 6L & 2L^2 & -6L & 4L^2\end{bmatrix}
# + \frac{N}{30L}\begin{bmatrix}36 & 3L & -36 & 3L\\ 3L & 4L^2 & -3L & -L^2\\
# -36 & -3L & 36 & -3L\\ 3L & -L^2 & -3L & 4L^2\end{bmatrix}.
# $$
#
# The tension is not uniform: an element carries the bottom cables' tension plus the weight of
# everything below it, so the top cables carry the bottom tension plus the total weight.
#
# **Cables.** Each cable is a single string-in-tension element fixed at its far end, with
# stiffness $T/L\,[1, -1; -1, 1]$ and consistent mass $\rho L/6\,[2, 1; 1, 2]$; only its
# beam end moves, so it adds no degree of freedom.
#
# **Crosspiece.** Only its symmetric out-of-plane motion is modelled, as a spring-mass system:
# an effective mass on an effective spring attached to the beam at the clamp. The clamp adds a
# lumped mass and rotary inertia there, and the coils (grid points 5, 7, 9) and the cable clamps
# (1, 9) add lumped masses. That makes $n = 2 \times 9 + 1 = 19$ degrees of freedom. The
# functions are {func}`ssclib.core.elements.beam_element`,
# {func}`ssclib.core.elements.string_element` and the {class}`ssclib.core.assembly.Assembler`.
# A first check: sixteen elements of a pinned-pinned beam under tension against the exact
# $\omega_k^2 = (k\pi/L)^4 EI/\rho A + (k\pi/L)^2 N/\rho A$.

# %% tags=["nbval-check-output"]
EI, rhoA, L, N = 9.7e3, 1.83e-4, 80.0, 70.0  # lb·in², lb·s²/in², in., lb
ne = 16  # elements
asm = ssclib.Assembler()
for i in range(ne + 1):  # pinned ends: no translation at the two end nodes
    if 0 < i < ne:
        asm.add_dof(f"w{i}")
    asm.add_dof(f"t{i}")
for e in range(ne):
    k, m = ssclib.beam_element(L / ne, EI, rhoA, axial_force=N)
    dofs = [f"w{e}", f"t{e}", f"w{e + 1}", f"t{e + 1}"]
    asm.add([d if d in asm.labels else None for d in dofs], k, m)
fe = ssclib.Structure(asm.M, asm.K, asm.labels).modes().omega[:3]
kk = np.arange(1, 4) * np.pi / L
exact = np.sqrt(kk**4 * EI / rhoA + kk**2 * N / rhoA)
print("FE    (rad/s):", np.round(fe, 2))
print("exact (rad/s):", np.round(exact, 2))

# %% [markdown]
# ````{admonition} Self-check
# :class: tip
#
# 1. Why does the beam's stiffness depend on the cable tension?
# 2. A cable adds stiffness and mass but no degree of freedom. Why?
# 3. Where do the $2 \times 9 + 1 = 19$ DOF come from?
#
# ```{dropdown} Answers
# 1. The axial tension adds the geometric stiffness $N/(30L)[\dots]$ to the elastic one: a string in tension resists sideways motion, and so does a beam under tension.
# 2. Its far end is fixed, so only its beam end moves; its matrices are added to the beam's DOF there.
# 3. A translation and a rotation at each of the nine grid points, plus the crosspiece's one.
# ```
# ````
#
# ## What is reconstructed, and from what
#
# The quantities the paper does not give are the cable tensions and lengths, the lumped masses,
# where the crosspiece is clamped, the crosspiece's effective spring and mass, the clamp's rotary
# inertia, and the beam's Young's modulus (the paper says "steel" only): the
# {glue:text}`n_params` fields of {class}`ssclib.model.lab.LabParameters`. They are bounded by
# physics: handbook ranges for the modulus, cantilever theory for the crosspiece arms with
# magnets of plausible weight, lumped masses from a few grams up (the bounds are in
# {data}`ssclib.calibration.fit.PARAMETER_BOUNDS`, and in the table further down).
#
# Frequencies alone cannot fix the scale of the masses: multiply every mass and stiffness by the
# same factor and they do not change ({numref}`ex-ch1-scale` tries it). The published
# rate-feedback gains can. Under $u = -D\dot q$ a mode $i$ gains a decay rate of about
# $\tfrac12 \phi_i^T U D U^T \phi_i$, which depends on the mass-normalized mode shapes at the
# actuators, that is, on the mass scale. So the fit uses:
#
# * the 19 open-loop frequencies of Table 4;
# * the two published gains of Table 1 with the closed-loop real parts of modes 1-6 they produce
#   (Table 4, MFDRF and LQDRF columns) and their damping ratios (Table 2, same columns);
# * the measured open-loop damping of modes 1-6 (Table 4) as the inherent damping.
#
# Every result of the linear quadratic designs ({term}`LQR` and {term}`LQG`, the LQ columns of
# Tables 2-5) stays out of the fit: chapter 2 uses them as the held-out test of the
# reconstruction. The residuals are logarithmic ratios $\ln(\text{model}/\text{paper})$, with the
# six modelled frequencies weighted three times:

# %%
weights = pd.DataFrame(list(calibration.FIT_WEIGHTS.items()),
                       columns=["residual group", "weight"])
show(weights, digits=1)

# %% [markdown]
# {func}`ssclib.calibration.fit.fit_lab_parameters` runs nonlinear least squares in the
# logarithms of the parameters from {glue:text}`n_starts` quasi-random starts (a seeded Sobol
# sequence) and keeps the best; it takes about a minute, and its result is stored in the package
# (`ssclib/data/lab_parameters.json`) so that {func}`ssclib.model.lab.lab_structure` is instant
# and deterministic. The test suite re-runs the whole multistart and checks that it reproduces the
# stored parameters. Here we refine from the stored point only, which shows that it is a
# converged minimum:

# %% tags=["nbval-check-output"]
stored = lab.lab_parameters()
refit = calibration.fit_lab_parameters(n_starts=0, x0=stored)
change = np.abs(refit.parameters.to_vector() / stored.to_vector() - 1).max()
print(f"fit cost {refit.cost:.4f}; largest change of a parameter on "
      f"refinement: {below(change, 1e-3)}")

# %% tags=["remove-input"]
import inspect

STEP = inspect.signature(calibration.fit_sensitivity).parameters["rel_step"].default
bounds = pd.DataFrame(calibration.bounds_report(stored))
sens = pd.DataFrame(calibration.fit_sensitivity(stored)).sort_values("jacobian norm", ascending=False)
on_bound = bounds.loc[bounds.at_bound != "", "parameter"].tolist()
n_starts = inspect.signature(calibration.fit_lab_parameters).parameters["n_starts"]
# the fields of LabParameters as a reader names them, with their units
NAMES = {"E_steel": "Young's modulus (psi)", "tension_bottom": "bottom cable tension (lb)",
         "cable_length_top": "top cable length (in.)",
         "cable_length_bottom": "bottom cable length (in.)",
         "coil_mass": "coil mass (lb·s²/in.)", "cable_clamp_mass": "cable clamp mass (lb·s²/in.)",
         "crosspiece_position": "crosspiece clamp below grid point 1 (in.)",
         "crosspiece_clamp_mass": "crosspiece clamp mass (lb·s²/in.)",
         "crosspiece_stiffness": "crosspiece spring (lb/in.)",
         "crosspiece_mass": "crosspiece mass (lb·s²/in.)",
         "crosspiece_clamp_inertia": "clamp rotary inertia (lb·s²·in.)"}
assert set(NAMES) == set(lab.LabParameters.names())
plain = {k: v.rsplit(" (", 1)[0] for k, v in NAMES.items()}  # without the unit
glue_all({
    "n_starts": n_starts.default,
    "n_params": len(lab.LabParameters.names()),
    "on_bound": ", ".join(plain[n] for n in on_bound) or "no parameter",
    "sharp": ", ".join(plain[n] for n in sens["parameter"][:4]),
    "loose": ", ".join(plain[n] for n in sens["parameter"][-3:]),
    "sens_step": 100 * STEP,
})


def reading_name(quantity):
    """'omega 3' -> 'ω, mode 3'; 'MFDRF zeta 2' -> 'MFDRF ζ, mode 2'; RP stays RP."""
    kind, _, mode = quantity.rpartition(" ")
    kind = "ω" if kind == "omega" else kind.replace(" zeta", " ζ")
    return f"{kind}, mode {mode}"

# %% [markdown]
# The fitted parameters against their bounds ({glue:text}`on_bound` lies on a bound; `position`
# is 0 at the lower bound and 1 at the upper, on a logarithmic scale), in inches, pounds and
# seconds, each with its unit in the parameter's name:

# %%
heads = {"parameter": "parameter", "lower": "lower bound",
         "value": "fitted value", "upper": "upper bound", "position": "position"}
show(bounds.replace({"parameter": NAMES}), heads,
     digits={"lower bound": "g4", "fitted value": "g4", "upper bound": "g4",
             "position": 2})

# %% [markdown]
# The same values in the units one would measure them in:

# %% tags=["nbval-check-output"]
p = stored
info = lab.lab_structure().info
print(f"Young's modulus {p.E_steel / 1e6:.2f} × 10⁶ psi")
print(f"bottom cable tension {p.tension_bottom:.1f} lb, "
      f"top {info['tension_top']:.1f} lb, "
      f"total weight {info['total_weight']:.2f} lb")
print(f"cable lengths: top {p.cable_length_top:.1f} in., "
      f"bottom {p.cable_length_bottom:.1f} in.")
print(f"weights: coil {p.coil_mass * lab.G:.3f} lb, "
      f"cable clamp {p.cable_clamp_mass * lab.G:.3f} lb, "
      f"crosspiece clamp {p.crosspiece_clamp_mass * lab.G:.3f} lb")
print(f"crosspiece clamped {p.crosspiece_position:.1f} in. below grid point 1")
f_cross = np.sqrt(p.crosspiece_stiffness / p.crosspiece_mass) / (2 * np.pi)
print(f"crosspiece alone: {f_cross:.2f} Hz")

# %% tags=["remove-input"]
grid_xc = 1 + p.crosspiece_position / paper.value("beam element length")
hz = lab.lab_structure().modes().hz
glue_all({"xc": p.crosspiece_position, "xc_grid": round(grid_xc, 1), "f_cross": f_cross,
          "f3": hz[2], "f4": hz[3]})

# %% [markdown]
# The values are physical: a modulus within the handbook range for steel, a few pounds of
# hardware, cables a few feet long. The crosspiece lands {glue:text}`xc:.1f` in. below the top,
# at grid point {glue:text}`xc_grid` (the fit places it freely along the beam); on its own it
# would vibrate at {glue:text}`f_cross:.2f` Hz, between the structure's third and fourth modes
# ({glue:text}`f3:.2f` and {glue:text}`f4:.2f` Hz), which is what makes them a close pair. The
# largest residual of each group of calibration quantities:

# %% tags=["nbval-check-output"]
report = pd.DataFrame(calibration.fit_report(stored))  # a record array, as a table
largest = report.groupby("group", as_index=False)["error %"].agg(
    lambda e: np.abs(e).max())
show(largest, {"group": "calibration quantities",
               "error %": "largest |model/paper - 1| (%)"}, digits=2)

# %% [markdown]
# and every quantity, the paper beside the model (frequencies in rad/s, real parts in 1/s,
# damping ratios dimensionless; open the table):

# %% tags=["hide-output"]
show(report.assign(quantity=report["quantity"].map(reading_name)),
     {"quantity": "quantity", "paper": "paper", "model": "model",
      "error %": "error (%)"},
     digits={"paper": "g4", "model": "g4", "error (%)": 2})

# %% [markdown]
# How sensitive is the fit to each parameter? The table gives the change in the fit cost when one
# parameter alone moves by $\pm${glue:text}`sens_step:.0f` %, and the norm of the residuals'
# derivative with respect to its logarithm. The data determine {glue:text}`sharp` most sharply;
# {glue:text}`loose` are the loosest, so their values matter least to anything that follows
# (open the table).

# %% tags=["hide-output"]
show(sens.replace({"parameter": NAMES}),
     {"parameter": "parameter",
      "cost change +": f"cost change, +{100 * STEP:g} %",
      "cost change -": f"cost change, -{100 * STEP:g} %",
      "jacobian norm": "|d residuals / d ln p|"}, digits="g3")

# %% [markdown]
# ````{admonition} Self-check
# :class: tip
#
# 1. Why can the natural frequencies alone not fix the masses?
# 2. A parameter's sensitivity is small. What does that say about its fitted value?
#
# ```{dropdown} Answers
# 1. Scaling $m$ and $k$ by one factor leaves $k\phi = \omega^2 m\phi$ unchanged; only the mass-normalized shapes, and so the effect of feedback, see the scale.
# 2. That the data hardly determine it: other values fit almost as well, and it matters little to what follows.
# ```
# ````
#
# ## The 19 natural frequencies
#
# {func}`ssclib.model.lab.build_lab_structure` assembles the elements above with the fitted
# parameters into the 19-DOF $m$ and $k$ (Eq. 1); the natural frequencies and the
# mass-normalized mode shapes are the generalized symmetric eigenproblem
# $k\phi = \omega^2 m\phi$, $\phi^T m\phi = 1$, one call of `scipy.linalg.eigh`:

# %% tags=["nbval-check-output"]
s = lab.build_lab_structure(lab.lab_parameters())  # the assembly of Eq. (1)
print(f"{s.n} DOF:", " ".join(s.dof_labels))
w2, Phi = scipy.linalg.eigh(s.K, s.M)  # k phi = omega^2 m phi, phi^T m phi = 1
omega = np.sqrt(w2)
print("first six frequencies (Hz):", np.round(omega[:6] / (2 * np.pi), 2))
print("against Structure.modes():",
      below(np.abs(omega / s.modes().omega - 1).max(), 1e-10))
print("ΦᵀmΦ = I:", below(np.abs(Phi.T @ s.M @ Phi - np.eye(s.n)).max(), 1e-10))

# %% [markdown]
# The model beside the paper's Table 4, the paper's own finite-element frequencies quoted to
# three significant figures ({numref}`fig-ch1-frequencies`):

# %% tags=["nbval-check-output"]
freq = study.tables.frequencies(sc)
show(freq, {"mode": "mode", "paper": "paper (rad/s)", "model": "model (rad/s)",
            "model Hz": "model (Hz)", "error %": "error (%)"},
     digits={"paper (rad/s)": 1, "model (rad/s)": 2, "model (Hz)": 3,
             "error (%)": 2},
     index="mode")

# %% mystnb={"figure": {"caption": "Error of the model's natural frequencies against the paper's Table 4. The six modelled modes (left of the dotted line) are fitted with three times the weight of the others.", "name": "fig-ch1-frequencies"}} tags=["hide-input"]
fig, ax = plt.subplots(figsize=style.figsize(3.0))
colour = style.design_style("open loop")["color"]
ax.bar(freq["mode"], freq["error %"], color=colour)
ax.axvline(6.5, color="0.4", ls=":")
ax.axhline(0, color="k", lw=0.8)
ax.set_xticks(freq["mode"])
ax.set_xlabel("mode")
ax.set_ylabel("model / paper - 1 (%)")
plt.show()

# %% tags=["remove-input"]
err = freq["error %"].abs()
glue_all({"err6": err[:6].max(), "err19": err.max(),
          "errdrf": report.loc[report.group == "DRF root", "error %"].abs().max()})

# %% [markdown]
# The first six modes agree within {glue:text}`err6:.2f` %, all nineteen within
# {glue:text}`err19:.2f` %; the published frequencies below mode 7 are themselves rounded to
# the nearest 1 rad/s. The paper quotes the first two as 1.9 Hz and 4.8 Hz.
#
# ## The first six mode shapes
#
# The paper's Fig. 2 shows the six lowest modes; {numref}`fig-ch1-modes` shows them for the
# model, with the model's frequency and the paper's in parentheses. Modes 1 and 2 are the beam
# swinging and rocking on its cables; modes 3 and 4 are the close pair in which the crosspiece
# moves against and with the beam.

# %% mystnb={"figure": {"caption": "The six lowest mode shapes: the beam's translations at grid points 1 to 9 (line) and the crosspiece's motion (square, at its clamp), each scaled to a largest translation of 1; frequencies of the model, the paper's in parentheses.", "name": "fig-ch1-modes"}} tags=["hide-input"]
s = lab.lab_structure()
fig, axes = plt.subplots(2, 3, figsize=style.figsize(7.0), sharey=True)
w_paper = freq["paper"].to_numpy()  # rad/s
plots.plot_mode_shapes(s, 6, axes=axes.ravel(), omega_paper=w_paper)
fig.tight_layout()
plt.show()

# %% [markdown]
# {numref}`fig-ch1-mode-animation` shows the same six modes moving, each through one period of
# its own vibration.

# %% tags=["hide-input"]
anim = plots.structure.animate_mode_shapes(s, 6, omega_paper=w_paper)
glue("ch1_mode_animation", anim, display=False)

# %% [markdown]
# ```{glue:figure} ch1_mode_animation
# :name: fig-ch1-mode-animation
#
# The six lowest mode shapes vibrating (play, or step with the buttons): the beam's
# translations at grid points 1 to 9 (blue), the crosspiece's motion at its clamp (red
# square), the extreme shape in grey; each mode goes through one period of its own in the
# same number of frames, so the panels keep step although the frequencies differ (model, in
# Hz; the paper's in parentheses).
# ```

# %% [markdown]
# ## Inherent damping
#
# The paper includes the measured open-loop damping of the first six modes only, "because
# actual damping ratios could not be determined" for the higher ones, which are left undamped;
# for the performance indices of Table 3 it adds $\zeta = 0.001$ to the higher modes. Both
# variants come from {func}`ssclib.model.lab.lab_damping_ratios`, and the damping matrix is built
# mode by mode, $c = m\Phi\,\mathrm{diag}(2\zeta_i\omega_i)\,\Phi^T m$, so that it does not
# couple the undamped modes (the assumption under Eq. 1). The damping ratios of the first eight
# modes:

# %% tags=["nbval-check-output"]
z3 = sc.higher_mode_damping_table3
zeta = {"mode": np.arange(1, 9),
        "paper's analysis": lab.lab_damping_ratios(0.0)[:8],
        f"Table 3 variant ({z3:g} in 7-19)": lab.lab_damping_ratios(z3)[:8]}
show(pd.DataFrame(zeta), digits=4, index="mode")

# %% [markdown]
# ## The reduced model (Eqs. 6-8)
#
# The controller hardware limits the LQG design to a reduced model: the translations at grid
# points 1, 3, 5, 7, 9 and the crosspiece, and the six lowest modes ($n_R = 6$). The reduced
# coordinates are physical DOF, not modal amplitudes. With $\Phi_R$ the $6 \times 6$ partition
# of the mass-normalized modal matrix at those DOF and modes,
#
# $$
# m_R^{-1}c_R = \Phi_R\,\mathrm{diag}(2\zeta_i\omega_i)\,\Phi_R^{-1} \quad (6), \qquad
# m_R^{-1}k_R = \Phi_R\,\mathrm{diag}(\omega_i^2)\,\Phi_R^{-1} \quad (7), \qquad
# m_R^{-1}U_R = \Phi_R\,\mathrm{diag}(M_i^{-1})\,\Phi_R^T U_R \quad (8).
# $$
#
# The three equations are three matrix products on the full model's modes, here in numpy;
# {func}`ssclib.core.reduction.reduce_model` computes the same, with its checks (a retained
# partition $\Phi_R$ far from singular, one damping ratio per mode):

# %% tags=["nbval-check-output"]
sd = lab.damped_lab_structure()
full = sd.modes()
n_R, idx = lab.N_R, sd.index(list(lab.REDUCED_DOF))
Phi_R = full.Phi[np.ix_(idx, range(n_R))]  # retained DOF x retained modes
w, z = full.omega[:n_R], lab.lab_damping_ratios()[:n_R]
inv = np.linalg.inv(Phi_R)
MinvC_R = Phi_R @ np.diag(2 * z * w) @ inv  # Eq. (6)
MinvK_R = Phi_R @ np.diag(w**2) @ inv  # Eq. (7)
at = [lab.REDUCED_DOF.index(a) for a in lab.PAIRS]
U_R = np.eye(n_R)[:, at]  # unit forces at grid points 5, 7, 9
MinvU_R = Phi_R @ Phi_R.T @ U_R  # Eq. (8), modal masses M_i = 1
red = ssclib.reduce_model(sd, lab.REDUCED_DOF, z)
pairs = [(MinvC_R, red.MinvC), (MinvK_R, red.MinvK),
         (MinvU_R, red.MinvU(lab.PAIRS))]
gap = max(np.abs(a - b).max() / np.abs(b).max() for a, b in pairs)
print("Eqs. (6)-(8) in numpy against reduce_model:", below(gap, 1e-12))

# %% [markdown]
# By construction the reduced model has exactly the six frequencies, damping ratios and mode
# shapes (at the retained DOF) of the full model, and the check is direct (errors at the level
# of rounding are printed as a bound):

# %% tags=["nbval-check-output"]
sd = lab.damped_lab_structure()
red = ssclib.reduce_model(sd, lab.REDUCED_DOF, lab.lab_damping_ratios()[:6])
A_R, _ = ssclib.first_order(red.MinvC, red.MinvK, red.MinvU(lab.PAIRS))
lam = np.linalg.eigvals(A_R)
lam = lam[lam.imag > 0][np.argsort(lam[lam.imag > 0].imag)]
full = sd.modes()
freq_err = np.abs(np.abs(lam) / full.omega[:6] - 1).max()
zeta_err = np.abs(-lam.real / np.abs(lam) - lab.lab_damping_ratios()[:6]).max()
residual = red.MinvK @ red.Phi_R - red.Phi_R * full.omega[:6] ** 2
shape_err = np.linalg.norm(residual) / np.linalg.norm(red.MinvK)
print("frequency error (relative):", below(freq_err, 1e-12))
print("damping error:", below(zeta_err, 1e-12))
print("mode-shape residual ‖m⁻¹k Φ − Φ diag(ω²)‖ / ‖m⁻¹k‖ (reduced):",
      below(shape_err, 1e-12))

# %% [markdown]
# ````{admonition} Self-check
# :class: tip
#
# 1. The reduced coordinates are physical DOF, not modal amplitudes. What does the controller gain from that?
# 2. What does the reduced model not know about?
#
# ```{dropdown} Answers
# 1. Its states are translations it can relate to sensors and actuators at those points; the model still holds exactly the six modes at those DOF (Eqs. 6-8).
# 2. Modes 7-19: they are absent from $\Phi_R$, although the sensors and actuators see them. Chapter 2 shows what that costs (spillover).
# ```
# ````
#
# ## Try it
#
# The reconstruction is a set of numbers a reader can change. {func}`ssclib.model.lab.build_lab_structure`
# assembles the model for any {class}`~ssclib.model.lab.LabParameters`; a changed copy is
# `dataclasses.replace(lab.lab_parameters(), crosspiece_position=40.0)`. The same parameters
# drive every later chapter through the study's scenario:
# `Scenario(lab=...)` (or `sc.replace(lab=...)`) is a study of its own: every design
# and table for another structure. The bounds of the fit are
# {data}`ssclib.calibration.fit.PARAMETER_BOUNDS`, and
# `calibration.fit_lab_parameters(n_starts=8, seed=1)` repeats the fit from other starts in a few
# seconds per start.
#
# ## Exercises
#
# ```{exercise} The mass scale
# :label: ex-ch1-scale
#
# Multiply the mass and the stiffness matrices of the lab structure by the same factor 2. Predict
# what happens to the natural frequencies and to the mass-normalized mode shapes, then check with
# {class}`ssclib.core.structure.Structure`. Why does this make the published rate-feedback roots
# (Table 4) necessary for the fit?
# ```
#
# ```{solution-start} ex-ch1-scale
# :class: dropdown
# ```
#
# The eigenproblem $k\phi = \omega^2 m\phi$ is unchanged by a common factor, so the frequencies
# stay; mass-normalized shapes ($\phi^T m \phi = 1$) shrink by $1/\sqrt{2}$, and with them the
# modal force of a rate gain, $\phi^T U D U^T \phi$, halves. Only feedback sees the mass scale.

# %%
s = lab.lab_structure()
s2 = ssclib.Structure(2 * s.M, 2 * s.K, s.dof_labels)
w, w2 = s.modes().omega, s2.modes().omega
print(f"largest frequency change: {below(np.abs(w2 / w - 1).max(), 1e-12)}")
phi, phi2 = s.modes().Phi[:, 0], s2.modes().Phi[:, 0]
print(f"shape ratio: {np.abs(phi2).max() / np.abs(phi).max():.4f}")

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} Move the crosspiece
# :label: ex-ch1-crosspiece
#
# Clamp the crosspiece at grid point 5 (40 in. below the top) instead of near grid point 7.
# Before computing: which modes do you expect to change most, and will modes 3 and 4 stay a close
# pair? Then compute the first six frequencies of the changed structure.
# ```
#
# ```{solution-start} ex-ch1-crosspiece
# :class: dropdown
# ```
#
# The crosspiece couples to the modes that move at its clamp; at grid point 5 (a node of mode 2
# nearby) the coupling with modes 3 and 4 changes and so does their spacing.

# %%
at_5 = 4 * paper.value("beam element length")  # grid point 5, in. below 1
moved = lab.build_lab_structure(
    dataclasses.replace(lab.lab_parameters(), crosspiece_position=at_5))
hz_7 = lab.lab_structure().modes().hz[:6]
print("Hz, clamp near grid point 7:", np.round(hz_7, 2))
print("Hz, clamp at grid point 5:  ", np.round(moved.modes().hz[:6], 2))

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} The cable tension
# :label: ex-ch1-tension
#
# The bottom cables' tension is one of the sharply determined parameters. Raise it by 20 % and
# lower it by 20 %. Which modes move most, and why those? Compare with the sensitivity table above.
# ```
#
# ```{solution-start} ex-ch1-tension
# :class: dropdown
# ```
#
# The tension stiffens the cables and, through the geometric stiffness, the beam: the modes in
# which the beam swings and rocks on its cables (1 and 2) move most.

# %%
p0, hz0 = lab.lab_parameters(), lab.lab_structure().modes().hz[:6]
for factor in (0.8, 1.2):
    q = dataclasses.replace(p0, tension_bottom=factor * p0.tension_bottom)
    change = 100 * (lab.build_lab_structure(q).modes().hz[:6] / hz0 - 1)
    print(f"tension x {factor}: frequency change (%)", np.round(change, 1))

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} A refit from other starts
# :label: ex-ch1-refit
#
# Run `calibration.fit_lab_parameters(n_starts=4, seed=7)` (about ten seconds). Does it find
# the stored minimum, a different one, or none better? What does the answer say about how
# unique the reconstruction is? (Chapter 7 asks the same question of the whole book.)
# ```
#
# ```{solution} ex-ch1-refit
# :class: dropdown
#
# Compare its `cost` and `parameters` with `lab.lab_parameters()`: a start that ends at a higher
# cost is a different local minimum, one at the same cost the same reconstruction. The fitted
# frequencies and roots leave some parameters loose (the sensitivity table), so nearby parameter
# sets fit almost as well: the reconstruction is one plausible structure, not the only one.
# ```
#
# ## What you learned
#
# * A finite-element model of a cable-suspended beam needs the geometric stiffness of the
#   tension: the cables and the hanging weight stiffen the beam, and the element of
#   Sec. "The elements" reproduces the exact tensioned-beam frequencies.
# * Natural frequencies alone cannot fix a structure's masses; closed-loop roots under known
#   feedback can, because feedback sees the mass-normalized mode shapes at the actuators. The
#   {glue:text}`n_params` unstated quantities were fitted that way, within physical bounds.
# * The reconstruction matches the paper's first six frequencies within
#   {glue:text}`err6:.2f` %; a close pair of modes 3 and 4 comes from the crosspiece tuned
#   between them.
# * The reduced model of Eqs. (6)-(8) is three matrix products on the modes: exact in six
#   modes at six DOF, blind to the other thirteen.
# * The LQ results of the paper were held out: chapter 2 recomputes them on this model as the
#   test of the reconstruction.

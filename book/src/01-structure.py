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
# closed-loop behaviour of two published feedback gains (Tables 1, 2 and 4). The model itself
# (its Ref. 15) is not available. This chapter builds the finite elements, rebuilds the
# structure from what the paper states, fits what it does not state, and shows how well the
# reconstruction agrees.

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import ssclib
from ssclib.notebook import glue, mode_numbers_text

from ssclib import calibration, plots
from ssclib.model import lab, paper
from ssclib.study import Study

study = Study()

pd.set_option("display.precision", 4)
print(f"ssclib {ssclib.__version__}")

# %% [markdown]
# ## The structure
#
# The figure redraws the paper's Figs. 1 and 2 with the reconstructed proportions (the cable
# lengths and the crosspiece position are fitted below). Grid point 1 is the top of the beam,
# grid point 9 the bottom, 10 in. apart. The model moves out of the plane of the drawing: each
# grid point has a translation $w_i$ and a bending rotation $\theta_i$, and the crosspiece has
# one degree of freedom of its own, its symmetric out-of-plane bending.

# %%
fig, ax = plt.subplots(figsize=(7, 7))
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
# functions are {func}`ssclib.core.elements.beam_element`, {func}`ssclib.core.elements.string_element` and the
# {class}`ssclib.core.assembly.Assembler`; a quick check that the beam element reproduces the
# pinned-pinned beam under tension, $\omega_k^2 = (k\pi/L)^4 EI/\rho A + (k\pi/L)^2 N/\rho A$:

# %%
# NBVAL_CHECK_OUTPUT
EI, rhoA, L, N, ne = 9.7e3, 1.83e-4, 80.0, 70.0, 16
asm = ssclib.Assembler()
for i in range(ne + 1):  # pinned ends: no translation DOF at the two end nodes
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
# ## What is reconstructed, and from what
#
# The quantities the paper does not give are the cable tensions and lengths, the lumped masses,
# where the crosspiece is clamped, the crosspiece's effective spring and mass, the clamp's rotary
# inertia, and the beam's Young's modulus (the paper says "steel" only). They are collected in
# {class}`ssclib.model.lab.LabParameters` and bounded by physics: handbook ranges for the modulus,
# cantilever theory for the crosspiece arms with magnets of plausible weight, lumped masses from
# a few grams up (every bound is in the table below, from {data}`ssclib.calibration.fit.PARAMETER_BOUNDS`).
#
# Frequencies alone cannot fix the scale of the masses: multiply every mass and stiffness by the
# same factor and they do not change. The published rate-feedback gains can. Under $u = -D\dot q$
# a mode $i$ gains a decay rate of about $\tfrac12 \phi_i^T U D U^T \phi_i$, which depends on the
# mass-normalized mode shapes at the actuators, that is, on the mass scale. So the fit uses:
#
# * the 19 open-loop frequencies of Table 4;
# * the two published gains of Table 1 with the closed-loop real parts of modes 1-6 they produce
#   (Table 4, MFDRF and LQDRF columns) and their damping ratios (Table 2, same columns);
# * the measured open-loop damping of modes 1-6 (Table 4) as the inherent damping.
#
# Every LQ result (the LQR and LQG columns of Tables 2-5) stays out of the fit: chapter 2 uses
# them as the held-out test of the reconstruction. The residuals are logarithmic ratios, with
# the six modelled frequencies weighted three times:

# %%
import inspect

glue("n_starts", inspect.signature(calibration.fit_lab_parameters).parameters["n_starts"].default, display=False)
glue("n_params", len(lab.LabParameters.names()), display=False)
pd.Series(calibration.FIT_WEIGHTS, name="weight")

# %% [markdown]
# {func}`ssclib.calibration.fit.fit_lab_parameters` runs nonlinear least squares in the logarithms of the
# parameters from {glue:text}`n_starts` quasi-random starts (a seeded Sobol sequence) and keeps
# the best; it takes about a minute, and its result is stored in the package (`ssclib/data/lab_parameters.json`) so
# that {func}`ssclib.model.lab.lab_structure` is instant and deterministic. The test suite re-runs the whole
# multistart and checks that it reproduces the stored parameters. Here we refine from the stored
# point only, which shows that it is a converged minimum:

# %%
# NBVAL_CHECK_OUTPUT
stored = lab.lab_parameters()
refit = calibration.fit_lab_parameters(n_starts=0, x0=stored)
change = np.abs(refit.parameters.to_vector() / stored.to_vector() - 1).max()
print(f"fit cost {refit.cost:.5f}; every parameter moves by less than 0.1 % on refinement: {change < 1e-3}")

# %% [markdown]
# The fitted parameters against their bounds (`position` 0 is the lower bound, 1 the upper, on a
# logarithmic scale):

# %%
# NBVAL_CHECK_OUTPUT
bounds = calibration.bounds_report(stored)
shown = bounds.copy()
for c in ("lower", "value", "upper"):
    shown[c] = shown[c].map(lambda v: f"{v:.4g}")
shown.round(2)

# %%
# NBVAL_CHECK_OUTPUT
p = stored
info = lab.lab_structure().info
print(f"Young's modulus {p.E_steel / 1e6:.2f} x 10^6 psi")
print(f"bottom cable tension {p.tension_bottom:.1f} lb, top {info['tension_top']:.1f} lb, "
      f"total weight {info['total_weight']:.2f} lb")
print(f"cable lengths: top {p.cable_length_top:.1f} in., bottom {p.cable_length_bottom:.1f} in.")
print(f"weights: coil {p.coil_mass * lab.G:.3f} lb, cable clamp {p.cable_clamp_mass * lab.G:.3f} lb, "
      f"crosspiece clamp {p.crosspiece_clamp_mass * lab.G:.3f} lb")
print(f"crosspiece clamped {p.crosspiece_position:.1f} in. below grid point 1 "
      f"(grid point 7 is at 60 in.)")
print(f"crosspiece alone: {np.sqrt(p.crosspiece_stiffness / p.crosspiece_mass) / (2 * np.pi):.2f} Hz")
print("parameters on a bound:", ", ".join(bounds.loc[bounds.at_bound != "", "parameter"]) or "none")

# %% [markdown]
# No parameter sits on a bound, and the values are physical: a modulus within the handbook
# range for steel, a few pounds of hardware, cables a few feet long. The crosspiece lands
# practically at grid point 7 (the fit places it freely along the beam), and on its own it would
# vibrate between the structure's third and fourth modes, which is what makes them a close pair.
# The residuals of every calibration quantity:

# %%
# NBVAL_CHECK_OUTPUT
report = calibration.fit_report(stored)
report.groupby("group")["error %"].agg(lambda e: np.abs(e).max()).rename("largest |error| %").round(2)

# %%
report.round(4)

# %% [markdown]
# How sensitive is the fit to each parameter? The table gives the change in the fit cost when one
# parameter alone moves by +-{glue:text}`sens_step:.0f` %, and the norm of the residuals' derivative with respect to its
# logarithm. The crosspiece's position, spring and mass and the bottom cable tension are
# sharply determined by the data; the clamp's rotary inertia and the small lumped masses are the
# loosest, so their values matter little to anything that follows.

# %%
# NBVAL_CHECK_OUTPUT
glue("sens_step", 100 * inspect.signature(calibration.fit_sensitivity).parameters["rel_step"].default, display=False)
sens = calibration.fit_sensitivity(stored).sort_values("jacobian norm", ascending=False)
with pd.option_context("display.float_format", "{:.3g}".format):
    display(sens)

# %% [markdown]
# ## The 19 natural frequencies
#
# The model beside the paper's Table 4 (the paper's own finite-element frequencies, quoted to
# three significant figures):

# %%
# NBVAL_CHECK_OUTPUT
freq = study.tables.frequencies()
freq.round(2)

# %%
# NBVAL_CHECK_OUTPUT
err = freq["error %"].abs()
print(f"largest error, modes 1-6: {err[:6].max():.2f} %; all 19 modes: {err.max():.2f} %")
glue("err6", float(err[:6].max()), display=False)
glue("err19", float(err.max()), display=False)
drf_err = report.loc[report.group == "DRF root", "error %"].abs().max()
glue("errdrf", float(drf_err), display=False)

# %% [markdown]
# The first six modes agree within {glue:text}`err6:.2f` %, all nineteen within
# {glue:text}`err19:.2f` %; the published frequencies below mode 7 are themselves rounded to
# the nearest 1 rad/s. The paper quotes the first two as 1.9 Hz and 4.8 Hz.
#
# ## The first six mode shapes
#
# The paper's Fig. 2 shows the six lowest modes; here they are, with the model's frequency and
# the paper's in parentheses. Modes 1 and 2 are the beam swinging and rocking on its cables;
# modes 3 and 4 are the close pair in which the crosspiece moves against and with the beam.

# %%
s = lab.lab_structure()
fig, axes = plt.subplots(1, 6, figsize=(12, 4.2), sharey=True)
plots.plot_mode_shapes(s, 6, axes=axes, omega_paper=freq["paper"].to_numpy())
fig.suptitle("Mode shapes: beam translations (line) and crosspiece (square)")
fig.tight_layout()
plt.show()

# %% [markdown]
# ## Inherent damping
#
# The paper includes the measured open-loop damping of the first six modes only, "because
# actual damping ratios could not be determined" for the higher ones, which are left undamped;
# for the performance indices of Table 3 it adds $\zeta = 0.001$ to the higher modes. Both
# variants come from {func}`ssclib.model.lab.lab_damping_ratios`, and the damping matrix is built
# mode by mode, $c = m\Phi\,\mathrm{diag}(2\zeta_i\omega_i)\,\Phi^T m$, so that it does not
# couple the undamped modes (the assumption under Eq. 1).

# %%
# NBVAL_CHECK_OUTPUT
zeta = pd.DataFrame({
    "paper analysis": lab.lab_damping_ratios(0.0),
    "Table 3 variant": lab.lab_damping_ratios(lab.HIGHER_MODE_DAMPING_TABLE3),
}, index=pd.RangeIndex(1, 20, name="mode"))
zeta.iloc[:8].round(5)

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
# By construction the reduced model has exactly the six frequencies, damping ratios and mode
# shapes (at the retained DOF) of the full model. {func}`ssclib.core.reduction.reduce_model` builds it, and the
# check is direct:

# %%
# NBVAL_CHECK_OUTPUT
sd = lab.damped_lab_structure()
red = ssclib.reduce_model(sd, lab.REDUCED_DOF, lab.lab_damping_ratios()[:6])
A_R, _ = ssclib.core.first_order(red.MinvC, red.MinvK, red.MinvU(lab.PAIRS))
lam = np.linalg.eigvals(A_R)
lam = lam[lam.imag > 0][np.argsort(lam[lam.imag > 0].imag)]
full = sd.modes()
print("frequency error (relative):", f"{np.abs(np.abs(lam) / full.omega[:6] - 1).max():.1e}")
print("damping error:", f"{np.abs(-lam.real / np.abs(lam) - lab.lab_damping_ratios()[:6]).max():.1e}")
shape_err = np.linalg.norm(red.MinvK @ red.Phi_R - red.Phi_R * full.omega[:6] ** 2) / np.linalg.norm(red.MinvK)
print(f"mode-shape residual |m_R^-1 k_R Phi_R - Phi_R diag(w^2)|: {shape_err:.1e}")

# %% [markdown]
# ## Summary
#
# * The finite-element model has the 19 DOF of the paper: eight beam elements with geometric
#   stiffness, four cables as strings in tension, the crosspiece as a spring-mass, lumped masses.
# * {glue:text}`n_params` unstated quantities were fitted, within physical bounds and none on a bound, to the 19
#   frequencies and to the closed-loop roots that the published DRF gains produce.
# * Frequencies: modes 1-6 within {glue:text}`err6:.2f` %, all 19 within
#   {glue:text}`err19:.2f` % of Table 4. The published gains give the Table 4 real parts of
#   modes 1-6 within {glue:text}`errdrf:.2f` %.
# * The LQ results were not used. Chapter 2 recomputes them on this model: they are the test of
#   whether the reconstruction is the paper's structure or only resembles it.

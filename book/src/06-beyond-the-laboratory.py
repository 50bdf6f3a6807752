# %% [markdown]
# # Beyond the laboratory
#
# The paper's structure has 19 degrees of freedom ({term}`DOF`); the structures it stands in
# for have thousands. Its closing argument is about them: the advantage of direct rate feedback
# ({term}`DRF`) over the reduced-model linear-quadratic-Gaussian controller ({term}`LQG`) is
# "an advantage likely to be more dramatic for real-life systems for which the ratio of the
# numbers of modeled to unmodeled modes is much smaller" (Sec. III). The paper could not
# test that claim. This chapter does, in two ways. It refines the laboratory beam from {glue:text}`el0` to
# {glue:text}`el1` elements, and it
# designs the paper's three controllers, LQG and the minimized maximum force and linear
# quadratic direct rate feedback laws ({term}`MFDRF`, {term}`LQDRF`), for a lattice platform
# of {glue:text}`grid_dof` DOF.
#
# **In this chapter you will learn**
#
# * how to design for a structure of $10^4$-$10^5$ degrees of freedom without ever forming its
#   dense matrices: sparse assembly, the lowest modes by shift-invert Lanczos, and a modal
#   plant with a static correction for the modes it leaves out;
# * how to check such a truncated model: double its basis and compare;
# * whether the reduced LQG's spillover grows, shrinks or settles as the model of the lab beam
#   approaches the continuum, and whether the MFDRF design converges;
# * what the three designs do on a large, lightly damped platform over its lowest 200 modes;
# * how to bring your own structure, as sparse mass and stiffness matrices, to the designs:
#   where to put the pairs, and what the designs do when a target is out of their reach.
#
# ```{note}
# This page is a notebook. To run it yourself, set up the book as in {doc}`before-you-start`,
# then download the page (the download button at the top) or open
# `book/06-beyond-the-laboratory.ipynb`.
# ```

# %%
import tempfile
import textwrap
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from ssclib import plots, style
from ssclib.core import SparseStructure
from ssclib.laws import modal_convergence
from ssclib.laws.placement import propose_pairs
from ssclib.model import grid
from ssclib.model.lab import PAIRS
from ssclib.model.tower import tower_frame
from ssclib.notebook import glue_all, show
from ssclib import study
from ssclib.study import Scenario, large, large_rules, refinement

style.use_book_style()
scenario = Scenario()  # the book's scenario (chapters 1-5)
n_lab = study.lab.structure(scenario, 0.0).n
print(f"the laboratory structure: {n_lab} DOF, pairs at {', '.join(PAIRS)}")

# %% [markdown]
# ## The methods at scale
#
# Chapters 2 and 3 work with the dense state matrix of the whole structure: $2n = 38$ states.
# Each step of the MFDRF and LQDRF optimizations computes the eigenvalues and eigenvectors of
# the closed loop, and the spillover analysis needs the closed loop of the plant together with
# the controller. At $n = 10^4$ a single dense eigen-decomposition of $2n$ states would take
# hours. Three tools of the package replace it.
#
# * **Sparse assembly.** {class}`ssclib.core.assembly.Assembler` collects the element matrices
#   as triplets and sums them into sparse matrices
#   (`Assembler.sparse_matrices`), in a time linear in the number of elements. The result is a
#   {class}`ssclib.core.sparse.SparseStructure`.
# * **The lowest modes.** `SparseStructure.lowest_modes(k)` finds the $k$ lowest modes of
#   $K \phi = \omega^2 M \phi$ by shift-invert Lanczos (`scipy.sparse.linalg.eigsh`). It checks
#   every mode against its residual and its mass orthonormality, and checks the count below the
#   shift by a Sturm sequence, so no mode is skipped without an error.
# * **The modal plant.** {func}`ssclib.laws.modal.modal_plant` writes Eq. (1) in the
#   coordinates $q = \Phi \eta + \Psi \xi$. Here $\Phi$ holds the $k$ modes that are kept, and
#   $\Psi$ holds the static residual shapes of the modes left out (modal truncation
#   augmentation):
#
#   $$\Psi \propto K^{-1} U - \Phi\, \Omega^{-2} \Phi^T U .$$
#
#   These shapes make the model's static response to the actuator forces exact. One sparse
#   factorization of $K$ gives them. The result is an ordinary
#   {class}`~ssclib.core.statespace.Plant` of $2(k + n_c)$ states, so the designs of chapters 2
#   and 3 run on it unchanged.
#
# A truncated model must be checked. {func}`ssclib.laws.modal_checks.modal_convergence` doubles the
# basis and reports how far the closed-loop roots move. Here it is applied to the lab beam
# refined to 64 elements, under the book's MFDRF gain (chapter 3):

# %%
fine = refinement.refined_scenario(scenario, 8)
fine_models = study.lab.models(fine, 0.0)
conv = {k: modal_convergence(fine_models.structure, fine_models.modes, PAIRS, PAIRS,
                             0.0, study.drf.gain(scenario, "MFDRF"), k=k)
        for k in (6, 12, 24)}
for k, c in conv.items():
    print(f"{k:2d} -> {2 * k:2d} modes: roots of modes 1-6 move by "
          f"{c.change:.0e} (relative)")

# %% [markdown]
# The change falls quickly with the size of the basis. The designs below keep a few tens of
# modes with the residual correction, and the spillover scans keep a quarter more modes than
# they scan, so that the scanned modes stay clear of the truncation.
#
# **Self-check.** (1) The modal plant adds one static shape per actuator to the $k$ modes it
# keeps. What do the shapes $\Psi$ supply that more modes would supply only slowly?
# (2) Lanczos can miss a mode, for example one of two close ones. How does `lowest_modes`
# know that none is missing? (3) Why does the size of the design problem not grow with $n$,
# and what takes the place of the dense model's exactness?
#
# ```{dropdown} Answers
# (1) The quasi-static response of the modes left out. Well below their frequencies these
# modes act as springs. Their sum converges slowly with the number of modes, but $\Psi$ makes
# the static response to the actuator forces exact at the cost of $n_c$ coordinates.
# (2) By the Sturm count. The number of negative pivots in a factorization of $K - sM$ is the
# number of eigenvalues $\omega^2$ below $s$ (Sylvester's law of inertia), so a mode missing
# below the shift is detected: it is searched for again, or an error says so.
# (3) After the sparse steps every design sees a plant of $2(k + n_c)$ states, whatever $n$.
# The truncation is checked instead: double $k$ and see how far the closed-loop roots move.
# Above, the change falls by orders of magnitude with each doubling.
# ```

# %% [markdown]
# ## The laboratory beam refined
#
# Refining the beam is the simplest way to a larger model of the same structure. Each 10-in.
# element of chapter 1 is split into `n_sub` elements; the grid points, lumped masses,
# crosspiece and cables stay as they were, so the actuators, the sensors and the reduced
# model's DOF keep their meaning. The scenario's `beam_elements_per_bay`
# ({glue:text}`tag_bay`) is this refinement. On each refined model,
# {func}`ssclib.study.refinement.refinement` designs the reduced LQG exactly as chapter 2 does. The alpha shift is held at the book's
# value, so only the structure changes. It also designs MFDRF as chapter 3 does. Then it scans
# both loops over the lowest 200 modes, with no damping beyond mode 6, as in the paper's model:

# %%
ref = refinement.refinement(scenario, n_subs=(1, 2, 4, 8, 16, 32, 64))
print(f"{len(ref)} models of {ref['dof'].min()} to {ref['dof'].max():,} DOF")

# %% tags=["remove-input"]
show(ref, {"elements": "beam elements", "dof": "DOF", "f1": "f1 (Hz)", "f6": "f6 (Hz)",
           "modes scanned": "modes scanned", "LQG unstable": "LQG unstable",
           "LQG least zeta": "LQG least zeta", "MFDRF gamma": "MFDRF gamma (lb-s/in.)",
           "MFDRF unstable": "MFDRF unstable"},
     digits={"f1 (Hz)": 4, "f6 (Hz)": 3, "LQG least zeta": 5,
             "MFDRF gamma (lb-s/in.)": 5})

# %% tags=["nbval-check-output"]
f = ref[[f"f{i}" for i in range(1, 7)]].iloc[-1]
n_el, gamma = ref["elements"], ref["MFDRF gamma"]
print(f"f1-f6 (Hz), {n_el.iloc[-1]} elements:", ", ".join(f"{v:.3f}" for v in f))
print(f"MFDRF gamma, {n_el.iloc[0]} -> {n_el.iloc[-1]} elements: "
      f"{gamma.iloc[0]:.4f} -> {gamma.iloc[-1]:.4f} lb-s/in.")

# %% tags=["remove-input"]
first, last = ref.iloc[0], ref.iloc[-1]
glue_all({"tag_bay": scenario.source("beam_elements_per_bay"),
          "el0": int(first["elements"]), "el1": int(last["elements"]),
          "n_u0": int(first["LQG unstable"]), "n_u1": int(last["LQG unstable"]),
          "dof0": int(first["dof"]), "dof1": int(last["dof"]),
          "scan1": int(last["modes scanned"]),
          "z0": -float(first["LQG least zeta"]), "z1": -float(last["LQG least zeta"]),
          "g_change": 100 * abs(last["MFDRF gamma"] / first["MFDRF gamma"] - 1),
          "f6_change": 100 * abs(last["f6"] / first["f6"] - 1),
          "mf_unstable": int(ref["MFDRF unstable"].max())})

# %% [markdown]
# The frequencies of the first six modes hardly move: the eight elements of the paper already
# converged them (the sixth changes by {glue:text}`f6_change:.2f` %). The MFDRF optimum
# converges as well: $\gamma$ changes by {glue:text}`g_change:.1f` % from the 19-DOF model to
# the refined ones. The gain matrices agree to the digits of Table 1, and none of the scanned
# modes is unstable under MFDRF ({glue:text}`mf_unstable` in every model), as the guarantee
# requires.
#
# Spillover behaves in two ways at once ({numref}`fig-ch6-refinement`). The number of modes the
# reduced LQG makes unstable grows with the model, from {glue:text}`n_u0` of
# {glue:text}`dof0` to {glue:text}`n_u1` of the lowest {glue:text}`scan1` at
# {glue:text}`dof1` DOF. Every new mode of the refined beam that the sensors see and the
# actuators drive, and that has no damping, is a candidate. But the worst instability does not
# grow. The least damped mode needs an inherent damping ratio of {glue:text}`z0:.5f` in the
# paper's model and {glue:text}`z1:.5f` in the refined one. So the paper's model of eight
# elements already predicts the margin correctly. What it cannot predict is how many modes
# share that fate.

# %% mystnb={"figure": {"caption": "The lab beam refined from its 8 elements to hundreds. Left: the number of modes the reduced LQG makes unstable (of the lowest 200, or of all modes when there are fewer; grey: the modes scanned). Right: the inherent damping the least damped of them would need (to first order, minus its closed-loop damping ratio), and the MFDRF optimum gamma, both relative to the paper's 19-DOF model. The count grows with the model; the damping needed and the MFDRF optimum do not.", "name": "fig-ch6-refinement"}} tags=["hide-input"]
fig, axes = plt.subplots(1, 2, figsize=style.figsize(3.2))
plots.plot_refinement(ref, axes)
fig.tight_layout()
plt.show()

# %% [markdown]
# **Self-check.** (1) Refinement multiplies the modes the reduced LQG makes unstable, but not
# the damping the worst of them needs ({numref}`fig-ch6-refinement`). Why both? (2) MFDRF is
# designed for modes 1-6 only. Why does its optimum converge, and why is no scanned mode of any
# refined model unstable under it? (3) What, then, does the paper's 19-DOF model predict
# correctly about spillover, and what can it not predict?
#
# ```{dropdown} Answers
# (1) Each refinement adds undamped modes that the sensors see and the actuators drive. Each
# one is a new candidate for the coupling terms $K_RC$ and $BF_R$ of Eq. (21) to push across
# the axis, so the count grows. The worst mode is the same low mode in every model, one the
# paper's eight elements already resolve. Its frequency and shape hardly change, and neither
# does the damping it needs.
# (2) Its floors involve only modes 1-6 (its objective, the largest row sum of the gain, no
# mode at all), and their frequencies and shapes at the pairs have converged, so the optimum
# converges with them. Its gain is colocated and positive definite, so it only removes
# energy, from every mode the refinement adds as well.
# (3) The margin: the inherent damping the worst destabilized mode needs. Not the number of
# modes that share that fate, which depends on modes the model does not have.
# ```

# %% [markdown]
# ## A large space structure
#
# A long truss or a flat lattice is the kind of structure the paper had in mind. The package's
# {func}`ssclib.model.grid.space_grid` is such a lattice: a flat platform {glue:text}`side_m:.0f` m across,
# made of aluminium tubes, like the structure that carries a large antenna reflector or a solar
# array. Its members are grillage elements with bending and torsion. It hangs on four soft
# springs, as the lab beam hangs on its cables. Its sides differ by {glue:text}`side_diff:.0f` %, so that its low modes
# are closely spaced but distinct. The member properties are handbook values for 6061-T6
# tube; the tube size and the platform are illustrative, not the data of a particular
# spacecraft. Its damping, {glue:text}`grid_zeta` in every mode, is a choice:

# %%
nx, ny = grid.bays_for_dof(10_000)
platform = grid.space_grid(nx, ny)
ports = list(platform.info["ports"].values())  # the colocated pairs
print(textwrap.fill(platform.info["description"], 88))

# %% [markdown]
# The paper's three designs on it, by {func}`ssclib.study.large.large_designs`:
#
# * LQG on a reduced model of the first {glue:text}`n_c` modes. $Q = I$, and $R = rI$ is
#   chosen by the paper's rule: the largest $r$ that gives the controlled modes
#   {glue:text}`floor_pct:.0f` % damping. The Kalman filter is
#   {glue:text}`kalman_ratio:.0f` times faster than the regulator.
# * MFDRF and LQDRF with the {glue:text}`floor_pct:.0f` % floor on the same modes. For LQDRF,
#   $Q$ is twice the energy of the modal coordinates.
# * All three are designed on a modal plant of {glue:text}`k_design` modes plus the residual,
#   in the time unit of {glue:text}`tu:.0f` s (the platform's first mode has a period of
#   {glue:text}`period1:.0f` s). Each is scanned over the lowest {glue:text}`n_scan` modes.
#
# As in the paper's analysis, the modes beyond the controlled ones get no inherent damping:

# %%
settings = large_rules.LargeSettings(zeta=grid.GRID_ZETA, zeta_unmodelled=0.0,
                               n_starts=2)  # two starts reach the optimum of four here
designs = large.large_designs(platform, ports, settings)
print(designs.report())

# %% tags=["remove-input"]
Lx, Ly = platform.info["lengths"]  # in.
f1 = float(designs.omega[0]) / (2 * np.pi)  # Hz
glue_all({"side_m": Lx * 0.0254, "side_diff": 100 * (Lx / Ly - 1),
          "n_c": settings.n_controlled,
          "floor_pct": 100 * settings.zeta_floor, "kalman_ratio": settings.kalman_ratio,
          "k_design": settings.k_design, "tu": settings.time_unit, "period1": 1 / f1,
          "n_scan": settings.n_scan})

# %% tags=["remove-input"]
t6 = designs.table().drop(columns="seconds")  # timings: the stored benchmark
show(t6, {"design": "design", "controlled zeta min": "least zeta, modes 1-6",
          "unmodelled zeta min": "least zeta, modes 7-200",
          "unstable": "unstable modes",
          "max real part": "largest real part, modes 1-200 (1/s)",
          "guarantee": "guarantee"},
     digits={"least zeta, modes 1-6": 4, "least zeta, modes 7-200": "g2",
             "largest real part, modes 1-200 (1/s)": "g2"}, tiny=1e-9)

# %% tags=["remove-input"]
lqg_z = designs.scans["LQG"].zeta[settings.n_controlled:]
mf_z = designs.scans["MFDRF"].zeta[settings.n_controlled:]
glue_all({"grid_dof": f"{platform.n:,}", "grid_zeta": grid.GRID_ZETA,
          "lqg_min": float(lqg_z.min()), "lqg_med": float(np.median(lqg_z)),
          "mf_med": float(np.median(mf_z)), "mf_p90": float(np.quantile(mf_z, 0.9)),
          "mf_max": float(mf_z.max()),
          "n_lqg_u": len(designs.scans["LQG"].unstable_modes),
          "f1_grid": float(designs.omega[0] / (2 * np.pi)), "r_grid": designs.lq_r,
          "n_unmod": settings.n_scan - settings.n_controlled})

# %% [markdown]
# {numref}`fig-ch6-spillover` shows what the table sums up. Under the reduced LQG,
# {glue:text}`n_lqg_u` of the lowest 200 modes of this platform are unstable, yet it leaves them,
# as the paper found on the lab, with almost no stability margin: the median damping ratio of modes 7-200
# under LQG is {glue:text}`lqg_med:.1e`, the least {glue:text}`lqg_min:.1e`. Under MFDRF every
# one of them is damped: the median is {glue:text}`mf_med:.1e`, a tenth of them get more than
# {glue:text}`mf_p90:.4f` and the best {glue:text}`mf_max:.3f`. Direct rate feedback damps every
# mode its actuators can move, and its guarantee holds: the pairs are colocated and the
# symmetric part of $D$ is positive definite. Every number here speaks for the lowest 200
# modes, the ones scanned: a scan says which modes it covers
# (`designs.scans["LQG"].coverage`), and the modes above them are not in it. What the
# designs cost is in the stored benchmark at the end of the chapter.

# %% mystnb={"figure": {"caption": "Closed-loop damping ratio of each of the lowest 200 modes of the lattice platform, with no inherent damping beyond mode 6 (symmetric-log axis, linear within 1e-5). Grey band: the six controlled modes. The reduced LQG leaves the unmodelled modes at about the open loop's zero; MFDRF and LQDRF give every one of them some damping, most of them orders of magnitude more than LQG.", "name": "fig-ch6-spillover"}} tags=["hide-input"]
fig, ax = plt.subplots(figsize=style.figsize(3.6))
plots.plot_spillover_damping(designs.scans, settings.n_controlled, ax=ax)
plt.show()

# %% [markdown]
# The platform's own damping of {glue:text}`grid_zeta` in every mode changes only the margins.
# {meth}`~ssclib.study.large.LargeDesigns.rescan` keeps the designs and scans the loops again:

# %% tags=["remove-input"]
show(designs.table(designs.rescan(platform, grid.GRID_ZETA)),
     {"design": "design", "unmodelled zeta min": "least zeta, modes 7-200",
      "unstable": "unstable modes",
      "max real part": "largest real part, modes 1-200 (1/s)"},
     digits={"least zeta, modes 7-200": 4,
             "largest real part, modes 1-200 (1/s)": "g3"})

# %% [markdown]
# So is the paper's conjecture right? Partly. On this platform the reduced LQG does not make
# any of the 200 modes unstable. Whether an unmodelled mode crosses the axis depends on how the
# estimator's errors couple into it, and the size of the model does not decide that: here the
# modes stay on the stable side by a hair, while on the refined lab beam above
# {glue:text}`n_u1` of the lowest {glue:text}`scan1` cross. What does hold is
# the paper's observation: the LQG leaves the unmodelled modes almost no margin. That is what
# makes a design fragile when the ratio of modelled to unmodelled modes is small. Rate feedback
# gives the modes its pairs can move a margin, and needs no model of them to do so.

# %% [markdown]
# **Self-check.** (1) On the platform the reduced LQG makes none of the scanned modes
# unstable. Why does the chapter still call it fragile? (2) MFDRF is designed for modes 1-6.
# Why do modes 7-200 gain damping under it, and why do some gain far less than others
# ({numref}`fig-ch6-spillover`)? (3) With the platform's own damping restored, all four loops
# have the same least damping ratio of modes 7-200. Is the LQG then as safe as rate feedback?
#
# ```{dropdown} Answers
# (1) It leaves the unmodelled modes with damping ratios of order {glue:text}`lqg_med:.1e`:
# their roots sit on the axis. Whether one of them crosses depends on how the estimator's
# errors couple into it, which the design does not control, so a small change of the
# structure or of its model can tip it.
# (2) The colocated force $-UDU^T\dot q$ with $D$ positive definite removes energy from every
# mode that moves at the pairs. To first order a mass-normalized mode $\phi_j$ gets
# $\zeta_j \approx \phi_j^TUDU^T\phi_j/(2\omega_j)$, so a mode that hardly moves at the pairs,
# or one of high frequency, gets little.
# (3) No. The LQG's margin there is the structure's own damping, which the LQG barely changes:
# it is only as large as a damping that is rarely known well. The stability of rate feedback
# does not rest on that damping; its guarantee holds with none.
# ```

# %% [markdown]
# ## Your own structure
#
# Any structure with sparse (or dense) $M$ and $K$ and named degrees of freedom goes through
# the same path. A new user usually has just the two matrices, written by a finite-element
# program as Matrix Market files (the exchange format of most of them), and a list of what each
# DOF is. This section walks such a model from its files to the three designs. The model is a
# 30-story steel frame tower, built here by {func}`ssclib.model.tower.tower_frame`: columns
# and floor beams as planar frame members with the floors' mass at the joints, fixed at the
# base. Its files are written, and everything after that starts from the files
# ({meth}`SparseStructure.from_matrix_market <ssclib.core.sparse.SparseStructure.from_matrix_market>`).
# The package also ships a small platform as files, read by
# {func}`ssclib.model.grid.example_grid`.

# %% tags=["nbval-check-output"]
tower = tower_frame(30, 3)
folder = Path(tempfile.mkdtemp())
tower.to_matrix_market(folder / "M.mtx", folder / "K.mtx")
labels = tower.dof_labels  # u, w (in.) and t (rad) of each joint
mine = SparseStructure.from_matrix_market(folder / "M.mtx", folder / "K.mtx", labels,
                                          info=tower.info)
low = mine.lowest_modes(12)
print(f"{mine.n} DOF from the files; f1-f6 (Hz):",
      ", ".join(f"{f:.3f}" for f in low.hz[:6]))

# %% [markdown]
# ### Where to put the pairs
#
# With only $M$ and $K$ the first question is where the colocated pairs go. A mode can be
# damped only as far as it moves at the pairs: the modal input matrix of Eq. (5) is
# $\Phi^T U$, whose entries are the mode shapes at the pair DOF. Effective independence
# {cite:p}`kammer1991sensor` chooses the locations. Start from every translational DOF. The target
# shapes at the candidates, $\Phi_s$, give each candidate $i$ a share
# $E_i = [\Phi_s (\Phi_s^T \Phi_s)^{-1} \Phi_s^T]_{ii}$ of their linear independence. The
# candidate with the smallest share is removed, and the step is repeated until as many remain as
# there are pairs. {func}`ssclib.laws.placement.propose_pairs` does this;
# {func}`ssclib.study.large_rules.pair_reach` then reports each mode's participation at the pairs:
# its largest $|\phi_j|$ there, relative to its largest anywhere.

# %% tags=["nbval-check-output"]
pairs = propose_pairs(low, 3, target_modes=6, labels=mine)
reach = large_rules.pair_reach(mine, low, pairs, n_modes=6)
print("proposed pairs:", ", ".join(pairs))
print(f"least participation of modes 1-6 at them: {reach['participation'].min():.2f}")

# %% mystnb={"figure": {"caption": "The six lowest modes of the 30-story frame tower read from its Matrix Market files (grey: the frame at rest; blue: the mode, deflection exaggerated), and the three colocated pairs proposed by effective independence for modes 1-6 (red triangles, on horizontal DOF). Together the three reach every one of the six modes near its largest motion.", "name": "fig-ch6-tower-modes"}} tags=["hide-input"]
fig, axes = plt.subplots(1, 6, figsize=style.figsize(3.2))
plots.plot_frame_modes(mine, low, pairs, 6, axes)
fig.tight_layout()
plt.show()

# %% [markdown]
# ### The three designs and their scans
#
# The designs are those of the platform, with 0.5 % damping in every mode of the tower (a
# choice). {numref}`fig-ch6-tower-modes` shows the pairs; {numref}`fig-ch6-tower-scan` the
# damping of the lowest {glue:text}`t_scan` modes under each design:

# %%
tower_settings = large_rules.LargeSettings(k_design=20, n_scan=60, n_starts=2)
ours = large.large_designs(mine, pairs, tower_settings)
print(ours.report())

# %% tags=["remove-input"]
show(ours.table().drop(columns="seconds"),
     {"design": "design", "controlled zeta min": "least zeta, modes 1-6",
      "unmodelled zeta min": "least zeta, modes 7-60", "unstable": "unstable modes",
      "max real part": "largest real part, modes 1-60 (1/s)", "guarantee": "guarantee"},
     digits={"least zeta, modes 1-6": 4, "least zeta, modes 7-60": 4,
             "largest real part, modes 1-60 (1/s)": 4}, tiny=1e-9)

# %% tags=["remove-input"]
glue_all({"t_scan": tower_settings.n_scan, "t_r": ours.lq_r,
          "t_gamma": ours.mfdrf.objective,
          "t_lqg_u": len(ours.scans["LQG"].unstable_modes)})

# %% mystnb={"figure": {"caption": "Closed-loop damping ratio of each of the lowest 60 modes of the frame tower under the three designs, with 0.5 % inherent damping in every mode (symmetric-log axis). Grey band: the six controlled modes. The rate feedback designs add damping to modes their pairs move; the modes their pairs do not move keep the inherent 0.5 %.", "name": "fig-ch6-tower-scan"}} tags=["hide-input"]
fig, ax = plt.subplots(figsize=style.figsize(3.2))
plots.plot_spillover_damping(ours.scans, tower_settings.n_controlled, ax=ax)
plt.show()

# %% [markdown]
# The control-weight rule gives $r$ = {glue:text}`t_r:.2e`, MFDRF a largest row sum of
# {glue:text}`t_gamma:.3g` lb-s/in.; under the reduced LQG, {glue:text}`t_lqg_u` of the 60
# scanned modes are unstable. Every bracket and tolerance the rules use is a setting of
# {class}`~ssclib.study.large_rules.LargeSettings` (the book's values by default): the bracket of
# $r$ and how far it may widen (`lq_r_bounds`, `lq_r_widen_to`), the same for the alpha
# shift, the modes' shift `sigma`, the iteration cap `maxiter` and a `time_budget` of the
# optimizations. Their cost depends on the number of modes kept, not on the DOF.
#
# ### When a target is out of reach
#
# Pairs in the wrong place show what the designs do when a target cannot be met. Two pairs on
# the roof's vertical DOF hardly move the sway modes:

# %%
roof = ["w30_0", "w30_3"]
show(large_rules.pair_reach(mine, low, roof, n_modes=6),
     digits={"Hz": 3, "participation": 3})
try:
    large.large_designs(mine, roof, tower_settings)
except large_rules.DesignTargetError as err:
    print(textwrap.fill(str(err), 88))

# %% [markdown]
# The design stops with its reason: which rule has no solution and which modes the pairs reach
# least. A milder case does not stop the design. A mode whose participation is below
# `reach_tol` (0.1 % by default) is left out of every design's targets. A rule with no answer in
# its bracket widens the bracket geometrically up to a limit. A rate feedback design with no
# feasible gain drops the floor of its most violated mode, at most `max_dropped` times. If the
# optimizer's last polish fails, the design keeps the best feasible point with its KKT
# evidence. Each such step is written in `report()`, as it is above.

# %% [markdown]
# **Self-check.** (1) Why does the location of the pairs decide what any of the three designs
# can do for a mode, and what does effective independence choose them for? (2) Why did the
# pairs on the roof's vertical DOF stop the design instead of giving a weak one? (3) In
# {numref}`fig-ch6-tower-scan` some modes keep just the inherent damping under rate feedback.
# Does that break its guarantee?
#
# ```{dropdown} Answers
# (1) The modes enter the plant through $\Phi^TU$ (Eq. (5)), their shapes at the pair DOF: a
# mode that does not move at a pair can be neither seen nor driven there. Effective
# independence removes, one at a time, the candidate that adds least to the linear
# independence of the target shapes, so every target mode is seen and told apart from the
# others ({numref}`fig-ch6-tower-modes`); `pair_reach` then checks each mode's participation.
# (2) The tower's low modes sway sideways and hardly move the roof vertically (the output
# gives the first mode a participation of 3.6e-02 there). The filter can barely see them: the
# alpha-shift rule has no solution in its bracket, and widening it ends in an inaccurate
# Riccati solution. A gain from it would mean nothing, so the design stops and says which
# rule failed and which modes the pairs reach least.
# (3) No. The guarantee is that no mode becomes unstable, not that every mode is damped. A
# mode that does not move at the pairs gets no force from them and keeps its own damping.
# ```

# %% [markdown]
# ## How the cost grows
#
# `benchmarks/bench_scale.py` times each stage on the platform from about a hundred to 100,000
# DOF. The stages are the assembly, the modes, the whole MFDRF design, the LQG and its scan,
# and one evaluation of the damping constraints with their gradient by the modal and by the
# dense path. The script writes one row per size and stage. The results of one run, stored in
# `benchmarks/results/bench_scale.csv` with the machine it ran on, are plotted in
# {numref}`fig-ch6-scaling`:

# %% tags=["remove-input"]
bench = large.stored_benchmark()
glue_all(large.benchmark_facts(bench))

# %% mystnb={"figure": {"caption": "Time of each stage against the number of DOF of the lattice platform (log-log), from the stored run of benchmarks/bench_scale.py. The dashed line is linear growth. The dense evaluation stops at 2,000 DOF, where it still fits in memory.", "name": "fig-ch6-scaling"}} tags=["hide-input"]
fig, ax = plt.subplots(figsize=style.figsize(3.6))
plots.plot_scaling(bench, ax=ax)
plt.show()

# %% [markdown]
# At 2,000 DOF one evaluation by the modal path takes {glue:text}`eval_modal:.2g` s, against
# {glue:text}`eval_dense:.2g` s for the dense one. The MFDRF design, with its modes, takes
# {glue:text}`mf10k:.0f` s at 10,000 DOF and {glue:text}`mf100k:.0f` s at 100,000, a growth of
# {glue:text}`growth:.1f` times for ten times the DOF. The peak memory at 100,000 DOF is
# {glue:text}`peak100k:.0f` MiB.
#
# **Self-check.** (1) Why does the dense evaluation stop where it does, while the modal one
# takes about the same time at every size once its basis is full
# ({numref}`fig-ch6-scaling`)? (2) The MFDRF design grows far less than tenfold for ten times
# the DOF. Which part of it grows with $n$, and which does not?
#
# ```{dropdown} Answers
# (1) The dense path decomposes the whole $2n$-state closed loop. Its memory grows as $n^2$
# and its time as $n^3$, the steepest line of the figure. The modal path works on the
# $2(k + n_c)$ states of the modal plant, and these do not depend on $n$.
# (2) Only the sparse steps grow: the design's modes (shift-invert Lanczos on a factorization
# of $K - sM$) and the residual shapes (one factorization of $K$), each about linear in $n$.
# The optimization, many evaluations on the modal plant, costs the same at every size.
# ```
#
# ## Try it
#
# * `refinement.refinement(scenario, n_subs=..., n_scan=..., k_design=...)`: other refinements. The
#   scenario's `beam_elements_per_bay` refines every chapter's lab model:
#   `scenario.replace(beam_elements_per_bay=4)` (the dense chapters grow slow beyond about 8).
# * `large_rules.LargeSettings(...)`: the number of controlled modes `n_controlled`, the floor
#   `zeta_floor`, the damping `zeta` and `zeta_unmodelled`, the bases `k_design` and `n_scan`,
#   the time unit `time_unit`, the control weight `lq_r` (None: the paper's rule); the
#   rules' brackets and tolerances (`lq_r_bounds`, `alpha_bracket` and their `..._widen_to`
#   limits, `reach_tol`, `max_dropped`, `maxiter`, `time_budget`) and the modes' shift `sigma`.
# * `propose_pairs(modes, k_pairs, target_modes, labels=structure)` and
#   `large_rules.pair_reach(structure, modes, pairs)`: pairs for other target modes, and how well
#   any pairs reach the modes.
# * `grid.space_grid(nx, ny, suspension_hz=...)`: the platform at other sizes
#   (`grid.bays_for_dof(n)`); its `info["ports"]` names the six pairs, and any subset of its
#   `w` DOF can serve.
#
# ## Exercises
#
# ```{exercise} Fewer pairs
# :label: ex-ch6-pairs
#
# Ask `propose_pairs` for two pairs instead of three for modes 1-6 of the tower. Predict: do
# MFDRF and LQDRF still reach 3 % in the first six modes, and with larger or smaller gains?
# Then check with `large.large_designs`.
# ```
#
# ```{solution-start} ex-ch6-pairs
# :class: dropdown
# ```
#
# Two pairs can still move all six modes, if each sits where several of them move; each pair
# must then do more, so the largest row sum of the gains ($\gamma$ of MFDRF) grows. A mode with
# a node at both pairs could not be damped at all: the design would leave it out of its floors
# and say so in `report()`.

# %%
two = propose_pairs(low, 2, target_modes=6, labels=mine)
few = large.large_designs(mine, two, tower_settings)
print("pairs:", ", ".join(two))
print(few.table()[["design", "controlled zeta min", "unstable"]].round(4).to_string())
print(f"MFDRF gamma: three pairs {ours.mfdrf.objective:.0f}, "
      f"two {few.mfdrf.objective:.0f} lb-s/in.")

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} How many modes does the scan need?
# :label: ex-ch6-scan
#
# The tower's scans keep 75 modes plus the residual. Scan its MFDRF loop with 30 and with 60
# modes in the plant. Do the damping ratios of the first 30 modes change? What does the static
# residual correction contribute?
# ```
#
# ```{solution-start} ex-ch6-scan
# :class: dropdown
# ```

# %%
from ssclib.laws import modal_plant, spillover_scan

z = {}
for k in (30, 60):
    mp = modal_plant(mine, mine.lowest_modes(k), pairs, pairs, 0.005, time_unit=1.0)
    z[k] = spillover_scan(mp, ours.mfdrf.D, 30).zeta
print(f"largest change of the 30 damping ratios: {np.abs(z[60] - z[30]).max():.1e}")

# %% [markdown]
# ```{solution-end}
# ```
#
# ```{exercise} Damping of the refined beam's modes
# :label: ex-ch6-damping
#
# The refined beam's reduced LQG makes many modes unstable without damping beyond mode 6, but
# the least damped needs only about {glue:text}`z1:.4f`. Predict how many of the refined beam's
# modes stay unstable with a damping of 0.002 in every mode beyond the sixth. Check with
# `refinement.lab_modal_plant(st, 200, higher_modes=0.002)` and `spillover_scan`.
# ```
#
# ```{solution-start} ex-ch6-damping
# :class: dropdown
# ```

# %%
st = refinement.refined_scenario(scenario, 16)
mp = refinement.lab_modal_plant(st, 200, higher_modes=0.002)
scan = spillover_scan(mp, study.digital.lqg_controller(st).controller, 200)
print(textwrap.fill(scan.summary(), 88))

# %% [markdown]
# ```{solution-end}
# ```
#
# ## What you learned
#
# * Sparse assembly, shift-invert Lanczos and a modal plant with a static residual correction
#   take the paper's designs to $10^4$-$10^5$ degrees of freedom. Their cost grows about
#   linearly with the model, and doubling the basis checks the truncation.
# * Refining the lab beam leaves its low frequencies and the MFDRF optimum unchanged. It
#   multiplies the modes the reduced LQG destabilizes, from {glue:text}`n_u0` to
#   {glue:text}`n_u1`, but not the damping the worst of them needs.
# * On a {glue:text}`grid_dof`-DOF platform, the reduced LQG leaves the {glue:text}`n_unmod`
#   unmodelled modes scanned
#   with essentially the open loop's margin. Direct rate feedback damps them, and its guarantee
#   holds without any model of them.
# * Your own structure takes the same path: sparse $M$ and $K$, for example from Matrix Market
#   files. Effective independence proposes pairs that reach the target modes, and a design
#   whose target is out of the pairs' reach says which modes and why, then continues with what
#   it can reach or stops.
# * A scan speaks for the modes it scanned, and says so; the modes above them are not in it.

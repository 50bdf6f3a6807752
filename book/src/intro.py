# %% [markdown]
# # Output feedback vs linear quadratic regulator
#
# This book re-works, step by step and in executable form, the study *Analytical and Experimental
# Investigation of Output Feedback vs Linear Quadratic Regulator* (Journal of Guidance, Control,
# and Dynamics, {cite:year}`paper`), called "the paper" below. The small Python package `ssclib`
# that comes with the book computes every result, including the numbers on this page, and every
# chapter can be re-run on an ordinary laptop.
#
# ```{note}
# This page is a notebook. To run it yourself, set up the book as in {doc}`before-you-start`,
# then download the page (the download button at the top) or open `book/intro.ipynb`.
# ```
#
# ## What the paper did
#
# Large space structures are light, flexible and barely damped. Their finite-element models have
# far more degrees of freedom than any controller can carry, so a controller is designed on a
# reduced model that keeps only the first few vibration modes. The modes left out still respond to
# the control forces and still appear in the measurements. When the controller feeds them back it
# can destabilize them: this is *spillover* {cite}`balas1978feedback`.
#
# The paper studies this on a laboratory structure built to have some of the features of a large
# space structure: low, closely spaced natural frequencies and little inherent damping. A vertical
# steel beam, 80 in. long, hangs on four cables in tension; an aluminum crosspiece clamped to it
# puts two modes close together. Three coil actuators, each at the same point as a velocity
# sensor, act on the beam.
#
# Three control laws are compared on this structure:
#
# {term}`LQG`
# : the linear quadratic regulator ({term}`LQR`) with a Kalman filter, designed on a reduced
#   model with six modes {cite:p}`kwakernaak1972linear`; the filter poles are given a prescribed
#   degree of stability (the "alpha shift", {cite:t}`anderson1971linear`).
#
# {term}`MFDRF`
# : minimized maximum force direct rate feedback: $u = -D y$ from the three velocity sensors to
#   the three actuators, with the gain matrix $D$ found by constrained optimization so that the
#   largest actuator force is as small as possible while the first six modes keep at least 3 %
#   damping.
#
# {term}`LQDRF`
# : linear quadratic direct rate feedback: the same feedback, with $D$ chosen instead to minimize
#   the quadratic performance index of the LQ design for initial conditions shaped like the first
#   modes.
#
# A positive definite $D$ acting through colocated pairs can only remove energy, so both direct
# rate feedback laws are stable for every mode, modelled or not {cite}`balas1979direct`. The
# optimization problems were solved with the penalty-function program NEWSUMT-A
# {cite}`grandhi1985newsumt`.
#
# The paper reports that the three laws perform about equally on the six modelled modes, that the
# LQG design leaves the unmodelled modes with almost no stability margin (three of them are
# predicted to become unstable), and that the direct rate feedback laws damp every mode. The
# controllers were then run on a PC-1000 digital controller, and the measured frequency responses
# of the controlled beam agreed well with the predicted ones.
#
# ## What this book adds
#
# The paper leaves several things out, and the book fills them in.
#
# * **The model.** The full modelling report behind the paper is not publicly available. Chapter 1
#   rebuilds the 19-degree-of-freedom finite-element model from the dimensions, materials and
#   results the paper does publish, and says plainly how well the rebuilt model agrees and where
#   it does not.
# * **The optimizer.** NEWSUMT-A is long out of use. The direct rate feedback designs are solved
#   again with a current optimizer, using exact gradients of the performance index (one extra
#   Lyapunov solve, as in {cite:t}`levine1970determination`) and of the damping ratios, and each
#   optimum comes with evidence that it is one: the constraints that are active, the multipliers,
#   and what happens when it is perturbed.
# * **The hardware the analysis ignored.** The paper notes that the digital controller delays its
#   output by 1.35 sampling periods and that low-pass filters sit on the sensor and actuator
#   signals, but its analysis leaves both out. Chapter 4 puts them back and measures what they
#   change.
# * **A virtual laboratory.** The measurements cannot be repeated, so Chapter 5 replaces the
#   experiment by a simulated one: random excitation of the model with the digital controller in
#   the loop, and frequency responses estimated from the simulated records as they were from the
#   measured ones.
# * **When spillover happens.** The predicted instabilities did not appear on the real structure,
#   which the paper attributes to the inherent damping missing from the model's higher modes. The
#   book finds how much damping those modes need for the LQG design to stay stable.
#
# ## What the reproduction finds
#
# The table holds each of the paper's results beside the model's, with the tolerance the book
# judges it by (chosen before the comparison; {func}`ssclib.study.findings.findings` computes the
# table from the same study the chapters use):

# %%
from ssclib.notebook import glue, show
from ssclib.study import Scenario
from ssclib.study.findings import findings

scenario = Scenario()
found = findings(scenario)
show(found.assign(reproduced=found["reproduced"].map({True: "yes", False: "no"})),
     {"result": "result", "paper": "paper", "model": "model", "criterion": "criterion",
      "reproduced": "reproduced", "chapter": "chapter"})

# %% tags=["remove-input"]
ok = found["reproduced"]
glue("n_results", len(found))
glue("n_reproduced", int(ok.sum()))
glue("missed", "; ".join(f"{r.result} (paper: {r.paper}; model: {r.model})"
                         for r in found[~ok].itertuples()))

# %% [markdown]
# Of the {glue:text}`n_results` results, {glue:text}`n_reproduced` are reproduced within their
# tolerance. Not reproduced: {glue:text}`missed`. Each chapter shows why: the LQDRF problem is
# nearly degenerate, so its gains (and with them its damping and indices) are barely fixed by the
# optimum, and the published gains sit off the exact optimum (Chapter 3); the reduced LQG of the
# rebuilt structure destabilizes more high modes than the paper's, by tiny margins, which is why
# the paper's 0.001 of higher-mode damping does not stabilize it (Chapter 2); the large mode-6 loss
# of Table 5 arises only near the reduced LQG's stability boundary, where the paper's unpublished
# model and ours differ most (Chapter 2).
#
# How far do these conclusions depend on the one reconstruction? Chapter 7 recomputes every
# result over an ensemble of plausible laboratory models, each refitted to the published
# targets perturbed within their printed digits and the fit's misfit:

# %% tags=["remove-input"]
from ssclib.study import ensemble, ensemble_results

ens = ensemble_results.load_ensemble()
inside = ensemble_results.inside_counts(ens.summary(reference=ensemble.member_entries(scenario)))
always = [k for k in range(7, 20) if ens.unstable_fraction(k).value >= 0.995]
ratio = ens.values("table5 LQG mode 6") / ens.values("table5 LQR mode 6")
glue("ens_n", int(len(ens.ok)))
names = {"frequency": "frequencies", "fig5": "Fig. 5", "parameter": "the parameters table"}
names |= {f"table{i}": f"Table {i}" for i in range(1, 6)}
glue("ens_inside", "; ".join(f"{names.get(t, t)} {a} of {b}"
                             for t, (a, b) in inside.items()))
glue("ens_always", ", ".join(str(k) for k in always) or "none")
glue("ens_ratio", f"{ratio.min():.2f} to {ratio.max():.2f}")

# %% [markdown]
# over {glue:text}`ens_n` converged members, the paper's value lies inside the 95 % band of the
# plausible models for this many of its entries: {glue:text}`ens_inside`. The reduced LQG destabilizes
# modes {glue:text}`ens_always` in every member, so spillover does not hinge on the
# reconstruction; the Table 5 mode-6 loss stays between {glue:text}`ens_ratio` times in every
# member, far from the paper's, and the published LQDRF gains lie outside every band.
# Chapter 6 takes the methods beyond the laboratory: the lab beam refined to hundreds of
# elements, and a lattice platform of ten thousand degrees of freedom, where direct rate
# feedback again damps the modes the reduced LQG leaves without margin. Chapter 8 asks the
# paper's question with today's tools: disk margins, robust-stability certificates against the
# unmodelled modes, and the paper's two controller structures tuned by structured H-infinity
# synthesis.
#
# ## Reading and re-running the book
#
# Each chapter is a Jupyter notebook that tells the story in prose and leaves the computation to
# `ssclib`. The notebooks are stored with their outputs; the book shows these outputs, and the
# tests check that re-running the notebooks reproduces the key numbers. Each chapter re-executes
# in under a minute.
#
# {doc}`before-you-start` says what the book expects of its reader, gives the two commands
# (from the repository's `README.md`) that set up the book and run all the tests on a fresh
# machine, shows how to re-run and check one chapter, and how the chapters depend on each other.
# To get the reproduced tables of the paper without building the book, run
#
# ```console
# $ python -m ssclib reproduce --out results/
# ```
#
# which writes one CSV file per published table, each with the published value (`paper`) next to
# the value computed here (`model`).
#
# ## Outline
#
# 1. **The laboratory structure**: the finite-element model, its modes and the reduced model.
# 2. **LQG control and spillover**: the regulator, the Kalman filter, the reduced-order controller
#    connected to the full structure, and the unstable unmodelled modes.
# 3. **Direct rate feedback**: the MFDRF and LQDRF designs, found again by constrained optimization.
# 4. **Digital implementation**: the PC-1000 coefficient matrices, the sampling, the delay and the
#    filters.
# 5. **The simulated experiment**: frequency responses measured on the virtual laboratory and
#    compared with the paper's.
# 6. **Beyond the laboratory**: the paper's methods on structures of 10^4 to 10^5 degrees of
#    freedom.
# 7. **How sure is each conclusion?**: the results over an ensemble of plausible laboratory models.
# 8. **Today's answer**: disk margins, the small-gain and passivity certificates against the
#    unmodelled modes, and structured H-infinity tuning of the paper's two controller structures.
#
# ## Conventions
#
# * Units are inches, pounds and seconds throughout: rate gains in lb-s/in., roots in 1/s,
#   frequency responses in in./lb.
# * The paper designs its LQ controllers in the time unit $10^{-2}$ s, which it calls "cs", so
#   that velocities and displacements in the state vector are of similar size. In the code this
#   unit is {data}`ssclib.core.statespace.TIME_UNIT_CS`, and every conversion to and from it is
#   explicit.
# * The state vector is $x = [\dot q^T\ q^T]^T$, velocities first, as in Eq. (5) of the paper.
# * Equations carry the numbers they have in the paper, so Eq. (21) here is Eq. (21) there.
#   Equations the paper does not have are numbered separately.
# * Grid points are numbered 1 (top of the beam) to 9 (bottom), 10 in. apart; the sensor and
#   actuator pairs are at grid points 5, 7 and 9.
# * Every setting of the study is a field of {class}`ssclib.study.scenario.Scenario`, tagged as
#   the paper's value, the book's choice or fitted; `scenario.table()` lists them all.

"""Chapter 8 beyond the laboratory: the colocated H-infinity rate gain on the chapter 6 platform.

The same tuning as chapter 8's design (a) (:mod:`ssclib.study.robust_designs`): a symmetric
colocated rate gain, the MFDRF structure of Eqs. (25)-(28), ``u = -D y``, tuned by
:func:`ssclib.robust.hinfstruct.hinfstruct` against the disturbance-to-displacement objective of
:func:`ssclib.study.robust.performance_channel`, here on the lattice platform of chapter 6
(:func:`ssclib.model.grid.space_grid`, about 10^4 DOF, its six ports as the colocated pairs) by
the modal path of :mod:`ssclib.laws.modal`:

1. the lowest modes by shift-invert Lanczos; the design model of chapter 6
   (:func:`ssclib.study.large.large_modal_plant`: ``k_design`` modes plus the static residual,
   damping ``zeta`` in modes 1-6 and ``zeta_unmodelled``, the paper's zero, in the others);
2. the generalized plant in modal coordinates ``x = [eta'; eta]`` (seconds): ``w`` a unit modal
   force on each of modes 1-6 (``B1`` the unit vectors of their ``eta'`` rows), ``z_k = omega_k^2
   eta_k`` (their displacements in units of the static deflection), ``y`` the port velocities,
   ``u`` the port forces. ``||T_zw||_inf`` is about ``1 / (2 min zeta_k)`` over modes 1-6. Every
   coordinate of the design model, the undamped modes 7-40 and the residual included, must be
   stable with the spectral abscissa below ``-margin``;
3. the starts, each a stated choice: chapter 6's MFDRF gain on the same design model (the
   paper's design, as design (a) starts from it on the lab), a uniform damper ``uniform_gain I``
   (lb-s/in.) at every port, and ``n_random`` random symmetric perturbations of it; the best
   norm wins. Each start's gain is also scanned, so that a local minimum that spills over shows;
4. the best gain closed on the scan model (``scan_basis`` modes plus the residual, undamped
   beyond mode 6) and :func:`ssclib.laws.spillover.spillover_scan` of its lowest ``n_scan``
   (200) modes.

Nothing in the tuning asks ``D`` to be positive definite: the guarantee of Eq. (31) (every
mode stable whatever the model leaves out) holds only if it is, and the result says whether it
is. ``benchmarks/bench_hinf_platform.py`` runs :func:`platform_hinf` and writes its numbers;
``ssclib/data/bench_hinf_platform*.csv`` ship one run (:func:`stored_platform_hinf`).

Units: inches, pounds, seconds; ``D`` in lb-s/in., frequencies rad/s, real parts 1/s.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..core._checks import check_count, check_in_range, check_positive, readonly
from ..laws.modal import ModalPlant
from ..laws.spillover import SpilloverScan, spillover_scan
from ..optim._threads import one_blas_thread
from .large import large_mfdrf, large_modal_plant
from .large_rules import LargeSettings

__all__ = ["PlatformHinfSettings", "PlatformHinf", "platform_performance_plant", "platform_hinf",
           "write_platform_hinf", "stored_platform_hinf"]

_STEM = "bench_hinf_platform"


@dataclass(frozen=True)
class PlatformHinfSettings:
    """The choices of :func:`platform_hinf` (the reasons in the module docstring).

    Attributes
    ----------
    dof : int
        Target size of the platform (``grid.bays_for_dof``) when no structure is given.
    large : LargeSettings
        The modal side, chapter 6's: modes 1-6 damped 0.005, none beyond (the paper's analysis),
        a design model of ``k_design`` = 40 modes plus the residual, ``n_scan`` = 200 modes
        scanned on a basis a quarter larger, seconds as the time unit.
    n_performance : int
        Modes of the performance channel (the paper's six).
    margin : float
        Spectral abscissa every closed loop of the tuning must be below (1/s), as chapter 8's.
    uniform_gain : float
        The uniform start ``D = uniform_gain I`` (lb-s/in.).
    n_random : int
        Random starts ``uniform_gain (I + random_scale S)``, ``S`` symmetric standard normal.
    random_scale : float
    seed : int
    maxit : int
        BFGS iterations per phase and start.
    """

    dof: int = 10_000
    large: LargeSettings = field(default_factory=lambda: LargeSettings(zeta=0.005, zeta_unmodelled=0.0))
    n_performance: int = 6
    margin: float = 1e-3
    uniform_gain: float = 1.0
    n_random: int = 1
    random_scale: float = 0.3
    seed: int = 1
    maxit: int = 800

    def __post_init__(self) -> None:
        check_count(self.dof, "dof", 12)
        if not isinstance(self.large, LargeSettings):
            raise TypeError(f"large must be a LargeSettings, got {type(self.large).__name__}.")
        check_count(self.n_performance, "n_performance", 1, self.large.k_design)
        check_positive(self.margin, "margin (1/s)")
        check_positive(self.uniform_gain, "uniform_gain (lb-s/in.)")
        check_count(self.n_random, "n_random", 0)
        check_in_range(self.random_scale, "random_scale", 0.0, 10.0)
        check_count(self.seed, "seed", 0)
        check_count(self.maxit, "maxit", 1)


@dataclass(frozen=True)
class PlatformHinf:
    """The H-infinity rate gain of :func:`platform_hinf` and its spillover scan.

    Attributes
    ----------
    n_dof : int
    actuators : tuple of str
        The colocated pairs (rows and columns of ``D``).
    settings : PlatformHinfSettings
    D : ndarray
        The tuned gain (lb-s/in., ``u = -D y``), symmetric.
    eigenvalues : ndarray
        Of ``D``, ascending (lb-s/in.); ``positive_definite`` whether the smallest is > 0.
    hinf, peak_frequency, spectral_abscissa : float
        ``||T_zw||_inf`` on the design model, where it peaks (rad/s), the loop's largest real
        part there (1/s).
    mfdrf_D : ndarray
        Chapter 6's MFDRF gain on the same design model (start 0); ``mfdrf_hinf`` its norm.
    scan : SpilloverScan
        The best gain on the scan model (its lowest ``n_scan`` modes).
    starts : pandas.DataFrame
        One row per start: ``start``, ``hinf``, ``D min eigenvalue``, ``spectral abscissa`` (of
        the design loop, 1/s), ``unstable modes`` (their number in the scan) and ``which
        unstable`` (1-based, space-separated, ``-`` for none), ``max real part`` (scanned modes,
        1/s), ``iterations``, ``stopped``, ``seconds``.
    seconds : dict
        Wall time per stage: ``modes``, ``plants``, ``mfdrf``, ``hinfstruct``, ``scan``, ``total``.
    """

    n_dof: int
    actuators: tuple
    settings: PlatformHinfSettings
    D: np.ndarray
    eigenvalues: np.ndarray
    positive_definite: bool
    hinf: float
    peak_frequency: float
    spectral_abscissa: float
    mfdrf_D: np.ndarray
    mfdrf_hinf: float
    scan: SpilloverScan = field(repr=False)
    starts: pd.DataFrame = field(repr=False)
    seconds: dict = field(repr=False)

    @property
    def least_zeta_designed(self) -> float:
        """Least closed-loop damping ratio of modes 1-``n_performance`` (the scan's roots)."""
        return float(self.scan.zeta[: self.settings.n_performance].min())

    @property
    def least_zeta_unmodelled(self) -> float:
        """Least damping ratio of the other scanned modes (beyond the performance channel)."""
        return float(self.scan.zeta[self.settings.n_performance:].min())

    def table(self) -> pd.DataFrame:
        """``quantity``, ``value``, ``unit``: the numbers of the run (the benchmark's CSV)."""
        s, sc = self.settings, self.scan
        rows = [("dof", self.n_dof, "DOF"), ("pairs", len(self.actuators), "-"),
                ("design modes", s.large.k_design, "modes + residual"),
                ("hinf", self.hinf, "-"), ("peak frequency", self.peak_frequency, "rad/s"),
                ("design spectral abscissa", self.spectral_abscissa, "1/s"),
                ("D min eigenvalue", self.eigenvalues[0], "lb-s/in."),
                ("D max eigenvalue", self.eigenvalues[-1], "lb-s/in."),
                ("positive definite", int(self.positive_definite), "yes=1"),
                ("least zeta modes 1-6", self.least_zeta_designed, "-"),
                ("least zeta modes 7-200", self.least_zeta_unmodelled, "-"),
                ("modes scanned", sc.n_modes, "modes"),
                ("scan lowest Hz", sc.omega[0] / (2 * np.pi), "Hz"),
                ("scan highest Hz", sc.omega[-1] / (2 * np.pi), "Hz"),
                ("unstable modes", len(sc.unstable_modes), "modes"),
                ("max real part scanned", sc.max_real_part_scanned, "1/s"),
                ("guaranteed", int(bool(sc.guaranteed)), "yes=1"),
                ("mfdrf hinf", self.mfdrf_hinf, "-")]
        rows += [(f"seconds {k}", v, "s") for k, v in self.seconds.items()]
        return pd.DataFrame(rows, columns=["quantity", "value", "unit"])


@one_blas_thread
def _lowest_modes(structure: Any, k: int, sigma: float | None):
    """The lowest ``k`` modes (shift-invert Lanczos for a sparse structure), on one BLAS thread
    as chapter 6's designs."""
    if hasattr(structure, "lowest_modes"):
        return structure.lowest_modes(k) if sigma is None else structure.lowest_modes(k, sigma=sigma)
    return structure.modes().lowest(k)


def platform_performance_plant(model: ModalPlant, n_performance: int = 6) -> tuple:
    """The generalized plant ``(A, B1, B2, C1, C2, D11, D12, D21)`` of the platform design.

    Parameters
    ----------
    model : ModalPlant
        A modal plant (:func:`ssclib.study.large.large_modal_plant`), state ``[eta'; eta]``.
    n_performance : int
        Modes of the performance channel: ``w`` a unit modal force on each, ``z_k = omega_k^2
        eta_k`` (chapter 8's channel, :func:`ssclib.study.robust.performance_channel`).

    Returns
    -------
    tuple
        The eight matrices in seconds, ``y`` the port velocities, ``u`` the port forces
        (``u = K y`` in :func:`~ssclib.robust.hinfstruct.hinfstruct`, ``K = -D``).

    Examples
    --------
    >>> from ssclib.model.grid import space_grid
    >>> from ssclib.study.large import large_modal_plant
    >>> s = space_grid(6)
    >>> mp = large_modal_plant(s, s.lowest_modes(12), list(s.info["ports"].values()), k=8)
    >>> [m.shape for m in platform_performance_plant(mp)[:5]]
    [(28, 28), (28, 6), (28, 6), (6, 28), (6, 28)]
    """
    if not isinstance(model, ModalPlant):
        raise TypeError(f"model must be a ModalPlant, got {type(model).__name__}.")
    k = check_count(n_performance, "n_performance", 1, model.n_retained)
    p = model.plant.in_time_unit(1.0)
    m = model.size
    B1 = np.zeros((2 * m, k))
    B1[:k, :k] = np.eye(k)
    C1 = np.zeros((k, 2 * m))
    C1[:, m:m + k] = np.diag(model.omega[:k] ** 2)
    n_u, n_y = p.B.shape[1], p.C.shape[0]
    return p.A, B1, p.B, C1, p.C, np.zeros((k, k)), np.zeros((k, n_u)), np.zeros((n_y, k))


def platform_hinf(structure: Any = None, actuators: Any = None,
                  settings: PlatformHinfSettings | None = None, progress: bool = False) -> PlatformHinf:
    """Tune the colocated symmetric rate gain by H-infinity on a large structure, then scan it.

    Steps 1-4 of the module docstring; about a minute on the chapter 6 platform (9,912 DOF), most of
    it the BFGS iterations of the starts, none of it growing with the DOF but the modes.

    Parameters
    ----------
    structure : SparseStructure or Structure, optional
        Default: the chapter 6 platform, ``space_grid(*bays_for_dof(settings.dof))``.
    actuators : sequence of str, optional
        The colocated pairs; default the platform's six ports (``info["ports"]``).
    settings : PlatformHinfSettings, optional
    progress : bool
        Print one line per stage.

    Returns
    -------
    PlatformHinf

    Raises
    ------
    TypeError
        ``settings`` is not a PlatformHinfSettings.
    ValueError, KeyError
        As :func:`ssclib.study.large.large_modal_plant` (a structure smaller than the scan basis,
        an unknown pair); ``OptimizationError`` when no start stabilizes.
    """
    from ..model.grid import bays_for_dof, space_grid
    from ..robust.hinfstruct import StaticGain, hinfstruct

    s = PlatformHinfSettings() if settings is None else settings
    if not isinstance(s, PlatformHinfSettings):
        raise TypeError(f"settings must be a PlatformHinfSettings, got {type(s).__name__}.")
    st = s.large
    t_all = time.perf_counter()
    seconds: dict = {}

    def lap(name, t0):
        seconds[name] = time.perf_counter() - t0
        if progress:
            print(f"{name}: {seconds[name]:.1f} s", flush=True)

    if structure is None:
        structure = space_grid(*bays_for_dof(s.dof))
    if actuators is None:
        actuators = list(structure.info["ports"].values())
    n = int(structure.M.shape[0])
    if n <= st.scan_basis:
        raise ValueError(f"the structure has {n} DOF; the scan basis ({st.scan_basis} modes) must be smaller.")
    t0 = time.perf_counter()
    modes = _lowest_modes(structure, st.scan_basis, st.sigma)
    lap("modes", t0)
    t0 = time.perf_counter()
    design = large_modal_plant(structure, modes, actuators, st, st.k_design)
    scan_model = large_modal_plant(structure, modes, actuators, st, st.scan_basis)
    P = platform_performance_plant(design, s.n_performance)
    acts = tuple(design.plant.actuators)
    lap("plants", t0)
    t0 = time.perf_counter()
    mf = large_mfdrf(design, st)
    lap("mfdrf", t0)

    n_p = len(acts)
    rng = np.random.default_rng(s.seed)
    inits = {"MFDRF": mf.D, "uniform": s.uniform_gain * np.eye(n_p)}
    for i in range(s.n_random):
        S = rng.standard_normal((n_p, n_p))
        inits[f"random {i + 1}"] = s.uniform_gain * (np.eye(n_p) + s.random_scale * 0.5 * (S + S.T))
    sym = StaticGain(n_p, n_p, symmetric=True)
    t0 = time.perf_counter()
    runs = {}
    for name, D0 in inits.items():
        t1 = time.perf_counter()
        r = hinfstruct(*P, structure=sym, n_starts=1, init=-D0, margin=s.margin, maxit=s.maxit)
        runs[name] = (r, time.perf_counter() - t1)
    lap("hinfstruct", t0)
    t0 = time.perf_counter()
    rows, scans = [], {}
    for name, (r, sec) in runs.items():
        D = -0.5 * (r.K + r.K.T)
        scans[name] = spillover_scan(scan_model, D, st.n_scan)
        rows.append({"start": name, "hinf": r.hinf, "D min eigenvalue": float(np.linalg.eigvalsh(D)[0]),
                     "spectral abscissa": r.spectral_abscissa,
                     "unstable modes": len(scans[name].unstable_modes),
                     "which unstable": " ".join(map(str, scans[name].unstable_modes)) or "-",
                     "max real part": scans[name].max_real_part_scanned, "iterations": r.iterations,
                     "stopped": r.stopped, "seconds": sec})
    best = min(runs, key=lambda k: runs[k][0].hinf)
    lap("scan", t0)
    seconds["total"] = time.perf_counter() - t_all
    r = runs[best][0]
    D = readonly(-0.5 * (r.K + r.K.T))
    lam = readonly(np.linalg.eigvalsh(D))
    from ..robust.hinfnorm import hinfnorm

    A, B1, B2, C1, C2, D11, *_ = P
    h_mf = hinfnorm(A - B2 @ mf.D @ C2, B1, C1, D11).norm
    return PlatformHinf(n_dof=n, actuators=acts, settings=s, D=D, eigenvalues=lam,
                        positive_definite=bool(lam[0] > 0), hinf=float(r.hinf),
                        peak_frequency=float(r.peak_frequency), spectral_abscissa=float(r.spectral_abscissa),
                        mfdrf_D=readonly(np.array(mf.D)), mfdrf_hinf=float(h_mf), scan=scans[best],
                        starts=pd.DataFrame(rows), seconds=seconds)


def write_platform_hinf(result: PlatformHinf, folder: str | Path, stem: str = _STEM) -> list[Path]:
    """Write ``<stem>.csv`` (:meth:`PlatformHinf.table`), ``<stem>_gain.csv`` (``D``, rows and
    columns the pairs, lb-s/in.) and ``<stem>_starts.csv`` (:attr:`PlatformHinf.starts`) into
    ``folder``; returns the three paths."""
    if not isinstance(result, PlatformHinf):
        raise TypeError(f"result must be a PlatformHinf, got {type(result).__name__}.")
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise OSError(f"folder {folder} exists and is not a folder.")
    folder.mkdir(parents=True, exist_ok=True)
    paths = [folder / f"{stem}.csv", folder / f"{stem}_gain.csv", folder / f"{stem}_starts.csv"]
    result.table().to_csv(paths[0], index=False)
    pd.DataFrame(result.D, index=result.actuators, columns=result.actuators).to_csv(paths[1], index_label="pair")
    result.starts.to_csv(paths[2], index=False)
    return paths


def stored_platform_hinf() -> dict:
    """The run of ``benchmarks/bench_hinf_platform.py`` that ships with the package: ``table``
    (``quantity``, ``value``, ``unit``; also as the mapping ``values``), ``D`` (the gain, a
    DataFrame with the pairs as index and columns, lb-s/in.) and ``starts``."""
    base = resources.files("ssclib").joinpath("data")
    with base.joinpath(f"{_STEM}.csv").open() as f:
        table = pd.read_csv(f)
    with base.joinpath(f"{_STEM}_gain.csv").open() as f:
        D = pd.read_csv(f, index_col="pair")
    with base.joinpath(f"{_STEM}_starts.csv").open() as f:
        starts = pd.read_csv(f)
    return {"table": table, "values": dict(zip(table["quantity"], table["value"])), "D": D, "starts": starts}

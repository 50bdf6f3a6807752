"""The uncertainty of the ensemble's calibration targets (chapter 7; Tables 1, 2 and 4, Sec. III).

An ensemble member (:mod:`ssclib.study.ensemble`) is a refit of the laboratory structure's
calibration (:mod:`ssclib.calibration`) to targets perturbed by their uncertainty: the
frequencies of Table 4 (open loop, IP), the real parts of the MFDRF and LQDRF roots of Table 4
and their damping ratios of Table 2, with the published gains of Table 1 as inputs. This module
draws those targets, reproducibly from the member's seed (:func:`member_targets`).

The uncertainty of the targets (:class:`Perturbation`)
------------------------------------------------------
Two parts, drawn independently for every member from its own seed:

* **Rounding.** A published number is known only to the last digit printed. Each target is
  drawn uniformly within +-half a unit of its last printed digit, read from the printed value
  itself in ``ssclib/data/paper.json`` (which keeps the paper's trailing zeros): ``0.0304`` is
  +-0.00005, ``-2.1`` is +-0.05 (:func:`printed_half_units`). One exception: a column whose every
  entry ends in ``.0`` (the open-loop frequencies of Table 4, all of Tables 3 and 5) was printed
  as whole numbers, the ``.0`` being the text recovery's (no table prints an index as
  ``10675.0``); its unit is 1, so the frequencies are +-0.5 rad/s, as chapter 1 reads them. The
  published gains of Table 1, inputs of the fit, are rounded the same way (+-0.00005 lb-s/in.;
  the six distinct entries of each symmetric matrix, mirrored).
* **Misfit (residual bootstrap).** No parameter set of the model reproduces the targets
  exactly: the stored fit leaves log-ratio residuals ``ln(paper / model)`` of a few per cent
  (:func:`ssclib.calibration.fit.fit_report`). Within each residual group of
  :data:`ssclib.calibration.fit.FIT_WEIGHTS` (frequencies 1-6, frequencies 7-19, DRF real
  parts, DRF damping ratios), the group's residuals, centred on their mean, are drawn with
  replacement and added to the (rounded) targets in log space: each member's targets differ
  from the paper's by a misfit of the size the book's own model has.

Left fixed: the measured open-loop damping of modes 1-6 (Table 4), which the study reads from
the paper as the structure's inherent damping, and every setting of the
:class:`~ssclib.study.Scenario` but its laboratory parameters.

Examples
--------
>>> from ssclib.study.ensemble_targets import member_targets
>>> a, b = member_targets(3), member_targets(3)
>>> bool((a["omega"] == b["omega"]).all()), a["omega"].shape
(True, (19,))
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import decimal
import functools
import json
from dataclasses import dataclass
from importlib import resources

import numpy as np

from ..model.lab import LabParameters

__all__ = [
    "ENSEMBLE_SEED",
    "Perturbation",
    "printed_half_units",
    "fit_log_residuals",
    "member_seed",
    "member_targets",
]

#: Seed of the book's ensemble (the year of the paper).
ENSEMBLE_SEED = 1990


@functools.lru_cache(maxsize=1)
def printed_paper() -> dict:
    """paper.json with every number as the :class:`decimal.Decimal` printed (trailing zeros kept)."""
    text = resources.files("ssclib").joinpath("data/paper.json").read_text(encoding="utf-8")
    return json.loads(text, parse_float=decimal.Decimal)


def half_units(values: Sequence) -> np.ndarray:
    """Half a unit of the last printed digit of each value of one printed column.

    A column whose every entry ends in ``.0`` was printed as whole numbers (module docstring).
    """
    vals = [decimal.Decimal(v) if not isinstance(v, decimal.Decimal) else v for v in values]
    exps = np.array([v.as_tuple().exponent for v in vals], dtype=int)
    whole = all(e == -1 and v == v.to_integral_value() for e, v in zip(exps, vals))
    if whole:
        exps = np.zeros_like(exps)
    # 5 x 10^(e - 1) from its decimal form: correctly rounded on every numpy (a float power of
    # 10 is not: numpy 1.26's gives 0.049999999999999996 for 0.5 x 10^-1)
    return np.array([float(decimal.Decimal(5).scaleb(int(e) - 1)) for e in exps])


def printed_half_units() -> dict:
    """Half a unit of the last printed digit of every calibration target and published gain.

    Returns
    -------
    dict
        In the form of :func:`ssclib.calibration.fit.calibration_data`: ``omega`` (19, rad/s),
        ``drf_rp`` and ``drf_zeta`` (``{'MFDRF': (6,), 'LQDRF': (6,)}``, 1/s and damping
        ratio), ``D`` (``{design: (3, 3)}``, lb-s/in.).

    Examples
    --------
    >>> h = printed_half_units()
    >>> float(h["omega"][0]), float(h["drf_rp"]["MFDRF"][0]), float(h["drf_zeta"]["MFDRF"][1])
    (0.5, 0.05, 5e-05)
    """
    from ..model.lab import N_R

    raw = printed_paper()["tables"]
    t4, t2, t1 = raw["4"]["columns"], raw["2"]["columns"], raw["1"]["designs"]
    designs = ("MFDRF", "LQDRF")
    return {
        "omega": half_units(t4["open loop IP"]),
        "drf_rp": {d: half_units(t4[f"{d} RP"])[:N_R] for d in designs},
        "drf_zeta": {d: half_units(t2[d])[:N_R] for d in designs},
        "D": {d: half_units(np.ravel(t1[d])).reshape(3, 3) for d in designs},
    }


def _target_labels(data: dict) -> list:
    """``(group, label, key path)`` of every target, in the order of the fit's residuals."""
    from ..calibration.fit import FIT_WEIGHTS
    from ..model.lab import N_R

    low, high = list(FIT_WEIGHTS)[:2]
    out = [(low if i < N_R else high, f"omega {i + 1}", ("omega", i)) for i in range(len(data["omega"]))]
    for d in ("MFDRF", "LQDRF"):
        out += [("DRF root", f"{d} RP {i + 1}", ("drf_rp", d, i)) for i in range(N_R)]
        out += [("DRF damping", f"{d} zeta {i + 1}", ("drf_zeta", d, i)) for i in range(N_R)]
    return out


def fit_log_residuals(parameters: LabParameters | None = None) -> dict[str, np.ndarray]:
    """The stored fit's log-ratio residuals ``ln(paper / model)`` per residual group.

    Unweighted (the weights of :data:`ssclib.calibration.fit.FIT_WEIGHTS` divided out), from
    :func:`ssclib.calibration.fit.fit_report` at ``parameters`` (default the stored fit).

    Returns
    -------
    dict
        ``{group: ndarray}``, the groups of ``FIT_WEIGHTS``, entries in the order of the targets.
    """
    from ..calibration.fit import fit_report
    from ..model.lab import lab_parameters

    rep = fit_report(lab_parameters() if parameters is None else parameters)
    groups = dict.fromkeys(rep.group)  # in the order of the report
    return {g: np.log(rep.paper[rep.group == g] / rep.model[rep.group == g]) for g in groups}


def _copy_data(data: dict) -> dict:
    return {k: ({d: np.array(v, dtype=float) for d, v in val.items()} if isinstance(val, dict)
                else np.array(val, dtype=float)) for k, val in data.items()}


@dataclass(frozen=True)
class Perturbation:
    """The uncertainty model of the calibration targets (module docstring).

    Attributes
    ----------
    rounding : bool
        Draw each target uniformly within +-half a unit of its last printed digit.
    bootstrap : bool
        Add, per residual group, the stored fit's centred log residuals drawn with replacement.
    gains : bool
        Round the published gains of Table 1 too (they are inputs of the fit).
    """

    rounding: bool = True
    bootstrap: bool = True
    gains: bool = True

    def __post_init__(self):
        for name in ("rounding", "bootstrap", "gains"):
            if not isinstance(getattr(self, name), (bool, np.bool_)):
                raise TypeError(f"Perturbation.{name} must be True or False, got {getattr(self, name)!r}.")

    def describe(self) -> str:
        """One line for the provenance."""
        parts = []
        if self.rounding:
            parts.append("targets uniform within +-half a unit of their last printed digit")
        if self.gains:
            parts.append("Table 1 gains likewise (symmetric)")
        if self.bootstrap:
            parts.append("plus, per residual group, the stored fit's centred log residuals resampled "
                         "with replacement, added in log space")
        return "; ".join(parts) or "none (the published targets)"

    def targets(self, rng: np.random.Generator, base: dict | None = None, residuals: dict | None = None) -> dict:
        """Perturbed calibration data, in the form of :func:`ssclib.calibration.fit.calibration_data`.

        Parameters
        ----------
        rng : numpy.random.Generator
            The member's generator; the draws are made in a fixed order (rounding of the
            targets, of the gains, then the bootstrap), so one seed gives one set of targets.
        base : dict, optional
            The published data (default :func:`~ssclib.calibration.fit.calibration_data`).
        residuals : dict, optional
            ``{group: log residuals}`` (default :func:`fit_log_residuals`).
        """
        from ..calibration.fit import calibration_data

        if not isinstance(rng, np.random.Generator):
            raise TypeError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}.")
        data = _copy_data(calibration_data() if base is None else base)
        labels = _target_labels(data)
        half = printed_half_units()

        def at(d, path):
            return d[path[0]][path[1]] if len(path) == 2 else d[path[0]][path[1]][path[2]]

        def put(d, path, v):
            if len(path) == 2:
                d[path[0]][path[1]] = v
            else:
                d[path[0]][path[1]][path[2]] = v

        if self.rounding:
            u = rng.uniform(-1.0, 1.0, len(labels))
            for k, (_, _, path) in enumerate(labels):
                put(data, path, at(data, path) + u[k] * at(half, path))
        if self.gains:
            iu = np.triu_indices(3)
            for d in ("MFDRF", "LQDRF"):
                du = np.zeros((3, 3))
                du[iu] = rng.uniform(-1.0, 1.0, len(iu[0])) * half["D"][d][iu]
                data["D"][d] = data["D"][d] + du + np.triu(du, 1).T
        if self.bootstrap:
            res = fit_log_residuals() if residuals is None else residuals
            for group in dict.fromkeys(g for g, _, _ in labels):
                paths = [p for g, _, p in labels if g == group]
                e = np.asarray(res[group], float)
                e = e - e.mean()
                draw = e[rng.integers(0, e.size, len(paths))]
                for path, eps in zip(paths, draw):
                    put(data, path, at(data, path) * np.exp(eps))
        return data


def member_seed(seed: int, index: int) -> np.random.SeedSequence:
    """The seed sequence of member ``index`` of the ensemble of ``seed``: the ``index``-th child
    of ``numpy.random.SeedSequence(seed).spawn``, independent of the ensemble's size."""
    for name, v in (("seed", seed), ("index", index)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not 0 <= v < 2**63:
            raise ValueError(f"{name} must be an integer >= 0 and < 2**63 (a whole number a CSV column "
                             f"keeps), got {str(v)[:40]}.")
    return np.random.SeedSequence(int(seed), spawn_key=(int(index),))


def member_targets(index: int, seed: int = ENSEMBLE_SEED, perturbation: Perturbation | None = None) -> dict:
    """The perturbed calibration targets of member ``index`` (reproducible from the seed)."""
    perturbation = Perturbation() if perturbation is None else perturbation
    if not isinstance(perturbation, Perturbation):
        raise TypeError(f"perturbation must be a Perturbation or None, got {type(perturbation).__name__}.")
    return perturbation.targets(np.random.default_rng(member_seed(seed, index)))


def decimal_half_unit(v: Any) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, decimal.Decimal)):
        return np.nan
    return 0.5 * 10.0 ** (v.as_tuple().exponent if isinstance(v, decimal.Decimal) else 0)

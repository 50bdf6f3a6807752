"""The virtual laboratory: the paper's experiment (Sections IV-V) repeated on a model.

:func:`virtual_lab` connects a continuous structure to the emulated PC-1000 through the paper's
signal chain (:class:`SignalChain`: sensor amplifier, RC filters, the controller's delay, the hold
and the output smoothing filters), with an excitation added to one actuator's control signal and
displacement probes (:class:`VirtualLab`). :func:`dfrf_single_period` measures a DFRF as the paper
did (one excitation period, no window, no averaging) and :func:`dfrf_h1_averaged` with the
averaged ``H1`` estimator. Units: inches, pounds, seconds; DFRFs in in./lb.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from ..laws._validate import SystemLike, check_interval, check_seed
from ..core._checks import (
    as_square,
    check_choice,
    check_count,
    check_finite,
    check_in_range,
    check_labels,
    check_nonnegative,
    check_positive,
)
from ..core.closedloop import system_matrices
from ..digital.discretize import MAX_DELAY_STEPS
from ..digital.pc1000 import PC1000, first_order_lowpass
from ..digital.sampled import SampledClosedLoop, sampled_closed_loop
from .frf import frf_discrete, frf_h1, frf_single_record
from .simulate import band_limited_noise, samples_for_resolution, simulate_discrete

__all__ = [
    "SignalChain",
    "LabRecord",
    "VirtualLab",
    "virtual_lab",
    "dfrf_single_period",
    "dfrf_h1_averaged",
]


class SignalChain(NamedTuple):
    """The analog and digital hardware between the structure and the PC-1000 (Section IV).

    Velocity sensor -> sensor amplifier (gain 6) -> RC low-pass (corner ``sensor_filter_hz``)
    -> sampled ``y_k`` -> PC-1000 (Eq. 37) -> ``u_k`` -> transport delay ``delay_steps * dt``
    -> zero-order hold (the converter; it adds its own average lag of ``dt / 2``) -> RC smoothing
    filter (200 Hz) -> current amplifier -> actuator force.

    Calibration: the paper's matrices hold ``y`` in in./s and ``u`` in lb. The chain is
    calibrated when ``sensor_calibration * sensor_amplifier = 1`` (the velocity coil's volts per
    in./s times the converter's scaling, referred to in./s, undoes the amplifier's gain) and
    ``current_amplifier = 1`` (pounds of force per pound of command: amperes per volt of the
    amplifier times pounds per ampere of the coil). Change one to study a mis-calibrated loop
    (the loop gain is the product of the three).

    The defaults are the ideal chain: unit gains, no filters, no delay (only the zero-order
    hold remains). The paper's chain (sensor amplifier 6, 100 Hz sensor filters, 200 Hz output
    filters, a delay of 1.35 sampling periods) is :func:`ssclib.study.vlab.chain`.

    Fields (all documented below): the three gains, the two filter corners (``None``: no
    filter), the delay in sampling periods and where the excitation enters.
    """

    #: Analog voltage gain of the sensor amplifier (6 in the paper).
    sensor_amplifier: float = 1.0
    #: Sensor coil and converter scaling, referred to in./s (``1 / sensor_amplifier`` when
    #: calibrated).
    sensor_calibration: float = 1.0
    #: Force per unit command, lb/lb (1 when calibrated).
    current_amplifier: float = 1.0
    #: Corner of the single-stage RC filter on each velocity signal, Hz (None: no filter).
    sensor_filter_hz: float | None = None
    #: Corner of the RC smoothing filter after the converter, Hz (200 in the paper; None: no
    #: filter).
    output_filter_hz: float | None = None
    #: Transport delay from the sampling instant to the converter update, in sampling periods
    #: (1.35 in the paper).
    delay_steps: float = 0.0
    #: Where the excitation is added to the actuator command: ``'analog'`` (after the converter,
    #: ahead of the smoothing filter and the current amplifier, held at the sampling rate,
    #: without the controller's delay) or ``'digital'`` (added to ``u_k`` inside the loop,
    #: before the delay and the hold).
    excitation_entry: str = "analog"

    @classmethod
    def ideal(cls) -> "SignalChain":
        """No filters and no delay (only the zero-order hold remains), unit gains: the defaults."""
        return cls()

    def checked(self) -> "SignalChain":
        """The chain with every field checked (and numbers as floats), as :func:`virtual_lab`
        uses it.

        Raises
        ------
        TypeError
            A field of the wrong kind (a string or a bool where a number is needed).
        ValueError
            A gain or a filter corner that is not a positive finite number, a negative delay, an
            unknown ``excitation_entry``.

        Examples
        --------
        >>> SignalChain(sensor_amplifier=6, sensor_calibration=1 / 6).checked().sensor_amplifier
        6.0
        >>> SignalChain(delay_steps=-1).checked()
        Traceback (most recent call last):
        ...
        ValueError: delay_steps must lie in [0, 10000], got -1.
        """
        return SignalChain(
            sensor_amplifier=check_positive(self.sensor_amplifier, "sensor_amplifier"),
            sensor_calibration=check_positive(self.sensor_calibration, "sensor_calibration"),
            current_amplifier=check_positive(self.current_amplifier, "current_amplifier"),
            sensor_filter_hz=None if self.sensor_filter_hz is None else check_positive(
                self.sensor_filter_hz, "sensor_filter_hz"),
            output_filter_hz=None if self.output_filter_hz is None else check_positive(
                self.output_filter_hz, "output_filter_hz"),
            delay_steps=check_in_range(self.delay_steps, "delay_steps", 0.0, MAX_DELAY_STEPS),
            excitation_entry=check_choice(self.excitation_entry, "excitation_entry", ("analog", "digital")),
        )


class LabRecord(NamedTuple):
    """One simulated measurement: time, excitation and probe records at the sampling rate."""

    #: Time, s, from the start of the recorded part, shape (N,).
    t: np.ndarray
    #: The excitation signal as the analyser generated it, lb, shape (N,).
    excitation: np.ndarray
    #: Displacement probe readings (response plus measurement noise), in., shape (N, n_probes).
    probes: np.ndarray
    #: Sampling rate, samples/s.
    fs: float


class VirtualLab:
    """A sampled-data closed loop of the structure, the hardware chain and the PC-1000.

    ``w_{k+1} = Phi w_k + G e_k``, ``d_k = C_probe w_k`` (+ probe noise), with ``e_k`` the
    excitation (lb) added to the command of one actuator and ``d_k`` the probe displacements
    (in.). Build one with :func:`virtual_lab`.

    Attributes
    ----------
    loop : ssclib.digital.SampledClosedLoop
        The closed loop (state layout in ``loop.slices``).
    G : ndarray, shape (n_w, 1)
        Input matrix of the excitation.
    C_probe : ndarray, shape (n_probes, n_w)
        Probe displacements from the loop state.
    chain : SignalChain
    probe_labels : tuple of str
    excitation_input : int
        Index of the actuator whose command carries the excitation.
    """

    def __init__(self, loop: SampledClosedLoop, G: np.ndarray, C_probe: np.ndarray, chain: SignalChain,
                 probe_labels: Sequence[str], excitation_input: int) -> None:
        if not isinstance(loop, SampledClosedLoop):
            raise TypeError(f"loop must be an ssclib.digital.SampledClosedLoop (build the lab with virtual_lab), "
                            f"got {type(loop).__name__}.")
        if not isinstance(chain, SignalChain):
            raise TypeError(f"chain must be an ssclib.experiment.SignalChain, got {type(chain).__name__}.")
        self.loop = loop
        self.G = G
        self.C_probe = C_probe
        self.chain = chain
        self.probe_labels = tuple(probe_labels)
        self.excitation_input = int(excitation_input)

    @property
    def dt(self) -> float:
        """Sampling period, s."""
        return self.loop.dt

    @property
    def fs(self) -> float:
        """Sampling rate, samples/s."""
        return 1.0 / self.loop.dt

    @property
    def Phi(self) -> np.ndarray:
        return self.loop.Phi_cl

    def spectral_radius(self) -> float:
        """Largest ``|z|`` of the closed loop (< 1: asymptotically stable)."""
        return float(np.abs(np.linalg.eigvals(self.Phi)).max())

    def is_stable(self) -> bool:
        """Whether every eigenvalue of the closed loop lies inside the unit circle."""
        return self.spectral_radius() < 1.0

    def frf(self, freqs_hz: ArrayLike) -> np.ndarray:
        """Exact DFRF of the virtual lab, excitation (lb) to probes (in.): ``(n_freq, n_probes)``.

        The steady-state ratio a noise-free periodic measurement converges to
        (:func:`frf_discrete` of the sampled loop): the continuous theory plus the effects of the
        hold, the delay, the filters and the sampled controller.
        """
        return frf_discrete((self.Phi, self.G, self.C_probe), freqs_hz, self.fs)[:, :, 0]

    def periodic_state(self, excitation: ArrayLike) -> np.ndarray:
        """Initial state from which a periodic excitation gives the periodic steady state at once.

        With ``x_N = Phi^N x_0 + r`` (``r``: the response from rest after one period), the
        periodic state solves ``(I - Phi^N) x_0 = r``; it is what a long settling run converges
        to. Needs an asymptotically stable loop.
        """
        e = _record(excitation)
        if not self.is_stable():
            raise ValueError(
                f"the loop is unstable (spectral radius {self.spectral_radius():.6f} >= 1): it has no "
                "periodic steady state; add higher-mode damping or change the controller."
            )
        _, x = simulate_discrete((self.Phi, self.G, self.C_probe), e, return_states=True)
        r = self.Phi @ x[-1] + self.G[:, 0] * e[-1]
        PhiN = np.linalg.matrix_power(self.Phi, e.size)
        return np.linalg.solve(np.eye(self.Phi.shape[0]) - PhiN, r)

    def run(self, excitation: ArrayLike, probe_noise_rms: float = 0.0, seed: int | np.random.SeedSequence | None = None,
            x0: ArrayLike | str | None = None, settle: int = 0,
            progress: bool | Callable[[float], None] | None = None) -> LabRecord:
        """Simulate a measurement: drive the loop with ``excitation`` and read the probes.

        Parameters
        ----------
        excitation : array_like, shape (N,)
            Excitation record, lb, one sample per sampling period.
        probe_noise_rms : float
            Standard deviation of the white measurement noise added to every probe reading, in.
        seed : int or numpy.random.SeedSequence, optional
            Seed of the probe noise (needed when ``probe_noise_rms > 0``).
        x0 : array_like or 'periodic', optional
            Initial loop state (default: at rest); ``'periodic'`` starts in the periodic steady
            state of the excitation (:meth:`periodic_state`), as after a long settling time.
        settle : int
            Number of samples of the excitation (repeated periodically) run before recording
            starts, for the transients to decay.
        progress : None, bool or callable
            Passed to :func:`simulate_discrete`.

        Returns
        -------
        LabRecord

        Raises
        ------
        TypeError
            ``settle`` not an integer, ``probe_noise_rms`` not a number, ``seed`` not an integer
            or a SeedSequence.
        ValueError
            An excitation that is empty, not finite or not one record; ``settle < 0``; probe
            noise without a seed; an unknown ``x0`` string.
        """
        e = _record(excitation)
        settle = check_count(settle, "settle (samples)")
        noise = check_nonnegative(probe_noise_rms, "probe_noise_rms (in.)")
        if noise > 0 and seed is None:
            raise ValueError("give a seed for the probe noise so that the record is reproducible.")
        if seed is not None:
            check_seed(seed)
        if isinstance(x0, str):
            if x0 != "periodic":
                raise ValueError(f"x0 must be an array, None or 'periodic', got {x0!r}.")
            x0 = self.periodic_state(e)
        u = np.concatenate([np.resize(e, settle), e]) if settle else e
        d = simulate_discrete((self.Phi, self.G, self.C_probe), u, x0=x0, progress=progress)
        d = d[settle:]
        if noise > 0:
            d = d + noise * np.random.default_rng(seed).standard_normal(d.shape)
        return LabRecord(np.arange(e.size) * self.dt, e, d, self.fs)


def _record(excitation) -> np.ndarray:
    """One excitation record: a finite, non-empty 1-D array (a single column is accepted)."""
    e = check_finite(excitation, "excitation record")
    if e.ndim == 2 and e.shape[1] == 1:
        e = e[:, 0]
    if e.ndim != 1 or e.size == 0:
        raise ValueError(f"the excitation must be one non-empty record (shape (N,)), got shape {e.shape}.")
    return e


def virtual_lab(plant: SystemLike, C_probe: ArrayLike, controller: PC1000 | tuple, dt: float, excitation_input: int,
                chain: SignalChain | None = None, probe_labels: Sequence[str] | None = None) -> VirtualLab:
    """Assemble the virtual laboratory: structure, signal chain, digital controller, probes.

    Parameters
    ----------
    plant : Plant, control.StateSpace or tuple (A, B, C)
        Continuous structure in seconds: ``x' = A x + B f`` with actuator forces ``f`` (lb) and
        velocity sensors ``y = C x`` (in./s), colocated or not.
    C_probe : array_like, shape (n_probes, n)
        Probe displacements (in.) from the structure's state.
    controller : ssclib.digital.PC1000 or tuple
        The digital controller (or its used blocks ``(F11, F12, F21, F22)``; with ``F11 = 0`` and
        empty other blocks it is the open loop).
    dt : float
        Sampling period, s.
    excitation_input : int
        Index (0-based) of the actuator whose command carries the excitation.
    chain : SignalChain, optional
        Hardware settings (default: the ideal chain,
        :meth:`ssclib.experiment.SignalChain.ideal`; the paper's is
        :func:`ssclib.study.vlab.chain`).
    probe_labels : sequence of str, optional

    Returns
    -------
    VirtualLab

    Raises
    ------
    TypeError
        ``chain`` not a :class:`SignalChain` (or a field of it of the wrong kind),
        ``excitation_input`` not an integer, ``probe_labels`` not strings.
    ValueError
        A plant not in seconds, matrices of the wrong shape, ``dt`` not positive, an actuator
        index out of range, a chain field out of range (:meth:`SignalChain.checked`), probe
        labels that do not match the probes.

    Examples
    --------
    A unit mass on a spring (``omega = 2`` rad/s) in open loop, sampled at 100 samples/s: at
    low frequency the DFRF is the static compliance ``1/4`` in./lb.

    >>> lab = virtual_lab(([[0.0, 1.0], [-4.0, -0.1]], [[0.0], [1.0]], [[0.0, 1.0]]), [[1.0, 0.0]],
    ...                   (np.zeros((1, 1)), np.zeros((1, 0)), np.zeros((0, 1)), np.zeros((0, 0))), 0.01, 0)
    >>> lab.is_stable(), lab.probe_labels, round(abs(complex(lab.frf([0.001])[0, 0])), 4)
    (True, ('probe 1',), 0.25)
    """
    chain = SignalChain() if chain is None else chain
    if not isinstance(chain, SignalChain):
        raise TypeError(f"chain must be an ssclib.experiment.SignalChain (or None), got {type(chain).__name__}.")
    given_chain = chain
    chain = chain.checked()
    if float(getattr(plant, "time_unit", 1.0)) != 1.0:
        raise ValueError(f"the structure must be in seconds; it is in units of {plant.time_unit:g} s "
                         "(use plant.in_time_unit(1.0)).")
    A, B, C = system_matrices(plant)
    A = as_square(A, "A")
    n = A.shape[0]
    B = check_finite(B, "B")
    C = check_finite(C, "C")
    if B.ndim != 2 or B.shape[0] != n or C.ndim != 2 or C.shape[1] != n:
        raise ValueError(f"B must be {n} x n_u and C n_y x {n}; got {B.shape} and {C.shape}.")
    C_probe = check_finite(C_probe, "C_probe")
    if C_probe.ndim == 1:
        C_probe = C_probe[None, :]
    if C_probe.ndim != 2 or C_probe.shape[1] != n:
        raise ValueError(f"C_probe must be n_probes x {n}, got shape {C_probe.shape}.")
    nu, ny = B.shape[1], C.shape[0]
    k = check_count(excitation_input, "excitation_input")
    if not 0 <= k < nu:
        raise ValueError(f"excitation_input must be an actuator index in 0..{nu - 1}, got {excitation_input!r}.")
    dt = check_positive(dt, "sampling period dt (s)")
    delay = chain.delay_steps
    sf = None if chain.sensor_filter_hz is None else first_order_lowpass(chain.sensor_filter_hz, ny)
    of = None if chain.output_filter_hz is None else first_order_lowpass(chain.output_filter_hz, nu)
    loop = sampled_closed_loop(
        (A, B, C), controller, dt, delay=delay * dt, sensor_filter=sf, output_filter=of,
        sensor_gain=chain.sensor_amplifier * chain.sensor_calibration,
        actuator_gain=chain.current_amplifier,
    )
    nw = loop.Phi_cl.shape[0]
    if chain.excitation_entry == "digital":
        G = loop.Gamma_cl[:, [k]]
    else:
        # Held for one period and applied without the controller's delay: the whole-step hold
        # integral Gamma(dt) B_c = B1 + B0 of the continuous part (plant and filters).
        h = loop.hold
        G = np.zeros((nw, 1))
        G[: h.n_plant, 0] = (h.B1 + h.B0)[:, k]
    Cp = np.zeros((C_probe.shape[0], nw))
    Cp[:, loop.slices["plant"]] = C_probe
    if probe_labels is not None and isinstance(probe_labels, str):
        raise TypeError(f"probe_labels must be a sequence of strings, got the string {probe_labels!r}.")
    labels = (check_labels(probe_labels, "probe_labels") if probe_labels is not None
              else [f"probe {i + 1}" for i in range(Cp.shape[0])])
    if len(labels) != Cp.shape[0]:
        raise ValueError(f"{len(labels)} probe labels for {Cp.shape[0]} probes.")
    return VirtualLab(loop, G, Cp, given_chain, labels, int(k))


def _check_lab(lab):
    if not isinstance(lab, VirtualLab):
        raise TypeError(f"lab must be an ssclib.experiment.VirtualLab (from virtual_lab), got {type(lab).__name__}.")
    return lab


def dfrf_single_period(lab: VirtualLab, df: float, f_band: tuple[float, float], rms: float,
                       seed: int | np.random.SeedSequence, probe_noise_rms: float = 0.0,
                       settle_periods: int | None = None,
                       progress: bool | Callable[[float], None] | None = None
                       ) -> tuple[np.ndarray, np.ndarray, LabRecord]:
    """The paper's measurement: one period of periodic random excitation, ``H = Y / X``.

    A random-phase multisine (:func:`band_limited_noise`, ``kind='periodic'``) of
    ``N = samples_for_resolution(fs, df)`` samples excites the loop; the probes are recorded over
    one period and :func:`frf_single_record` divides their FFT by the excitation's (no window,
    no averaging, Section IV).

    Parameters
    ----------
    lab : VirtualLab
    df : float
        Frequency resolution, Hz (0.0840 in the paper).
    f_band : (float, float)
        Excited band, Hz.
    rms : float
        Excitation level, lb rms.
    seed : int
        Seeds the excitation phases and the probe noise (independent streams).
    probe_noise_rms : float
        Probe noise, in. rms.
    settle_periods : int or None
        ``None`` (default): start in the periodic steady state, as after a long wait. An integer:
        start at rest and run that many periods before recording (with too few, the transient
        leaks into the estimate).
    progress : None, bool or callable

    Returns
    -------
    f : ndarray
        Frequencies of the excited bins, Hz.
    H : ndarray, complex, shape (n_freq, n_probes)
    record : LabRecord

    Raises
    ------
    TypeError
        ``lab`` not a :class:`VirtualLab`, ``seed`` not an integer or a SeedSequence,
        ``settle_periods`` not an integer, ``f_band`` not a pair.
    ValueError
        ``df``, ``rms`` not positive, a band outside ``[0, fs/2]`` or not increasing, a
        negative ``settle_periods``.
    """
    _check_lab(lab)
    n = samples_for_resolution(lab.fs, df)
    f_band = check_interval(f_band, "f_band (Hz)", 0.0, lab.fs / 2)
    seed = _seed_sequence(seed)
    if settle_periods is not None:
        settle_periods = check_count(settle_periods, "settle_periods")
    s_exc, s_noise = seed.spawn(2)
    e = band_limited_noise(n, lab.fs, f_band[0], f_band[1], rms, s_exc, kind="periodic")
    if settle_periods is None:
        rec = lab.run(e, probe_noise_rms, s_noise, x0="periodic", progress=progress)
    else:
        rec = lab.run(e, probe_noise_rms, s_noise, settle=settle_periods * n, progress=progress)
    f, H = frf_single_record(rec.excitation, rec.probes, lab.fs)
    keep = np.isfinite(H[:, 0])
    return f[keep], H[keep], rec


def _seed_sequence(seed):
    """``seed`` as a SeedSequence (checked: an integer >= 0 or a SeedSequence)."""
    seed = check_seed(seed)
    return seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)


def dfrf_h1_averaged(lab: VirtualLab, df: float, f_band: tuple[float, float], rms: float,
                     seed: int | np.random.SeedSequence, n_averages: int = 16, probe_noise_rms: float = 0.0,
                     overlap: float = 0.5, window: str | tuple | ArrayLike = "hann",
                     progress: bool | Callable[[float], None] | None = None
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, LabRecord]:
    """The better practice: random excitation, Hann window, averaged ``H1`` with coherence.

    Band-limited Gaussian noise (:func:`band_limited_noise`, ``kind='random'``) runs through the
    loop from rest for one segment (discarded, for the start transient) and then for enough
    samples to give ``n_averages`` segments of ``nperseg = samples_for_resolution(fs, df)``
    with the given overlap; :func:`frf_h1` estimates ``H1 = S_xy / S_xx``.

    Returns
    -------
    f : ndarray
        Frequencies in ``f_band``, Hz.
    H : ndarray, complex, shape (n_freq, n_probes)
    coherence : ndarray, shape (n_freq, n_probes)
    record : LabRecord

    Raises
    ------
    TypeError, ValueError
        As :func:`dfrf_single_period`; also ``n_averages`` not an integer >= 1, ``overlap``
        not in ``[0, 1)``.
    """
    _check_lab(lab)
    nper = samples_for_resolution(lab.fs, df)
    n_avg = check_count(n_averages, "n_averages", 1)
    overlap = check_in_range(overlap, "overlap", 0.0, 1.0, high_open=True)
    f_band = check_interval(f_band, "f_band (Hz)", 0.0, lab.fs / 2)
    nover = int(round(overlap * nper))
    n = nper + (n_avg - 1) * (nper - nover)
    s_exc, s_noise = _seed_sequence(seed).spawn(2)
    e = band_limited_noise(n + nper, lab.fs, f_band[0], f_band[1], rms, s_exc, kind="random")
    rec_full = lab.run(e, probe_noise_rms, s_noise, progress=progress)  # first nper: settling
    rec = LabRecord(rec_full.t[nper:] - rec_full.t[nper], e[nper:], rec_full.probes[nper:], lab.fs)
    f, H, coh = frf_h1(rec.excitation, rec.probes, lab.fs, nper, window=window, noverlap=nover)
    keep = (f >= f_band[0]) & (f <= f_band[1])
    return f[keep], H[keep], coh[keep], rec

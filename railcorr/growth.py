"""Roughness growth over many passages (paper Sect. 7, docs/model.md Sect. 6).

The paper's scheme, for each of ``n_realisations`` random-phase profiles
of the initial spectrum:

1. synthesise the profile (Eqs. 2-5) over the track model;
2. compute the wear after one driven wheelset passage of each traffic class
   on the 0.5 mm grid of the evaluated bays (:func:`railcorr.passage.simulate`);
3. multiply by the number of passages of the step and lower the rail by it
   (``r -> r - n * depth``);
4. repeat for the next step with the new profile;

and the spectrum after each step is the energy average of the realisations'
band levels over the evaluated bays.  One step of a year is the paper's
first approach, ``n_steps`` steps with intermediate profiles its second.

Realisations are independent and run through a
:class:`concurrent.futures.Executor` (default: a process pool over the
machine's cores; any executor with ``submit`` works, e.g. a
dask.distributed client's).  Every random draw takes a seed: realisation
``i`` uses ``seed + i``, so the result does not depend on the executor.

References
----------
.. [1] Paper Sect. 7 (simulation scheme), Sect. 8 (1 x 200,000 vs
   8 x 25,000 passages).
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import inspect
import os
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
import pandas as pd

from railcorr import checks
from railcorr import passage as psg
from railcorr import roughness as rough
from railcorr import wear as wr
from railcorr.cache import (RESULTS_DIR, cached_table, parameter_hash,
                            plain, read_table)
from railcorr.params import CONTACT, WEAR, Contact, Track, Traffic, Wear

__all__ = ["GrowthResult", "grow", "parameter_record", "parameter_hash",
           "cached_table", "cached_grow", "read_cached_grow", "energy_mean",
           "RESULTS_DIR", "runaway_step", "growth_versus_scale",
           "wear_coefficient_for_growth"]

@dataclass
class GrowthResult:
    """Spectra after each growth step.

    Attributes
    ----------
    spectra : pandas.DataFrame
        dB re 1 um; index: band centre wavelength (m); columns: step number
        (0 = the initial profiles analysed), energy mean over realisations.
    spread : pandas.DataFrame
        Standard deviation of the realisations' band levels, dB.
    passages : pandas.Series
        Cumulative driven passages (all traffic) after each step.
    years : pandas.Series
        Time after each step, years.
    realisation_spectra : list of pandas.DataFrame
        Each realisation's band levels, bands x steps.
    profiles : list of list of railcorr.roughness.Profile
        Each realisation's profile over the evaluated bays after each step
        (step 0 first).
    wear : list of list of railcorr.roughness.Profile
        Each realisation's wear over the evaluated bays (all traffic,
        scaled by the passages) of steps 1 .. n: ``wear[r][k]`` took
        ``profiles[r][k]`` to ``profiles[r][k + 1]``.
    diagnostics : list of list of dict
        Per realisation and step, the passages' counts of lost-contact
        steps, floored curvatures, patch sizes outside the filter table,
        unconverged contact solves and wear-position reversals (summed over
        the traffic classes) -- a large roughness shows here first.
    record : dict
        The parameters (see :func:`parameter_record`).
    """

    spectra: pd.DataFrame
    spread: pd.DataFrame
    passages: pd.Series
    years: pd.Series
    realisation_spectra: list
    profiles: list
    wear: list
    diagnostics: list = field(default_factory=list)
    record: dict = field(default_factory=dict)

    def growth_per_year(self) -> pd.Series:
        """Mean growth of each band over the run, dB per year."""
        total = self.years.iloc[-1]
        return (self.spectra.iloc[:, -1] - self.spectra.iloc[:, 0]) / total


#: Longest run :func:`grow` takes, years (the range of the linear model's
#: ``years`` too, :func:`railcorr.linear.growth_rate`).
MAX_YEARS = 100.0


def _check(traffic, n_realisations, n_steps, years):
    if isinstance(traffic, Traffic):
        traffic = [traffic]
    if isinstance(traffic, (str, bytes)) or not hasattr(traffic, "__iter__"):
        raise checks.InputTypeError(
            "traffic must be a Traffic or a non-empty list of Traffic, got "
            f"{traffic!r}")
    traffic = list(traffic)
    if not traffic or not all(isinstance(t, Traffic) for t in traffic):
        raise ValueError("traffic must be a Traffic or a non-empty list of "
                         "Traffic")
    checks.whole("n_realisations", n_realisations, 1, 1000)
    checks.whole("n_steps", n_steps, 1, 10_000)
    checks.number("years", years, 0, MAX_YEARS, lo_open=True, unit="years")
    return traffic


def _check_run(track, seed, executor, numerics, contact, wear):
    """The other arguments of :func:`grow` (and of the sweeps)."""
    checks.instance("track", track, Track)
    if executor is None or isinstance(executor, str):
        checks.choice("executor (or an object with submit, such as a "
                      "concurrent.futures.Executor)", executor or "serial",
                      ("process", "serial"))
    elif not callable(getattr(executor, "submit", None)):
        raise checks.InputTypeError(
            "executor must be 'process', 'serial' or an object with submit "
            f"(a concurrent.futures.Executor), got {executor!r}")
    checks.instance("numerics", numerics, psg.Numerics)
    checks.instance("contact", contact, Contact)
    checks.instance("wear", wear, Wear)
    return checks.seed("seed", seed)


def _one_realisation(args):
    """Grow one realisation through all steps (runs in a worker).

    The wear is computed over the evaluated bays plus one bay at each end;
    in those two extra bays it is faded to zero (raised cosine) before the
    rail is lowered, so that no step grows at the ends of the worn stretch
    (a growing step would make the wheel impact and the growth run away).
    The spectra are analysed over the evaluated bays, where the full wear
    is applied.
    """
    (track, traffic, spectrum, seed, n_steps, years, numerics, contact,
     wear, n_per_band, lam_min, lam_max) = args
    prof = rough.synthesize(spectrum, length_m=track.length, seed=seed,
                            n_per_band=n_per_band)
    dx = prof.dx
    if abs(numerics.wear_dx - dx) > 1e-9 * dx:
        raise ValueError("Numerics.wear_dx must equal the profile spacing "
                         f"({dx:g} m) for the growth scheme")
    x0, x1 = psg.evaluation_window(track, numerics)
    wide = dataclasses.replace(numerics,
                               evaluated_bays=numerics.evaluated_bays + 2)
    w0x, w1x = psg.evaluation_window(track, wide)
    i0 = int(round((x0 - prof.x[0]) / dx))          # analysed window
    n = int(round((x1 - x0) / dx))
    j0 = int(round((w0x - prof.x[0]) / dx))         # worn window
    m = int(round((w1x - w0x) / dx))
    edge = i0 - j0
    if edge <= 0 or j0 + m < i0 + n:
        raise ValueError("the worn window must contain the evaluated bays")
    fade = np.ones(m)
    ramp = 0.5 - 0.5 * np.cos(np.pi * np.arange(edge) / edge)
    fade[:edge] = ramp
    fade[m - edge:] = ramp[::-1]
    r = np.array(prof.r, dtype=float)
    levels, profiles, wears, diags = [], [], [], []

    def window():
        return rough.Profile(x=prof.x[i0:i0 + n].copy(), r=r[i0:i0 + n].copy())

    w0 = window()
    levels.append(rough.band_levels(w0, lambda_min_m=lam_min,
                                    lambda_max_m=lam_max))
    profiles.append(w0)
    per_step = years / n_steps
    for _ in range(n_steps):
        current = rough.Profile(x=prof.x, r=r.copy())
        depth = np.zeros(m)
        step_diag = {}
        for t in traffic:
            res = psg.simulate(track, t.wheelset, current,
                               speed_kmh=t.speed_kmh, contact=contact,
                               wear=wear, numerics=wide)
            depth += t.passages_per_year * per_step * res.wear_depth[:m]
            for k_, v_ in res.diagnostics.items():
                if k_.endswith(("_steps", "_table", "_reversals")):
                    step_diag[k_] = step_diag.get(k_, 0) + int(v_)
        if wear.peak_resistance_ratio != 1.0:
            # the wear resistance of the rail where it is worn, from the
            # profile this step started from (wear is linear in Cw)
            depth *= wr.resistance_factor(r, dx, wear)[j0:j0 + m]
        r[j0:j0 + m] -= depth * fade
        wears.append(rough.Profile(x=prof.x[i0:i0 + n].copy(),
                                   r=depth[edge:edge + n].copy()))
        diags.append(step_diag)
        w = window()
        profiles.append(w)
        levels.append(rough.band_levels(w, lambda_min_m=lam_min,
                                        lambda_max_m=lam_max))
    return (pd.concat(levels, axis=1, keys=range(n_steps + 1)), profiles,
            wears, diags)


class _Serial(cf.Executor):
    """Runs submitted work at once, in this process."""

    def submit(self, fn, /, *args, **kwargs):
        fut = cf.Future()
        try:
            fut.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # pragma: no cover - re-raised by result
            fut.set_exception(exc)
        return fut


def grow(track: Track, traffic, initial: pd.Series | None = None,
         n_realisations: int = 7, n_steps: int = 1, years: float = 1.0,
         seed: int = 0, executor="process", progress: bool = True,
         numerics: psg.Numerics = psg.Numerics(), contact: Contact = CONTACT,
         wear: Wear = WEAR, n_per_band: int = rough.DEFAULT_N_PER_BAND,
         lambda_min_m: float = 0.010, lambda_max_m: float = 0.100
         ) -> GrowthResult:
    """Grow the roughness under a traffic, the paper's scheme.

    Parameters
    ----------
    track : railcorr.params.Track
    traffic : Traffic or sequence of Traffic
        Wheelset, speed and driven passages per year of each traffic class
        (mixed traffic: every class passes in every step).
    initial : pandas.Series, optional
        Initial spectrum; default :func:`railcorr.roughness.initial_spectrum`.
    n_realisations : int
        Random-phase profiles (the paper: 7); realisation ``i`` uses the
        seed ``seed + i``.
    n_steps : int
        Growth steps over ``years`` (1: the wear of one passage times the
        whole traffic; more: intermediate profiles).
    years : float, year
        In (0, 100] (:data:`MAX_YEARS`).
    seed : int
        Whole number >= 0 (numpy integers too).
    executor : {"process", "serial"} or concurrent.futures.Executor
        Where the realisations run; "process" is a process pool over the
        machine's cores; any object with ``submit`` is used as it is.
    progress : bool
        Show a progress bar over the realisations.

    Returns
    -------
    GrowthResult
    """
    traffic = _check(traffic, n_realisations, n_steps, years)
    seed = _check_run(track, seed, executor, numerics, contact, wear)
    spectrum = rough.initial_spectrum() if initial is None else initial
    rough.check_spectrum(spectrum, "initial")
    jobs = _jobs(track, traffic, spectrum, n_realisations, n_steps, years,
                 seed, numerics, contact, wear, n_per_band, lambda_min_m,
                 lambda_max_m)
    results = run_jobs(jobs, executor, progress, [track], numerics)
    return _result(results, track, traffic, spectrum, n_realisations,
                   n_steps, years, seed, numerics, contact, wear, n_per_band,
                   lambda_min_m, lambda_max_m)


def _jobs(track, traffic, spectrum, n_realisations, n_steps, years, seed,
          numerics, contact, wear, n_per_band, lambda_min_m, lambda_max_m):
    """One job per realisation (seed ``seed + i``) for the executor."""
    return [(track, traffic, spectrum, seed + i, int(n_steps), float(years),
             numerics, contact, wear, n_per_band, lambda_min_m, lambda_max_m)
            for i in range(int(n_realisations))]


def run_jobs(jobs, executor="process", progress=True, tracks=(),
             numerics=psg.Numerics(), desc="realisations"):
    """Run realisation jobs through an executor; results in job order.

    ``executor="process"`` makes a pool over the machine's cores for these
    jobs (the track modes of ``tracks`` are built first, so that forked
    workers inherit them), ``"serial"`` runs them here, any
    :class:`concurrent.futures.Executor` is used as it is.
    """
    own = None
    if executor == "process":
        # a forked worker inherits the parent's cached track modes
        for trk_ in tracks:
            psg.complex_modes(trk_, numerics.f_max_hz
                              if numerics.f_max_hz is not None else np.inf)
        own = executor = cf.ProcessPoolExecutor(
            max_workers=min(len(jobs), os.cpu_count() or 1))
    elif executor in (None, "serial"):
        executor = _Serial()
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(jobs), desc=desc, unit="realisation")
    try:
        if isinstance(executor, _Serial):
            # one job at a time, so that the bar moves as each one ends
            futures = []
            for job in jobs:
                futures.append(executor.submit(_one_realisation, job))
                futures[-1].result()
                if bar is not None:
                    bar.update(1)
        else:
            futures = [executor.submit(_one_realisation, job) for job in jobs]
            for fut in cf.as_completed(futures):
                fut.result()
                if bar is not None:
                    bar.update(1)
        return [f.result() for f in futures]   # in job order
    finally:
        if bar is not None:
            bar.close()
        if own is not None:
            own.shutdown()


def energy_mean(levels_db, axis=0):
    """Energy average of levels in dB, ``10 log10(mean(10^(L/10)))``.

    The array form of :func:`railcorr.roughness.average_spectra`, over the
    realisations axis of a (realisation, band, step) stack.
    """
    return 10 * np.log10(np.mean(10 ** (np.asarray(levels_db) / 10),
                                 axis=axis))


def _result(results, track, traffic, spectrum, n_realisations, n_steps,
            years, seed, numerics, contact, wear, n_per_band, lambda_min_m,
            lambda_max_m) -> GrowthResult:
    """Assemble the realisations' results into a :class:`GrowthResult`."""
    per_real = [r[0] for r in results]
    stack = np.stack([d.to_numpy() for d in per_real])       # (real, band, step)
    mean = energy_mean(stack)
    idx = per_real[0].index
    cols = pd.Index(range(int(n_steps) + 1), name="step")
    spectra = pd.DataFrame(mean, index=idx, columns=cols)
    spread = pd.DataFrame(stack.std(axis=0, ddof=1) if len(per_real) > 1
                          else np.zeros_like(mean), index=idx, columns=cols)
    per_year = sum(t.passages_per_year for t in traffic)
    yrs = pd.Series(np.linspace(0, years, int(n_steps) + 1), index=cols,
                    name="years")
    return GrowthResult(
        spectra=spectra, spread=spread, passages=(yrs * per_year).rename(
            "passages"), years=yrs, realisation_spectra=per_real,
        profiles=[r[1] for r in results], wear=[r[2] for r in results],
        diagnostics=[r[3] for r in results],
        record=parameter_record(track, traffic, spectrum, n_realisations,
                                n_steps, years, seed, numerics, contact,
                                wear, n_per_band, lambda_min_m, lambda_max_m))


# --------------------------------------------------------------------------
# provenance and cache
# --------------------------------------------------------------------------

def parameter_record(track, traffic, spectrum, n_realisations, n_steps,
                     years, seed, numerics, contact, wear, n_per_band,
                     lambda_min_m=0.010, lambda_max_m=0.100):
    """All physical and numerical inputs of a growth run, JSON-ready."""
    return {"bands_m": [float(lambda_min_m), float(lambda_max_m)],
            "track": plain(track), "traffic": plain(list(traffic)),
            "initial_spectrum_db": plain(spectrum),
            "n_realisations": int(n_realisations), "n_steps": int(n_steps),
            "years": float(years), "seeds": [int(seed) + i for i in
                                             range(int(n_realisations))],
            "numerics": plain(numerics), "contact": plain(contact),
            "wear": plain(wear), "n_per_band": int(n_per_band)}


def cached_grow(name: str, track: Track, traffic, directory=None,
                **kwargs) -> tuple[pd.DataFrame, pd.DataFrame, dict, bool]:
    """:func:`grow`, its spectra cached under ``data/results/``.

    The cache is ``name.csv`` (bands x steps, mean and spread) with a JSON
    sidecar ``name.json`` holding every parameter, its hash, the railcorr
    version and the CSV's digest, shape, index and columns.  A cache is
    used only when the hash of the requested parameters equals the stored
    one and the CSV is the one the sidecar describes; otherwise the run is
    recomputed and the pair rewritten (:func:`railcorr.cache.cached_table`).

    Returns
    -------
    spectra, spread : pandas.DataFrame
    record : dict
        The sidecar (parameters, hash, version).
    reused : bool
        True when the cache was valid.
    """
    # the run's inputs as grow() will see them (its own defaults)
    a = inspect.signature(grow).bind(track, traffic, **kwargs)
    a.apply_defaults()
    a = a.arguments
    traffic = _check(traffic, a["n_realisations"], a["n_steps"], a["years"])
    record = parameter_record(
        track, traffic,
        rough.initial_spectrum() if a["initial"] is None else a["initial"],
        a["n_realisations"], a["n_steps"], a["years"], a["seed"],
        a["numerics"], a["contact"], a["wear"], a["n_per_band"],
        a["lambda_min_m"], a["lambda_max_m"])

    def compute():
        res = grow(track, traffic, **kwargs)
        table = pd.concat([res.spectra.add_prefix("mean_step_"),
                           res.spread.add_prefix("spread_step_")], axis=1)
        table.index.name = "wavelength_m"
        return table

    table, meta, reused = cached_table(name, record, compute, directory)
    mean, spread = _split(table)
    return mean, spread, meta, reused


def _split(table: pd.DataFrame):
    """Mean and spread halves of a cached growth table, columns = steps."""
    half = table.shape[1] // 2
    mean, spread = table.iloc[:, :half].copy(), table.iloc[:, half:].copy()
    mean.columns = spread.columns = pd.Index(range(half), name="step")
    return mean, spread


def read_cached_grow(name: str, directory=None):
    """The committed spectra of a cached growth run, without recomputing.

    For a notebook in quick mode to set its small live case beside the
    full-fidelity result.

    Returns
    -------
    (pandas.DataFrame, pandas.DataFrame, dict) or None
        Mean and spread (bands x steps) and the sidecar; ``None`` when the
        cache is absent.

    Raises
    ------
    railcorr.cache.CacheError
        When the cache does not prove its contents (an edited, reordered
        or truncated CSV, a half-written pair): never a wrong number.
    """
    got = read_table(name, directory)
    if got is None:
        return None
    table, meta = got
    mean, spread = _split(table)
    return mean, spread, meta


# --------------------------------------------------------------------------
# analysis of a run: the runaway detector and the Cw calibration
# --------------------------------------------------------------------------

def runaway_step(spectra: pd.DataFrame, threshold_db: float = 1.0):
    """The first step in which every band rises by more than ``threshold_db``.

    Corrugation growth raises some bands; a step that lifts all of them at
    once, the long waves the traffic does not wear included, is a runaway
    of the scheme (the profile has left the range where the one-passage
    wear times the passages of the step is meaningful), not growth.

    Parameters
    ----------
    spectra : pandas.DataFrame, dB
        Bands x steps (step 0 the initial).
    threshold_db : float, dB

    Returns
    -------
    int or None
        The step (column position), or None when there is none.
    """
    rise = spectra.diff(axis=1).iloc[:, 1:]
    bad = np.flatnonzero((rise > threshold_db).all(axis=0).to_numpy())
    return int(bad[0]) + 1 if bad.size else None


def _band_powers(result, scales: Sequence[float], lambda_min_m=0.010,
                 lambda_max_m=0.100) -> np.ndarray:
    """Band mean squares of r0 - k * wear (first step), (real, k, band)."""
    out = []
    for profs, wears in zip(result.profiles, result.wear):
        r0, w = profs[0], wears[0]
        out.append([10 ** (rough.band_levels(
            rough.Profile(x=r0.x, r=r0.r - k * w.r), lambda_min_m=lambda_min_m,
            lambda_max_m=lambda_max_m).to_numpy() / 10) for k in scales])
    return np.asarray(out)


def growth_versus_scale(result: GrowthResult, scales: Sequence[float]
                        ) -> pd.DataFrame:
    """Growth of each band after the first step with the wear scaled by k, dB.

    Scaling the wear of a step by ``k`` is scaling the wear coefficient Cw
    (the wear depth of one passage is proportional to Cw, and the dynamics
    of the passage do not depend on it), so for a run of one step this is
    the growth the scheme gives with ``k * Cw`` -- exactly, not a
    linearisation.  Each realisation's band mean square of ``r0 - k dr`` is
    computed and the energy mean over the realisations taken, as
    :func:`grow` does.

    Parameters
    ----------
    result : GrowthResult
    scales : sequence of float
        Factors on the wear coefficient.

    Returns
    -------
    pandas.DataFrame
        Index: the scales; columns: band centre (m); growth in dB.
    """
    p = _band_powers(result, list(scales)).mean(axis=0)        # (k, band)
    p0 = _band_powers(result, [0.0]).mean(axis=0)[0]
    bands = result.spectra.index
    return pd.DataFrame(10 * np.log10(p / p0), index=pd.Index(
        list(scales), name="Cw scale"), columns=bands)


def wear_coefficient_for_growth(result: GrowthResult, band_m: float,
                                target_db: float, coefficient: float) -> dict:
    """The wear coefficient that gives ``target_db`` in one band, one step.

    The energy-mean band mean square after the step is exactly quadratic in
    the scale ``k`` of Cw, ``P(k) = P0 - 2 k B + k^2 C`` (``B``: correlation
    of roughness and wear in the band, ``C``: the wear's own band power), so
    the growth in dB, ``10 log10(P(k)/P0)``, is not linear in Cw.  The
    smallest positive root of ``P(k) = P0 10^(target/10)`` is returned.

    Parameters
    ----------
    result : GrowthResult
        A run of one step (for more steps the intermediate profiles depend
        on Cw and this is only the first-step estimate).
    band_m : float, m
        A band centre of ``result.spectra``.
    target_db : float, dB
    coefficient : float, kg/(N m)
        The Cw the run used.

    Returns
    -------
    dict
        ``scale``, ``coefficient`` (kg/(N m)), and the band's ``P0``,
        ``B``, ``C`` (um^2).
    """
    j = int(np.argmin(np.abs(np.asarray(result.spectra.index) - band_m)))
    p = _band_powers(result, [0.0, 1.0, 2.0]).mean(axis=0)[:, j]
    p0, c = p[0], 0.5 * (p[2] - 2 * p[1] + p[0])
    b = 0.5 * (p0 + c - p[1])
    roots = np.roots([c, -2 * b, p0 * (1 - 10 ** (target_db / 10))])
    roots = np.sort(roots[np.isreal(roots)].real)
    k = roots[roots > 0][0] if np.any(roots > 0) else np.nan
    return {"scale": float(k), "coefficient": float(k * coefficient),
            "P0": float(p0), "B": float(b), "C": float(c)}

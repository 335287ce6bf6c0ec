"""Figures (and the small tables behind them) for notebook 04.

Only draws and tabulates what :func:`railcorr.growth.grow` computes: the
spectra after a year of traffic (the paper's Fig. 4(b)), the difference
between one and several growth steps, the spectra over several years, the
wear coefficient that would give a target growth (exact for one step, see
:func:`wear_coefficient_for_growth`) and where along a bay the largest wear
falls.  The helpers hold no physics beyond re-analysing the stored profiles
with :func:`railcorr.roughness.band_levels`.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from railcorr import roughness as rough
from railcorr.plotting.roughness import band_axis

__all__ = ["change_table", "growth_versus_scale", "wear_coefficient_for_growth",
           "wear_maximum_offsets", "plot_growth_spectra", "plot_step_difference",
           "plot_years", "plot_growth_versus_cw", "plot_wear_offsets"]


def _nominal_index(index) -> pd.Index:
    return pd.Index(rough.nominal_mm(np.asarray(index, dtype=float)),
                    name="band, mm")


def change_table(initial: pd.Series, after: Mapping[str, pd.Series]
                 ) -> pd.DataFrame:
    """Initial level and the change of each case per band, dB.

    Parameters
    ----------
    initial : pandas.Series, dB re 1 um
        Band levels before (index: band centre, m).
    after : mapping of str to pandas.Series, dB re 1 um
        Band levels after, one per case.

    Returns
    -------
    pandas.DataFrame
        Index: nominal band (mm), long waves first; columns ``initial, dB``
        and ``<case> change, dB``.
    """
    out = {"initial, dB": initial}
    out.update({f"{k} change, dB": s - initial for k, s in after.items()})
    df = pd.DataFrame(out)
    df.index = _nominal_index(df.index)
    return df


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


def growth_versus_scale(result, scales: Sequence[float]) -> pd.DataFrame:
    """Growth of each band after the first step with the wear scaled by k, dB.

    Scaling the wear of a step by ``k`` is scaling the wear coefficient Cw
    (the wear depth of one passage is proportional to Cw, and the dynamics
    of the passage do not depend on it), so for a run of one step this is
    the growth the scheme gives with ``k * Cw`` -- exactly, not a
    linearisation.  Each realisation's band mean square of ``r0 - k dr`` is
    computed and the energy mean over the realisations taken, as
    :func:`railcorr.growth.grow` does.

    Parameters
    ----------
    result : railcorr.growth.GrowthResult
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


def wear_coefficient_for_growth(result, band_m: float, target_db: float,
                                coefficient: float) -> dict:
    """The wear coefficient that gives ``target_db`` in one band, one step.

    The energy-mean band mean square after the step is exactly quadratic in
    the scale ``k`` of Cw, ``P(k) = P0 - 2 k B + k^2 C`` (``B``: correlation
    of roughness and wear in the band, ``C``: the wear's own band power), so
    the growth in dB, ``10 log10(P(k)/P0)``, is not linear in Cw.  The
    smallest positive root of ``P(k) = P0 10^(target/10)`` is returned.

    Parameters
    ----------
    result : railcorr.growth.GrowthResult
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


def wear_maximum_offsets(wear_profiles: Sequence, spacing_m: float,
                         top_fraction: float | None = 0.01) -> np.ndarray:
    """Positions of the largest wear relative to the nearest sleeper, m.

    Sleepers at ``(j + 0.5) * spacing``; of each profile the samples in the
    top ``top_fraction`` of its wear depth are taken, or, with
    ``top_fraction=None``, the deepest sample of each bay (midspan to
    midspan), one per bay.

    Parameters
    ----------
    wear_profiles : sequence of railcorr.roughness.Profile
        Wear depth (m) against x (m), e.g. ``[w[0] for w in result.wear]``.
    spacing_m : float, m
    top_fraction : float or None

    Returns
    -------
    numpy.ndarray, m
        Signed distance in [-spacing/2, spacing/2): positive after the
        sleeper in the direction of travel.
    """
    out = []
    for w in wear_profiles:
        if top_fraction is None:
            bay = np.floor(w.x / spacing_m + 1e-9).astype(int)
            sel = np.zeros(w.r.size, dtype=bool)
            for j in np.unique(bay):
                idx = np.flatnonzero(bay == j)
                if idx.size > 0.9 * spacing_m / (w.x[1] - w.x[0]):  # whole bays
                    sel[idx[np.argmax(w.r[idx])]] = True
        else:
            sel = w.r >= np.quantile(w.r, 1.0 - top_fraction)
        out.append(np.mod(w.x[sel], spacing_m) - 0.5 * spacing_m)
    return np.concatenate(out)


def plot_growth_spectra(spectra: Mapping[str, pd.Series], ax=None,
                        title: str | None = None, spread=None):
    """Band spectra (Fig. 4(b)); the first is drawn as the reference.

    Parameters
    ----------
    spectra : mapping of str to pandas.Series, dB re 1 um
    spread : mapping of str to pandas.Series, dB, optional
        Standard deviation over the realisations, drawn as a band.
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(7.5, 4.0), layout="constrained")
    for k, (label, s) in enumerate(spectra.items()):
        style = dict(color="k", ls="--", marker=None) if k == 0 else dict(
            color=f"C{k - 1}", marker="o", ms=3)
        ax.plot(s.index * 1e3, s.to_numpy(), label=label, **style)
        if spread is not None and label in spread and k > 0:
            sd = spread[label].to_numpy()
            ax.fill_between(s.index * 1e3, s - sd, s + sd, color=style["color"],
                            alpha=0.12, lw=0)
    band_axis(ax, next(iter(spectra.values())).index)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title)
    return ax


def plot_step_difference(differences: Mapping[str, pd.Series], ax=None,
                         title: str | None = None,
                         ylabel: str = "growth and difference, dB"):
    """Per-band growths and differences (dB) as grouped bars."""
    if ax is None:
        _, ax = plt.subplots(figsize=(7.5, 3.4), layout="constrained")
    df = pd.DataFrame(differences)
    df.index = _nominal_index(df.index)
    df.plot.bar(ax=ax, width=0.8)
    ax.set_xticklabels([f"{v:g}" for v in df.index], rotation=0)
    ax.axhline(0, color="k", lw=0.8)
    ax.set_ylabel(ylabel)
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title)
    return ax


def plot_years(spectra: pd.DataFrame, years: pd.Series,
               target_db: float | None = None, target_label: str = ""):
    """Spectra after each step (left) and the growth rate of each step (right).

    Parameters
    ----------
    spectra : pandas.DataFrame, dB re 1 um
        Bands x steps (step 0 the initial).
    years : pandas.Series, year
        Time after each step.
    target_db : float, dB re 1 um, optional
        A level to mark (e.g. the measured corrugation).
    """
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.0), layout="constrained")
    cmap = plt.get_cmap("viridis")
    n = spectra.shape[1] - 1
    wl = spectra.index * 1e3
    for k, step in enumerate(spectra.columns):
        a1.plot(wl, spectra[step], color=cmap(k / max(n, 1)), marker="o", ms=2,
                ls="--" if k == 0 else "-",
                label=f"{years.iloc[k]:g} years" if k in (0, n) or n <= 4
                else None)
    if target_db is not None:
        a1.axhline(target_db, color="C3", ls=":", label=target_label)
    band_axis(a1, spectra.index)
    a1.legend(fontsize=8)
    a1.set_title("roughness spectrum over time")
    rate = spectra.diff(axis=1).iloc[:, 1:] / np.diff(years.to_numpy())
    for k, step in enumerate(rate.columns):
        a2.plot(wl, rate[step], color=cmap((k + 1) / max(n, 1)), marker="o",
                ms=2, label=f"year {years.iloc[k]:g}–{years.iloc[k + 1]:g}"
                if k in (0, n - 1) or n <= 4 else None)
    a2.axhline(0, color="k", lw=0.8)
    band_axis(a2, spectra.index, ylabel="growth rate, dB/year")
    a2.legend(fontsize=8)
    a2.set_title("growth rate of each step")
    return fig


def plot_growth_versus_cw(curve: pd.DataFrame, coefficient: float,
                          bands_m: Sequence[float], marks: Mapping[str, float],
                          target_db: float, ax=None):
    """Growth after one year against the wear coefficient, chosen bands.

    Parameters
    ----------
    curve : pandas.DataFrame
        :func:`growth_versus_scale` (index: scale of Cw).
    coefficient : float, kg/(N m)
        The Cw of scale 1.
    marks : mapping of str to float, kg/(N m)
        Coefficients to mark with vertical lines.
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 4.0), layout="constrained")
    cw = curve.index.to_numpy() * coefficient
    for k, band in enumerate(bands_m):
        j = int(np.argmin(np.abs(curve.columns.to_numpy() - band)))
        ax.plot(cw, curve.iloc[:, j], color=f"C{k}",
                label=f"{rough.nominal_mm([curve.columns[j]])[0]:g} mm band")
    for k, (label, v) in enumerate(marks.items()):
        ax.axvline(v, color="0.3", ls=("--", ":", "-.")[k % 3], label=label)
    ax.axhline(target_db, color="C3", lw=0.8, label=f"{target_db:g} dB")
    ax.set_xscale("log")
    ax.set_xlabel("wear coefficient Cw, kg/(N m)")
    ax.set_ylabel("growth after one year, dB")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return ax


def plot_wear_offsets(offsets_m: Mapping[str, np.ndarray], spacing_m: float,
                      ax=None, bin_mm: float = 20.0, title: str | None = None):
    """Histograms of wear-maximum positions relative to the nearest sleeper.

    Parameters
    ----------
    offsets_m : mapping of str to numpy.ndarray, m
        :func:`wear_maximum_offsets` of one or more selections.
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 3.4), layout="constrained")
    half = 0.5 * spacing_m * 1e3
    bins = np.arange(-half, half + 1e-9, bin_mm)
    for k, (label, off) in enumerate(offsets_m.items()):
        ax.hist(np.asarray(off) * 1e3, bins=bins, color=f"C{k}",
                alpha=0.8 if k == 0 else 1.0, density=True,
                histtype="stepfilled" if k == 0 else "step", lw=1.5,
                label=f"{label} ({len(off)})")
    ax.axhline(1 / (2 * half), color="k", ls=":", lw=1,
               label="uniform along the bay")
    ax.axvline(0, color="C3", lw=1.5, label="sleeper")
    ax.set_xlim(-half, half)
    ax.set_xlabel("distance from the nearest sleeper (+ = after it, direction "
                  "of travel), mm")
    ax.set_ylabel("density, 1/mm")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title)
    return ax

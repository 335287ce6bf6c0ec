"""Figures and small tables for notebook 06 (the linear growth model).

Only draws and tabulates what :mod:`railcorr.linear` computes: the track's
receptances across a bay, the wear transfer (bay mean, energy, range over
the positions), the transfer at each position of the bay, the comparison
with the time-domain model, growth spectra, and the growth map of a sweep.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from railcorr.plotting.roughness import band_axis
from railcorr.roughness import nominal_mm

__all__ = ["plot_bay_receptances", "plot_transfer", "plot_position_map",
           "plot_comparison", "agreement_table", "peak_table",
           "plot_growth", "plot_growth_map", "growth_map_table"]


def _axes(ax=None, figsize=(7.0, 3.6)):
    if ax is None:
        _, ax = plt.subplots(figsize=figsize, layout="constrained")
    return ax


def plot_bay_receptances(rec, positions: Sequence[int] | None = None,
                         axes=None):
    """Direct receptance and rotation transfer at positions of the bay.

    Parameters
    ----------
    rec : railcorr.linear.Receptances
    positions : sequence of int, optional
        Which positions to draw (default: sleeper, quarter bay, midspan).
    axes : two matplotlib Axes, optional

    Returns
    -------
    (Axes, Axes)
    """
    n = rec.positions_m.size
    if positions is None:
        positions = sorted({0, n // 4, n // 2})
    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(10, 3.6), layout="constrained")
    a0, a1 = axes
    top = np.abs(rec.wp).max()
    for j in positions:
        lab = f"{rec.positions_m[j] * 1e3:.0f} mm from the sleeper"
        line, = a0.loglog(rec.freqs_hz, np.abs(rec.ww[:, j] + rec.g_el[j]),
                          label=lab, lw=1)
        wp = np.abs(rec.wp[:, j])
        if wp.max() > 1e-6 * top:          # not a point of symmetry
            a1.loglog(rec.freqs_hz, wp, label=lab, lw=1,
                      color=line.get_color())
    a0.set_ylabel("|w / N|, m/N")
    a0.set_title("direct vertical receptance", fontsize=9)
    a1.set_ylabel("|psi / N| = |w / M|, 1/N")
    a1.set_title("rotation per vertical force (what u̇s = h ψ̇ feeds on; "
                 "zero at the model's midspan of symmetry)", fontsize=8)
    for ax in axes:
        ax.set_xlabel("frequency, Hz")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    return a0, a1


def plot_transfer(transfers: Mapping[str, pd.DataFrame], ax=None,
                  column: str = "energy_db", band: bool = True,
                  title: str = ""):
    """Wear transfer curves against wavelength.

    Parameters
    ----------
    transfers : mapping of label to DataFrame
        :func:`railcorr.linear.band_transfer` (or wear_transfer) tables.
    column : str
        Column drawn as the line (``energy_db``, ``coherent_db``,
        ``magnitude_db`` ...).
    band : bool
        Shade the range ``min_db`` .. ``max_db`` over the bay positions.
    """
    ax = _axes(ax)
    for label, df in transfers.items():
        x = df.index.to_numpy() * 1e3
        line, = ax.plot(x, df[column], marker="o", ms=3, label=label)
        if band and {"min_db", "max_db"} <= set(df.columns):
            ax.fill_between(x, df["min_db"], df["max_db"],
                            color=line.get_color(), alpha=0.12, lw=0)
    first = next(iter(transfers.values()))
    band_axis(ax, first.index, "wear per passage / roughness, dB re 1")
    ax.legend(fontsize=7)
    if title:
        ax.set_title(title, fontsize=9)
    return ax


def plot_position_map(table: pd.DataFrame, spacing_m: float, ax=None,
                      title: str = ""):
    """``20 log10 |W|`` over the bay positions and wavelengths.

    Parameters
    ----------
    table : pandas.DataFrame, complex
        :func:`railcorr.linear.transfer_by_position` (index wavelength,
        columns position from the sleeper).
    spacing_m : float, m
        Bay length (the sleeper at 0 and at ``spacing_m``).
    """
    ax = _axes(ax, (7.0, 3.8))
    pos = table.columns.to_numpy(dtype=float)
    pos = np.append(pos, spacing_m)
    val = 20 * np.log10(np.abs(table.to_numpy()))
    val = np.concatenate([val, val[:, :1]], axis=1)
    wl = table.index.to_numpy() * 1e3
    mesh = ax.pcolormesh(pos * 1e3, np.arange(wl.size), val,
                         shading="nearest", cmap="viridis")
    ax.set_yticks(np.arange(wl.size))
    ax.set_yticklabels([f"{v:g}" for v in nominal_mm(table.index)],
                       fontsize=7)
    ax.set_ylabel("wavelength, mm")
    ax.set_xlabel("wheel position from the sleeper, mm")
    for xs in (0.0, spacing_m * 1e3):
        ax.axvline(xs, color="w", lw=2, alpha=0.7)
    plt.colorbar(mesh, ax=ax, label="|W|, dB re 1 (m/m)")
    if title:
        ax.set_title(title, fontsize=9)
    return ax


def plot_comparison(table: pd.DataFrame, axes=None, title: str = ""):
    """Band levels of the wear: time domain, frozen and harmonic balance.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`railcorr.linear.compare_time_domain`.
    """
    cases = list(dict.fromkeys(table["case"]))
    if axes is None:
        _, axes = plt.subplots(1, len(cases), figsize=(3.2 * len(cases), 3.4),
                               layout="constrained", sharey=True)
    axes = np.atleast_1d(axes)
    for ax, case in zip(axes, cases):
        g = table[table["case"] == case]
        x = g["wavelength_m"].to_numpy() * 1e3
        ax.plot(x, g["wear_db"], "k-o", ms=3, label="time domain")
        ax.plot(x, g["linear_db"], "C0--s", ms=3, label="linear, frozen")
        if "harmonic_db" in g:
            ax.plot(x, g["harmonic_db"], "C1:^", ms=3,
                    label="linear, harmonic balance")
        near = g["near_peak"].to_numpy(dtype=bool)
        ax.plot(x[near], g["wear_db"].to_numpy()[near], "o", mfc="none",
                mec="C3", ms=8, label="transfer within 10 dB of max")
        band_axis(ax, g["wavelength_m"], "wear caused by the roughness, "
                  "dB re 1 µm" if ax is axes[0] else "")
        ax.set_title(case, fontsize=9)
    axes[0].legend(fontsize=6)
    if title:
        axes[0].figure.suptitle(title, fontsize=10)
    return axes


def agreement_table(table: pd.DataFrame) -> pd.DataFrame:
    """Per case: the bands near the peak and the largest differences, dB.

    Returns
    -------
    pandas.DataFrame
        Index case; columns ``bands near peak`` (nominal mm),
        ``max |diff| near peak, frozen``, ``... harmonic``, ``max |diff|
        elsewhere, frozen`` and ``within 1 dB`` (frozen, near the peak).
    """
    rows = {}
    for case, g in table.groupby("case", sort=False):
        near = g["near_peak"].to_numpy(dtype=bool)
        d = g["difference_db"].abs().to_numpy()
        h = g["harmonic_difference_db"].abs().to_numpy()
        rows[case] = {
            "bands near peak, mm": ", ".join(
                f"{v:g}" for v in g["nominal_mm"][near]),
            "max |diff| near peak, frozen": float(d[near].max()),
            "max |diff| near peak, harmonic": float(h[near].max()),
            "max |diff| elsewhere, frozen": float(d[~near].max()),
            "within 1 dB": "yes" if d[near].max() <= 1.0 else "no",
        }
    return pd.DataFrame.from_dict(rows, orient="index")


def peak_table(spectra: Mapping[str, pd.Series],
               targets_mm: Mapping[str, float] | None = None,
               ) -> pd.DataFrame:
    """Peak band (nominal mm) of each spectrum, next to a target band."""
    rows = {}
    for label, s in spectra.items():
        row = {"peak band, mm": float(nominal_mm([s.idxmax()])[0]),
               "peak level, dB": float(s.max())}
        if targets_mm is not None and label in targets_mm:
            row["paper, mm"] = float(targets_mm[label])
            row["agrees"] = "yes" if row["peak band, mm"] == row[
                "paper, mm"] else "no"
        rows[label] = row
    return pd.DataFrame.from_dict(rows, orient="index")


def plot_growth(growth: Mapping[str, pd.DataFrame],
                time_domain: Mapping[str, pd.Series] | None = None, ax=None,
                title: str = ""):
    """Growth per year by band, with the range across the bay.

    Parameters
    ----------
    growth : mapping of label to :func:`railcorr.linear.growth_rate` tables
    time_domain : mapping of label to Series, optional
        Time-domain growth (dB/year) to mark, same labels.
    """
    ax = _axes(ax)
    for label, g in growth.items():
        x = g.index.to_numpy() * 1e3
        line, = ax.plot(x, g["growth_db_per_year"], "-o", ms=3,
                        label=f"{label}: linear")
        ax.fill_between(x, g["growth_min_db_per_year"],
                        g["growth_max_db_per_year"], color=line.get_color(),
                        alpha=0.1, lw=0)
        if time_domain is not None and label in time_domain:
            td = time_domain[label]
            ax.plot(td.index.to_numpy() * 1e3, td.to_numpy(), "x",
                    color=line.get_color(), ms=7,
                    label=f"{label}: time domain")
    first = next(iter(growth.values()))
    band_axis(ax, first.index, "growth, dB per year")
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.legend(fontsize=7)
    if title:
        ax.set_title(title, fontsize=9)
    return ax


def growth_map_table(sweep: pd.DataFrame, values: Mapping) -> pd.DataFrame:
    """The largest growth over the bands for each (design, speed).

    Parameters
    ----------
    sweep : pandas.DataFrame
        :func:`railcorr.linear.sweep`.
    values : mapping of design label to a number
        The design parameter (e.g. pad stiffness in MN/m) of each label.

    Returns
    -------
    pandas.DataFrame
        Columns ``design``, ``parameter``, ``speed_kmh``,
        ``peak_growth_db_per_year``, ``peak_band_mm``.
    """
    idx = sweep.groupby(["design", "speed_kmh"], sort=False)[
        "growth_db_per_year"].idxmax()
    best = sweep.loc[idx.to_numpy()]
    return pd.DataFrame({
        "design": best["design"].to_numpy(),
        "parameter": [values[d] for d in best["design"]],
        "speed_kmh": best["speed_kmh"].to_numpy(),
        "peak_growth_db_per_year": best["growth_db_per_year"].to_numpy(),
        "peak_band_mm": best["nominal_mm"].to_numpy()}).reset_index(drop=True)


def plot_growth_map(table: pd.DataFrame, points: Mapping[str, tuple] = {},
                    parameter_label: str = "rail pad stiffness, MN/m",
                    axes=None, title: str = ""):
    """Maps of the peak growth rate and its band over speed x parameter.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`growth_map_table`.
    points : mapping of label to (speed_kmh, parameter)
        Operating points to mark.
    """
    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(11, 4), layout="constrained")
    speeds = np.sort(table["speed_kmh"].unique())
    pars = np.sort(table["parameter"].unique())
    grid = table.pivot_table(index="parameter", columns="speed_kmh",
                             values="peak_growth_db_per_year").reindex(
        index=pars, columns=speeds)
    band = table.pivot_table(index="parameter", columns="speed_kmh",
                             values="peak_band_mm").reindex(index=pars,
                                                            columns=speeds)
    m0 = axes[0].pcolormesh(speeds, pars, grid.to_numpy(), shading="nearest",
                            cmap="magma")
    plt.colorbar(m0, ax=axes[0], label="largest band growth, dB/year")
    levels = np.sort(np.unique(band.to_numpy()))
    m1 = axes[1].pcolormesh(speeds, pars, np.log(band.to_numpy()),
                            shading="nearest", cmap="viridis")
    cb = plt.colorbar(m1, ax=axes[1], label="band of largest growth, mm")
    cb.set_ticks(np.log(levels))
    cb.set_ticklabels([f"{v:g}" for v in levels])
    for ax in axes:
        ax.set_yscale("log")
        ax.set_xlabel("speed, km/h")
        ax.set_ylabel(parameter_label)
        for label, (v, p) in points.items():
            ax.plot(v, p, "w*", ms=12, mec="k")
            ax.annotate(label, (v, p), textcoords="offset points",
                        xytext=(6, 6), color="w", fontsize=8,
                        bbox=dict(boxstyle="round", fc="k", alpha=0.5))
    axes[0].set_title("largest growth over the 10-100 mm bands", fontsize=9)
    axes[1].set_title("where it is", fontsize=9)
    if title:
        axes[0].figure.suptitle(title, fontsize=10)
    return axes

"""Explorer of notebook 05: choose a remedy and its magnitude.

:func:`explore` is the plain function: it builds the variant
(:func:`railcorr.remedies.variant`), draws its receptance beside the
baseline's and grows both with small (quick) numerics through
:func:`railcorr.sweep.run`; where a committed full-fidelity sweep holds the
same remedy at the same magnitude, its growth is drawn too.
:func:`explorer` wraps it in :func:`ipywidgets.interact` with
``continuous_update=False`` (one computation per release of the slider).
"""

from __future__ import annotations

import dataclasses
from typing import Mapping

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from railcorr import params, passage, remedies, sweep
from railcorr.plotting import remedies as prem

__all__ = ["QUICK_TRACK", "QUICK_NUMERICS", "explore", "explorer"]

#: The explorer's live case: a 20-bay model, 4 evaluated bays.
QUICK_TRACK = dataclasses.replace(params.SILENT_TRACK, n_bays=20)
QUICK_NUMERICS = passage.Numerics(evaluated_bays=4)
_FREQS = np.linspace(50.0, 2500.0, 981)


def explore(remedy: str = "pads", magnitude: float = 300.0,
            track: params.Track = QUICK_TRACK,
            traffic: params.Traffic = params.PASSENGER_TRAFFIC,
            n_realisations: int = 1, numerics=QUICK_NUMERICS,
            cached: Mapping[str, pd.DataFrame] | None = None, draw=True):
    """Receptance and growth of one remedy at one magnitude vs the baseline.

    Parameters
    ----------
    remedy : str
        One of :data:`railcorr.remedies.REMEDIES`.
    magnitude : float
        In the unit of :data:`railcorr.remedies.MAGNITUDES` ``[remedy]``.
    track, traffic
        The baseline of the live case.
    n_realisations : int
        Realisations of the live growth (same seeds for both).
    numerics : railcorr.passage.Numerics
    cached : mapping of remedy to sweep table, optional
        Committed full-fidelity sweeps (:func:`railcorr.sweep.read_cached`).
    draw : bool
        Draw the two figures (False: only compute, for tests).

    Returns
    -------
    pandas.DataFrame
        Growth (dB) per band, index nominal band (mm), columns the baseline
        and the variant (live), plus ``"<variant> (full fidelity)"`` when a
        cached sweep has it.
    """
    var = remedies.variant(remedy, magnitude, track, traffic)
    base = sweep.Variant(var.parameter, remedies.MAGNITUDES[remedy][3],
                         var.unit, track, (traffic,), params.WEAR,
                         label="baseline")
    live = sweep.run([base, var], n_realisations=n_realisations,
                     numerics=numerics, executor="serial", progress=False)
    out = prem.growth_table(live, bands_mm=tuple(sorted(set(live["band_mm"]))))
    ref = None
    if cached and remedy in cached and cached[remedy] is not None:
        t = cached[remedy]
        hit = t[np.isclose(t["value"], var.value)
                & (t["parameter"] == var.parameter)]
        if not hit.empty:
            ref = hit
            label = sweep.variants_of(hit)[0]
            g = hit[hit["label"] == label].set_index("band_mm")["growth_db"]
            out[f"{label} (full fidelity)"] = g.reindex(out.index).to_numpy()
    if draw:
        fig, axes = plt.subplots(1, 2, figsize=(12, 4))
        prem.plot_receptances(prem.receptance_table([base, var], _FREQS),
                              ax=axes[0], title="receptance")
        prem.plot_growth(live, ax=axes[1], reference=ref,
                         title=f"growth in one year ({n_realisations} "
                               f"realisation(s), "
                               f"{numerics.evaluated_bays} bays)")
        plt.show()
    return out


def explorer(cached: Mapping[str, pd.DataFrame] | None = None, **kwargs):
    """:func:`explore` behind a remedy menu, a magnitude slider and a button.

    The slider's range and value follow the chosen remedy
    (:data:`railcorr.remedies.MAGNITUDES`: its typical magnitude); a live
    growth takes seconds, so it runs when the button is pressed.
    """
    first = "pads"
    name, unit, (lo, hi, step), _, typical = remedies.MAGNITUDES[first]
    remedy = widgets.Dropdown(options=list(remedies.REMEDIES), value=first,
                              description="remedy")
    mag = widgets.FloatSlider(value=typical, min=lo, max=hi, step=step,
                              description=f"{name}, {unit}",
                              continuous_update=False,
                              style={"description_width": "initial"})

    def follow(change):
        name_, unit_, (lo_, hi_, step_), _, typ = \
            remedies.MAGNITUDES[change["new"]]
        with mag.hold_trait_notifications():
            # widen first so that the value never falls outside on the way
            mag.min, mag.max = min(mag.min, lo_), max(mag.max, hi_)
            mag.value = typ
            mag.min, mag.max, mag.step = lo_, hi_, step_
        mag.description = f"{name_}, {unit_}"

    remedy.observe(follow, names="value")

    def show(remedy, magnitude):
        table = explore(remedy, magnitude, cached=cached, **kwargs)
        print(table.round(2).to_string())

    return widgets.interactive(show, {"manual": True,
                                      "manual_name": "grow one year"},
                               remedy=remedy, magnitude=mag)

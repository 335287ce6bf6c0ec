"""The paper's four passage cases of Fig. 4(a) and their runs.

:class:`Case` (a wheelset at a speed), :data:`PAPER_CASES`, the
initial-roughness profiles of Eq. (4) (:func:`profiles`) and the runs of
every case over every profile (:func:`run_cases`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from railcorr import roughness as rough
from railcorr.params import (CONTACT, ICM3_PASSENGER, LOCO1700_FREIGHT,
                             Contact, Track, Wheelset)
from railcorr.passage.settings import Numerics
from railcorr.passage.simulate import simulate


@dataclass(frozen=True)
class Case:
    """One passage case: a wheelset at a speed (km/h), with a label.

    Attributes
    ----------
    label : str
    wheelset : railcorr.params.Wheelset
    speed_kmh : float, km/h
    target_key : str
        The key of the paper's value for this case in
        :func:`railcorr.paper_targets` (its peak wear band), or ``""``.
    """

    label: str
    wheelset: Wheelset
    speed_kmh: float
    target_key: str = ""


#: The paper's four cases of Fig. 4(a) -- passenger (ICM-III) and freight
#: (loco 1700) at 130 and 80 km/h -- with the keys of their peak wear bands
#: in :func:`railcorr.paper_targets`.  The one definition used by
#: :mod:`railcorr.linear`, :mod:`railcorr.reproduce` and the notebooks.
PAPER_CASES = (
    Case("passenger 130", ICM3_PASSENGER, 130.0, "wear_peak_passenger_130_mm"),
    Case("passenger 80", ICM3_PASSENGER, 80.0, "wear_peak_passenger_80_mm"),
    Case("freight 80", LOCO1700_FREIGHT, 80.0, "wear_peak_freight_80_mm"),
    Case("freight 130", LOCO1700_FREIGHT, 130.0, "wear_peak_freight_130_mm"))


def profiles(track: Track, seeds: Sequence[int]) -> list:
    """The initial-roughness profiles (Eq. 4) over the whole model, one per
    seed."""
    return [rough.synthesize(rough.initial_spectrum(), length_m=track.length,
                             seed=int(s)) for s in seeds]


def run_cases(track: Track, cases: Sequence[Case], profiles_: Sequence,
              numerics: Numerics = Numerics(), contact: Contact = CONTACT,
              progress: bool = True) -> dict:
    """Simulate every case over every profile.

    Parameters
    ----------
    track : railcorr.params.Track
    cases : sequence of Case
    profiles_ : sequence of railcorr.roughness.Profile
        One per realisation (e.g. :func:`profiles`).
    numerics : Numerics
    contact : railcorr.params.Contact
    progress : bool
        Show a tqdm bar over the runs.

    Returns
    -------
    dict
        ``{case.label: [PassageResult, ...]}`` in the order of ``profiles_``.
    """
    runs = [(c, p) for c in cases for p in profiles_]
    if progress:
        from tqdm.auto import tqdm
        runs = tqdm(runs, desc="passages")
    out = {c.label: [] for c in cases}
    for c, p in runs:
        out[c.label].append(simulate(track, c.wheelset, p,
                                     speed_kmh=c.speed_kmh, contact=contact,
                                     numerics=numerics))
    return out

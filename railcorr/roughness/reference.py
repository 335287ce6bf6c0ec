"""Reference tables read from the package data (``railcorr/tables/``).

The ISO 3095:2013 rail roughness limit spectrum and the CNOSSOS-EU contact
filter, each as a spectrum in the house format, for comparison with
railcorr's own spectra and patch filter.

References
----------
ISO 3095:2013; CNOSSOS-EU (Commission Directive (EU) 2015/996, Annex II),
contact filter after Ford & Thompson (2006); docs/reference_data.md.
"""

from __future__ import annotations

import pandas as pd

from railcorr.data import read_reference_csv
from railcorr.roughness.spectrum import spectrum_from_table


def iso3095_limit() -> pd.Series:
    """The ISO 3095:2013 rail roughness limit spectrum, 100-5 mm.

    Returns
    -------
    pandas.Series
        Spectrum, dB re 1 um (``railcorr/tables/iso3095_limit.csv``,
        package data).

    References
    ----------
    ISO 3095:2013 (limit for the reference track), as tabulated in
    docs/reference_data.md (agreed by phonometry and NoiseModelling's CNOSSOS-EU
    2020 data).
    """
    table = read_reference_csv("iso3095_limit.csv")
    missing = {"wavelength_mm", "level_db"} - set(table.columns)
    if missing:
        raise ValueError(f"iso3095_limit.csv lacks columns {sorted(missing)}")
    return spectrum_from_table(table["wavelength_mm"], table["level_db"])


def cnossos_contact_filter() -> pd.DataFrame:
    """The CNOSSOS-EU contact filter table (920 mm wheel), dB.

    Returns
    -------
    pandas.DataFrame
        Indexed by exact band centre (``wavelength_m``), one column per
        wheel load in N (50e3, 100e3; column index ``wheel_load_N``),
        values in dB.

    References
    ----------
    CNOSSOS-EU / IMAGINE contact filter for a 920 mm wheel, from the 2-D
    distributed-spring model of Ford & Thompson (2006), as tabulated in
    docs/reference_data.md (``railcorr/tables/contact_filter_cnossos.csv``,
    package data).
    """
    table = read_reference_csv("contact_filter_cnossos.csv")
    missing = {"wavelength_mm", "wheel_load_kN", "filter_db"} \
        - set(table.columns)
    if missing:
        raise ValueError(f"contact_filter_cnossos.csv lacks columns "
                         f"{sorted(missing)}")
    columns = {}
    for load_kn, group in table.groupby("wheel_load_kN", sort=True):
        columns[float(load_kn) * 1e3] = spectrum_from_table(
            group["wavelength_mm"], group["filter_db"])
    out = pd.DataFrame(columns)
    out.columns.name = "wheel_load_N"
    return out.sort_index(ascending=False)

"""Locating the project's data: reference tables, examples, results.

* **Reference tables** that railcorr reads at run time -- the ISO 3095
  limit spectrum, the CNOSSOS-EU contact filter and the paper's targets --
  ship inside the package (``railcorr/tables/``, package data) and are read
  with :mod:`importlib.resources` (:func:`read_reference_csv`), so a
  non-editable install (``pip install .``) finds them as well.
* **Examples** (``data/example_mobility_synthetic.csv``) and the committed
  **results** and **figures** stay in the working copy's ``data/`` folder
  (:func:`data_path`, :data:`SOURCE_DATA_DIR`); where the caches go is
  :data:`railcorr.cache.RESULTS_DIR`.

Everything is found relative to this package, never relative to the
current directory.
"""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path

__all__ = ["DATA_DIR", "SOURCE_DATA_DIR", "REFERENCE_TABLES", "data_path",
           "read_reference_csv", "paper_targets", "paper_target",
           "quick_mode"]

#: The working copy's ``data/`` folder (results, figures, examples); it
#: exists only when railcorr runs from its source tree (an editable
#: install).
DATA_DIR = Path(__file__).resolve().parent.parent / "data"

#: :data:`DATA_DIR` when railcorr runs from its working copy (a
#: ``pyproject.toml`` beside ``data/``), else ``None``.
SOURCE_DATA_DIR = (DATA_DIR if (DATA_DIR.is_dir() and (
    DATA_DIR.parent / "pyproject.toml").is_file()) else None)

#: The reference tables shipped as package data in ``railcorr/tables/``.
REFERENCE_TABLES = ("iso3095_limit.csv", "contact_filter_cnossos.csv",
                    "paper_targets.csv")


def data_path(*parts: str) -> Path:
    """Path of a file under the working copy's ``data/``; raises
    FileNotFoundError if absent (as in a non-editable install, which ships
    the reference tables but not the examples)."""
    path = DATA_DIR.joinpath(*parts)
    if not path.exists():
        raise FileNotFoundError(
            f"railcorr data file {path} not found: the examples, results and "
            "figures under data/ are in railcorr's working copy (install it "
            "with python -m pip install -e .); the reference tables ship "
            "with the package (read_reference_csv)")
    return path


def read_reference_csv(name: str):
    """One of :data:`REFERENCE_TABLES`, read from the package's data.

    Lines starting with ``#`` are comments.

    Returns
    -------
    pandas.DataFrame
    """
    import pandas as pd

    if name not in REFERENCE_TABLES:
        raise ValueError(f"name = {name!r} is not a railcorr reference table; "
                         f"known: {', '.join(REFERENCE_TABLES)}")
    res = resources.files("railcorr").joinpath("tables").joinpath(name)
    if not res.is_file():
        raise FileNotFoundError(
            f"railcorr's reference table tables/{name} is missing from the "
            "installed package (reinstall railcorr)")
    with res.open("r", encoding="utf-8") as fh:
        return pd.read_csv(fh, comment="#")


def paper_targets():
    """The paper's numbers that the notebooks compare against.

    Read from the package data (``railcorr/tables/paper_targets.csv``).

    Returns
    -------
    pandas.DataFrame
        Indexed by ``key``; columns ``quantity``, ``value``, ``unit``,
        ``source`` (where in the paper), ``note``.
    """
    table = read_reference_csv("paper_targets.csv")
    required = {"key", "quantity", "value", "unit", "source"}
    missing = required - set(table.columns)
    if missing:
        raise ValueError(f"paper_targets.csv lacks columns {sorted(missing)}")
    if table["key"].duplicated().any():
        dup = table.loc[table["key"].duplicated(), "key"].tolist()
        raise ValueError(f"paper_targets.csv has duplicate keys {dup}")
    return table.set_index("key")


def paper_target(key: str) -> float:
    """One target value by its key, in the unit given in the table."""
    targets = paper_targets()
    if key not in targets.index:
        raise KeyError(f"no paper target {key!r}; known: "
                       f"{', '.join(targets.index)}")
    return float(targets.loc[key, "value"])


def quick_mode() -> bool:
    """True when ``RAILCORR_QUICK`` is set to 1/true/yes (the CI mode)."""
    return os.environ.get("RAILCORR_QUICK", "0").strip().lower() in (
        "1", "true", "yes", "on")

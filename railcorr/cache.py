"""Provenance and on-disk caches of expensive results.

A cached result is a pair of files: ``name.csv``, the table, and
``name.json``, its sidecar, holding the parameter record that produced the
table (every physical and numerical input, JSON-ready), the record's
SHA-256 (:func:`parameter_hash`) and the railcorr version.  A cache is used
only when the hash of the requested parameters equals the stored one and
the CSV reads back whole; otherwise it is recomputed and both files are
rewritten atomically (:func:`atomic_write`).

:func:`railcorr.growth.cached_grow`, :func:`railcorr.sweep.cached_run`,
:func:`railcorr.linear.compare_time_domain` and
:mod:`railcorr.reproduce` all go through :func:`cached_table`.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

from railcorr import roughness as rough

__all__ = ["RESULTS_DIR", "plain", "parameter_hash", "atomic_write",
           "cached_table", "exact_bands"]

RESULTS_DIR = Path(__file__).resolve().parent.parent / "data" / "results"


def plain(obj):
    """A parameter object as JSON-ready builtins, for a parameter record.

    Dataclasses become dicts of their fields (a field whose metadata says
    ``omit_default`` is left out at its default, so that a field added
    after the first caches leaves their records as they were), sequences
    lists, Series ``{"%.6g" index: value}`` dicts, non-finite floats
    strings and numpy scalars Python numbers.
    """
    if dataclasses.is_dataclass(obj):
        # a field added after the first caches, at the default that
        # reproduces the earlier model, leaves the record as it was
        return {f.name: plain(getattr(obj, f.name))
                for f in dataclasses.fields(obj)
                if not (f.metadata.get("omit_default")
                        and getattr(obj, f.name) == f.default)}
    if isinstance(obj, (list, tuple)):
        return [plain(o) for o in obj]
    if isinstance(obj, pd.Series):
        return {f"{k:.6g}": float(v) for k, v in obj.items()}
    if isinstance(obj, float) and not np.isfinite(obj):
        return str(obj)
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    return obj


def parameter_hash(record: dict) -> str:
    """SHA-256 of the canonical JSON of a parameter record."""
    text = json.dumps(record, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def atomic_write(path: Path, text: str):
    """Write a text file so that it is either whole or absent."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def exact_bands(table: pd.DataFrame) -> pd.DataFrame:
    """Put a wavelength index read from a file back on exact band centres."""
    if table.index.name == "wavelength_m":
        table.index = pd.Index([rough.band_centre(w) for w in table.index],
                               name="wavelength_m")
    return table


def cached_table(name: str, record: dict, compute, directory=None):
    """A table computed once per parameter record, cached on disk.

    ``name.csv`` holds the table, ``name.json`` the record, its hash and the
    railcorr version.  The cache is used when the stored hash equals the
    record's and the CSV reads back whole (finite numbers, the stored
    shape); otherwise ``compute()`` runs and both files are rewritten
    atomically (CSV first, the sidecar last, so an interrupted write leaves
    no valid-looking cache).

    Returns
    -------
    table : pandas.DataFrame
    meta : dict
    reused : bool
    """
    from railcorr import __version__

    directory = RESULTS_DIR if directory is None else Path(directory)
    key = parameter_hash(record)
    csv, side = directory / f"{name}.csv", directory / f"{name}.json"
    try:
        meta = json.loads(side.read_text())
        if meta.get("hash") == key:
            table = exact_bands(pd.read_csv(csv, index_col=0))
            values = table.to_numpy(dtype=float)
            if (list(table.shape) == meta.get("shape")
                    and np.isfinite(values).all()):
                return table, meta, True
    except (OSError, ValueError, KeyError, TypeError,
            json.JSONDecodeError, pd.errors.ParserError):
        pass
    table = compute()
    meta = {"name": name, "hash": key, "railcorr_version": __version__,
            "shape": list(table.shape), "parameters": record}
    atomic_write(csv, table.to_csv(float_format="%.12g"))
    atomic_write(side, json.dumps(meta, indent=1, sort_keys=True))
    return table, meta, False

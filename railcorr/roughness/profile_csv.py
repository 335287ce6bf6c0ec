"""Roughness profiles at the file edge: CSV files ``x_m,roughness_um``.

x along the rail in m, roughness in um (positive = rail surface higher);
:func:`read_profile_csv` checks every line and resamples nothing,
:func:`write_profile_csv` writes atomically with an exact round trip.
"""

from __future__ import annotations

import csv
import math
import os
from pathlib import Path

import numpy as np

from railcorr._atomic import atomic_output
from railcorr.roughness.profile import Profile, _grid_problem


_CSV_COLUMNS = ("x_m", "roughness_um")


def read_profile_csv(path: str | os.PathLike) -> Profile:
    """Read a roughness profile from CSV (columns ``x_m,roughness_um``).

    Lines beginning with ``#`` and blank lines are skipped.  The first
    other line is the header; it must name exactly the columns ``x_m`` and
    ``roughness_um`` (x in m, roughness in um, positive = rail higher).

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    Profile

    Raises
    ------
    ValueError
        On a missing or wrong header, a row with the wrong number of fields,
        a non-numeric or non-finite value, fewer than 2 rows, or x that is
        not increasing and uniformly spaced -- naming the file line.  Nothing
        is dropped or resampled.
    """
    path = Path(path)
    try:
        return _read_profile_csv(path)
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not a UTF-8 text file ({exc.reason} at "
                         f"byte {exc.start})") from None


#: Largest |value| a profile CSV may hold per column (``roughness_um`` in um:
#: 10 mm is no roughness; ``x_m`` in m).
_CSV_LIMITS = {"x_m": 1e4, "roughness_um": 1e4}


def _read_profile_csv(path: Path) -> Profile:
    rows, lines = [], []
    header = None
    with open(path, newline="", encoding="utf-8-sig") as fh:
        for lineno, row in enumerate(csv.reader(fh), start=1):
            if not row or (len(row) == 1 and not row[0].strip()):
                continue
            if row[0].lstrip().startswith("#"):
                continue
            if header is None:
                header = [c.strip() for c in row]
                if sorted(header) != sorted(_CSV_COLUMNS):
                    raise ValueError(
                        f"{path}: line {lineno}: the header must name the "
                        f"columns x_m,roughness_um (x in m, roughness in "
                        f"um), got {','.join(header)!r}")
                continue
            if len(row) != len(header):
                raise ValueError(f"{path}: line {lineno}: expected "
                                 f"{len(header)} values, got {len(row)}")
            values = []
            for col, text in zip(header, row):
                try:
                    v = float(text)
                except ValueError:
                    raise ValueError(
                        f"{path}: line {lineno}: {col} value {text.strip()!r}"
                        " is not a number") from None
                if not math.isfinite(v):
                    raise ValueError(f"{path}: line {lineno}: {col} value "
                                     f"{text.strip()!r} is not finite")
                if abs(v) > _CSV_LIMITS[col]:
                    unit = "m" if col == "x_m" else "um"
                    raise ValueError(
                        f"{path}: line {lineno}: {col} value {text.strip()!r}"
                        f" is outside the allowed range [-{_CSV_LIMITS[col]:g},"
                        f" {_CSV_LIMITS[col]:g}] {unit} (is the column in "
                        f"{unit}, as its header says?)")
                values.append(v)
            rows.append(values)
            lines.append(lineno)
    if header is None:
        raise ValueError(f"{path}: no header line x_m,roughness_um found")
    if len(rows) < 2:
        raise ValueError(f"{path}: a profile needs at least 2 rows, got "
                         f"{len(rows)}")
    data = np.array(rows)
    x = data[:, header.index("x_m")]
    r = data[:, header.index("roughness_um")] / 1e6
    problem = _grid_problem(x)
    if problem is not None:
        raise ValueError(f"{path}: line {lines[problem[0]]}: {problem[1]}")
    return Profile(x, r)


def write_profile_csv(profile: Profile, path: str | os.PathLike,
                      comment: str | None = None) -> Path:
    """Write a profile as CSV ``x_m,roughness_um``, atomically.

    The file is written to a temporary file in the same folder and moved
    into place with :func:`os.replace`, so a reader never sees half a file.
    Values are written with 17 significant digits (an exact round trip).

    Parameters
    ----------
    profile : Profile
    path : str or path-like
    comment : str, optional
        Extra comment lines (each prefixed with ``#``).

    Returns
    -------
    pathlib.Path
        The path written.
    """
    if not isinstance(profile, Profile):
        raise ValueError(f"profile must be a Profile, got "
                         f"{type(profile).__name__}")
    path = Path(path)
    head = ["# railcorr roughness profile: x along the rail in m, roughness "
            "in um (positive = rail surface higher)"]
    if comment:
        head += [f"# {line}" for line in str(comment).splitlines()]
    with atomic_output(path) as tmp:
        with open(tmp, "w", encoding="utf-8", newline="") as fh:
            fh.write("\n".join(head) + "\n")
            fh.write(",".join(_CSV_COLUMNS) + "\n")
            np.savetxt(fh, np.column_stack([profile.x, profile.r * 1e6]),
                       fmt="%.17g", delimiter=",")
    return path

"""Receptance and mobility of the rail (paper Sect. 4, Fig. 3).

Direct and transfer receptances and the direct mobility of the FE model
(:func:`railcorr.track.model.build`), at the centre sleeper, the midspan
next to it or any model coordinate.  Signs and time dependence as in
:mod:`railcorr.track.model`: displacement and force positive downward,
``exp(i omega t)``, mobility = ``i omega`` x receptance.
"""

from __future__ import annotations

import numpy as np

from railcorr._banded import check_freqs
from railcorr.params import Track
from railcorr.track.model import Position, build


def receptance(track: Track, freqs_hz, position: Position = "sleeper"
               ) -> np.ndarray:
    """Direct vertical receptance of the rail at a position.

    Parameters
    ----------
    track : railcorr.params.Track
        Track parameters (the FE model is built and cached).
    freqs_hz : array_like, Hz
        Frequencies, non-empty, finite and > 0.
    position : {"sleeper", "midspan"} or float, m
        The centre sleeper, the midspan next to it, or a model coordinate
        ``x`` in ``[0, L]``.

    Returns
    -------
    numpy.ndarray, complex, shape (n_freq,), m/N
        Displacement over force, both positive downward, ``exp(i omega t)``.

    References
    ----------
    Paper Sect. 4 and Fig. 3 (the paper plots the mobility above a sleeper).
    """
    model = build(track)
    x = model.position_x(position)
    return model.frf(freqs_hz, [x], [x])[:, 0, 0]


def mobility(track: Track, freqs_hz, position: Position = "sleeper"
             ) -> np.ndarray:
    """Direct vertical mobility ``i omega alpha`` of the rail.

    Parameters and position keywords as :func:`receptance`.

    Returns
    -------
    numpy.ndarray, complex, shape (n_freq,), m/(N s)

    References
    ----------
    Paper Fig. 3 (measured and calculated mobility above a sleeper).
    """
    f = check_freqs(freqs_hz)
    return 2j * np.pi * f * receptance(track, f, position)


def transfer_receptance(track: Track, freqs_hz, x_response: Position,
                        x_force: Position) -> np.ndarray:
    """Transfer receptance: rail displacement at one point, force at another.

    Parameters
    ----------
    track : railcorr.params.Track
    freqs_hz : array_like, Hz
    x_response, x_force : {"sleeper", "midspan"} or float, m
        Response and force positions (as in :func:`receptance`).

    Returns
    -------
    numpy.ndarray, complex, shape (n_freq,), m/N
    """
    model = build(track)
    return model.frf(freqs_hz, [model.position_x(x_response)],
                     [model.position_x(x_force)])[:, 0, 0]

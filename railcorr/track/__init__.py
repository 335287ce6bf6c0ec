"""Finite-element model of the discretely supported track (paper Sect. 4)."""

from railcorr.track.elements import element_matrices, shape_functions
from railcorr.track.model import (
    Position, RESONANCE_WINDOWS, Resonances, TrackModel, build,
    pinned_pinned_frequency, resonances,
)
from railcorr.track.response import mobility, receptance, transfer_receptance
from railcorr.track.eigenmodes import Modes, modes
from railcorr.track.tables import (
    convergence_table, paper_comparison, replace_parameter,
    resonance_sensitivity, resonance_table,
)

__all__ = [
    "TrackModel", "Resonances", "Modes", "RESONANCE_WINDOWS",
    "build", "receptance", "mobility", "transfer_receptance",
    "resonances", "modes", "pinned_pinned_frequency",
    "shape_functions", "element_matrices", "replace_parameter",
    "resonance_table", "convergence_table", "resonance_sensitivity",
    "paper_comparison", "Position",
]

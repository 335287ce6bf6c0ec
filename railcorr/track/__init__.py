"""Finite-element model of the discretely supported track (paper Sect. 4)."""

from railcorr.track.elements import element_matrices, shape_functions
from railcorr.track.model import (
    Position, RESONANCE_WINDOWS, Resonances, TrackModel, build,
    convergence_table, paper_comparison, pinned_pinned_frequency,
    replace_parameter, resonance_sensitivity, resonance_table, resonances,
)
from railcorr.track.response import mobility, receptance, transfer_receptance
from railcorr.track.eigenmodes import Modes, modes

__all__ = [
    "TrackModel", "Resonances", "Modes", "RESONANCE_WINDOWS",
    "build", "receptance", "mobility", "transfer_receptance",
    "resonances", "modes", "pinned_pinned_frequency",
    "shape_functions", "element_matrices", "replace_parameter",
    "resonance_table", "convergence_table", "resonance_sensitivity",
    "paper_comparison", "Position",
]

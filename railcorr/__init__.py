"""railcorr: prediction of short-pitch rail roughness growth on tangent track.

A Python reproduction and extension of "Numerical prediction of rail roughness
growth on tangent railway tracks" (the Silent Track case study of the
Amersfoort-Baarn line).  The model, its conventions, the reference tables and
the validation are described in ``docs/`` (``docs/model.md`` first).

Modules, one per part of the model (``docs/model.md`` section in brackets):

- :mod:`railcorr.params` -- the physical inputs as validated frozen
  dataclasses, and the paper's presets (Table 1)
- :mod:`railcorr.track` -- FE model of the discretely supported track:
  receptance, modes, characteristic frequencies (1)
- :mod:`railcorr.tuning` -- fitting the pad and ballast parameters to a
  measured track mobility (1)
- :mod:`railcorr.roughness` -- 1/3-octave spectra, profile synthesis and
  analysis, the contact-patch filter (3, 4)
- :mod:`railcorr.contact` -- 3D Hertz, Kalker's creep coefficient,
  Shen-Hedrick-Elkins saturation (3)
- :mod:`railcorr.passage` -- one driven wheelset passage in the time domain
  (2, 3, 5)
- :mod:`railcorr.wear` -- frictional-power wear of one passage, Eqs. 6-8 (5)
- :mod:`railcorr.growth` -- roughness growth over many passages, the
  paper's scheme, and the cached tables of its results (6)
- :mod:`railcorr.sweep` -- parameter sweeps through the growth pipeline, as
  one tidy table (8)
- :mod:`railcorr.remedies` -- the paper's remedies as variants of a track, a
  traffic or a rail (8)
- :mod:`railcorr.linear` -- linear frequency-domain growth-rate model, a
  cross-check of the time domain and a fast explorer
- :mod:`railcorr.dashboard` -- the what-if dashboard's settings and
  predictions (plain functions on top of :mod:`railcorr.linear`)
- :mod:`railcorr.reproduce` -- headless reproduction,
  ``python -m railcorr reproduce`` (:mod:`railcorr.__main__`)
- :mod:`railcorr.bench` -- benchmark of one passage,
  ``python -m railcorr.bench``
- :mod:`railcorr.data` -- locating the data files; the paper's targets
- :mod:`railcorr.plotting`, :mod:`railcorr.widgets` -- figures and widgets
  (the only modules that import matplotlib / ipywidgets; they draw and bind)

``import railcorr`` is light: it imports numpy and the parameters only.
"""

from railcorr import params
from railcorr.data import paper_targets, quick_mode

__version__ = "0.1.0"

__all__ = ["params", "paper_targets", "quick_mode", "__version__"]

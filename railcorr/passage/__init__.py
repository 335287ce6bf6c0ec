"""One driven wheelset passage in the time domain (paper Sects. 4 and 6).

Being split into files by job; for now everything is in ``kernel.py``.
"""

from railcorr.passage.kernel import (DT_MAX, DT_SHORTEST_WAVELENGTH,
                                     DT_STEPS_PER_WAVELENGTH, PAPER_CASES,
                                     Case, Numerics, PassageResult,
                                     complex_modes, contact_period,
                                     element_flexibility, evaluation_window,
                                     max_time_step, profiles, run_cases,
                                     simulate, startup_transient,
                                     wear_spectrum)

__all__ = ["Numerics", "PassageResult", "simulate", "wear_spectrum",
           "startup_transient", "max_time_step", "DT_MAX",
           "DT_STEPS_PER_WAVELENGTH", "DT_SHORTEST_WAVELENGTH",
           "evaluation_window", "contact_period", "element_flexibility",
           "Case", "PAPER_CASES", "profiles", "run_cases"]

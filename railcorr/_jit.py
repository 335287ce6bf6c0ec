"""numba's decorators for the compiled passage loop and its callees (private).

``njit``: IEEE arithmetic, stated (``fastmath=False``), for every function
the time loop calls (the passage's contact solves, the creep law and the
transient step of :mod:`railcorr.contact`); ``njit_loop``: fast-math, for the time loop alone;
``inline``: compiled into its caller (the loop's mode pass);
``njit_inline``: IEEE arithmetic, compiled into each caller (the transient
contact's passes, called from IEEE functions only).  Why only the loop is
fast-math, and why its callees state the flag, is in
:mod:`railcorr.passage.kernel`.  Without numba the four return the
function as it is, and the passage runs interpreted.
"""

from __future__ import annotations

try:  # the compiled kernel; without numba the fast solver runs interpreted
    import numba
    # IEEE arithmetic, stated (fastmath=False): a function whose flag is
    # not set and that is compiled while the loop is inherits its fast-math
    njit = numba.njit(cache=True, fastmath=False)
    # the time loop alone, and its mode pass compiled into it (no copy)
    njit_loop = numba.njit(cache=True, fastmath=True)
    inline = numba.njit(cache=True, inline="always")
    # IEEE arithmetic, compiled into each caller (no call, no reference
    # counts of its array arguments): for the transient contact's passes,
    # called from IEEE functions only
    njit_inline = numba.njit(cache=True, fastmath=False, inline="always")
except ImportError:  # pragma: no cover
    numba = None

    def njit(f):
        return f

    njit_loop = inline = njit_inline = njit

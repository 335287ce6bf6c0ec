"""Wheel-rail contact: 3D Hertz, Kalker's creep coefficient, saturation.

The contact model of docs/model.md sections 3 and 9, by job:

- :mod:`railcorr.contact.normal_contact` -- the rest, until it is split.
- :mod:`railcorr.contact.hertz_table` -- Hertz tabulated in the curvature.
- :mod:`railcorr.contact.kalker` -- Kalker's creep coefficient C11.
- :mod:`railcorr.contact.creep` -- the saturated creep force and its
  compiled twin.
"""

from railcorr.contact.creep import (
    creep_force, creep_force_and_derivative, creep_force_derivative,
    creep_force_kernel, creep_force_kernel_dn, creepage_from_force, saturate)
from railcorr.contact.hertz_table import HertzTable
from railcorr.contact.kalker import (C11_A_GT_B, C11_A_LE_B, C11_POISSON,
                                     C11_RATIO, kalker_c11)
from railcorr.contact.normal_contact import (
    HertzCoefficients, HertzResult, curvature_sum_across,
    curvature_sum_along, effective_modulus, floor_curvature,
    force_from_approach, hertz, hertz_coefficients, hertz_constant,
    hertz_curvatures, hertz_stiffness, shear_modulus)

__all__ = [
    "HertzCoefficients", "HertzResult", "HertzTable",
    "effective_modulus", "shear_modulus",
    "curvature_sum_along", "curvature_sum_across", "floor_curvature",
    "hertz_coefficients", "hertz_curvatures", "hertz", "hertz_constant",
    "force_from_approach", "hertz_stiffness",
    "kalker_c11", "saturate", "creep_force", "creep_force_derivative",
    "creep_force_and_derivative", "creepage_from_force",
    "creep_force_kernel", "creep_force_kernel_dn",
    "C11_POISSON", "C11_RATIO", "C11_A_LE_B", "C11_A_GT_B",
]

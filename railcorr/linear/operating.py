"""The operating point: the passage's start state and the contact's slopes.

The static, steady-creep state about which :mod:`railcorr.linear.transfer`
linearises (``N0 = P0``, ``F0 = T/R``, ``gamma0``, the patch ``a0, b0``,
``delta0``, ``k_H``) and the partial derivatives of the creep force and of
the Hertz coefficients there (the "Operating point" and creep-law
paragraphs of that module's docstring).

References
----------
The paper, Sect. 4 (the contact); docs/model.md Sect. 3;
:mod:`railcorr.contact` for the laws differentiated.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

from railcorr import checks
from railcorr import contact as hz
from railcorr.params import CONTACT, Contact, Wheelset

__all__ = ["OperatingPoint", "operating_point"]


@dataclass(frozen=True)
class OperatingPoint:
    """The static, steady-creep state and the derivatives about it.

    Attributes
    ----------
    normal_force, creep_force : float, N
        ``N0`` (static wheel load) and ``F0`` (traction per wheel).
    creepage : float, -
        ``gamma0``, from :func:`railcorr.contact.creepage_from_force`.
    a, b : float, m
        Patch semi-axes along and across the rail.
    c11 : float, -
    approach : float, m
        ``delta0 = (N0/C_H)^(2/3)``.
    hertz_stiffness : float, N/m
        ``k_H = 1.5 C_H delta0^(1/2)``.
    dF_dgamma, dF_dN, dF_dkappa : float, N, -, N m
        Partial derivatives of the creep force (at fixed N and curvature;
        fixed creepage and curvature; fixed creepage and N).
    dlnb_dkappa, dlna_dkappa, dlnch_dkappa : float, m
        ``d ln(beta)/d kappa``, ``d ln(alpha)/d kappa``,
        ``d ln(C_H)/d kappa`` at the nominal curvature ``1/R``.
    traction_ratio : float, -
        ``F0 / (mu N0)``.
    """

    normal_force: float
    creep_force: float
    creepage: float
    a: float
    b: float
    c11: float
    approach: float
    hertz_stiffness: float
    dF_dgamma: float
    dF_dN: float
    dF_dkappa: float
    dlnb_dkappa: float
    dlna_dkappa: float
    dlnch_dkappa: float
    traction_ratio: float


@functools.lru_cache(maxsize=256)
def operating_point(wheelset: Wheelset, contact: Contact = CONTACT,
                    traction_force: float | None = None) -> OperatingPoint:
    """The passage's start state and the contact derivatives about it.

    Parameters
    ----------
    wheelset : railcorr.params.Wheelset
    contact : railcorr.params.Contact
    traction_force : float, N, optional
        Traction per wheel; default ``wheelset.traction_per_wheel``.

    Returns
    -------
    OperatingPoint
    """
    n0 = wheelset.static_load
    mu = contact.friction
    f0 = float(checks.number(
        "traction_force (below the friction limit mu N)",
        wheelset.traction_per_wheel if traction_force is None
        else traction_force, 0.0, mu * n0, hi_open=True, unit="N"))
    k0 = 1.0 / wheelset.wheel_radius
    ky = hz.curvature_sum_across(contact)
    co = hz.hertz_coefficients(k0, ky, contact)
    a0 = float(co.alpha) * n0 ** (1 / 3)
    b0 = float(co.beta) * n0 ** (1 / 3)
    c11 = float(co.c11)
    ch = float(co.hertz_constant)
    delta0 = (n0 / ch) ** (2 / 3)
    k_h = 1.5 * ch * math.sqrt(delta0)
    if f0 > 0:
        gamma0 = float(hz.creepage_from_force(f0, n0, a0, b0, contact,
                                              c11=c11))
    else:
        gamma0 = 0.0
    _, f_gam = hz.creep_force_and_derivative(gamma0, n0, a0, b0, contact,
                                             c11=c11)
    f_gam = float(f_gam)
    kc = hz.shear_modulus(contact) * a0 * b0 * c11
    beta = kc * gamma0 / (mu * n0)
    f_n = (2.0 / 3.0) * f_gam * gamma0 / n0 + mu * (beta**2 / 3
                                                    - 2 * beta**3 / 27)
    # curvature derivatives of the Hertz coefficients (central, relative)
    eps = 1e-4
    cp = hz.hertz_coefficients(k0 * (1 + eps), ky, contact)
    cm = hz.hertz_coefficients(k0 * (1 - eps), ky, contact)

    def dln(attr):
        return float((math.log(getattr(cp, attr)) - math.log(getattr(cm, attr)))
                     / (2 * eps * k0))

    dlna, dlnb, dlnc = dln("alpha"), dln("beta"), dln("c11")
    dlnch = -1.5 * dln("gamma")
    f_k = f_gam * gamma0 * (dlna + dlnb + dlnc)
    return OperatingPoint(
        normal_force=n0, creep_force=f0, creepage=gamma0, a=a0, b=b0,
        c11=c11, approach=delta0, hertz_stiffness=k_h, dF_dgamma=f_gam,
        dF_dN=float(f_n), dF_dkappa=float(f_k), dlnb_dkappa=dlnb,
        dlna_dkappa=dlna, dlnch_dkappa=dlnch,
        traction_ratio=f0 / (mu * n0))

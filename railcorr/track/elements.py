"""The rail element: Timoshenko beam shape functions and element matrices.

The rail of :mod:`railcorr.track.model` is a chain of these elements (paper
Sect. 4, Fig. 2), undamped unless ``rail.loss_factor`` adds damping there.

The rail element is the two-node, four-DOF Timoshenko element with
*interdependent interpolation* (IIE): cubic ``w`` and quadratic ``psi``
shape functions that solve the static homogeneous Timoshenko equations
exactly, so the element is free of shear locking and its stiffness matrix
is the classical one of Przemieniecki, with the shear parameter
``Phi = 12 EI / (kGA Le^2)``.  The consistent mass matrix combines
translational (``rho A``) and rotary (``rho I``) inertia with the same
shape functions (both integrated exactly by 4-point Gauss quadrature).

References
----------
.. [1] J.S. Przemieniecki, *Theory of Matrix Structural Analysis*,
   McGraw-Hill, 1968, Ch. 5 (beam stiffness with shear deformation).
.. [2] Z. Friedman and J.B. Kosmatka, "An improved two-node Timoshenko beam
   finite element", *Computers & Structures* 47 (1993) 473-481
   (interdependent interpolation shape functions, consistent mass).
"""

from __future__ import annotations

import numpy as np

from railcorr.params import Rail

# Gauss-Legendre points and weights on [0, 1]: exact to degree 7, enough for
# every product of the cubic/quadratic shape functions.
_GX, _GW = np.polynomial.legendre.leggauss(4)
_GX = 0.5 * (_GX + 1.0)
_GW = 0.5 * _GW


def shape_functions(xi, length: float, phi: float):
    """Interdependent-interpolation Timoshenko shape functions.

    Element DOFs are ``(w1, psi1, w2, psi2)``.  ``w`` is cubic and ``psi``
    quadratic; with ``phi = 0`` they reduce to the Hermite cubics and their
    derivative (Euler-Bernoulli).  The shear strain ``dw/dx - psi`` is
    constant along the element.

    Parameters
    ----------
    xi : array_like, -
        Local coordinate ``(x - x1) / length`` in [0, 1].
    length : float or array_like, m
        Element length ``Le`` (an array: one per ``xi``).
    phi : float or array_like, -
        Shear parameter ``12 EI / (kGA Le^2)`` (likewise).

    Returns
    -------
    Nw, Npsi, dNw, dNpsi : numpy.ndarray
        Shape ``xi.shape + (4,)``: values of the shape functions of ``w``
        (-, m for the rotation DOFs) and ``psi`` (1/m, -), and their
        derivatives with respect to ``x``.

    References
    ----------
    Friedman & Kosmatka (1993), Eqs. (19)-(20); see the module references.
    """
    s = np.asarray(xi, dtype=float)[..., None]
    L = np.asarray(length, dtype=float)[..., None] if np.ndim(length) \
        else length
    phi = np.asarray(phi, dtype=float)[..., None] if np.ndim(phi) else phi
    d = 1.0 + phi
    one = np.ones_like(s)
    nw = np.concatenate([
        2 * s**3 - 3 * s**2 - phi * s + 1 + phi,
        L * (s**3 - (2 + phi / 2) * s**2 + (1 + phi / 2) * s),
        -2 * s**3 + 3 * s**2 + phi * s,
        L * (s**3 - (1 - phi / 2) * s**2 - (phi / 2) * s)], axis=-1) / d
    dnw = np.concatenate([
        6 * s**2 - 6 * s - phi * one,
        L * (3 * s**2 - (4 + phi) * s + (1 + phi / 2) * one),
        -6 * s**2 + 6 * s + phi * one,
        L * (3 * s**2 - (2 - phi) * s - (phi / 2) * one)], axis=-1) / (d * L)
    npsi = np.concatenate([
        6 * (s**2 - s) / L,
        3 * s**2 - (4 + phi) * s + (1 + phi) * one,
        -6 * (s**2 - s) / L,
        3 * s**2 - (2 - phi) * s], axis=-1) / d
    dnpsi = np.concatenate([
        6 * (2 * s - 1) / L,
        6 * s - (4 + phi) * one,
        -6 * (2 * s - 1) / L,
        6 * s - (2 - phi) * one], axis=-1) / (d * L)
    return nw, npsi, dnw, dnpsi


def _shear_parameter(rail: Rail, length: float) -> float:
    return 12.0 * rail.bending_stiffness / (rail.shear_stiffness * length**2)


def element_matrices(rail: Rail, length: float):
    """Stiffness and consistent mass matrices of one rail element.

    .. math::

        K_e = \\int_0^{L_e} \\left[ EI\\, N_\\psi'^T N_\\psi'
              + kGA\\, (N_w' - N_\\psi)^T (N_w' - N_\\psi) \\right] dx ,
        \\qquad
        M_e = \\int_0^{L_e} \\left[ \\rho A\\, N_w^T N_w
              + \\rho I\\, N_\\psi^T N_\\psi \\right] dx

    integrated exactly (4-point Gauss).  ``K_e`` equals Przemieniecki's
    closed form ``EI / ((1 + Phi) Le^3) [[12, 6Le, -12, 6Le], [6Le,
    (4 + Phi) Le^2, -6Le, (2 - Phi) Le^2], ...]``.

    Parameters
    ----------
    rail : railcorr.params.Rail
        Section properties (EI, kGA, rho A, rho I).
    length : float, m
        Element length ``Le``.

    Returns
    -------
    K, M : numpy.ndarray, shape (4, 4)
        Units N/m, N, N m (by DOF pair) and kg, kg m, kg m^2.

    References
    ----------
    Przemieniecki (1968) Ch. 5; Friedman & Kosmatka (1993).
    """
    phi = _shear_parameter(rail, length)
    nw, npsi, dnw, dnpsi = shape_functions(_GX, length, phi)
    w = _GW * length
    gam = dnw - npsi
    K = (rail.bending_stiffness * np.einsum("g,gi,gj->ij", w, dnpsi, dnpsi)
         + rail.shear_stiffness * np.einsum("g,gi,gj->ij", w, gam, gam))
    M = (rail.mass_per_length * np.einsum("g,gi,gj->ij", w, nw, nw)
         + rail.rotary_inertia * np.einsum("g,gi,gj->ij", w, npsi, npsi))
    return 0.5 * (K + K.T), 0.5 * (M + M.T)

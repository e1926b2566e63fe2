"""Rolling-contact constraints of the stance and swing feet (Eqs. 13–14, 19) from any foot.

A foot's support function h(γ) gives the rolling ankle (DESIGN §3): y_A = h(γ),
dx_A/dγ = h(γ), so x_A = x_ref + X(γ) with X(γ) = ∫₀^γ h. The stance foot has γ₁ = θ,
the swing foot γ₂ = −ψ. The constraints are

    c_SSP = [x_A1 − x₁ − X(θ),  y_A1 − h(θ)]                                   (Eq. 13)
    c_DSP = c_SSP ++ [x_A1 + L1 sin θ + L2 sin ψ − x₂ − X(−ψ),
                      y_A1 + L1 cos θ − L2 cos ψ − h(−ψ)]                      (Eq. 19)

with x₁, x₂ the feet's rolling references. Π = (∂c/∂q)ᵀ (Eq. 4, 14) and Π̇ᵀq̇ (the
velocity products of c̈) are written out here. The kernels evaluate h, h′, h″ and X from the
foot's :class:`~footdesign.SupportTable` arrays with the table's own exact formulas, so any
``FootProfile`` (circle, ellipse, fitted, point) runs through the same code.
"""

from __future__ import annotations

import math
import weakref
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dynamics.errors import DynamicsError
from dynamics.model.jit import njit
from dynamics.model.state import as_state

FloatArray = NDArray[np.float64]

KINK_SLOPE_JUMP = 1e-10
"""A node is a kink when ρ′ jumps there by more than this times max ρ (per radian): smaller
jumps (the rounding of a table resampled from a coarser piecewise-linear ρ, ~1e-13 m/rad)
change h″ by less than rounding over a step."""


_PACKED: weakref.WeakKeyDictionary[Any, tuple[FloatArray, FloatArray]] = (
    weakref.WeakKeyDictionary())
"""The packed arrays of each support table seen (the tables are frozen, compared by identity):
every gait-map step and every evaluation of the section's constraints packs its foot, 0.07 ms
each (a plain step is ≈ 3 ms; the constraints' Jacobian, 32 packings, 2.5 ms)."""


def foot_arrays(foot: Any) -> tuple[FloatArray, FloatArray]:
    """Pack a ``FootProfile``'s support table for the kernels (once per table: read only).

    Parameters
    ----------
    foot : footdesign.FootProfile
        Anything with a ``table`` holding uniform ``gamma_rad`` and ``rho_m``, ``h_m``,
        ``dh_m``, ``ankle_x_m`` arrays (ARCHITECTURE.md, "The support table").

    Returns
    -------
    head : (4,) ndarray
        First node angle (rad), node spacing (rad), number of cells, h′ at the first node.
    coef : (6, N + 1) ndarray
        Rows ρ (m), ρ slope (m/rad, 0 past the end), A = h − ρ, B = h′ − slope, ∫h (m), and
        1 where the slope of ρ jumps at the node by more than ``KINK_SLOPE_JUMP`` · max ρ per
        radian (a kink of the equations of motion, :mod:`dynamics.simulation.kinks`), else 0.
    """
    try:
        tab = foot.table
    except AttributeError as e:
        raise DynamicsError(f"foot has no usable support table ({e})") from e
    try:
        return _PACKED[tab]
    except (KeyError, TypeError):
        packed = _packed(tab)
    try:
        _PACKED[tab] = packed
    except TypeError:  # not weakly referenceable: packed at every call
        pass
    return packed


def _packed(tab: Any) -> tuple[FloatArray, FloatArray]:
    """:func:`foot_arrays` of one support table, computed."""
    try:
        g = np.asarray(tab.gamma_rad, dtype=float)
        rho = np.asarray(tab.rho_m, dtype=float)
        h, dh = np.asarray(tab.h_m, dtype=float), np.asarray(tab.dh_m, dtype=float)
        ax = np.asarray(tab.ankle_x_m, dtype=float)
    except AttributeError as e:
        raise DynamicsError(f"foot has no usable support table ({e})") from e
    if g.ndim != 1 or g.size < 2 or not all(a.shape == g.shape for a in (rho, h, dh, ax)):
        raise DynamicsError("foot support table arrays must be 1-D of one length ≥ 2")
    d = float(g[1] - g[0])
    coef = np.empty((6, g.size))
    coef[0], coef[2], coef[4] = rho, h - rho, ax
    np.subtract(rho[1:], rho[:-1], out=coef[1, :-1])
    coef[1, :-1] /= d
    coef[1, -1] = 0.0  # past the end: ρ held constant
    np.subtract(dh, coef[1], out=coef[3])
    before = np.concatenate([[0.0], coef[1, :-1]])  # slope of ρ left of each node (0 outside)
    jump = np.abs(coef[1] - before)
    coef[5] = jump > KINK_SLOPE_JUMP * max(float(np.max(np.abs(rho))), 1e-300)
    return np.array([g[0], d, g.size - 1, dh[0]]), coef


@njit(cache=True, error_model="numpy")
def support4(fh: FloatArray, fc: FloatArray, gamma: float) -> tuple[float, float, float, float]:
    """h, h′, h″ and X = ∫₀^γ h at foot angle γ (m, m/rad, m/rad², m) from the table."""
    t = (gamma - fh[0]) / fh[1]
    if t < 0.0:
        k, s, m, bk = 0, gamma - fh[0], 0.0, fh[3]
    else:
        k = min(int(t), int(fh[2]))
        s = gamma - (fh[0] + k * fh[1])
        m, bk = fc[1, k], fc[3, k]
    ak, rk = fc[2, k], fc[0, k]
    c, sn = math.cos(s), math.sin(s)
    h2 = -ak * c - bk * sn
    xint = fc[4, k] + rk * s + 0.5 * m * s * s + ak * sn + bk * (1.0 - c)
    return rk + m * s - h2, m - ak * sn + bk * c, h2, xint


@njit(cache=True, error_model="numpy")
def ssp_map(par: FloatArray, fh: FloatArray, fc: FloatArray, ctl: FloatArray, y: FloatArray
            ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Single stance in minimal coordinates p = (θ, L1, ψ, L2) (rigid legs: p = (θ, ψ)).

    Parameters
    ----------
    par : (11,) ndarray
        Body vector.
    fh, fc : ndarray
        Foot table (:func:`foot_arrays`).
    ctl : (3,) ndarray
        [x₁, x₂, fall height] (m): the feet's rolling references, x_A1 = x₁ + X(θ),
        x_A2 = x₂ + X(−ψ) (x₂ used in double stance only).
    y : (9,) ndarray
        Integrator state [θ, L1, ψ, L2, θ̇, L̇1, ψ̇, L̇2, damper energy].

    Returns
    -------
    q, qd : (6,) ndarray
        Full coordinates and rates satisfying c_SSP = 0, ċ_SSP = 0 exactly.
    jac : (6, n) ndarray
        ∂q/∂p (n = 4, or 2 for rigid legs).
    acc0 : (6,) ndarray
        q̈ when p̈ = 0, i.e. −(Π̇ᵀ q̇) resolved on the dependent coordinates.
    """
    h1, dh1, d2h1, xi1 = support4(fh, fc, y[0])
    td = y[4]
    q = np.array([ctl[0] + xi1, h1, y[0], y[1], y[2], y[3]])
    qd = np.array([h1 * td, dh1 * td, td, y[5], y[6], y[7]])
    rigid = par[9] != 0.0
    n = 2 if rigid else 4
    jac = np.zeros((6, n))
    jac[0, 0], jac[1, 0], jac[2, 0] = h1, dh1, 1.0
    if rigid:
        jac[4, 1] = 1.0
        qd[3] = 0.0
        qd[5] = 0.0
    else:
        jac[3, 1], jac[4, 2], jac[5, 3] = 1.0, 1.0, 1.0
    acc0 = np.zeros(6)
    acc0[0], acc0[1] = dh1 * td * td, d2h1 * td * td
    return q, qd, jac, acc0


@njit(cache=True, error_model="numpy")
def _solve_legs(u: tuple[float, float, float, float], v0: float, v1: float
                ) -> tuple[float, float]:
    """Solve [[s1, s2], [c1, −c2]] (L1, L2) = (v0, v1), u = (s1, c1, s2, c2) (Eq. 19 closure)."""
    s1, c1, s2, c2 = u
    det = -(s1 * c2 + s2 * c1)
    return (-c2 * v0 - s2 * v1) / det, (-c1 * v0 + s1 * v1) / det


@njit(cache=True, error_model="numpy")
def dsp_map(par: FloatArray, fh: FloatArray, fc: FloatArray, ctl: FloatArray, y: FloatArray
            ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Double stance in minimal coordinates p = (θ, ψ): both feet roll, L1, L2 follow.

    Given θ and ψ the two rolling ankles A1(θ), A2(−ψ) are known and the hip closes the loop
    A1 + L1 (sin θ, cos θ) = A2 − L2 (sin ψ, −cos ψ): two *linear* equations for L1, L2
    (determinant −sin(θ + ψ), non-zero while the legs are spread). Same returns as
    :func:`ssp_map` with ``jac`` of shape (6, 2).
    """
    th, ps, td, pd = y[0], y[2], y[4], y[6]
    h1, dh1, d2h1, xi1 = support4(fh, fc, th)
    h2, dh2, d2h2, xi2 = support4(fh, fc, -ps)
    s1, c1, s2, c2 = math.sin(th), math.cos(th), math.sin(ps), math.cos(ps)
    u = (s1, c1, s2, c2)
    ax1, ax2 = ctl[0] + xi1, ctl[1] + xi2
    l1, l2 = _solve_legs(u, ax2 - ax1, h2 - h1)
    l1t, l2t = _solve_legs(u, -h1 - c1 * l1, -dh1 + s1 * l1)
    l1p, l2p = _solve_legs(u, -h2 - c2 * l2, -dh2 - s2 * l2)
    l1d, l2d = l1t * td + l1p * pd, l2t * td + l2p * pd
    # Velocity products: U L̈ = D̈₀ − Ü₀ L − 2 U̇ L̇ with p̈ = 0.
    v0 = (dh2 * pd * pd - dh1 * td * td) + s1 * td * td * l1 + s2 * pd * pd * l2 \
        - 2.0 * (c1 * td * l1d + c2 * pd * l2d)
    v1 = (d2h2 * pd * pd - d2h1 * td * td) + c1 * td * td * l1 - c2 * pd * pd * l2 \
        - 2.0 * (-s1 * td * l1d + s2 * pd * l2d)
    b1, b2 = _solve_legs(u, v0, v1)
    q = np.array([ax1, h1, th, l1, ps, l2])
    qd = np.array([h1 * td, dh1 * td, td, l1d, pd, l2d])
    jac = np.zeros((6, 2))
    jac[0, 0], jac[1, 0], jac[2, 0], jac[3, 0], jac[5, 0] = h1, dh1, 1.0, l1t, l2t
    jac[3, 1], jac[4, 1], jac[5, 1] = l1p, 1.0, l2p
    acc0 = np.array([dh1 * td * td, d2h1 * td * td, 0.0, b1, 0.0, b2])
    return q, qd, jac, acc0


@njit(cache=True, error_model="numpy")
def constraint_jacobian_k(fh: FloatArray, fc: FloatArray, q: FloatArray, n: int) -> FloatArray:
    """Π = (∂c/∂q)ᵀ of Eq. 14 (n = 2) or of Eq. 19 appended (n = 4), shape (6, n)."""
    h1, dh1, _, _ = support4(fh, fc, q[2])
    pi = np.zeros((6, n))
    pi[0, 0], pi[2, 0] = 1.0, -h1
    pi[1, 1], pi[2, 1] = 1.0, -dh1
    if n == 4:
        h2, dh2, _, _ = support4(fh, fc, -q[4])
        s1, c1, s2, c2 = math.sin(q[2]), math.cos(q[2]), math.sin(q[4]), math.cos(q[4])
        pi[0, 2], pi[2, 2], pi[3, 2], pi[4, 2], pi[5, 2] = 1.0, q[3] * c1, s1, q[5] * c2 + h2, s2
        pi[1, 3], pi[2, 3], pi[3, 3], pi[4, 3], pi[5, 3] = 1.0, -q[3] * s1, c1, q[5] * s2 + dh2, -c2
    return pi


@njit(cache=True, error_model="numpy")
def position_residual_k(fh: FloatArray, fc: FloatArray, x: FloatArray, refs: FloatArray,
                        contacts: int) -> float:
    """Largest |c| of Eq. 13 (contacts = 1) or Eqs. 13 and 19 (contacts = 2) at a 12-vector (m)."""
    h1, _, _, xi1 = support4(fh, fc, x[2])
    worst = max(abs(x[0] - refs[0] - xi1), abs(x[1] - h1))
    if contacts == 2:
        h2, _, _, xi2 = support4(fh, fc, -x[4])
        c3 = x[0] + x[3] * math.sin(x[2]) + x[5] * math.sin(x[4]) - refs[1] - xi2
        c4 = x[1] + x[3] * math.cos(x[2]) - x[5] * math.cos(x[4]) - h2
        worst = max(worst, abs(c3), abs(c4))
    return worst


def residual_k(fh: FloatArray, fc: FloatArray, x: FloatArray, refs: tuple[float, float],
               contacts: int) -> tuple[FloatArray, FloatArray]:
    """Return c and ċ = Πᵀq̇ (Eqs. 13, 19) at a 12-vector from a packed foot table (m, m/s).

    ``refs`` are the feet's rolling references (x₁, x₂) (m).
    """
    x1, x2 = refs
    h1, _, _, xi1 = support4(fh, fc, x[2])
    c = [x[0] - x1 - xi1, x[1] - h1]
    if contacts == 2:
        h2, _, _, xi2 = support4(fh, fc, -x[4])
        c += [x[0] + x[3] * math.sin(x[2]) + x[5] * math.sin(x[4]) - x2 - xi2,
              x[1] + x[3] * math.cos(x[2]) - x[5] * math.cos(x[4]) - h2]
    pi = constraint_jacobian_k(fh, fc, np.ascontiguousarray(x[:6]), 2 * contacts)
    return np.array(c), pi.T @ x[6:]


def constraint_residual(foot: Any, state: ArrayLike, x_refs_m: tuple[float, float],
                        contacts: int = 1) -> tuple[FloatArray, FloatArray]:
    """Position and velocity residuals c, ċ = Πᵀq̇ of Eqs. 13, 19 at a 12-vector state.

    Parameters
    ----------
    foot : FootProfile
    state : (12,) array_like
    x_refs_m : (float, float)
        Rolling references x₁, x₂ of the stance and swing foot (m): x_A = x_ref + ∫₀^γ h.
    contacts : int
        1 for single stance (Eq. 13), 2 for double stance (Eq. 19 appended).

    Returns
    -------
    c : (2 * contacts,) ndarray (m)
    cdot : (2 * contacts,) ndarray (m/s)
    """
    fh, fc = foot_arrays(foot)
    return residual_k(fh, fc, as_state(state), (float(x_refs_m[0]), float(x_refs_m[1])),
                      contacts)


def constraint_bias(foot: Any, state: ArrayLike, contacts: int = 1) -> FloatArray:
    """Π̇ᵀ q̇: the velocity-product part of c̈ = Πᵀ q̈ + Π̇ᵀ q̇ (Eqs. 13–14, 19 differentiated).

    Parameters
    ----------
    foot : FootProfile
    state : (12,) array_like
    contacts : int
        1 (single stance) or 2 (double stance).

    Returns
    -------
    (2 * contacts,) ndarray
        m/s², with h, h′, h″ of the stance foot at θ and of the swing foot at −ψ.
    """
    x = as_state(state)
    fh, fc = foot_arrays(foot)
    _, dh1, d2h1, _ = support4(fh, fc, x[2])
    td, l1d, pd, l2d = x[8], x[9], x[10], x[11]
    out = [-dh1 * td * td, -d2h1 * td * td]
    if contacts == 2:
        _, dh2, d2h2, _ = support4(fh, fc, -x[4])
        s1, c1, s2, c2 = math.sin(x[2]), math.cos(x[2]), math.sin(x[4]), math.cos(x[4])
        l1, l2 = x[3], x[5]
        out += [2 * l1d * c1 * td - l1 * s1 * td * td + 2 * l2d * c2 * pd - l2 * s2 * pd * pd
                - dh2 * pd * pd,
                -2 * l1d * s1 * td - l1 * c1 * td * td + 2 * l2d * s2 * pd + l2 * c2 * pd * pd
                - d2h2 * pd * pd]
    return np.array(out)


def constraint_jacobian(foot: Any, q: ArrayLike, contacts: int = 1) -> FloatArray:
    """Π(q) of Eq. 14 (one contact, (6, 2)) or of Eq. 19 (two contacts, (6, 4))."""
    fh, fc = foot_arrays(foot)
    qq = np.asarray(q, dtype=float)
    if qq.shape != (6,):
        raise DynamicsError("q must be a 6-vector")
    return constraint_jacobian_k(fh, fc, qq, 2 * contacts)

"""Equations of motion M(q) q̈ + C(q, q̇) q̇ + K(q) + G(q) − f = 0 in closed form (Eq. 2).

q = [x_A1, y_A1, θ, L1, ψ, L2] (Eq. 1). The body is three point masses plus two leg inertias:

    hip  H  = A1 + L1 (sin θ, cos θ)
    leg 1 P1 = A1 + a (sin θ, cos θ)            (a: leg mass above its ankle, Table I's l)
    leg 2 P2 = H + (L2 − a) (sin ψ, −cos ψ)     (its ankle is A2 = H + L2 (sin ψ, −cos ψ))

so with the point Jacobians J_i = ∂P_i/∂q and their velocity products J̇_i q̇,

    M = Σ m_i J_iᵀ J_i + I (e_θ e_θᵀ + e_ψ e_ψᵀ),   C q̇ = Σ m_i J_iᵀ J̇_i q̇ + b (0,0,0,L̇1,0,L̇2),
    K = k (0, 0, 0, L1 − L_nat, 0, L2 − L_nat),     G = −Σ m_i J_iᵀ g.

Everything below is written out entry by entry (compiled with numba, callable from Python);
``tests/dynamics/test_dyn_equations.py`` checks it against a numerical Lagrangian.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dynamics.model.jit import njit
from dynamics.model.models import Walker, body_vector
from dynamics.model.state import as_state

FloatArray = NDArray[np.float64]


@njit(cache=True, error_model="numpy")
def point_jacobians(par: FloatArray, q: FloatArray) -> FloatArray:
    """Jacobians of the hip, leg-1 and leg-2 masses with respect to q.

    Parameters
    ----------
    par : (11,) ndarray
        Body vector (:func:`dynamics.model.models.body_vector`).
    q : (6,) ndarray
        Generalised coordinates (m, rad).

    Returns
    -------
    (3, 2, 6) ndarray
        ∂(x, y)/∂q of H, P1, P2 (m/m, m/rad).
    """
    a = par[2]
    s1, c1 = math.sin(q[2]), math.cos(q[2])
    s2, c2 = math.sin(q[4]), math.cos(q[4])
    jac = np.zeros((3, 2, 6))
    for i in range(3):
        jac[i, 0, 0] = 1.0
        jac[i, 1, 1] = 1.0
    jac[0, 0, 2], jac[0, 0, 3] = q[3] * c1, s1
    jac[0, 1, 2], jac[0, 1, 3] = -q[3] * s1, c1
    jac[1, 0, 2], jac[1, 1, 2] = a * c1, -a * s1
    r2 = q[5] - a
    jac[2, 0, 2], jac[2, 0, 3], jac[2, 0, 4], jac[2, 0, 5] = q[3] * c1, s1, r2 * c2, s2
    jac[2, 1, 2], jac[2, 1, 3], jac[2, 1, 4], jac[2, 1, 5] = -q[3] * s1, c1, r2 * s2, -c2
    return jac


@njit(cache=True, error_model="numpy")
def point_velocity_products(par: FloatArray, q: FloatArray, qd: FloatArray) -> FloatArray:
    """J̇_i q̇ of the hip, leg-1 and leg-2 masses: their accelerations when q̈ = 0, (3, 2) m/s²."""
    a = par[2]
    s1, c1 = math.sin(q[2]), math.cos(q[2])
    s2, c2 = math.sin(q[4]), math.cos(q[4])
    td, l1d, pd, l2d = qd[2], qd[3], qd[4], qd[5]
    out = np.empty((3, 2))
    out[0, 0] = 2.0 * l1d * td * c1 - q[3] * td * td * s1
    out[0, 1] = -2.0 * l1d * td * s1 - q[3] * td * td * c1
    out[1, 0] = -a * td * td * s1
    out[1, 1] = -a * td * td * c1
    r2 = q[5] - a
    out[2, 0] = out[0, 0] + 2.0 * l2d * pd * c2 - r2 * pd * pd * s2
    out[2, 1] = out[0, 1] + 2.0 * l2d * pd * s2 + r2 * pd * pd * c2
    return out


@njit(cache=True, error_model="numpy")
def _mass_from(par: FloatArray, jac: FloatArray) -> FloatArray:
    """M = Σ m_i J_iᵀ J_i + I (e_θ e_θᵀ + e_ψ e_ψᵀ) from the point Jacobians, (6, 6)."""
    mm = np.zeros((6, 6))
    for i in range(3):
        m = par[0] if i == 0 else par[1]
        for r in range(6):
            ar, br = m * jac[i, 0, r], m * jac[i, 1, r]
            if ar == 0.0 and br == 0.0:
                continue
            for c in range(r, 6):
                mm[r, c] += ar * jac[i, 0, c] + br * jac[i, 1, c]
    for r in range(6):
        for c in range(r):
            mm[r, c] = mm[c, r]
    mm[2, 2] += par[3]
    mm[4, 4] += par[3]
    return mm


@njit(cache=True, error_model="numpy")
def _bias_from(par: FloatArray, q: FloatArray, qd: FloatArray, jac: FloatArray) -> FloatArray:
    """Rows C q̇, K, G (3, 6) from the point Jacobians (see :func:`bias_k`)."""
    acc = point_velocity_products(par, q, qd)
    gx, gy = par[7], par[8]
    out = np.zeros((3, 6))
    for i in range(3):
        m = par[0] if i == 0 else par[1]
        for r in range(6):
            out[0, r] += m * (jac[i, 0, r] * acc[i, 0] + jac[i, 1, r] * acc[i, 1])
            out[2, r] -= m * (jac[i, 0, r] * gx + jac[i, 1, r] * gy)
    out[0, 3] += par[5] * qd[3]
    out[0, 5] += par[5] * qd[5]
    out[1, 3] = par[4] * (q[3] - par[6])
    out[1, 5] = par[4] * (q[5] - par[6])
    return out


@njit(cache=True, error_model="numpy")
def mass_matrix_k(par: FloatArray, q: FloatArray) -> FloatArray:
    """M(q) of Eq. 2, (6, 6) in kg, kg m, kg m² (symmetric positive definite)."""
    return _mass_from(par, point_jacobians(par, q))


@njit(cache=True, error_model="numpy")
def bias_k(par: FloatArray, q: FloatArray, qd: FloatArray) -> FloatArray:
    """B = C q̇ + K + G of Eq. 27, (6,) in N and N m.

    Rows: [C q̇ (centrifugal, Coriolis, damping), K (springs), G (gravity)] stacked as (3, 6).
    """
    return _bias_from(par, q, qd, point_jacobians(par, q))


@njit(cache=True, error_model="numpy")
def mass_and_bias_k(par: FloatArray, q: FloatArray, qd: FloatArray
                    ) -> tuple[FloatArray, FloatArray]:
    """M (6, 6) and B = C q̇ + K + G (6,) together (one set of point Jacobians)."""
    jac = point_jacobians(par, q)
    b = _bias_from(par, q, qd, jac)
    for r in range(6):
        b[0, r] += b[1, r] + b[2, r]
    return _mass_from(par, jac), b[0]


@njit(cache=True, error_model="numpy")
def energy_k(par: FloatArray, q: FloatArray, qd: FloatArray) -> tuple[float, float, float]:
    """Kinetic, gravitational and spring energy (J) at (q, q̇)."""
    mm = mass_matrix_k(par, q)
    t = 0.0
    for r in range(6):
        for c in range(6):
            t += 0.5 * qd[r] * mm[r, c] * qd[c]
    a = par[2]
    s1, c1 = math.sin(q[2]), math.cos(q[2])
    s2, c2 = math.sin(q[4]), math.cos(q[4])
    hx, hy = q[0] + q[3] * s1, q[1] + q[3] * c1
    pts = ((hx, hy, par[0]), (q[0] + a * s1, q[1] + a * c1, par[1]),
           (hx + (q[5] - a) * s2, hy - (q[5] - a) * c2, par[1]))
    v = 0.0
    for px, py, m in pts:
        v -= m * (par[7] * px + par[8] * py)
    spring = 0.0
    if par[9] == 0.0:
        spring = 0.5 * par[4] * ((q[3] - par[6]) ** 2 + (q[5] - par[6]) ** 2)
    return t, v, spring


def equations_of_motion(
    walker: Walker, q: ArrayLike, qdot: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """M, C q̇, K and G of Eq. 2 for a walker at (q, q̇).

    Parameters
    ----------
    walker : CompliantBiped or RigidWalker
    q, qdot : (6,) array_like
        Coordinates (m, rad) and rates (m/s, rad/s) in the order of Eq. 1.

    Returns
    -------
    mass : (6, 6) ndarray
    coriolis_damping : (6,) ndarray
        C(q, q̇) q̇ including the leg dampers (N, N m).
    stiffness : (6,) ndarray
        K(q), the leg springs (N); zero for rigid legs.
    gravity : (6,) ndarray
        G(q) (N, N m).
    """
    par = body_vector(walker)
    x = as_state(np.concatenate([np.asarray(q, float), np.asarray(qdot, float)]))
    b = bias_k(par, x[:6], x[6:])
    return mass_matrix_k(par, x[:6]), b[0], b[1], b[2]


def mechanical_energy(walker: Walker, state: ArrayLike) -> tuple[float, float, float]:
    """Kinetic, gravitational potential and spring energy (J) of a 12-vector state."""
    x = as_state(state)
    return energy_k(body_vector(walker), x[:6], x[6:])

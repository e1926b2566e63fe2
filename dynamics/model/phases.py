"""Right-hand sides of single and double stance (Eqs. 2–3, 24–27) in minimal coordinates.

Rolling of a rigid convex foot is holonomic (DESIGN §4), so each phase is written in its own
independent coordinates p (``constraints.ssp_map``, ``constraints.dsp_map``):
q = φ(p), q̇ = J ṗ, q̈ = J p̈ + a₀. Since Jᵀ Π = 0, projecting Eq. 2 on J removes the
constraint forces:

    (Jᵀ M J) p̈ = −Jᵀ (M a₀ + C q̇ + K + G),

and the ground reaction forces follow from the full equations, Π λ = M q̈ + C q̇ + K + G
(Eq. 3): λ₁, λ₂ (stance foot tangential, normal) are rows x_A1, y_A1; in double stance
λ₃, λ₄ (swing foot) come from the L1 and L2 rows. The constraints hold *by construction*
(no drift, no stabilisation); the integrator state is

    y = [θ, L1, ψ, L2, θ̇, L̇1, ψ̇, L̇2, E_damper]                                  (9,)

(double stance integrates θ, ψ and their rates; the L entries are frozen and recomputed).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from dynamics.model.constraints import dsp_map, ssp_map
from dynamics.model.equations import mass_and_bias_k
from dynamics.model.jit import njit

FloatArray = NDArray[np.float64]

SSP, DSP = 0, 1
"""Phase codes of the kernels."""

Env = tuple[FloatArray, FloatArray, FloatArray, FloatArray]
"""(body vector, foot head, foot coefficients, ctl) handed to every kernel."""


@njit(cache=True, error_model="numpy")
def solve_in_place(m: FloatArray, x: FloatArray) -> None:
    """Overwrite x with m⁻¹ x (m is destroyed); partial pivoting, for n ≤ 6."""
    n = x.shape[0]
    for k in range(n):
        p = k
        for i in range(k + 1, n):
            if abs(m[i, k]) > abs(m[p, k]):
                p = i
        if p != k:
            for j in range(n):
                m[k, j], m[p, j] = m[p, j], m[k, j]
            x[k], x[p] = x[p], x[k]
        for i in range(k + 1, n):
            f = m[i, k] / m[k, k]
            for j in range(k, n):
                m[i, j] -= f * m[k, j]
            x[i] -= f * x[k]
    for k in range(n - 1, -1, -1):
        s = x[k]
        for j in range(k + 1, n):
            s -= m[k, j] * x[j]
        x[k] = s / m[k, k]


@njit(cache=True, error_model="numpy")
def phase_map(phase: int, env: Env, y: FloatArray
              ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Return q, q̇, J and a₀ of the phase at integrator state y.

    ``env`` = (body vector, foot head, foot coefficients, ctl = [x₁, x₂, fall height]).
    """
    par, fh, fc, ctl = env
    if phase == SSP:
        return ssp_map(par, fh, fc, ctl, y)
    return dsp_map(par, fh, fc, ctl, y)


@njit(cache=True, error_model="numpy")
def reduced_accel(par: FloatArray, q: FloatArray, qd: FloatArray, jac: FloatArray,
                  acc0: FloatArray) -> tuple[FloatArray, FloatArray]:
    """p̈ of the projected equations and the residual r = M q̈ + B = Π λ, (n,) and (6,)."""
    mm, btot = mass_and_bias_k(par, q, qd)
    n = jac.shape[1]
    buf = np.empty(6 * n + n * n + n + 6)
    mj = buf[:6 * n].reshape((6, n))
    mr = buf[6 * n:6 * n + n * n].reshape((n, n))
    pdd = buf[6 * n + n * n:6 * n + n * n + n]
    w = buf[6 * n + n * n + n:]
    for i in range(6):
        acc = btot[i]
        for k in range(6):
            acc += mm[i, k] * acc0[k]
        w[i] = acc
        for j in range(n):
            acc = 0.0
            for k in range(6):
                acc += mm[i, k] * jac[k, j]
            mj[i, j] = acc
    for i in range(n):
        acc = 0.0
        for k in range(6):
            acc -= jac[k, i] * w[k]
        pdd[i] = acc
        for j in range(n):
            acc = 0.0
            for k in range(6):
                acc += jac[k, i] * mj[k, j]
            mr[i, j] = acc
    solve_in_place(mr, pdd)
    # r = M q̈ + B with q̈ = J p̈ + a₀: r = (M J) p̈ + (M a₀ + B).
    r = w.copy()
    for i in range(6):
        for j in range(n):
            r[i] += mj[i, j] * pdd[j]
    return pdd.copy(), r


@njit(cache=True, error_model="numpy")
def contact_forces(phase: int, q: FloatArray, r: FloatArray, lam: FloatArray) -> None:
    """Fill λ = [F_T1, F_N1, F_T2, F_N2] (N, CS-1) from r = Π λ (Eq. 3)."""
    if phase == SSP:
        lam[0], lam[1], lam[2], lam[3] = r[0], r[1], 0.0, 0.0
        return
    s1, c1, s2, c2 = math.sin(q[2]), math.cos(q[2]), math.sin(q[4]), math.cos(q[4])
    det = -(s1 * c2 + c1 * s2)
    lam[2] = (-c2 * r[3] - c1 * r[5]) / det
    lam[3] = (-s2 * r[3] + s1 * r[5]) / det
    lam[0], lam[1] = r[0] - lam[2], r[1] - lam[3]


@njit(cache=True, error_model="numpy")
def rhs(phase: int, env: Env, y: FloatArray, dy: FloatArray, lam: FloatArray) -> None:
    """Fill dy = ẏ (9,) and λ (4,) (N) for the phase at integrator state y."""
    par = env[0]
    q, qd, jac, acc0 = phase_map(phase, env, y)
    pdd, r = reduced_accel(par, q, qd, jac, acc0)
    contact_forces(phase, q, r, lam)
    for i in range(9):
        dy[i] = 0.0
    dy[0], dy[2] = y[4], y[6]
    if phase == DSP or par[9] != 0.0:
        dy[4], dy[6] = pdd[0], pdd[1]
    else:
        dy[1], dy[3] = y[5], y[7]
        dy[4], dy[5], dy[6], dy[7] = pdd[0], pdd[1], pdd[2], pdd[3]
    dy[8] = par[5] * (qd[3] * qd[3] + qd[5] * qd[5])

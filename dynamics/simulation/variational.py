"""Variational equations of a phase, integrated by the same Runge–Kutta steps as the state.

The sensitivities S = ∂Y/∂z of the *extended* state Y = [y (9), x₁, x₂] — the integrator state
of :mod:`dynamics.model.phases` and the feet's rolling references ``ctl[0:2]``, constant within
a phase — to the step's free start coordinates z (m columns) obey Ṡ = Df(Y) S (the rows of the
rolling references have zero rate). Each accepted Dormand–Prince step propagates S through the
*same* stages as y:

    K_s = Df(Y_s) (S + h Σ_{j<s} a_sj K_j),   S_new = S + h Σ_s b_s K_s,

with Y_s the stage states of the y step, so S is the derivative of the discrete step at its
accepted size (internal differentiation of the integrator). The products Df(Y_s) T are
directional central differences of the right-hand side, (f(Y_s + εT) − f(Y_s − εT)) / (2ε),
ε‖T‖∞ = ``DIRECTION_STEP``: truncation ~ε² |f‴| ≈ 1e-10 and rounding ~1e-16/ε ≈ 1e-11,
relative, far below the integrator's own error (the right-hand side is closed form but its
derivative is not written out). Df jumps at the foot's table nodes (:mod:`dynamics.simulation.
kinks`), on which the integrator lands its steps: a stage on a node is differenced
one-sidedly, (∓3f(Y) ± 4f(Y ± εT) ∓ f(Y ± 2εT)) / (2ε), on the side of the step's own piece
(the cell of the step's midpoint), never across the node. Events are corrected outside
(saltation, :mod:`dynamics.simulation.monodromy`).

A cheaper *rule* (issue 11, the slope map's rows): forward differences (f(Y_s + εT) − f(Y_s)) / ε
reusing the stage's own f(Y_s), one evaluation a direction instead of two (next to a node on
the side that stays in the piece, (f(Y_s) − f(Y_s − εT)) / ε), at ε‖T‖∞ = the rule's step
(``FORWARD_STEP``: truncation ~ε |f″| / 2, rounding ~1e-16 / ε; the rule 0 is the central one).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from dynamics.model.jit import njit
from dynamics.model.phases import DSP, Env, rhs
from dynamics.simulation.kinks import cell_of

FloatArray = NDArray[np.float64]

NY = 9
NE = NY + 2
"""Extended state: the 9 integrator components, then x₁ and x₂ (m)."""
A_TABLEAU = np.array([
    [0, 0, 0, 0, 0, 0],
    [1 / 5, 0, 0, 0, 0, 0],
    [3 / 40, 9 / 40, 0, 0, 0, 0],
    [44 / 45, -56 / 15, 32 / 9, 0, 0, 0],
    [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0, 0],
    [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656, 0],
    [35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
])
"""Dormand–Prince 5(4) stage coefficients a_sj (row 6: the fifth-order weights b)."""
E_WEIGHTS = np.array([71 / 57600, 0, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40])
"""Weights of the embedded error estimate (fifth- minus fourth-order solution)."""
DIRECTION_STEP = 1e-5
"""ε‖T‖∞ of the directional central differences (state components are O(0.01–1))."""
CENTRAL = 0.0
"""The difference rule of the central (and one-sided second-order) differences."""
FORWARD_STEP = 1e-6
"""ε‖T‖∞ of the forward rule. Its rounding noise (~1e-16/ε of f) is what the sensitivities' step
control sees: on the bundled example's foot (4 tangent directions, error at rtol 1e-9) 31 930
right-hand sides at 1e-6, 35 414 at 3e-7, 39 796 at 1e-7 (about √eps: 66 526 at 3e-8, at 0.3 rtol)
against 53 384 central; the multipliers 1.0e-6 of max |λ| off an rtol-1e-11 reference at 1e-6
(central: 6.9e-7), the truncation ~ε |f″| below the integration's own error."""


@njit(cache=True, error_model="numpy")
def _shift_into(env: Env, y: FloatArray, shift: tuple[FloatArray, float],
                out: tuple[FloatArray, FloatArray]) -> Env:
    """Env and y moved by ε T along an extended direction T (11,), written into ``out``.

    ``out`` = (y′ (9,), ctl′ (like env[3])): scratch arrays, so that no array is allocated
    per difference (the sensitivities take 12m of them a step).
    """
    par, fh, fc, ctl = env
    t_dir, eps = shift
    y2, c2 = out
    for i in range(ctl.size):
        c2[i] = ctl[i]
    c2[0] += eps * t_dir[NY]
    c2[1] += eps * t_dir[NY + 1]
    for i in range(NY):
        y2[i] = y[i] + eps * t_dir[i]
    return par, fh, fc, c2


@njit(cache=True, error_model="numpy")
def workspace(env: Env) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Scratch arrays of :func:`directional_rhs`: states and rates (4, 9), λ (4,), ctl (2, k)."""
    return np.empty((4, NY)), np.empty(4), np.empty((2, env[3].size))


@njit(cache=True, error_model="numpy")
def _in_piece(fh: FloatArray, y: FloatArray, shift: tuple[FloatArray, float],
              piece: tuple[int, int]) -> bool:
    """Whether y + ε T keeps both foot angles in the step's cells (piece[1] < −1: no γ₂)."""
    t_dir, eps = shift
    if cell_of(fh, y[0] + eps * t_dir[0]) != piece[0]:
        return False
    return piece[1] < -1 or cell_of(fh, -(y[2] + eps * t_dir[2])) == piece[1]


@njit(cache=True, error_model="numpy")
def _side(fh: FloatArray, y: FloatArray, shift: tuple[FloatArray, float],
          piece: tuple[int, int]) -> float:
    """0 for a central difference, +1 / −1 for one-sided on the side that stays in the piece."""
    t_dir, eps = shift
    plus = _in_piece(fh, y, (t_dir, 2.0 * eps), piece) and _in_piece(fh, y, shift, piece)
    minus = _in_piece(fh, y, (t_dir, -2.0 * eps), piece) and _in_piece(fh, y, (t_dir, -eps),
                                                                        piece)
    if plus == minus:
        return 0.0
    return 1.0 if plus else -1.0


@njit(cache=True, error_model="numpy")
def _forward_side(fh: FloatArray, y: FloatArray, shift: tuple[FloatArray, float],
                  piece: tuple[int, int]) -> float:
    """+1, or −1 when y + ε T leaves the step's piece and y − ε T does not (forward rule)."""
    t_dir, eps = shift
    if _in_piece(fh, y, shift, piece) or not _in_piece(fh, y, (t_dir, -eps), piece):
        return 1.0
    return -1.0


@njit(cache=True, error_model="numpy")
def directional_rhs(phase: int, env: Env, point: tuple[FloatArray, FloatArray],
                    along: tuple[FloatArray, tuple[int, int], float],
                    io: tuple[FloatArray, tuple[FloatArray, FloatArray, FloatArray]]) -> None:
    """Write Df(Y) T (11,) into ``io[0]``: a central (or, next to a node, one-sided) difference.

    Parameters
    ----------
    phase, env : int, tuple
        As for :func:`dynamics.model.phases.rhs`; ``env[3][0:2]`` are x₁, x₂ of Y.
    point : tuple of ndarray
        The integrator state y (9,) and f(y) (9,).
    along : tuple
        The direction T (11,) in the extended state, the table cells (piece) of γ₁ = θ and
        γ₂ = −ψ that the step integrates (γ₂ < −1: not used), and the rule: ``CENTRAL``, or
        the forward step ε‖T‖∞ (one evaluation, f(y) reused).
    io : tuple
        The output (11,) (its last two rows, the references' rates, are 0) and the
        :func:`workspace` scratch arrays.
    """
    y, f0 = point
    t_dir, piece, rule = along
    out, (rows, lam, ctls) = io
    out[:] = 0.0
    size = 0.0
    for i in range(NE):
        size = max(size, abs(t_dir[i]))
    if size == 0.0:
        return
    if rule > 0.0:
        _forward_into(phase, env, (y, f0), (t_dir, rule / size, piece), io)
        return
    eps = DIRECTION_STEP / size
    side = _side(env[1], y, (t_dir, eps), piece)
    e1 = _shift_into(env, y, (t_dir, eps if side == 0.0 else side * eps), (rows[0], ctls[0]))
    e2 = _shift_into(env, y, (t_dir, -eps if side == 0.0 else 2.0 * side * eps),
                     (rows[1], ctls[1]))
    f1, f2 = rows[2], rows[3]
    rhs(phase, e1, rows[0], f1, lam)
    rhs(phase, e2, rows[1], f2, lam)
    for i in range(NY):
        if side == 0.0:
            out[i] = (f1[i] - f2[i]) / (2.0 * eps)
        else:
            out[i] = side * (-3.0 * f0[i] + 4.0 * f1[i] - f2[i]) / (2.0 * eps)


@njit(cache=True, error_model="numpy")
def _forward_into(phase: int, env: Env, point: tuple[FloatArray, FloatArray],
                  along: tuple[FloatArray, float, tuple[int, int]],
                  io: tuple[FloatArray, tuple[FloatArray, FloatArray, FloatArray]]) -> None:
    """Write the forward difference (f(y ± εT) − f(y)) / (±ε) into ``io[0]`` (one rhs call)."""
    y, f0 = point
    t_dir, eps, piece = along
    out, (rows, lam, ctls) = io
    step = _forward_side(env[1], y, (t_dir, eps), piece) * eps
    rhs(phase, _shift_into(env, y, (t_dir, step), (rows[0], ctls[0])), rows[0], rows[2], lam)
    for i in range(NY):
        out[i] = (rows[2][i] - f0[i]) / step


@njit(cache=True, error_model="numpy")
def step_piece(phase: int, fh: FloatArray, stages: FloatArray) -> tuple[int, int]:
    """Table cells (γ₁, γ₂) of a step's midpoint, the piece its derivatives stay on."""
    c1 = cell_of(fh, 0.5 * (stages[0, 0] + stages[6, 0]))
    c2 = cell_of(fh, -0.5 * (stages[0, 2] + stages[6, 2])) if phase == DSP else -9
    return c1, c2


@njit(cache=True, error_model="numpy")
def _stage_slopes(phase: int, env: Env, stage_data: tuple[FloatArray, FloatArray],
                  start: tuple[FloatArray, float, FloatArray], along: tuple[tuple[int, int], float]
                  ) -> FloatArray:
    """K_s (7, 11, m) of the sensitivities for the stages of one step, K_0 given.

    ``along``: the step's piece and the difference rule (:func:`directional_rhs`).
    """
    stages, k = stage_data
    s_mat, h, k_first = start
    m = s_mat.shape[1]
    a = A_TABLEAU
    kk = np.zeros((7, NE, m))
    kk[0] = k_first
    t_dir, col, work = np.empty(NE), np.empty(NE), workspace(env)
    for s in range(1, 7):
        for j in range(m):
            for i in range(NE):
                acc = 0.0
                for q in range(s):
                    acc += a[s, q] * kk[q, i, j]
                t_dir[i] = s_mat[i, j] + h * acc
            directional_rhs(phase, env, (stages[s], k[s]), (t_dir, along[0], along[1]), (col, work))
            kk[s, :, j] = col
    return kk


@njit(cache=True, error_model="numpy")
def first_slope(phase: int, env: Env, point: tuple[FloatArray, FloatArray], s_mat: FloatArray,
                along: tuple[tuple[int, int], float]) -> FloatArray:
    """K_0 = Df(Y) S (11, m) at a step's start, on the step's piece, by the rule of ``along``."""
    out = np.zeros(s_mat.shape)
    t_dir, col, work = np.empty(NE), np.empty(NE), workspace(env)
    for j in range(s_mat.shape[1]):
        t_dir[:] = s_mat[:, j]
        directional_rhs(phase, env, point, (t_dir, along[0], along[1]), (col, work))
        out[:, j] = col
    return out


@njit(cache=True, error_model="numpy")
def sensitivity_error(s_mat: FloatArray, s_new: FloatArray, err: FloatArray, rtol: float
                      ) -> float:
    """RMS of the embedded error of S scaled per column: rtol (|S_ij| + max_i |S_ij|).

    The column scale makes the norm independent of the units of each start coordinate z_j;
    with it the step control bounds the sensitivities' error as it bounds the state's.
    """
    ne, m = s_mat.shape
    en = 0.0
    for j in range(m):
        col = 0.0
        for i in range(ne):
            col = max(col, abs(s_mat[i, j]), abs(s_new[i, j]))
        for i in range(ne):
            sc = rtol * (max(abs(s_mat[i, j]), abs(s_new[i, j])) + col)
            if sc > 0.0:
                en += (err[i, j] / sc) ** 2
    return np.sqrt(en / max(ne * m, 1))


@njit(cache=True, error_model="numpy")
def sensitivity_step(phase: int, env: Env, stage_data: tuple[FloatArray, FloatArray],
                     start: tuple[FloatArray, float, FloatArray],
                     along: tuple[tuple[int, int], float]
                     ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Propagate S (11, m) over one Runge–Kutta step of size h through its stage states.

    Parameters
    ----------
    phase, env : int, tuple
        The phase and its kernels' environment.
    stage_data : tuple of ndarray
        The y step's stage states Y_s (7, 9) (row 0: the step's start, row 6: its end) and
        their derivatives k_s = f(Y_s) (7, 9).
    start : tuple
        ``s_mat`` (11, m), ∂Y/∂z at the step's start, the step size ``h`` (s) and K_0 =
        Df(Y_0) S (11, m) (:func:`first_slope`; the previous step's last slope when both
        lie on the same piece: first same as last).
    along : tuple
        :func:`step_piece` of the step and the difference rule (:func:`directional_rhs`).

    Returns
    -------
    s_new, err, k_last : (11, m) ndarray
        ∂Y/∂z at the step's end, its embedded (4th-order) error estimate h Σ e_s K_s and the
        slope Df(Y_new) S_new at the end.
    """
    s_mat, h, _k0 = start
    kk = _stage_slopes(phase, env, stage_data, start, along)
    out = s_mat.copy()
    err = np.zeros(s_mat.shape)
    for s in range(7):
        if s < 6 and A_TABLEAU[6, s] != 0.0:
            out += h * A_TABLEAU[6, s] * kk[s]
        err += h * E_WEIGHTS[s] * kk[s]
    return out, err, kk[6]

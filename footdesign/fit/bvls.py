"""Bounded least squares with a guessed final partition: ``scipy``'s BVLS, fewer iterations.

``scipy.optimize.lsq_linear(method="bvls")`` (Stark and Parker 1995) returns, whatever path
it took, the least-squares solution on its final free set with every other variable at its
bound: x_F = lstsq(A_F, b − A x_B) (its last step), x_B at the bounds. That result is a
function of the final partition alone. The joint fit solves a sequence of nearly equal
problems (the alternation's iterations, the bootstrap's refits from the full fit), whose
partitions rarely change, yet BVLS starts each from the unconstrained solution and spends
≈ 15 ``lstsq`` calls finding the partition again (≈ 30 % of the foot stage).

:func:`bounded_lstsq` solves the guessed partition with BVLS's own last step, the same
operations on the same arrays, and keeps it if it satisfies the optimality conditions with a
margin: every free variable strictly inside its bounds and every bound variable's gradient
pointing out of the box by more than ``MARGIN`` of the gradient's scale. The problem is strictly
convex (A is a Cholesky factor), so its minimiser and, away from degeneracy, its partition
are unique: BVLS, which stops when the conditions hold to ``tol = 1e-10``, ends on that
partition and returns the same solution: the same bits, but for a variable BVLS stopped at a
bound by interpolating (left within rounding of it, 1e-19 m, where the guess puts it on the
bound), whose rounding then moves the others by ~1e-16 m; or where BVLS stalls (its
``cost_change < tol · cost`` stop) short of the optimum, which the guess then reaches. A guess
that fails the test is repaired, each violation moved (:func:`_repaired`), on the normal
equations (:func:`_settled`); one that does not settle falls back on BVLS itself.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import LinAlgError, cho_factor, cho_solve
from scipy.optimize import lsq_linear

FloatArray = NDArray[np.float64]

#: Bound variables' gradients must exceed this fraction of max |Aᵀ b| with the right sign,
#: and free variables lie this fraction of the box's width inside it (a non-degenerate guess).
MARGIN = 1e-6
#: Active-set repairs of a guess before falling back on BVLS.
REPAIRS = 50


def bounded_lstsq(a: FloatArray, b: FloatArray, upper: float,
                  guess: NDArray[np.int8] | None = None) -> FloatArray:
    """Minimise ‖a x − b‖ subject to 0 ≤ x ≤ ``upper``, as ``lsq_linear(method="bvls")``.

    Parameters
    ----------
    a : (k, n) array
        Full column rank.
    b : (k,) array
    upper : float
        The upper bound of every variable (finite, > 0).
    guess : (n,) int8 array, optional
        The expected partition: −1 at the lower bound, +1 at the upper bound, 0 free
        (:func:`partition` of a previous, similar solution), repaired up to ``REPAIRS`` times.

    Returns
    -------
    (n,) array
        BVLS's solution (see the module notes).
    """
    if guess is not None and guess.shape == (a.shape[1],) and np.any(guess != 0):
        scale = float(np.max(np.abs(a.T.dot(b)))) or 1.0
        settled = _settled(a, b, upper, guess, scale)
        if settled is not None:
            x, g = _on_partition(a, b, upper, settled)
            if _repaired(x, g, settled, upper, scale) is None:
                return x
    return np.asarray(lsq_linear(a, b, bounds=(0.0, upper), method="bvls").x)


def partition(x: FloatArray, upper: float) -> NDArray[np.int8]:
    """Return the bound pattern of a solution, (n,): −1 at 0, +1 at ``upper``, else 0.

    Within ``MARGIN × upper`` of a bound counts as on it: BVLS leaves a variable it stopped at
    a bound by interpolation a rounding error away from it.
    """
    width = MARGIN * upper
    out = np.zeros(x.shape, dtype=np.int8)
    out[x <= width] = -1
    out[x >= upper - width] = 1
    return out


def _settled(a: FloatArray, b: FloatArray, upper: float, guess: NDArray[np.int8],
             scale: float) -> NDArray[np.int8] | None:
    """Repair ``guess`` until optimal with the margins (:func:`_repaired`), on the normal equations.

    Each trial partition is solved by Cholesky on aᵀa (cheap; ``a`` is well conditioned), only
    the settled one by BVLS's own step (:func:`_on_partition`). None after ``REPAIRS`` trials,
    on a cycle or on a singular trial.
    """
    gram, rhs = a.T @ a, a.T @ b
    seen = set()
    for _ in range(REPAIRS):
        seen.add(guess.tobytes())
        x = np.where(guess > 0, upper, 0.0)
        free, held = guess == 0, guess != 0
        if free.any():
            try:
                factor = cho_factor(gram[np.ix_(free, free)], check_finite=False)
            except LinAlgError:
                return None
            x[free] = cho_solve(factor, rhs[free] - gram[np.ix_(free, held)] @ x[held],
                                check_finite=False)
        repaired = _repaired(x, gram @ x - rhs, guess, upper, scale)
        if repaired is None:
            return guess
        if not np.any(repaired != 0) or repaired.tobytes() in seen:
            return None
        guess = repaired
    return None


def _on_partition(a: FloatArray, b: FloatArray, upper: float,
                  guess: NDArray[np.int8]) -> tuple[FloatArray, FloatArray]:
    """BVLS's last step on the partition ``guess``: the solution and its gradient aᵀ(a x − b)."""
    x = np.where(guess > 0, upper, 0.0)
    active = guess != 0
    free = np.flatnonzero(~active)
    if free.size:
        b_free = b - a.dot(x * active)
        x[free] = np.linalg.lstsq(a[:, free], b_free, rcond=None)[0]
    return x, a.T.dot(a.dot(x) - b)


def _repaired(x: FloatArray, g: FloatArray, guess: NDArray[np.int8], upper: float,
              scale: float) -> NDArray[np.int8] | None:
    """None if ``x`` is optimal with the margins, else the partition with each violation moved.

    A free variable at or past a bound (by ``MARGIN``) goes to that bound; a bound variable
    whose gradient does not point out of the box by ``MARGIN × scale`` is freed (a primal-dual
    active-set step, Hintermüller, Ito and Kunisch 2002).
    """
    width = MARGIN * upper
    free = guess == 0
    low, high = free & (x <= width), free & (x >= upper - width)
    # at the lower bound the gradient must be > 0, at the upper bound < 0 (out of the box)
    loose = ~free & (g * guess > -MARGIN * scale)
    if not (low.any() or high.any() or loose.any()):
        return None
    out = guess.copy()
    out[low], out[high], out[loose] = -1, 1, 0
    return out

"""A bracketed scalar root by Brent's method, without importing scipy.optimize.

:func:`brent_root` is the algorithm of ``scipy.optimize.brentq`` (Brent 1973, *Algorithms for
Minimization without Derivatives*, ch. 4; scipy's ``Zeros/brentq.c``) step for step, with its
default tolerances, so that it returns the same float (``tests/pipeline/test_pl_gait_stage``
compares them). The seeds of the gait search (:mod:`dynamics.analysis.seeds`) need one root per
seed; importing ``scipy.optimize`` for it cost 0.16 s (with ``scipy.linalg`` 0.3 s) of every
``run-pipeline`` that runs the gait stage (issue 11).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from dynamics.errors import DynamicsError

XTOL = 2e-12
"""Absolute tolerance on the root (``brentq``'s default)."""
RTOL = 4 * 2.220446049250313e-16
"""Relative tolerance on the root (``brentq``'s default: four machine epsilons)."""


@dataclass
class _Bracket:
    """Brent's state: the current iterate, the previous one, the other end of the bracket."""

    xpre: float
    fpre: float
    xcur: float
    fcur: float
    xblk: float = 0.0
    fblk: float = 0.0
    spre: float = 0.0
    scur: float = 0.0


def brent_root(f: Callable[[float], float], a: float, b: float, *, xtol: float = XTOL,
               rtol: float = RTOL, maxiter: int = 100) -> float:
    """Return a root of ``f`` in [a, b], where f(a) and f(b) differ in sign.

    Raises
    ------
    DynamicsError
        f(a) and f(b) have the same sign, or no convergence in ``maxiter`` iterations.
    """
    s = _Bracket(a, f(a), b, f(b))
    if s.fpre == 0:
        return a
    if s.fcur == 0:
        return b
    if math.copysign(1.0, s.fpre) == math.copysign(1.0, s.fcur):
        raise DynamicsError(f"brent_root: f({a}) and f({b}) have the same sign")
    for _ in range(maxiter):
        if s.fpre != 0 and s.fcur != 0 and math.copysign(1.0, s.fpre) != math.copysign(1.0, s.fcur):
            s.xblk, s.fblk = s.xpre, s.fpre
            s.spre = s.scur = s.xcur - s.xpre
        if abs(s.fblk) < abs(s.fcur):
            s.xpre, s.xcur, s.xblk = s.xcur, s.xblk, s.xcur
            s.fpre, s.fcur, s.fblk = s.fcur, s.fblk, s.fcur
        delta = (xtol + rtol * abs(s.xcur)) / 2
        sbis = (s.xblk - s.xcur) / 2
        if s.fcur == 0 or abs(sbis) < delta:
            return s.xcur
        _choose_step(s, delta, sbis)
        s.xpre, s.fpre = s.xcur, s.fcur
        s.xcur += s.scur if abs(s.scur) > delta else (delta if sbis > 0 else -delta)
        s.fcur = f(s.xcur)
    raise DynamicsError(f"brent_root: no convergence in {maxiter} iterations")


def _choose_step(s: _Bracket, delta: float, sbis: float) -> None:
    """Set the next step: inverse interpolation when it is short enough, else bisection."""
    if abs(s.spre) > delta and abs(s.fcur) < abs(s.fpre):
        if s.xpre == s.xblk:  # secant
            stry = -s.fcur * (s.xcur - s.xpre) / (s.fcur - s.fpre)
        else:  # inverse quadratic
            dpre = (s.fpre - s.fcur) / (s.xpre - s.xcur)
            dblk = (s.fblk - s.fcur) / (s.xblk - s.xcur)
            stry = -s.fcur * (s.fblk * dblk - s.fpre * dpre) / (dblk * dpre * (s.fblk - s.fpre))
        if 2 * abs(stry) < min(abs(s.spre), 3 * abs(sbis) - delta):
            s.spre, s.scur = s.scur, stry
            return
    s.spre = s.scur = sbis

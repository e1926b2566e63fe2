"""Fixed points of a Poincaré-type map by globalised Newton iteration.

The map ``P`` (here: the gait map G of Eq. 23 restricted to free coordinates) is a black box
``z -> P(z)`` that may *fail* (return ``None``: a fall, flight, no heel strike ...). We solve
F(z) = P(z) - z = 0 with Newton's method on the finite-difference Jacobian DP - I, globalised
by a step cap (trust radius in scaled coordinates) and backtracking on ||F||; when the
backtracking fails, Levenberg–Marquardt-regularised steps are tried before giving up (optionally
the trust radius grows after cut steps that did as the linear model predicted, and a stale
Broyden direction is refreshed after a few failed trials: ``NewtonSettings.trust_growth``,
``stale_trials``; the gait search's starts from far). Failures of
the map are part of the line search (a failed trial point is treated as an infinitely bad one),
never exceptions.

A computed map has a noise floor (:mod:`dynamics.analysis.map_noise`) that no iteration gets below.
When the iteration stalls or slows down at a small residual, the floor η is measured once and the
tolerance becomes max(tol, ``noise_factor``·η) (capped): a residual within a few η is as
converged as the map can tell (the reason then says so, and the result carries η).

Jacobians come from :mod:`dynamics.analysis.finite_differences`, or — given ``jacobian_fn``,
a map that returns DP with P (the gait map's variational equations) — with every evaluation:
full Newton, quadratically convergent, no finite differences and no Broyden updates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from dynamics.analysis.finite_differences import (
    CountedJacobianMap,
    CountedMap,
    FloatArray,
    JacobianFunction,
    MapFunction,
    coordinate_scale,
    fd_jacobian,
    refreshed_jacobian,
)
from dynamics.analysis.map_noise import noise_floor
from dynamics.analysis.newton_settings import NewtonSettings


@dataclass(frozen=True)
class FixedPointResult:
    """Outcome of :func:`solve_fixed_point`.

    Attributes
    ----------
    x : ndarray, shape (n,)
        The last accepted iterate (the fixed point when ``converged``).
    converged : bool
        Whether the scaled residual ``max |P(x) - x| / scale`` fell below the tolerance.
    residual : float
        The scaled infinity norm of ``P(x) - x`` at ``x``.
    iterations : int
        Newton iterations performed.
    map_calls : int
        Evaluations of the map, Jacobians included.
    reason : str
        Why the iteration stopped (``"converged"`` or a failure description).
    jacobian : ndarray, shape (n, n) or None
        The last finite-difference DP (not DP - I); ``None`` if none was computed.
    history : tuple of float
        The scaled residual after each iteration, the initial one first.
    noise : float
        The map's measured noise floor at ``x`` (scaled; NaN when it was not measured).
    jacobian_exact : bool
        Whether ``jacobian`` is the exact DP at ``x`` (full Newton with ``jacobian_fn``, or
        :func:`dynamics.analysis.newton_polish.polish_fixed_point`), not a Broyden estimate.
    image : ndarray, shape (n,) or None
        P(x) at ``x`` (None when the map failed at the guess).
    """

    x: FloatArray
    converged: bool
    residual: float
    iterations: int
    map_calls: int
    reason: str
    jacobian: FloatArray | None = None
    history: tuple[float, ...] = field(default_factory=tuple)
    noise: float = math.nan
    jacobian_exact: bool = False
    image: FloatArray | None = None

    def __post_init__(self) -> None:
        if self.x.ndim != 1:
            raise ValueError(f"x must be 1-D, got shape {self.x.shape}")
        if self.jacobian is not None and self.jacobian.shape != (self.x.size,) * 2:
            raise ValueError(f"jacobian must be ({self.x.size}, {self.x.size})")


@dataclass
class _State:
    """Mutable state of one Newton solve."""

    x: FloatArray
    f: FloatArray
    norm: float
    tol: float
    jac: FloatArray | None = None
    fresh: bool = False
    stale: bool = True
    history: list[float] = field(default_factory=list)
    noise: float = math.nan
    radius: float = math.inf

    @property
    def done(self) -> bool:
        """Whether the residual is within the (possibly noise-raised) tolerance."""
        return self.norm <= self.tol

    def verdict(self, base_tol: float) -> str:
        """Why the iteration converged: within ``base_tol``, or at the measured noise floor."""
        if self.norm <= base_tol:
            return "converged"
        return f"converged to the map's noise floor ({self.noise:.1e})"


def _start(counted: CountedMap | CountedJacobianMap, x0: FloatArray, px: FloatArray,
           sc: FloatArray, *, opts: NewtonSettings, jacobian: FloatArray | None) -> _State:
    """Newton's state at the guess: residual, and the Jacobian it starts from (if any)."""
    st = _State(x0, px - x0, scaled_norm(px - x0, sc), opts.tol, radius=opts.max_step)
    if isinstance(counted, CountedJacobianMap):
        st.jac, st.stale, st.fresh = counted.jacobian_at(x0), False, True
    elif jacobian is not None and opts.broyden:
        st.jac, st.stale = np.array(jacobian, dtype=float), False
    st.history.append(st.norm)
    return st


def solve_fixed_point(
    map_fn: MapFunction,
    x0: FloatArray,
    *,
    scale: FloatArray | None = None,
    settings: NewtonSettings | None = None,
    jacobian: FloatArray | None = None,
    jacobian_fn: JacobianFunction | None = None,
    refresh_fn: JacobianFunction | None = None,
) -> FixedPointResult:
    """Solve P(x) = x by globalised (damped, backtracking, trust-capped) Newton.

    Parameters
    ----------
    map_fn : callable
        z (n,) -> P(z) (n,), or ``None`` where the map fails.
    x0 : ndarray, shape (n,)
        Initial guess.
    scale : ndarray, shape (n,), optional
        Typical magnitude of each coordinate; residuals, steps and FD steps are relative to it.
    settings : NewtonSettings, optional
        Tolerances and options.
    jacobian : ndarray, shape (n, n), optional
        A DP to start from (e.g. the previous point of a continuation); with ``broyden`` it is
        updated rather than recomputed until a step has to be damped.
    jacobian_fn : callable, optional
        z -> (P(z), DP(z)) or ``None``: every Newton evaluation then uses it and carries its
        exact DP (``map_fn`` only probes the noise floor); the result's ``jacobian``: DP at x.
    refresh_fn : callable, optional
        z -> (P(z), DP(z)) or ``None`` where a Jacobian is (re)computed, instead of n + 1
        forward differences; ``map_fn`` and Broyden updates between (result: the updated DP).

    Returns
    -------
    FixedPointResult
        Never raises for map failures: they end up in ``reason``.
    """
    opts = settings or NewtonSettings()
    x0 = np.asarray(x0, dtype=float)
    sc = coordinate_scale(x0, scale)
    counted = _counted(map_fn, jacobian_fn, refresh_fn, opts)
    px = counted(x0)
    if px is None:
        return FixedPointResult(x0, False, np.inf, 0, counted.calls, "map failed at the guess")
    st = _start(counted, x0, px, sc, opts=opts, jacobian=jacobian)
    for it in range(1, opts.max_iterations + 1):
        if st.done:
            return _result(st, True, it - 1, counted, st.verdict(opts.tol))
        before = st.norm
        reason = _iterate(counted, st, sc, opts)
        st.history.append(st.norm)
        if reason or st.norm > 0.5 * before or it == opts.max_iterations:
            _probe_noise(counted, st, sc, opts)
        if counted.spent and not st.done:
            reason = f"gave up after {counted.failed} failed trial steps"
        reason = reason or _stop_early(st, st.x - x0, sc, opts)
        if reason:
            return _result(st, st.done, it, counted, st.verdict(opts.tol) if st.done else reason)
    return _result(st, st.done, opts.max_iterations, counted,
                   st.verdict(opts.tol) if st.done else "maximum iterations reached")


def _stop_early(st: _State, moved: FloatArray, sc: FloatArray, opts: NewtonSettings) -> str:
    """Why an unconverged Newton stops now ("" if not): too far from its guess, or stalled.

    ``moved``: the iterate minus the guess.
    """
    if st.done:
        return ""
    if opts.max_distance is not None and scaled_norm(moved, sc) > opts.max_distance:
        return f"left the guess's neighbourhood ({scaled_norm(moved, sc):.2g} scaled)"
    k = opts.stall_iterations
    if k is not None and len(st.history) > k and st.history[-1] > 0.5 * st.history[-1 - k]:
        return f"stalled (the residual fell by less than half over {k} iterations)"
    return ""


def _counted(map_fn: MapFunction, jacobian_fn: JacobianFunction | None,
             refresh_fn: JacobianFunction | None, opts: NewtonSettings) -> CountedMap:
    """Wrap the map Newton evaluates in its call counter (with its exact DP if given)."""
    counted = CountedMap(map_fn, refresh_fn=refresh_fn) if jacobian_fn is None else (
        CountedJacobianMap(map_fn, jacobian_fn=jacobian_fn))
    counted.max_failed = opts.max_failed_calls
    return counted


def _probe_noise(counted: CountedMap, st: _State, sc: FloatArray, opts: NewtonSettings) -> None:
    """Measure the map's noise floor once, at a small residual; raise the tolerance to it."""
    if opts.noise_factor == 0 or not math.isnan(st.noise) or st.norm > opts.noise_probe_below:
        return
    probe = counted.plain if isinstance(counted, CountedJacobianMap) else counted
    st.noise, _ = noise_floor(probe, st.x, scale=sc, value=st.f + st.x)
    if not math.isnan(st.noise):
        st.tol = max(opts.tol, min(opts.noise_factor * st.noise, 0.1 * opts.noise_probe_below))


def _result(st: _State, ok: bool, it: int, counted: CountedMap, reason: str) -> FixedPointResult:
    """Freeze the solver state."""
    exact = isinstance(counted, CountedJacobianMap) and st.jac is not None
    return FixedPointResult(st.x.copy(), ok, st.norm, it, counted.calls, reason,
                            None if st.jac is None else st.jac.copy(), tuple(st.history),
                            st.noise, exact, st.f + st.x)


def scaled_norm(f: FloatArray, sc: FloatArray) -> float:
    """Scaled infinity norm max |f / sc| (Newton's and the polish's residual and step)."""
    return float(np.max(np.abs(f / sc)))


def _iterate(counted: CountedMap, st: _State, sc: FloatArray, opts: NewtonSettings) -> str:
    """One Newton iteration in place; returns a non-empty reason to stop."""
    if st.stale or not opts.broyden:
        if not _refresh_jacobian(counted, st, sc, opts):
            return "finite-difference Jacobian failed (map undefined next to the iterate)"
    accepted = _line_search(counted, st, sc, opts)
    if accepted is None and not st.fresh:
        if not _refresh_jacobian(counted, st, sc, opts):
            return "finite-difference Jacobian failed (map undefined next to the iterate)"
        accepted = _line_search(counted, st, sc, opts)
    if accepted is None:
        accepted = _levenberg_marquardt(counted, st, sc, opts)
    if accepted is None:
        return "no step reduces the residual (line search and Levenberg-Marquardt failed)"
    return ""


def _refresh_jacobian(
    counted: CountedMap, st: _State, sc: FloatArray, opts: NewtonSettings
) -> bool:
    """Recompute DP at the current iterate: forward differences, or ``jacobian_fn``."""
    if isinstance(counted, CountedJacobianMap):
        jac = counted.jacobian_at(st.x) if counted(st.x) is not None else None
    elif counted.refresh_fn is not None:
        jac = refreshed_jacobian(counted, st.x)
    else:
        jac, _ = fd_jacobian(counted, st.x, step=opts.fd_step, scale=sc, value=st.f + st.x)
    st.jac, st.fresh, st.stale = jac, jac is not None, jac is None
    return jac is not None


def _trial(counted: CountedMap, st: _State, dx: FloatArray, sc: FloatArray) -> tuple | None:
    """Evaluate x + dx: (x_new, F_new, norm) or None if the map fails there."""
    x_new = st.x + dx
    p = counted(x_new)
    if p is None:
        return None
    return x_new, p - x_new, scaled_norm(p - x_new, sc)


def _exact(counted: CountedMap, x: FloatArray) -> FloatArray | None:
    """DP at x when the map returns it with every value, else None."""
    return counted.jacobian_at(x) if isinstance(counted, CountedJacobianMap) else None


def _accept(st: _State, trial: tuple, full: bool, opts: NewtonSettings, *,
            exact: FloatArray | None = None) -> None:
    """Move to the trial point with its exact DP, else Broyden-update (stale if damped)."""
    x_new, f_new, norm = trial
    if exact is not None:
        st.x, st.f, st.norm, st.jac, st.fresh, st.stale = x_new, f_new, norm, exact, True, False
        return
    if opts.broyden and st.jac is not None:
        dx, df = x_new - st.x, f_new - st.f
        a = st.jac - np.eye(dx.size)
        a += np.outer(df - a @ dx, dx) / float(dx @ dx)
        st.jac = a + np.eye(dx.size)
    st.x, st.f, st.norm, st.fresh, st.stale = x_new, f_new, norm, False, not full


def _line_search(
    counted: CountedMap, st: _State, sc: FloatArray, opts: NewtonSettings
) -> bool | None:
    """Backtracking along the (trust-capped) Newton direction; None when nothing is accepted."""
    assert st.jac is not None
    a = st.jac - np.eye(st.x.size)
    dx: FloatArray = np.linalg.lstsq(a, -st.f, rcond=None)[0].astype(float)
    cut = min(1.0, st.radius / max(scaled_norm(dx, sc), 1e-300))
    dx *= cut
    trials = 8 if st.fresh or opts.stale_trials is None else min(8, opts.stale_trials)
    t, before = 1.0, st.norm
    for _ in range(trials):
        trial = _trial(counted, st, t * dx, sc)
        if trial is not None and trial[2] <= (1.0 - 1e-4 * t) * st.norm:
            _accept(st, trial, t == 1.0, opts, exact=_exact(counted, trial[0]))
            _adapt_radius(st, opts, cut if t == 1.0 else math.nan, before)
            return True
        t *= 0.5
    st.radius = opts.max_step
    return None


def _adapt_radius(st: _State, opts: NewtonSettings, cut: float, before: float) -> None:
    """Grow the trust radius after a full cut step that did as predicted, else reset it.

    ``cut``: the fraction of the Newton step taken (NaN: a damped step); ``before``: the
    residual before it. The linear model predicts the residual (1 − cut)·before.
    """
    if math.isnan(cut):
        st.radius = opts.max_step
    elif cut < 1.0 and before - st.norm >= 0.75 * cut * before:
        st.radius = min(st.radius * opts.trust_growth, opts.max_trust_factor * opts.max_step)


def _levenberg_marquardt(
    counted: CountedMap, st: _State, sc: FloatArray, opts: NewtonSettings
) -> bool | None:
    """Regularised steps (J'J + mu D) dx = -J'F with growing mu, in scaled coordinates."""
    assert st.jac is not None
    a = (st.jac - np.eye(st.x.size)) * sc[None, :] / sc[:, None]
    g = a.T @ (st.f / sc)
    mu = 1e-3 * float(np.max(np.abs(np.diag(a.T @ a)))) + 1e-12
    for _ in range(6):
        dy = -np.linalg.solve(a.T @ a + mu * np.eye(st.x.size), g)
        dx = dy * sc
        dx *= min(1.0, opts.max_step / max(scaled_norm(dx, sc), 1e-300))
        trial = _trial(counted, st, dx, sc)
        if trial is not None and trial[2] < st.norm:
            _accept(st, trial, False, opts, exact=_exact(counted, trial[0]))
            return True
        mu *= 10.0
    return None

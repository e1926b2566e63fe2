"""The settings of the fixed-point Newton (:func:`dynamics.analysis.newton.solve_fixed_point`)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, kw_only=True)
class NewtonSettings:
    """Settings of :func:`solve_fixed_point` (all keyword-only).

    Attributes
    ----------
    tol : float
        Convergence threshold on the scaled residual ``max |P(x) - x| / scale``.
    max_iterations : int
        Newton iterations allowed.
    fd_step : float
        Relative finite-difference step (:func:`default_fd_step`).
    max_step : float
        Trust radius: largest Newton step in scaled infinity norm.
    broyden : bool
        Update the Jacobian by Broyden's rank-one formula after each accepted step and
        recompute it by finite differences only after a damped (not full) step or when the
        updated Jacobian's direction fails.
    noise_factor : float
        Accept a residual within this multiple of the map's measured noise floor (module
        docstring); 0 never measures it.
    noise_probe_below : float
        Measure the noise floor only once the residual is below this (a stall above it is not
        noise-limited); the raised tolerance never exceeds a tenth of it (a jump of the map,
        whose second differences are large, is not mistaken for noise).
    max_failed_calls : int or None
        Give up once this many map evaluations have failed (trial points in a flight or fall
        region: the iterate is at the edge of where the map is defined, and a search has
        better starts to try); None never gives up for that.
    max_distance : float or None
        Give up once an iterate is farther than this from the guess (scaled infinity norm):
        a continuation's Newton that has left its prediction's neighbourhood is converging to
        another branch; None never gives up for that.
    stall_iterations : int or None
        Give up once the residual has fallen by less than half over this many iterations: a
        Newton that only creeps has no root near it (a continuation past its branch's end);
        None never gives up for that.
    trust_growth : float
        After a full step cut to the trust radius whose residual fell as the linear model
        predicted (at least 3/4 of the predicted decrease), the radius grows by this factor, up
        to ``max_trust_factor``·``max_step``; a damped or failed step resets it to
        ``max_step``. 1: a fixed radius.
    max_trust_factor : float
        The largest trust radius a growing one reaches, in units of ``max_step`` (the direct
        search on seven fitted feet: 2, 4 and 8 find the same gaits; 4 and 8 in the same calls,
        2 in up to 7 more).
    stale_trials : int or None
        A Broyden-updated (not freshly computed) direction is abandoned after this many failed
        trial points of its line search, and the Jacobian recomputed (a stale direction rarely
        succeeds at the later halvings); None: all 8 halvings are tried first.
    """

    tol: float = 1e-8
    max_iterations: int = 40
    fd_step: float = 1e-4
    max_step: float = 0.5
    broyden: bool = True
    noise_factor: float = 4.0
    noise_probe_below: float = 1e-3
    max_failed_calls: int | None = None
    max_distance: float | None = None
    stall_iterations: int | None = None
    trust_growth: float = 1.0
    max_trust_factor: float = 4.0
    stale_trials: int | None = None

    def __post_init__(self) -> None:
        if self.tol <= 0 or self.fd_step <= 0 or self.max_step <= 0 or self.max_iterations < 1:
            raise ValueError("NewtonSettings need positive tol, fd_step, max_step, iterations")
        if self.noise_factor < 0:
            raise ValueError("NewtonSettings.noise_factor must be >= 0")
        if self.stall_iterations is not None and self.stall_iterations < 1:
            raise ValueError("NewtonSettings.stall_iterations must be None or >= 1")
        if self.trust_growth < 1 or self.max_trust_factor < 1:
            raise ValueError("NewtonSettings need trust_growth >= 1, max_trust_factor >= 1")
        if self.stale_trials is not None and self.stale_trials < 1:
            raise ValueError("NewtonSettings.stale_trials must be None or >= 1")

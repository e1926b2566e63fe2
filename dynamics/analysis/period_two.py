"""Period-2 gaits: fixed points of G∘G where the period-1 gait is flip-unstable (DESIGN §4).

A real multiplier below −1 makes the period-1 gait alternate away from itself, a long step then
a short one. Where that flip came from a period-doubling bifurcation, a period-2 orbit — two
different steps that map into each other — lies near the period-1 fixed point along the flip
eigenvector, and it may be stable where the period-1 gait is not: the biped limps. Whether it
exists, and whether it is stable, is a property of the foot that a designer wants to know.

:func:`find_period_two` looks for it by globalised Newton (:func:`solve_fixed_point`) on G∘G from
the period-1 fixed point displaced along the flip eigenvector, at a few amplitudes and both
signs; a converged point whose two steps' states differ by less than ``min_separation`` is the
period-1 gait again and does not count, and each of its steps must pass the period-1 search's
plausibility checks (:func:`dynamics.analysis.candidates.plausibility`). The multipliers of the
orbit are the eigenvalues of D(G∘G)(z₁) = DG(z₂) DG(z₁), each factor a Richardson-extrapolated
central difference, with the same structural zeros as DG.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from dynamics.analysis.candidates import plausibility
from dynamics.analysis.finite_differences import fd_jacobian, richardson_jacobian
from dynamics.analysis.floquet import FloquetMultipliers, floquet_multipliers
from dynamics.analysis.newton import FloatArray, solve_fixed_point
from dynamics.analysis.search_settings import SearchSettings
from dynamics.analysis.section import Section
from dynamics.analysis.tangent import (
    DeferredJacobian,
    orbit_bases,
    orbit_jacobian,
    tangent_rtol,
)
from dynamics.simulation.step import StepResult


@dataclass(frozen=True, kw_only=True)
class PeriodTwoSettings:
    """Where :func:`find_period_two` starts Newton and what counts as a second gait.

    Attributes
    ----------
    amplitudes : tuple of float
        Displacements of the starts along the flip eigenvector (scaled by the section's
        coordinate scales, largest component = amplitude); each is tried with both signs, in
        this order. The orbits lie 1.8–3.2 scaled units apart on the Table I feet tested, so a
        start a third of the way out converges first (one to two attempts, against five to
        eight from 0.05 upward); on one fitted foot (tests' foot_hl12) only the larger
        amplitudes find it at all.
    min_separation : float
        Scaled distance max |z₂ − z₁| / scale below which the two steps are one (period-1).
    """

    amplitudes: tuple[float, ...] = (0.3, 0.6, 0.15, 0.05)
    min_separation: float = 1e-2

    def __post_init__(self) -> None:
        if not self.amplitudes or min(self.amplitudes) <= 0.0 or self.min_separation <= 0.0:
            raise ValueError("PeriodTwoSettings need positive amplitudes and min_separation")


@dataclass(frozen=True)
class PeriodTwo:
    """A period-2 gait (or why none was found).

    Attributes
    ----------
    found : bool
        Whether a period-2 orbit distinct from the period-1 gait was found.
    reason : str
        Why not (empty when found).
    states : ndarray, shape (2, 12)
        The states at the start of its two steps (DESIGN §7 order); NaN when not found.
    multipliers : FloquetMultipliers
        Eigenvalues of D(G∘G) at the first state.
    step_lengths_m, step_periods_s : tuple of float
        Of the two steps (NaN when not found).
    attempts : int
        Newton starts tried.
    warm_start : bool
        Whether the orbit came from the earlier orbit given as ``warm_start`` (the record's
        ``"warm_start"`` key, only when true).
    steps : tuple of StepResult
        The two recorded steps z₁ → z₂ and z₂ → z₁ of the plausibility check (each with stance
        foot 0; in memory only: a slope-map row's friction ratio comes from them); empty when
        not found.
    completion : DeferredJacobian or None
        A slope-map row's D(G∘G) when deferred (``multipliers.matrix`` None then: the
        multipliers from the two steps' tangent DGs alone,
        `dynamics.analysis.tangent.orbit_multipliers`): computed when first called.
    """

    found: bool
    reason: str
    states: FloatArray = field(default_factory=lambda: np.full((2, 12), np.nan))
    multipliers: FloquetMultipliers = field(default_factory=FloquetMultipliers.none)
    step_lengths_m: tuple[float, float] = (math.nan, math.nan)
    step_periods_s: tuple[float, float] = (math.nan, math.nan)
    attempts: int = 0
    steps: tuple[StepResult, ...] = field(default=(), compare=False, repr=False)
    warm_start: bool = False
    completion: DeferredJacobian | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        if self.states.shape != (2, 12):
            raise ValueError("PeriodTwo.states must have shape (2, 12)")
        if self.found == bool(self.reason):
            raise ValueError("PeriodTwo: a reason exactly when not found")

    @property
    def stable(self) -> bool:
        """Found, and all nontrivial multipliers strictly inside the unit circle."""
        return self.found and self.multipliers.stable

    def record(self) -> dict[str, Any]:
        """Return the JSON-ready record kept in ``gait.json`` under ``period_two``."""
        out: dict[str, Any] = {"found": self.found, "stable": self.stable,
                               "attempts": self.attempts}
        if self.warm_start:
            out["warm_start"] = True
        if not self.found:
            return out | {"reason": self.reason}
        return out | {
            "floquet_multipliers": self.multipliers.as_pairs(),
            "max_abs_multiplier": self.multipliers.max_abs,
            "step_lengths_m": list(self.step_lengths_m),
            "step_periods_s": list(self.step_periods_s),
            "states": self.states.tolist(),
        }


def flip_direction(section: Section, z: FloatArray, settings: SearchSettings
                   ) -> FloatArray | None:
    """Return DG's eigenvector at ``z`` for its most negative real multiplier below −1.

    In scaled coordinates (z / scale) with unit max-norm; None when DG has no real eigenvalue
    below −1 (no flip) or cannot be evaluated. DG: exact, or forward differences at √rtol (a
    start direction needs no more: n + 1 map calls).
    """
    jac = flip_jacobian(section, z, settings)
    if jac is None:
        return None
    return _flip_vector(section, jac)


def flip_jacobian(section: Section, z: FloatArray, settings: SearchSettings
                  ) -> FloatArray | None:
    """DG at z for the flip direction: exact, or forward differences at √rtol."""
    if settings.exact:
        return _jacobian(section, z, settings.floquet_step(), exact=True)
    return fd_jacobian(section, z, step=settings.newton().fd_step, scale=section.scale)[0]


def _flip_vector(section: Section, jac: FloatArray) -> FloatArray | None:
    """Return the flip eigenvector of DG (scaled, unit max-norm); None without a real λ < −1."""
    scaled = jac * section.scale[None, :] / section.scale[:, None]  # DG in scaled coordinates
    values, vectors = np.linalg.eig(scaled)
    flips = np.flatnonzero((np.abs(values.imag) < 1e-9) & (values.real < -1.0))
    if flips.size == 0:
        return None
    v = np.real(vectors[:, flips[np.argmin(values.real[flips])]])
    return v / np.max(np.abs(v))


def find_period_two(section: Section, fixed_state: FloatArray, *,
                    settings: SearchSettings | None = None,
                    period_two: PeriodTwoSettings | None = None,
                    jacobian: FloatArray | None = None,
                    warm_start: FloatArray | None = None) -> PeriodTwo:
    """Look for a period-2 gait near a flip-unstable period-1 fixed point (module docstring).

    Parameters
    ----------
    section : Section
        The gait map on its free coordinates.
    fixed_state : ndarray, shape (12,)
        The period-1 fixed point (`LimitCycle.state`).
    settings : SearchSettings, optional
        Newton tolerances and the Floquet step (as for the period-1 search).
    period_two : PeriodTwoSettings, optional
        Starts and the separation threshold.
    jacobian : ndarray, shape (n, n), optional
        DG at the fixed point when the caller has it (`LimitCycle.multipliers.matrix`): the
        flip direction then costs no map call (else n + 1 forward differences, or one DG step).
    warm_start : ndarray, shape (12,), optional
        An earlier orbit's first state (the pipeline: the previous run's ``gait.json``
        ``period_two`` record, `pipeline.warm_start`): Newton on G∘G starts there first, its
        orbit checked like any other (distinct steps, plausibility, multipliers); the starts
        along the flip eigenvector follow only when it fails (``PeriodTwo.warm_start`` says
        which). From the orbit itself Newton's first evaluation is within tolerance: the same
        orbit, bit for bit, for 6 map calls instead of tens.

    Returns
    -------
    PeriodTwo
        Never raises for map failures: a search that finds nothing says why.
    """
    opts, p2 = settings or SearchSettings(), period_two or PeriodTwoSettings()
    z0 = section.restrict(fixed_state)
    flip = (flip_direction(section, z0, opts) if jacobian is None
            else _flip_vector(section, np.asarray(jacobian, dtype=float)))
    if flip is None:
        return PeriodTwo(False, "the period-1 gait has no real multiplier below -1")
    tried: list[str] = []
    if warm_start is not None:
        found = period_two_newton(section, section.restrict(warm_start), opts, p2, tried)
        if found is not None:
            return dataclasses.replace(found, warm_start=True)
        tried[-1] = f"warm start: {tried[-1]}"
    for start in (z0 + s * a * flip * section.scale for a in p2.amplitudes for s in (1.0, -1.0)):
        found = period_two_newton(section, start, opts, p2, tried)
        if found is not None:
            return found
    return PeriodTwo(False, "no period-2 gait near the flip: " + "; ".join(tried),
                     attempts=len(tried))


def period_two_newton(section: Section, start: FloatArray, opts: SearchSettings,
                      p2: PeriodTwoSettings, tried: list[str]) -> PeriodTwo | None:
    """One Newton start on G∘G; None (with a line in ``tried``) unless a period-2 gait results."""
    exact = (lambda z: _twice_dg(section, z)) if opts.exact else None
    full = opts.every_step_dg
    res = solve_fixed_point(lambda z: _twice(section, z), start, scale=section.scale,
                            settings=opts.newton(), jacobian_fn=exact if full else None,
                            refresh_fn=None if full else exact)
    if not res.converged:
        tried.append(f"no convergence ({res.reason})")
        return None
    z1 = res.x
    first = plausibility(section, z1, opts)  # its step also gives z2 = G(z1)
    z2 = section.restrict(first[1].next_state) if first[1].ok else None
    if z2 is None or np.max(np.abs(z2 - z1) / section.scale) < p2.min_separation:
        tried.append("back on the period-1 gait")
        return None
    checks = [first, plausibility(section, z2, opts)]
    verdict = next((v for v, _ in checks if v), "")
    tangent = opts.newton().fd_step if opts.tangent_floquet else None
    multipliers = None if verdict else period_two_multipliers(
        section, z1, z2, opts.floquet_step(), exact=opts.exact_floquet, tangent_step=tangent,
        forward_step=opts.forward_step)
    if multipliers is None:
        tried.append(f"rejected: {verdict or 'its Jacobian fails'}")
        return None
    steps = [step for _, step in checks]
    return PeriodTwo(True, "", np.stack([section.lift(z1), section.lift(z2)]), multipliers,
                     (steps[0].step_length_m, steps[1].step_length_m),
                     (steps[0].step_period_s, steps[1].step_period_s), attempts=len(tried) + 1,
                     steps=tuple(steps))


def _twice(section: Section, z: FloatArray) -> FloatArray | None:
    """G∘G on the free coordinates (None when either step fails)."""
    once = section(z)
    return None if once is None else section(once)


def _twice_dg(section: Section, z: FloatArray) -> tuple[FloatArray, FloatArray] | None:
    """G∘G and its Jacobian DG(G(z)) DG(z) from two steps with DG (None when either fails)."""
    first = section.with_jacobian(z)
    second = None if first is None else section.with_jacobian(first[0])
    if first is None or second is None:
        return None
    return second[0], second[1] @ first[1]


def _jacobian(section: Section, z: FloatArray, step: float, *, exact: bool
              ) -> FloatArray | None:
    """DG at z: from one step's variational equations, or Richardson central differences."""
    if exact:
        out = section.with_jacobian(z)
        return None if out is None else out[1]
    return richardson_jacobian(section, z, step=step, scale=section.scale)[0]


def period_two_multipliers(section: Section, z1: FloatArray, z2: FloatArray,
                           step: float, *, exact: bool = False,
                           tangent_step: float | None = None, forward_step: float | None = None
                           ) -> FloquetMultipliers | None:
    """Eigenvalues of DG(z₂) DG(z₁), the multipliers of the orbit z₁ → z₂ → z₁ (None on failure).

    DG by Richardson central differences at relative ``step``, or ``exact`` (one step each,
    the two side by side: `Section.with_jacobians`). ``tangent_step`` (with ``exact``): the
    two steps propagate the tangent directions of the section's manifold only, DG(z₁)
    completed by forward differences at that relative step off it
    (:func:`dynamics.analysis.tangent.orbit_jacobian`: 8 of 16 directions, 4 plain steps),
    by forward differences at ``forward_step`` when given (``gait_map``).
    """
    if exact and tangent_step is not None:
        bases = orbit_bases(section, [z1, z2])
        outs = section.with_jacobians([z1, z2], [b[0] for b in bases],
                                      tangent_rtol(section, forward_step), forward_step)
        dg2 = orbit_jacobian(section, z1, outs, bases, tangent_step)
        if dg2 is not None:  # else (a step grazes) all directions
            return floquet_multipliers(dg2, n_structural=section.n_structural)
    if exact:
        pair = section.with_jacobians([z1, z2])
        j1, j2 = (None if p is None else p[1] for p in pair)
    else:
        j1, j2 = (_jacobian(section, z, step, exact=False) for z in (z1, z2))
    if j1 is None or j2 is None:
        return None
    return floquet_multipliers(j2 @ j1, n_structural=section.n_structural)

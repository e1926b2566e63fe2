"""The period-2 gait followed over the slope, as the period-1 gait is (issue 10, item 1).

A period-2 gait is born at a flip of the period-1 gait; the slope map looks for it there from
scratch (:func:`dynamics.analysis.period_two.find_period_two`, several Newton starts along the
flip eigenvector: hundreds of map calls) and then *follows* it: each next slope's orbit starts
from the secant prediction through the branch's last two orbits (one Newton on G∘G, a few tens
of map calls), and a failed step is retried through intermediate slopes at half the spacing
(Newton only, no multipliers), once by default (a failed Newton on G∘G costs a hundred map
calls or more: three halvings cost 2 000 at one slope of the example). When that fails too the
branch is lost there — the map says so — and it is searched from scratch again only at a new
flip, not at every flip-unstable slope. Measured on the bundled example's fitted foot (−6° to
−0.25°): the previous rule (the neighbour's orbit as it is, else a cold search at that slope)
ran 12 cold searches, 60 % of the map's time; the secant continuation finds 20 of those 21
period-2 orbits from the study slope's one search, ≈ 95 map calls each, 64 of them the
multipliers' Richardson DGs (``checked_period_two`` says why not cheaper).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from dynamics.analysis.newton import FloatArray, solve_fixed_point
from dynamics.analysis.period_two import PeriodTwo, PeriodTwoSettings, find_period_two
from dynamics.analysis.search_settings import SearchSettings
from dynamics.analysis.section import Section
from dynamics.analysis.tangent import DeferredJacobian
from dynamics.design.branch_predictor import (
    BranchPoint,
    latest_jacobian,
    predict_jacobian,
    predict_lagged_jacobian,
    predict_state,
)
from dynamics.design.period_two_checks import checked_period_two
from dynamics.design.slope_map_settings import rows_rule
from dynamics.design.walk_point import GaitPoint, friction_ratio, period_two_gait_point
from dynamics.model.models import Walker
from footdesign import FootProfile

Trail = tuple[tuple[float, FloatArray, FloatArray | DeferredJacobian | None], ...]
"""The branch so far in one direction: (slope_deg, first state (12,), D(G∘G) at it on the free
coordinates, deferred (`PeriodTwo.completion`: computed when a prediction first reads it) or
None) of each solved orbit; the next orbit's Newton starts from the last D(G∘G),
Broyden-updated, instead of 2n forward-difference calls."""
RESOLVED = 5
"""The trail's last orbits whose deferred D(G∘G) a prediction computes (:func:`_path`): the
lagged cubic reads the four before the last, the parabola the last three."""


def period_two_row(walker: Walker, foot: FootProfile, fixed_state: FloatArray,
                   search: SearchSettings, mu_fraction: tuple[float, float], *,
                   trail: Trail = (), max_halvings: int = 1,
                   forward_above: float | None = None, dg_rtol: float | None = None
                   ) -> GaitPoint:
    """Return the period-2 row at ``walker``'s slope (``found`` False when none was reached).

    Parameters
    ----------
    walker, foot
        The body at this slope and the feet.
    fixed_state : ndarray, shape (12,)
        The flip-unstable period-1 fixed point here (the cold search starts next to it).
    search : SearchSettings
        Newton tolerances and the Floquet step.
    mu_fraction : tuple of float
        (μ, loaded-stance fraction) of the friction ratio.
    trail : Trail, optional
        The branch followed so far (empty: search from scratch, the module docstring).
    max_halvings : int, optional
        Times a failed continuation step is split through intermediate slopes.
    forward_above : float, optional
        A continued orbit whose starting D(G∘G) has a multiplier |λ| at least this takes its
        two DG steps by the forward rule (`dynamics.design.slope_map_settings.rows_rule`).
    dg_rtol : float, optional
        The integrator tolerance of a continued orbit's two DG steps and its normals'
        difference steps (default the search's, like its Newton;
        `SlopeMapSettings.period_two_dg_rtol`).
    """
    section = Section(walker, foot, search.rtol)
    if trail:
        return continued_row(section, search, trail, (max_halvings, forward_above, dg_rtol),
                             mu_fraction)
    p2 = find_period_two(section, fixed_state, settings=search)
    return period_two_gait_point(section, p2, search, mu_fraction)


def period_two_from_record(walker: Walker, foot: FootProfile, record: dict[str, Any],
                           search: SearchSettings, mu_fraction: tuple[float, float]
                           ) -> GaitPoint:
    """Return the period-2 row of a study's own search (``GaitStudy.period_two``), not redone.

    The gait stage's study has already searched the period-2 gait at the study slope; its
    record (``PeriodTwo.record``) gives the row, with the friction ratio computed here.
    """
    slope = round(math.degrees(walker.slope_rad), 9)
    if not record.get("found"):
        return GaitPoint.missing(slope, "period-2")
    lam = np.array([complex(re, im) for re, im in record["floquet_multipliers"]])
    real = lam.real[np.abs(lam.imag) < 1e-9]
    states = np.asarray(record["states"], dtype=float)
    ratio, calls = friction_ratio(walker, foot, states[0], rtol=search.rtol,
                                  mu_fraction=mu_fraction)
    lengths = np.asarray(record["step_lengths_m"], dtype=float)
    periods = np.asarray(record["step_periods_s"], dtype=float)
    return GaitPoint(slope, "period-2", True, bool(record["stable"]),
                     float(record["max_abs_multiplier"]),
                     float(np.min(real)) if real.size else math.inf, float(lengths.mean()),
                     float(periods.mean()), float(lengths.sum() / periods.sum()), ratio, calls,
                     states[0])


Orbit = tuple[FloatArray, FloatArray, FloatArray, FloatArray | None]
"""Newton's orbit on G∘G: (z₁, z₂ = G(z₁), state of z₁ (12,), its last D(G∘G)) (`_orbit`)."""


@dataclass(frozen=True)
class Attempt:
    """The first Newton on G∘G at a slope from the trail's prediction (`continued_orbit`).

    Attributes
    ----------
    orbit : Orbit or None
        Newton's orbit (None: it failed, or found the period-1 gait).
    search : SearchSettings
        The checks' settings (`rows_rule`: the forward rule where |λ| is large).
    """

    orbit: Orbit | None
    search: SearchSettings


def continued_orbit(section: Section, search: SearchSettings, trail: Trail,
                    forward_above: float | None) -> Attempt:
    """Newton on G∘G at ``section``'s slope from the trail's prediction (the first attempt).

    The state is the cubic through the trail's last four orbits, the starting D(G∘G) the
    parabola through the last three (:func:`predict_jacobian`); a trail whose last orbit has
    no D(G∘G) yet (its checks still running: :mod:`dynamics.design.period_two_rows`) starts
    from the cubic through the four before it (:func:`predict_lagged_jacobian`).
    """
    slope = round(math.degrees(section.walker.slope_rad), 9)
    path = _path(section, trail)
    jac = predict_lagged_jacobian(path, slope, 4)
    orbit = _orbit(section, search, predict_state(path, slope, 4), jac)
    last = path[-1].jacobian if path[-1].jacobian is not None else latest_jacobian(path[:-1])
    return Attempt(orbit, rows_rule(search, (last, jac), forward_above))


def warm_orbit(section: Section, search: SearchSettings, state: FloatArray, rule: str,
               jacobian: FloatArray | None = None) -> Attempt | None:
    """Return the first attempt from an earlier map's orbit here, if Newton takes no step.

    ``state``: that row's first state (12,), ``rule``: the DG difference rule its checks used.
    The earlier row's last Newton evaluation was G∘G at that state, so on the same foot its
    residual is again within tolerance: the orbit (z₁, z₂ = G(z₁)) is the earlier one bit for
    bit, and with the same rule so are its checks, for one G∘G (2 map calls) instead of
    Newton from the prediction. None (the calls in ``section.tally``) when Newton would have to
    move, or finds the period-1 gait; ``jacobian`` (the trail's latest D(G∘G)) is where its one
    step starts, instead of forward differences of G∘G.
    """
    twice = _Twice(section)
    res = solve_fixed_point(twice, section.restrict(state), scale=section.scale,
                            settings=dataclasses.replace(search, max_iterations=1).newton(),
                            jacobian=jacobian)
    orbit = _two_steps(section, twice, res.x, None) if res.converged and not res.iterations \
        else None
    if orbit is None:
        return None
    checks = search if rule == search.floquet_differences else dataclasses.replace(
        search, floquet_differences=rule)
    return Attempt(orbit, checks)


def continued_row(section: Section, search: SearchSettings, trail: Trail,
                  controls: tuple[int, float | None, float | None],
                  mu_fraction: tuple[float, float], *, first: Attempt | None = None
                  ) -> GaitPoint:
    """Return the continued period-2 row at ``section``'s slope (`period_two_row`).

    ``first``: its first attempt already made (`continued_orbit`); its checks, and on
    failure the intermediate slopes, are made here.
    """
    p2 = _continued(section, search, trail, controls, first=first)
    return period_two_gait_point(section, p2, search, mu_fraction)


def _continued(section: Section, search: SearchSettings, trail: Trail,
               controls: tuple[int, float | None, float | None], *, first: Attempt | None = None
               ) -> PeriodTwo:
    """Reach ``slope`` from the trail's end, through intermediate slopes on failure.

    ``controls``: (max_halvings, forward_above, dg_rtol) of :func:`period_two_row`;
    ``first``: the direct attempt when already made.
    """
    max_halvings, forward_above, dg_rtol = controls
    checking = section if dg_rtol is None else dataclasses.replace(section, rtol=dg_rtol)
    for halving in range(max_halvings + 1):
        attempt = (first or continued_orbit(section, search, trail, forward_above)
                   if halving == 0 else _halved(section, search, trail, halving, forward_above))
        if attempt is None or attempt.orbit is None:
            continue
        found = checked_period_two(checking, attempt.search, *attempt.orbit[:2], defer=True)
        if found is not None:
            return found
    return PeriodTwo(False, f"the period-2 branch from {trail[-1][0]:.4g} deg was lost")


def _halved(section: Section, search: SearchSettings, trail: Trail, halving: int,
            forward_above: float | None) -> Attempt | None:
    """Return the attempt at the slope through 2^halving − 1 intermediate ones (or None).

    Each intermediate orbit is Newton's (no checks) and carries Newton's own D(G∘G).
    """
    slope = round(math.degrees(section.walker.slope_rad), 9)
    path = _path(section, trail)
    for s in (float(v) for v in np.linspace(trail[-1][0], slope, 2 ** halving + 1)[1:-1]):
        walker = dataclasses.replace(section.walker, slope_rad=math.radians(s))
        orbit = _orbit(Section(walker, section.foot, search.rtol, tally=section.tally),
                       search, predict_state(path, s, 4), predict_jacobian(path, s, 3))
        if orbit is None:
            return None
        path.append(BranchPoint(s, orbit[2], orbit[3]))
    jac = predict_jacobian(path, slope, 3)
    orbit = _orbit(section, search, predict_state(path, slope, 4), jac)
    return Attempt(orbit, rows_rule(search, (path[-1].jacobian, jac), forward_above))


def _path(section: Section, trail: Trail) -> list[BranchPoint]:
    """Return the trail as the predictor's points, the last :data:`RESOLVED` D(G∘G)s made.

    A deferred D(G∘G) (a row's checks left it: `checked_period_two`) is computed here, its
    map calls added to ``section.tally``; an older one stays unknown (None: no prediction
    reads it).
    """
    path = []
    for i, (slope, state, matrix) in enumerate(trail):
        jac: FloatArray | None = None
        if not isinstance(matrix, DeferredJacobian):
            jac = matrix
        elif i >= len(trail) - RESOLVED:
            jac = matrix()
            section.tally.update(matrix.claim())
        path.append(BranchPoint(slope, np.asarray(state, dtype=float), jac))
    return path


@dataclass
class _Twice:
    """G∘G on the section's free coordinates (None when either step fails).

    It keeps the first step of its last evaluation, so G(z₁) at Newton's converged z₁ (whose
    G∘G was its last evaluation) costs no further step.
    """

    section: Section
    last: tuple[bytes, FloatArray | None] | None = None

    def __call__(self, z: FloatArray) -> FloatArray | None:
        """G(G(z)) (n,), remembering G(z)."""
        once = self.section(z)
        self.last = (np.asarray(z, dtype=float).tobytes(), once)
        return None if once is None else self.section(once)

    def first_step(self, z: FloatArray) -> FloatArray | None:
        """G(z): remembered when z was the last point evaluated, else one step."""
        if self.last is not None and self.last[0] == np.asarray(z, dtype=float).tobytes():
            return self.last[1]
        return self.section(z)


def _orbit(section: Section, search: SearchSettings, guess: FloatArray,
           jacobian: FloatArray | None = None) -> Orbit | None:
    """Newton on G∘G from ``guess`` (12,): (z₁, z₂ = G(z₁), state of z₁, last D(G∘G)) or None.

    The last D(G∘G) is Newton's (Broyden-updated). ``jacobian``: a D(G∘G) to start from (the
    neighbouring orbits', extrapolated). None when Newton fails or the two steps are one (the
    period-1 gait again).
    """
    twice = _Twice(section)
    res = solve_fixed_point(twice, section.restrict(guess), scale=section.scale,
                            settings=search.newton(), jacobian=jacobian)
    return _two_steps(section, twice, res.x, res.jacobian) if res.converged else None


def _two_steps(section: Section, twice: _Twice, z1: FloatArray, jacobian: FloatArray | None
               ) -> Orbit | None:
    """Return the orbit at Newton's converged ``z1`` (None: its two steps are one, or fail)."""
    z2 = twice.first_step(z1)
    apart = PeriodTwoSettings().min_separation
    if z2 is None or np.max(np.abs(z2 - z1) / section.scale) < apart:
        return None
    return z1, z2, section.lift(z1), jacobian

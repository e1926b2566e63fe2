"""Where a foot walks: the period-1 gait followed over the floor slope (issue 10, item 1).

:func:`slope_map` starts from the fixed point found at the study slope and follows it by
natural-parameter continuation over a grid of slopes, down and up from the study slope (the
two directions are independent jobs of ``map_fn``: by default two threads of this process,
:func:`thread_map`). Each grid slope's limit cycle starts from the tangent prediction
dz*/ds = (I − DG)⁻¹ ∂G/∂s of the last solved point (one plain map call there; quadratic with the
point before) and from the last two DGs extrapolated (:mod:`dynamics.design.branch_predictor`;
:func:`dynamics.find_limit_cycle` with ``guess=`` and ``jacobian=``: two Newton corrections, a
plausibility step and the exact DG of the multipliers, which is the next row's Jacobian); a
failed step is retried at half the spacing, up to ``max_halvings`` times, and then the branch
ends there. A branch that ends with a real multiplier near +1 has met a *fold* (DESIGN §4: the
fixed point and a twin merge and vanish); one whose most negative real multiplier crosses −1
between two grid slopes has a *flip* (period doubling), recorded at the linearly interpolated
slope, and where the period-1 gait is flip-unstable the period-2 gait next to it is followed
(:mod:`dynamics.design.period_two_branch`: searched from scratch where a flip begins, continued
from slope to slope after that). A prediction that lands more than ``max_jump`` scaled units
from the correction is a jump to another branch and counts as a failure.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from queue import Queue
from typing import Any

import numpy as np

from dynamics.analysis.limit_cycle import LimitCycle, find_limit_cycle
from dynamics.analysis.newton import FloatArray
from dynamics.analysis.search_settings import SearchSettings
from dynamics.analysis.section import Section
from dynamics.design.branch_predictor import (
    BranchPoint,
    predict_jacobian,
    predict_state,
    slope_tangent,
)
from dynamics.design.period_two_branch import Trail, period_two_from_record, period_two_row
from dynamics.design.walk_point import GaitPoint, evaluate_cycle
from dynamics.model.models import Walker
from footdesign import FootProfile

MapFn = Callable[[Callable[..., object], Iterable[object]], list[object]]
"""A ``map``-like callable returning a list in the order of the items (`pipeline.executor`)."""

FOLD_MULTIPLIER = 0.9
"""A branch that ends with a real multiplier above this has reached a fold (λ → +1)."""


def serial_map(fn: Callable[..., object], items: Iterable[object]) -> list[object]:
    """Return ``[fn(item) for item in items]`` in this process."""
    return [fn(item) for item in items]


def thread_map(fn: Callable[..., object], items: Iterable[object]) -> list[object]:
    """Return ``[fn(item) for item in items]`` from two threads of this process (the default).

    The gait map's integrator releases the GIL (:mod:`dynamics.simulation.integrator`), so the
    slope map's two directions run in parallel without spawning or re-importing anything; each
    job owns its data, and the results are those of :func:`serial_map`.
    """
    with ThreadPoolExecutor(max_workers=2) as pool:
        return list(pool.map(fn, items))


@dataclass(frozen=True, kw_only=True)
class SlopeMapSettings:
    """The grid and the continuation of :func:`slope_map`.

    Attributes
    ----------
    slope_range_deg : tuple of float
        The slopes mapped (deg, negative downhill), either order.
    points : int
        Grid slopes over the range (≥ 2), the study slope added when inside it.
    max_halvings : int
        Times a failed continuation step is retried at half the spacing before the branch ends.
    max_jump : float
        Largest scaled distance between prediction and correction accepted.
    period_two : bool
        Look for the period-2 gait where the period-1 gait is flip-unstable.
    friction_coefficient, friction_normal_fraction : float
        μ and the loaded-stance threshold of the friction ratio (`dynamics.friction_report`).
    """

    slope_range_deg: tuple[float, float] = (-6.0, -0.25)
    points: int = 24
    max_halvings: int = 3
    max_jump: float = 0.5
    period_two: bool = True
    friction_coefficient: float = 0.5
    friction_normal_fraction: float = 0.05

    def __post_init__(self) -> None:
        lo, hi = sorted(self.slope_range_deg)
        if not (math.isfinite(lo) and math.isfinite(hi) and -90 < lo < hi < 90):
            raise ValueError("slope_range_deg must be two different finite slopes within ±90°")
        if self.points < 2 or self.max_halvings < 0 or self.max_jump <= 0:
            raise ValueError("need points >= 2, max_halvings >= 0, max_jump > 0")

    def grid_deg(self, study_deg: float) -> FloatArray:
        """Return the grid slopes, increasing, with the study slope added when inside the range."""
        lo, hi = sorted(self.slope_range_deg)
        grid = np.round(np.linspace(lo, hi, self.points), 9)
        if lo <= study_deg <= hi:
            grid = np.sort(np.append(grid[~np.isclose(grid, study_deg, atol=1e-9)], study_deg))
        return grid


@dataclass(frozen=True)
class SlopeMap:
    """The gait over the floor slope.

    Attributes
    ----------
    study_slope_deg : float
        The slope the map started from.
    points : tuple of GaitPoint
        One period-1 row per grid slope (``found`` False where the branch did not reach), and
        a period-2 row where one was looked for, sorted by slope then branch.
    events : tuple of str
        Flips, folds and branch ends, in words with their slopes.
    map_calls : int
        Gait-map steps spent.
    jacobian_calls : int
        Of ``map_calls``, the steps that also integrated the variational equations (DG).
    seconds : float
        Wall time of the study slope's search plus each job's (a sum: the jobs may overlap).
    """

    study_slope_deg: float
    points: tuple[GaitPoint, ...]
    events: tuple[str, ...] = ()
    map_calls: int = 0
    seconds: float = 0.0
    jacobian_calls: int = 0

    def __post_init__(self) -> None:
        if not math.isfinite(self.study_slope_deg):
            raise ValueError("SlopeMap.study_slope_deg must be finite")
        keys = [(p.slope_deg, p.branch) for p in self.points]
        if keys != sorted(keys) or len(set(keys)) != len(keys):
            raise ValueError("SlopeMap.points must be sorted by slope and branch, one per pair")

    def stable_ranges_deg(self) -> list[list[float]]:
        """Return the runs of consecutive slopes with a stable gait (either branch), [from, to]."""
        slopes = sorted({p.slope_deg for p in self.points})
        stable = {p.slope_deg for p in self.points if p.stable}
        ranges: list[list[float]] = []
        for i, s in enumerate(slopes):
            if s not in stable:
                continue
            if ranges and i > 0 and slopes[i - 1] in stable:
                ranges[-1][1] = s
            else:
                ranges.append([s, s])
        return ranges

    def at(self, slope_deg: float, branch: str = "period-1") -> GaitPoint | None:
        """Return the row at one grid slope and branch (None when absent)."""
        for p in self.points:
            if p.branch == branch and math.isclose(p.slope_deg, slope_deg, abs_tol=1e-9):
                return p
        return None


@dataclass(frozen=True)
class _Solved:
    """A solved slope of the branch: the predictor's record and the limit cycle."""

    point: BranchPoint
    cycle: LimitCycle


@dataclass(frozen=True)
class _BranchJob:
    """One direction of the continuation (a picklable job for ``map_fn``)."""

    walker: Walker
    foot: FootProfile
    start: LimitCycle
    start_point: BranchPoint
    slopes_deg: tuple[float, ...]
    settings: SlopeMapSettings
    search: SearchSettings = field(default_factory=SearchSettings)
    period_two_trail: Trail = ()


@dataclass(frozen=True)
class _BranchResult:
    points: tuple[GaitPoint, ...]
    events: tuple[str, ...]
    map_calls: int
    seconds: float
    jacobian_calls: int


def slope_map(
    walker: Walker,
    foot: FootProfile,
    cycle: LimitCycle,
    *,
    settings: SlopeMapSettings | None = None,
    search: SearchSettings | None = None,
    map_fn: MapFn = thread_map,
    period_two: dict[str, Any] | None = None,
) -> SlopeMap:
    """Follow the period-1 gait ``cycle`` of ``walker`` on ``foot`` over the slope grid.

    Parameters
    ----------
    walker : CompliantBiped or RigidWalker
        The body at the study slope (``walker.slope_rad``).
    foot : FootProfile
        Both feet.
    cycle : LimitCycle
        The gait found at the study slope (a row ``found`` False everywhere when not found).
    settings : SlopeMapSettings, optional
        The grid and continuation controls.
    search : SearchSettings, optional
        Tolerances of every limit cycle.
    map_fn : callable, optional
        ``map``-like runner of the two directions (results do not depend on it): by default
        two threads (:func:`thread_map`), :func:`serial_map` in turn.
    period_two : dict, optional
        The study's own period-2 record at the study slope (``GaitStudy.period_two``; an empty
        dict: not searched there): its row is taken from it instead of searching again.

    Returns
    -------
    SlopeMap
    """
    opts, srch = settings or SlopeMapSettings(), search or SearchSettings()
    study = round(math.degrees(walker.slope_rad), 9)
    grid = [float(s) for s in opts.grid_deg(study)]
    if not cycle.found:
        rows = tuple(GaitPoint.missing(s, "period-1") for s in grid)
        return SlopeMap(study, rows, (f"no gait at the study slope {study:.3g} deg to follow",))
    down = tuple(s for s in reversed(grid) if s < study)
    up = tuple(s for s in grid if s > study)
    start = _evaluate(walker, foot, cycle, opts, srch, trail=(), search_p2=period_two is None)
    if period_two and opts.period_two:
        mu = (opts.friction_coefficient, opts.friction_normal_fraction)
        start.append(period_two_from_record(walker, foot, period_two, srch, mu))
    trail = tuple((study, r.state, r.floquet_matrix) for r in start
                  if r.branch == "period-2" and r.found)
    tangent, spent = slope_tangent(Section(walker, foot, srch.rtol), cycle.state,
                                   cycle.multipliers.matrix)
    origin = BranchPoint(study, cycle.state, cycle.multipliers.matrix, tangent)
    jobs = [_BranchJob(walker, foot, cycle, origin, d, opts, srch, trail) for d in (down, up)]
    parts: list[_BranchResult] = [r for r in map_fn(_follow_branch, jobs)
                                  if isinstance(r, _BranchResult)]
    points = sorted((*start, *(p for r in parts for p in r.points)),
                    key=lambda p: (p.slope_deg, p.branch))
    events = tuple(e for r in parts for e in r.events)
    return SlopeMap(study, tuple(points), _flips(points) + events,
                    map_calls=cycle.map_calls + spent + sum(r.map_calls for r in parts),
                    seconds=cycle.seconds + sum(r.seconds for r in parts),
                    jacobian_calls=cycle.jacobian_calls + sum(r.jacobian_calls for r in parts))


def _follow_branch(job: _BranchJob) -> _BranchResult:
    """Continue the gait over ``job.slopes_deg`` in order (one direction).

    Two threads: the period-1 continuation (:func:`_period_one_chain`: Newton, the exact DG,
    the tangent) hands each solved slope to :func:`_rows_along`, which computes its rows — the
    friction steps, and the period-2 orbit beside it (:mod:`dynamics.design.period_two_branch`:
    from the previous slope's orbit while it lasts, searched from scratch only at a new flip) —
    while the chain goes on to the next slope. Each thread's work is sequential and depends on
    the other only through the solved slopes, so the result does not depend on the timing.
    """
    t0 = time.perf_counter()
    solved: Queue[tuple[float, LimitCycle] | None] = Queue()
    with ThreadPoolExecutor(max_workers=1) as pool:
        rows = pool.submit(_rows_along, job, solved)
        try:
            missing, end, tally = _period_one_chain(job, solved)
        finally:
            solved.put(None)
        found, events = rows.result()
    points = found + missing
    calls = tally["map calls"] + sum(p.map_calls for p in points)
    jac = tally["jacobian calls"] + sum(p.jacobian_calls for p in points)
    return _BranchResult(tuple(points), tuple(events + end), calls, time.perf_counter() - t0,
                         jac)


def _period_one_chain(job: _BranchJob, out: Queue[tuple[float, LimitCycle] | None]
                      ) -> tuple[list[GaitPoint], list[str], Counter[str]]:
    """Continue the period-1 fixed point slope by slope, putting each (slope, cycle) in ``out``.

    Returns the rows of the slopes past the branch's end (not found), the event that says where
    it ended (none when it reached the last slope) and the chain's map calls.
    """
    history = [_Solved(job.start_point, job.start)]
    tally: Counter[str] = Counter()
    for i, slope in enumerate(job.slopes_deg):
        solved = _continue_to(job, history, slope, tally)
        if isinstance(solved, str):
            missing = [GaitPoint.missing(s, "period-1") for s in job.slopes_deg[i:]]
            return missing, [_branch_end(history[-1], slope, solved)], tally
        history.append(solved)
        out.put((slope, solved.cycle))
    return [], [], tally


def _rows_along(job: _BranchJob, solved: Queue[tuple[float, LimitCycle] | None]
                ) -> tuple[list[GaitPoint], list[str]]:
    """Return the rows of each solved slope from ``solved`` in order (until None), and events."""
    points: list[GaitPoint] = []
    events: list[str] = []
    trail, flipped = job.period_two_trail, job.start.multipliers.has_flip
    while (item := solved.get()) is not None:
        slope, lc = item
        rows = _evaluate(_at_slope(job.walker, slope), job.foot, lc, job.settings, job.search,
                         trail=trail, search_p2=bool(trail) or not flipped)
        p2 = next((r for r in rows if r.branch == "period-2"), None)
        if p2 is not None and not p2.found and trail:
            events.append(f"period-2 branch lost between {trail[-1][0]:.4g} and {slope:.4g} deg")
        if p2 is not None:
            trail = (*trail, (slope, p2.state, p2.floquet_matrix)) if p2.found else ()
        flipped = lc.multipliers.has_flip
        points.extend(rows)
    return points, events


def _evaluate(walker: Walker, foot: FootProfile, lc: LimitCycle, opts: SlopeMapSettings,
              search: SearchSettings, *, trail: Trail, search_p2: bool) -> list[GaitPoint]:
    """Return the rows of one solved slope: period-1, and period-2 when flip-unstable.

    ``search_p2`` False (the period-2 branch was lost and no new flip since): no period-2 row.
    """
    mu = (opts.friction_coefficient, opts.friction_normal_fraction)
    rows = [evaluate_cycle(walker, foot, lc, search=search, mu_fraction=mu)]
    if opts.period_two and search_p2 and lc.multipliers.has_flip:
        rows.append(period_two_row(walker, foot, lc.state, search, mu, trail=trail))
    return rows


def _continue_to(job: _BranchJob, history: list[_Solved], target: float,
                 tally: Counter[str]) -> _Solved | str:
    """Reach ``target`` from the last solved slope, halving the spacing on failure.

    Returns the solved target, or why the last attempt failed. ``tally`` counts the map calls
    (and those with DG) of every attempt, failed ones included.
    """
    why = ""
    for halving in range(job.settings.max_halvings + 1):
        last = history[-1].point.slope_deg
        slopes = np.linspace(last, target, 2 ** halving + 1)[1:]
        trail = list(history)
        for s in slopes:
            solved = _corrected(job, trail, float(s), tally)
            if isinstance(solved, str):
                why = f"at {s:.4g} deg: {solved}"
                break
            trail.append(solved)
        else:
            return trail[-1]
    return why


def _corrected(job: _BranchJob, trail: Sequence[_Solved], slope: float, tally: Counter[str]
               ) -> _Solved | str:
    """Solve the limit cycle at ``slope`` from the trail's prediction, and its tangent there.

    Newton starts from the tangent prediction with the extrapolated DG
    (:mod:`dynamics.design.branch_predictor`); a correction farther than ``max_jump`` from the
    prediction is a jump to another branch. On failure: why. The calls go to ``tally``.
    """
    walker = _at_slope(job.walker, slope)
    points = [t.point for t in trail]
    guess = predict_state(points, slope)
    lc = find_limit_cycle(walker, job.foot, guess, settings=job.search,
                          jacobian=predict_jacobian(points, slope))
    tally.update({"map calls": lc.map_calls, "jacobian calls": lc.jacobian_calls})
    if not lc.found:
        return lc.reason.removeprefix("no plausible period-1 gait: from the guess: ")
    section = Section(walker, job.foot, job.search.rtol)
    jump = np.abs(section.restrict(lc.state) - section.restrict(guess)) / section.scale
    if float(np.max(jump)) > job.settings.max_jump:
        return f"jumped to another branch ({float(np.max(jump)):.2g} scaled from the prediction)"
    tangent, spent = slope_tangent(section, lc.state, lc.multipliers.matrix)
    tally["map calls"] += spent
    return _Solved(BranchPoint(slope, lc.state, lc.multipliers.matrix, tangent), lc)


def _at_slope(walker: Walker, slope_deg: float) -> Walker:
    """Return the same walker on another slope."""
    return dataclasses.replace(walker, slope_rad=math.radians(slope_deg))


def _branch_end(last: _Solved, target: float, why: str) -> str:
    """Describe where and how the branch ended: a fold when a real multiplier nears +1.

    ``why``: how the last (most halved) attempt failed (a fall, flight, a spurious gait ...).
    """
    slope, lc = last.point.slope_deg, last.cycle
    lam = lc.multipliers.nontrivial
    real = lam.real[np.abs(lam.imag) < 1e-9]
    top = float(np.max(real)) if real.size else -math.inf
    kind = "fold" if top > FOLD_MULTIPLIER else "branch ends"
    return (f"{kind} between {slope:.4g} and {target:.4g} deg (largest real multiplier "
            f"{top:.3g} at {slope:.4g} deg; last attempt {why})")


def _flips(points: Sequence[GaitPoint]) -> tuple[str, ...]:
    """Where the period-1 branch's most negative real multiplier crosses −1 between rows."""
    rows = [p for p in points if p.branch == "period-1" and p.found]
    out = []
    for a, b in zip(rows, rows[1:], strict=False):
        fa, fb = a.min_real_multiplier + 1.0, b.min_real_multiplier + 1.0
        if math.isfinite(fa) and math.isfinite(fb) and fa * fb < 0:
            at = a.slope_deg + (b.slope_deg - a.slope_deg) * fa / (fa - fb)
            out.append(f"flip (period doubling) at {at:.3f} deg")
    return tuple(out)

"""Where a foot walks: the period-1 gait followed over the floor slope (issue 10, item 1).

:func:`slope_map` starts from the fixed point found at the study slope and follows it by
natural-parameter continuation over a grid of slopes, down and up from the study slope (the
two directions are independent jobs of ``map_fn``: by default two threads of this process,
:func:`thread_map`). Each grid slope's limit cycle starts from the tangent prediction
dz*/ds = (I − DG)⁻¹ ∂G/∂s of the last solved point (one plain map call there; quadratic with the
point before) and from the last two DGs extrapolated (:mod:`dynamics.design.branch_predictor`;
:func:`dynamics.find_limit_cycle` with ``guess=`` and ``jacobian=``: two Newton corrections, a
plausibility step and the exact DG of the multipliers, which is the next row's Jacobian — its
columns off the section's manifold and the slope tangent made only when a prediction reads
them, `dynamics.analysis.tangent.DeferredJacobian`: never for a row followed by a warm one); a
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
import hashlib
import math
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any

import numpy as np

from dynamics.analysis.limit_cycle import LimitCycle
from dynamics.analysis.newton import FloatArray
from dynamics.analysis.search_settings import SearchSettings
from dynamics.analysis.section import Section
from dynamics.design.branch_follow import (
    BranchJob,
    BranchResult,
    evaluate_row,
    follow_branch,
)
from dynamics.design.branch_predictor import (
    BranchPoint,
    slope_tangent,
)
from dynamics.design.period_two_branch import period_two_from_record
from dynamics.design.slope_map_period_two import (
    PeriodTwoSource,
    given_source,
    period_two_start,
)
from dynamics.design.slope_map_settings import SlopeMapSettings
from dynamics.design.walk_point import GaitPoint
from dynamics.model.models import Walker
from footdesign import FootProfile

MapFn = Callable[[Callable[..., object], Iterable[object]], list[object]]
"""A ``map``-like callable returning a list in the order of the items (`pipeline.executor`)."""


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
    foot_sha256 : str
        `foot_sha256` of the foot mapped ("" when unknown: a map read back from files): the
        rows' states (`warm_rows`) may seed a map of that foot only.
    seconds : float
        Wall time of the study slope's search plus each job's (a sum: the jobs may overlap).
    """

    study_slope_deg: float
    points: tuple[GaitPoint, ...]
    events: tuple[str, ...] = ()
    map_calls: int = 0
    seconds: float = 0.0
    jacobian_calls: int = 0
    foot_sha256: str = ""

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

    def warm_rows(self) -> list[tuple[float, str, FloatArray, str]]:
        """Return the found continued rows as ``slope_map(..., warm_rows=)`` takes them.

        (slope, branch, state (12,), DG rule) of each row with a known rule: the rows solved
        from the prediction by one Newton (the study slope's rows, a period-2 row searched
        from scratch or reached through intermediate slopes are not among them).
        """
        return [(p.slope_deg, p.branch, p.state, p.rule) for p in self.points
                if p.found and p.rule]

    def at(self, slope_deg: float, branch: str = "period-1") -> GaitPoint | None:
        """Return the row at one grid slope and branch (None when absent)."""
        for p in self.points:
            if p.branch == branch and math.isclose(p.slope_deg, slope_deg, abs_tol=1e-9):
                return p
        return None


def slope_map(
    walker: Walker,
    foot: FootProfile,
    cycle: LimitCycle,
    *,
    settings: SlopeMapSettings | None = None,
    search: SearchSettings | None = None,
    map_fn: MapFn = thread_map,
    period_two: dict[str, Any] | PeriodTwoSource | None = None,
    warm_rows: Sequence[tuple[float, str, FloatArray, str]] = (),
    warm_foot: str = "",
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
    period_two : dict or callable, optional
        The study's own period-2 record at the study slope (``GaitStudy.period_two``; an empty
        dict: not searched there): its row is taken from it instead of searching again. Or a
        `PeriodTwoSource` returning that record and its D(G∘G), called only where the
        period-2 rows need it (the gait stage passes its study still running in another
        thread: the period-1 chains start at once; ``map_fn`` must then run threads, or in
        this process).
    warm_rows : sequence of (float, str, ndarray (12,), str), optional
        An earlier map's found continued rows (slope, branch, state, DG rule:
        `SlopeMap.warm_rows`; the gait stage: the previous run's ``slope_map_states.csv``):
        each row among them is first solved from its state, Newton taking no step
        (`branch_follow`, `period_two_rows`); the same rows bit for bit on the same foot, the
        prediction's route wherever that fails.
    warm_foot : str, optional
        `foot_sha256` of the foot the ``warm_rows`` were found on: they are used only when it
        is ``foot``'s (on another foot every warm Newton would move and be discarded: ≈ 9 map
        calls a row for nothing, measured on the compass gait's stale states).

    Returns
    -------
    SlopeMap
    """
    opts, srch = settings or SlopeMapSettings(), search or SearchSettings()
    study = round(math.degrees(walker.slope_rad), 9)
    digest = foot_sha256(foot)
    grid = [float(s) for s in opts.grid_deg(study)]
    if not cycle.found:
        return _not_followed(study, grid)
    followed = _followed((walker, foot, cycle), (opts, srch), grid, period_two=period_two,
                         map_fn=map_fn, warm_rows=tuple(warm_rows if warm_foot == digest else ()))
    return dataclasses.replace(followed, foot_sha256=digest)


def _not_followed(study_deg: float, grid: Sequence[float]) -> SlopeMap:
    """Return the map of a study slope without a gait: a missing period-1 row at each slope."""
    rows = tuple(GaitPoint.missing(s, "period-1") for s in grid)
    return SlopeMap(study_deg, rows,
                    (f"no gait at the study slope {study_deg:.3g} deg to follow",))


def _followed(gait: tuple[Walker, FootProfile, LimitCycle],
              settings: tuple[SlopeMapSettings, SearchSettings], grid: Sequence[float], *,
              period_two: dict[str, Any] | PeriodTwoSource | None, map_fn: MapFn,
              warm_rows: tuple[tuple[float, str, FloatArray, str], ...]) -> SlopeMap:
    """Return the map from a found study cycle: the study slope's rows and both directions'.

    Parameters
    ----------
    gait : (Walker, FootProfile, LimitCycle)
        The body at the study slope, its feet and the found gait there (`slope_map`).
    settings : (SlopeMapSettings, SearchSettings)
        The grid and continuation controls; the tolerances of every limit cycle.
    grid : sequence of float
        The grid's slopes (deg), the study slope's among them or not.
    period_two, map_fn, warm_rows
        As in `slope_map` (``warm_rows`` already kept only for this foot).

    Returns
    -------
    SlopeMap
        Without its ``foot_sha256``.
    """
    (walker, foot, cycle), (opts, srch) = gait, settings
    study = round(math.degrees(walker.slope_rad), 9)
    down = tuple(s for s in reversed(grid) if s < study)
    up = tuple(s for s in grid if s > study)
    with ThreadPoolExecutor(max_workers=1) as pool:
        start = _study_rows(pool, (walker, foot, cycle), (opts, srch), period_two)
        source, trail, deferred = period_two_start(study, start, period_two, opts.period_two)
        origin, spent = _origin(walker, foot, cycle, (opts, srch), study)
        rows_search = dataclasses.replace(srch, floquet_directions=opts.floquet_directions,
                                          floquet_differences=opts.floquet_differences)
        jobs = [BranchJob(walker, foot, cycle, origin, d, opts, rows_search, trail, deferred,
                          warm_rows) for d in (down, up)]
        parts = [r for r in map_fn(follow_branch, jobs) if isinstance(r, BranchResult)]
        here = start.result() if isinstance(start, Future) else start
    return _assembled(study, here, parts, cycle, spent)


def foot_sha256(foot: FootProfile) -> str:
    """Return a digest of what the gait map reads of ``foot`` (its points and support table)."""
    table = foot.table
    digest = hashlib.sha256(repr((foot.kind, foot.smoothing_rad)).encode())
    for values in (foot.xy_m, table.gamma_rad, table.rho_m, table.h_m, table.dh_m,
                   table.arc_length_m, table.ankle_x_m):
        digest.update(np.ascontiguousarray(values, dtype=float).tobytes())
    return digest.hexdigest()


def _study_rows(pool: ThreadPoolExecutor, gait: tuple[Walker, FootProfile, LimitCycle],
                settings: tuple[SlopeMapSettings, SearchSettings],
                period_two: dict[str, Any] | PeriodTwoSource | None
                ) -> list[GaitPoint] | Future[list[GaitPoint]]:
    """Return the study slope's rows, or their future when the study gives the period-2 row.

    Without ``period_two`` the map searches the period-2 orbit there itself, and the rows'
    trail starts from it: the rows now. With it, neither branch needs the study slope's rows
    (their friction steps, the period-2 row from the study's record: `period_two_from_record`,
    waiting for the record), so they are computed in ``pool`` beside the branches, off the
    critical path; the same rows either way.
    """
    (walker, foot, cycle), (opts, srch) = gait, settings
    if period_two is None:
        return evaluate_row(walker, foot, cycle, opts, srch, trail=(), search_p2=True)
    source = given_source(period_two) if isinstance(period_two, dict) else period_two

    def rows() -> list[GaitPoint]:
        out = evaluate_row(walker, foot, cycle, opts, srch, trail=(), search_p2=False)
        if opts.period_two and (record := source()[0]):
            mu = (opts.friction_coefficient, opts.friction_normal_fraction)
            out.append(period_two_from_record(walker, foot, record, srch, mu))
        return out

    return pool.submit(rows)


def _origin(walker: Walker, foot: FootProfile, cycle: LimitCycle,
            settings: tuple[SlopeMapSettings, SearchSettings], study_deg: float
            ) -> tuple[BranchPoint, int]:
    """Return the branches' first point and the map calls its slope tangent spent.

    The point is the study slope's cycle with its slope tangent, at the period-1 rows' rtol.
    """
    opts, srch = settings
    section = Section(walker, foot, opts.period_one_search(srch).rtol)
    tangent, spent = slope_tangent(section, cycle.state, cycle.multipliers.matrix)
    return BranchPoint(study_deg, cycle.state, cycle.multipliers.matrix, tangent), spent


def _assembled(study_deg: float, start: Sequence[GaitPoint], parts: Sequence[BranchResult],
               cycle: LimitCycle, tangent_calls: int) -> SlopeMap:
    """Return the map of the study slope's rows and both directions' results, with its costs."""
    points = sorted((*start, *(p for r in parts for p in r.points)),
                    key=lambda p: (p.slope_deg, p.branch))
    events = tuple(e for r in parts for e in r.events)
    return SlopeMap(study_deg, tuple(points), _flips(points) + events,
                    map_calls=cycle.map_calls + tangent_calls + sum(r.map_calls for r in parts),
                    seconds=cycle.seconds + sum(r.seconds for r in parts),
                    jacobian_calls=cycle.jacobian_calls + sum(r.jacobian_calls for r in parts))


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

"""The rows of the slope map's branches: what each solved slope of a direction gives.

:func:`rows_along` (the second thread of :func:`dynamics.design.branch_follow.follow_branch`:
each solved slope's friction row and its period-2 row, :class:`PeriodTwoRows`) and
:func:`evaluate_row` (one slope's rows at once); :func:`at_slope` places the walker on a slope.
"""

from __future__ import annotations

import dataclasses
import math
from collections import Counter
from concurrent.futures import ThreadPoolExecutor
from queue import Queue
from typing import TYPE_CHECKING

from dynamics.analysis.limit_cycle import LimitCycle
from dynamics.analysis.search_settings import SearchSettings
from dynamics.design.period_two_branch import Trail, period_two_row
from dynamics.design.period_two_rows import PeriodTwoRows
from dynamics.design.slope_map_settings import SlopeMapSettings
from dynamics.design.walk_point import GaitPoint, evaluate_cycle
from dynamics.model.models import Walker
from footdesign import FootProfile

if TYPE_CHECKING:
    from dynamics.design.branch_follow import BranchJob


def rows_along(job: BranchJob, solved: Queue[tuple[float, LimitCycle, str] | None]
               ) -> tuple[list[GaitPoint], list[str], Counter[str]]:
    """Return the rows of each solved slope from ``solved`` in order (until None), and events.

    The period-1 rows (friction) here; the period-2 rows by :class:`PeriodTwoRows`, each row's
    checks in a thread of their own beside the next row's Newton. Also the map calls of the
    Newton solves it dropped.
    """
    points: list[GaitPoint] = []
    period_one = job.settings.period_one_search(job.search)
    mu = (job.settings.friction_coefficient, job.settings.friction_normal_fraction)
    with ThreadPoolExecutor(max_workers=1) as pool:
        trail = job.period_two_trail if job.deferred_trail is None else job.deferred_trail()
        rows = PeriodTwoRows(job.walker, job.foot, job.settings, job.search, pool, trail,
                             job.start.multipliers.has_flip, warm_rows=job.warm_rows)
        while (item := solved.get()) is not None:
            slope, lc, rule = item
            points.append(dataclasses.replace(evaluate_cycle(
                at_slope(job.walker, slope), job.foot, lc, search=period_one, mu_fraction=mu),
                rule=rule))
            rows.add(slope, lc)
        rows.settle()
    return points + rows.points, rows.events, rows.dropped


def evaluate_row(walker: Walker, foot: FootProfile, lc: LimitCycle, opts: SlopeMapSettings,
                 search: SearchSettings, *, trail: Trail, search_p2: bool,
                 period_one: SearchSettings | None = None) -> list[GaitPoint]:
    """Return the rows of one solved slope: period-1, and period-2 when flip-unstable.

    ``search_p2`` False (the period-2 branch was lost and no new flip since): no period-2 row;
    ``period_one``: the period-1 row's settings (its friction steps' rtol; default ``search``).
    """
    mu = (opts.friction_coefficient, opts.friction_normal_fraction)
    rows = [evaluate_cycle(walker, foot, lc, search=period_one or search, mu_fraction=mu)]
    if opts.period_two and search_p2 and lc.multipliers.has_flip:
        rows.append(period_two_row(walker, foot, lc.state, search, mu, trail=trail,
                                   forward_above=opts.forward_above,
                                   dg_rtol=opts.period_two_dg_rtol))
    return rows


def at_slope(walker: Walker, slope_deg: float) -> Walker:
    """Return the same walker on another slope."""
    return dataclasses.replace(walker, slope_rad=math.radians(slope_deg))

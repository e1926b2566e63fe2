"""The period-2 rows of one direction of the slope map, two slopes in flight (issue 11).

A continued period-2 row (:mod:`dynamics.design.period_two_branch`) is two stages: Newton on
G∘G from the trail's prediction (:func:`continued_orbit`: the next row needs its orbit), then
its checks — the two recorded DG steps, the multipliers, the plausibility and the friction
ratio (:func:`continued_row`), D(G∘G) deferred (`PeriodTwo.completion`: made when a
prediction first reads it, never before a warm row) — of which the next row needs only
D(G∘G), as Newton's starting Jacobian. So the next row's Newton starts from the D(G∘G) of the
rows before the last one, extrapolated two spacings (:func:`dynamics.design.branch_predictor.
predict_lagged_jacobian`), while the last row's checks run beside it in another thread; it
then waits for them. The branch's rows were a chain of Newton + checks + Newton + checks …
(the slope map's critical path: ARCHITECTURE §dynamics, "The slope map's critical path");
now each row's checks overlap the next row's Newton.

Every row is the same function of the rows before it whatever the threads' timing: a row's
Newton always starts from the trail without the last row's D(G∘G) once four are known
before it (before that it waits: a lagged constant or secant two spacings out costs more
Newton, measured 14 → 28 map calls at the second row), and when the last row's checks
reject its orbit (the row is retried through an intermediate slope there, or the branch is
lost) the Newton made beside them is dropped — its map calls still counted — and redone from
the trail as it now is (none when the branch is lost). The cost: Newton on G∘G from the
lagged cubic takes as many iterations as from the current parabola on the bundled example's
rows, one more (2 map calls) on a few of `human_foot`'s.
"""

from __future__ import annotations

import dataclasses
import math
from collections import Counter
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from dynamics.analysis.limit_cycle import LimitCycle
from dynamics.analysis.newton import FloatArray
from dynamics.analysis.search_settings import SearchSettings
from dynamics.analysis.section import Section
from dynamics.design.period_two_branch import (
    Attempt,
    Trail,
    continued_orbit,
    continued_row,
    period_two_row,
    warm_orbit,
)
from dynamics.design.slope_map_settings import SlopeMapSettings
from dynamics.design.walk_point import GaitPoint
from dynamics.model.models import Walker
from footdesign import FootProfile

LAG_AFTER = 4
"""A row's Newton starts beside the last row's checks once this many rows before the last have
their D(G∘G) (the lagged cubic through four); before that it waits for them."""


@dataclass(frozen=True)
class _Pending:
    """A continued row whose checks are running: its slope, Newton's state, the row to come.

    ``newton``: whether its first Newton found an orbit (else its state is NaN, and the next
    row waits for it: it is retried through an intermediate slope, or lost).
    """

    slope_deg: float
    state: FloatArray
    row: Future[GaitPoint]
    newton: bool
    rule: str = ""


@dataclass
class PeriodTwoRows:
    """The period-2 rows of one direction, fed solved slopes in order (:meth:`add`).

    Attributes
    ----------
    walker, foot, settings, search
        The body at the study slope, the feet, the map's settings, the rows' search settings.
    pool : ThreadPoolExecutor
        Runs the checks (one worker: they are taken in order).
    trail : Trail
        The rows followed so far whose checks are done (empty: the branch is lost or not met).
    flipped : bool
        Whether the last solved slope's period-1 gait was flip-unstable (a new flip starts a
        cold search).
    points, events : list
        The period-2 rows and the "lost" events, in slope order.
    dropped : Counter
        Map calls (and DG steps) of the Newton solves dropped after a rejected row.
    """

    walker: Walker
    foot: FootProfile
    settings: SlopeMapSettings
    search: SearchSettings
    pool: ThreadPoolExecutor
    trail: Trail = ()
    flipped: bool = False
    points: list[GaitPoint] = field(default_factory=list)
    events: list[str] = field(default_factory=list)
    dropped: Counter[str] = field(default_factory=Counter)
    pending: _Pending | None = None
    warm_rows: tuple[tuple[float, str, FloatArray, str], ...] = ()

    def add(self, slope_deg: float, lc: LimitCycle) -> None:
        """Take the slope's period-1 cycle: start its period-2 row, if it needs one.

        A continued row of ``warm_rows`` (an earlier map's) first takes its Newton from the
        earlier orbit (`warm_orbit`), beside the last row's checks whatever the trail's length:
        it needs no D(G∘G) of the rows before it.
        """
        wanted = self.settings.period_two and lc.multipliers.has_flip
        warm = self._warm(slope_deg) if wanted and (self.trail or self.pending) else None
        if warm is None and not (wanted and self.pending is not None and self.pending.newton
                                 and len(self.trail) >= LAG_AFTER):
            self.settle()
        if warm is not None:
            self._continue_warm(slope_deg, *warm)
        elif wanted and (self.trail or self.pending is not None):
            self._continue(slope_deg)
        elif wanted and not self.flipped:
            self._record(slope_deg, period_two_row(
                self._at(slope_deg), self.foot, lc.state, self.search, self._mu(),
                forward_above=self.settings.forward_above,
                dg_rtol=self.settings.period_two_dg_rtol))
        self.flipped = lc.multipliers.has_flip

    def settle(self) -> bool:
        """Wait for the running checks and record their row; whether its orbit was Newton's.

        False when the checks rejected the orbit (the row then comes from intermediate slopes,
        or the branch is lost there): a Newton made beside them is void.
        """
        if self.pending is None:
            return True
        pending, self.pending = self.pending, None
        row = pending.row.result()
        newton = row.found and np.array_equal(row.state, pending.state)
        self._record(pending.slope_deg, dataclasses.replace(row, rule=pending.rule)
                     if newton else row)
        return newton

    def _warm(self, slope_deg: float) -> tuple[Section, Attempt] | None:
        """Return the slope's first attempt from ``warm_rows`` (None: no row, or Newton moves).

        Newton's one step, if it must move, starts from the trail's latest D(G∘G) when that is
        known, forward differences when it is deferred (`PeriodTwo.completion`: a warm row
        accepted needs none).
        """
        row = next((r for r in self.warm_rows if r[1] == "period-2"
                    and math.isclose(r[0], slope_deg, abs_tol=1e-9)), None)
        if row is None:
            return None
        section = Section(self._at(slope_deg), self.foot, self.search.rtol)
        latest = next((m for _, _, m in reversed(self.trail) if m is not None), None)
        attempt = warm_orbit(section, self.search, row[2], row[3],
                             latest if isinstance(latest, np.ndarray) else None)
        if attempt is None:
            self.dropped.update(section.tally)
            return None
        return section, attempt

    def _continue_warm(self, slope_deg: float, section: Section, attempt: Attempt) -> None:
        """Check the warm attempt once the last row's checks are in (`_continue` otherwise).

        When those checks rejected the last orbit, the rows go on as without a warm start: the
        warm Newton is dropped (counted) and the slope's Newton made from the trail, if any.
        """
        if self.pending is not None and not self.settle():
            self.dropped.update(section.tally)
            if self.trail:
                self._continue(slope_deg)
            return
        self._check(slope_deg, section, attempt)

    def _continue(self, slope_deg: float) -> None:
        """Newton at the slope from the trail (beside the running checks), then its checks."""
        trail = self.trail + (() if self.pending is None else
                              ((self.pending.slope_deg, self.pending.state, None),))
        section = Section(self._at(slope_deg), self.foot, self.search.rtol)
        attempt = continued_orbit(section, self.search, trail, self.settings.forward_above)
        if self.pending is not None and not self.settle():
            self.dropped.update(section.tally)
            if not self.trail:
                return
            section = Section(self._at(slope_deg), self.foot, self.search.rtol)
            attempt = continued_orbit(section, self.search, self.trail,
                                      self.settings.forward_above)
        self._check(slope_deg, section, attempt)

    def _check(self, slope_deg: float, section: Section, attempt: Attempt) -> None:
        """Run the row's checks in the pool (the next row's Newton goes on meanwhile)."""
        controls = (1, self.settings.forward_above, self.settings.period_two_dg_rtol)
        row = self.pool.submit(continued_row, section, self.search, self.trail, controls,
                               self._mu(), first=attempt)
        state = (np.full(12, np.nan) if attempt.orbit is None
                 else np.asarray(attempt.orbit[2], dtype=float))
        self.pending = _Pending(slope_deg, state, row, attempt.orbit is not None,
                                attempt.search.floquet_differences)

    def _record(self, slope_deg: float, row: GaitPoint) -> None:
        """Add a finished period-2 row; extend the trail, or end it with a "lost" event."""
        if not row.found and self.trail:
            self.events.append(f"period-2 branch lost between {self.trail[-1][0]:.4g} and "
                               f"{slope_deg:.4g} deg")
        matrix = row.floquet_matrix if row.completion is None else row.completion
        self.trail = (*self.trail, (slope_deg, row.state, matrix)) if row.found else ()
        self.points.append(row)

    def _at(self, slope_deg: float) -> Walker:
        """Return the walker on another slope."""
        return dataclasses.replace(self.walker, slope_rad=math.radians(slope_deg))

    def _mu(self) -> tuple[float, float]:
        """(μ, loaded-stance fraction) of the friction ratio."""
        return self.settings.friction_coefficient, self.settings.friction_normal_fraction

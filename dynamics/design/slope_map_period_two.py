"""Where a slope map's period-2 branch starts: the study's own record, or the map's own row.

The gait stage's study searches the period-2 orbit at the study slope; the slope map
(:mod:`dynamics.design.slope_map`) takes its record instead of searching again, either known
already (a dict) or from a `PeriodTwoSource` read in the rows' threads when first needed
(:class:`DeferredTrail`), and starts the branch's trail (:mod:`dynamics.design.period_two_branch`)
from it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import Future
from dataclasses import dataclass
from typing import Any

import numpy as np

from dynamics.analysis.newton import FloatArray
from dynamics.design.period_two_branch import Trail
from dynamics.design.walk_point import GaitPoint

PeriodTwoSource = Callable[[], tuple[dict[str, Any], FloatArray | None]]
"""Returns the study's period-2 record at the study slope (``GaitStudy.period_two``) and D(G∘G)
at its first state (``GaitStudy.period_two_matrix``, None when unknown); it may block until a
study running in another thread has it."""


def period_two_start(study_deg: float, start: Sequence[GaitPoint] | Future[list[GaitPoint]],
                     period_two: dict[str, Any] | PeriodTwoSource | None, wanted: bool
                     ) -> tuple[PeriodTwoSource | None, Trail, DeferredTrail | None]:
    """Where the period-2 branch starts: the study's record (its source), or the map's own row.

    Returns the record's source (None: the map searched the study slope's row itself, in
    ``start``, then a list), the trail known now, and the trail to read from the source in the
    rows' threads (None unless ``period_two`` is a `PeriodTwoSource` and period-2 rows are
    wanted).
    """
    if period_two is None:
        assert not isinstance(start, Future)
        return None, tuple((study_deg, r.state, r.floquet_matrix) for r in start
                           if r.branch == "period-2" and r.found), None
    if isinstance(period_two, dict):
        trail = study_trail(study_deg, period_two, None) if wanted else ()
        return given_source(period_two), trail, None
    return period_two, (), DeferredTrail(study_deg, period_two) if wanted else None


def given_source(record: dict[str, Any]) -> PeriodTwoSource:
    """Return the source of a record already known (without its D(G∘G))."""
    return lambda: (record, None)


def study_trail(study_deg: float, record: dict[str, Any], matrix: FloatArray | None) -> Trail:
    """Return the period-2 trail that starts at the study slope (empty: no orbit there)."""
    if not record.get("found"):
        return ()
    return ((study_deg, np.asarray(record["states"], dtype=float)[0], matrix),)


@dataclass(frozen=True)
class DeferredTrail:
    """The study slope's period-2 trail, read from a `PeriodTwoSource` when first needed."""

    study_deg: float
    source: PeriodTwoSource

    def __call__(self) -> Trail:
        """Wait for the source and return the trail (`study_trail`)."""
        return study_trail(self.study_deg, *self.source())

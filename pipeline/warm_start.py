"""What a recomputed stage may start from in its own last output (`Stage.warm_start`).

The gait stage's search is the first half-second of ``--force gait`` (issue 11): from the
seeds it takes ≈ 50 map calls, from the previous run's fixed point 3 (Newton converges at once
on the same foot; on a similar one in a few iterations). Its period-2 search likewise (the
slope map's period-2 rows wait for it): ≈ 60 map calls from the flip eigenvector, 6 from the
previous run's orbit. A hint is only ever a starting point: `dynamics.find_limit_cycle` and
`dynamics.analysis.period_two.find_period_two` check the gait it leads to like any other and
fall back to the search from the seeds (the flip eigenvector). It is read only when the
previous output was made with the same parameters (walker, slope, search settings, study):
another walker's gait could lead Newton to another branch than the search would take.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dynamics.design.gait_analysis import read_warm_rows
from dynamics.model.state import STATE_NAMES
from pipeline.cache import canonical_json, read_manifest


@dataclass(frozen=True)
class PreviousGait:
    """Where a recomputed gait may start: the previous run's orbits (DESIGN §7 state order).

    Attributes
    ----------
    fixed_point : ndarray, shape (12,)
        The period-1 fixed point (``gait.json`` ``fixed_point``).
    period_two : ndarray, shape (12,), or None
        The period-2 orbit's first state (``gait.json`` ``period_two.states[0]``); None when
        no period-2 orbit was found (or none was looked for).
    slope_map_rows : tuple of (float, str, ndarray (12,), str)
        The slope map's found continued rows (``slope_map_states.csv``:
        `dynamics.design.gait_analysis.read_warm_rows`); empty when the file is missing or
        unreadable (the map then predicts every row as usual).
    slope_map_foot : str
        The `dynamics.design.slope_map.foot_sha256` of the foot those rows were found on: the
        map takes them only for that foot.
    """

    fixed_point: NDArray[np.float64]
    period_two: NDArray[np.float64] | None = None
    slope_map_rows: tuple[tuple[float, str, NDArray[np.float64], str], ...] = ()
    slope_map_foot: str = ""

    def __post_init__(self) -> None:
        for state in (self.fixed_point, self.period_two):
            if state is not None and (np.shape(state) != (12,) or not np.all(np.isfinite(state))):
                raise ValueError("PreviousGait: states must be 12 finite numbers")


def previous_gait(folder: Path, params: Any) -> PreviousGait | None:
    """Return the orbits of the gait last written to ``folder``, if they may seed this one.

    The gait stage's `Stage.warm_start` (``folder`` and ``params`` as for
    `previous_fixed_point`). None when the previous ``gait.json`` cannot seed this run
    (`previous_fixed_point` is None); its ``period_two`` None when the record holds no usable
    orbit (the period-2 search then starts from the flip eigenvector as usual).
    """
    gait = _previous_record(folder, params)
    fixed = None if gait is None else _fixed_point(gait)
    if gait is None or fixed is None:
        return None
    try:
        record = gait["period_two"]
        first = np.asarray(record["states"], dtype=float)[0] if record["found"] is True else None
    except (ValueError, KeyError, TypeError, IndexError):
        first = None
    usable = first is not None and first.shape == (12,) and bool(np.all(np.isfinite(first)))
    try:
        rows, foot = read_warm_rows(folder)
    except (OSError, ValueError):
        rows, foot = [], ""
    return PreviousGait(fixed, first if usable else None, tuple(rows), foot)


def previous_fixed_point(folder: Path, params: Any) -> NDArray[np.float64] | None:
    """Return the fixed point of the gait last written to ``folder``, if it may seed this one.

    Parameters
    ----------
    folder : Path
        The gait stage's folder (``<data>/<video>/gait``).
    params : Any
        This run's gait-stage parameters (the stage's ``params``).

    Returns
    -------
    (12,) ndarray or None
        The previous ``gait.json`` fixed point (DESIGN §7 order) when its manifest records the
        same parameters and a gait was found; None otherwise (no folder, another walker or
        search, no gait, unreadable files: the search from the seeds then runs as usual).
    """
    gait = _previous_record(folder, params)
    return None if gait is None else _fixed_point(gait)


def _previous_record(folder: Path, params: Any) -> dict[str, Any] | None:
    """Return the previous ``gait.json`` when its manifest records ``params``; else None."""
    manifest = read_manifest(folder)
    if manifest is None or canonical_json(manifest.get("params")) != canonical_json(params):
        return None
    try:
        gait = json.loads((folder / "gait.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return gait if isinstance(gait, dict) else None


def _fixed_point(gait: dict[str, Any]) -> NDArray[np.float64] | None:
    """Return a found gait's fixed point (DESIGN §7 order) from its record, or None."""
    try:
        state = np.array([float(gait["fixed_point"][k]) for k in STATE_NAMES])
    except (ValueError, KeyError, TypeError):
        return None
    return state if gait.get("found") is True and np.all(np.isfinite(state)) else None

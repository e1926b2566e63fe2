"""`GaitAnalysis`: the gait study with its slope map — the artifact of the ``gait`` stage.

It is a `dynamics.GaitStudy` (every field and file of it, so whatever reads a study reads this)
plus the `SlopeMap` (DESIGN §7):

``gait.json``
    the study's keys, and ``slope_deg`` (the study slope), ``stable_slope_ranges_deg`` (list of
    [from, to], deg) and ``slope_map`` (``events``, ``map_calls``, ``seconds``, the grid range).
``slope_map.csv``
    ``slope_deg, branch, found, max_abs_multiplier, stable, step_length_m, step_period_s,
    speed_m_s, max_friction_ratio`` and ``min_real_multiplier`` (the flip indicator).
``slope_map_states.csv``
    ``slope_deg, branch, rule, foot_sha256`` (`SlopeMap.foot_sha256`) and the 12 state
    columns (DESIGN §7 order, 17 digits; period-2: the orbit's first state) of each found
    continued row (`SlopeMap.warm_rows`): where a
    recomputed map starts those rows (`read_warm_rows`, `pipeline.warm_start`).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np

from dynamics.analysis.newton import FloatArray
from dynamics.analysis.study_artifact import GaitStudy, json_ready
from dynamics.design.slope_map import SlopeMap
from dynamics.design.walk_point import GaitPoint
from dynamics.model.state import STATE_NAMES
from footdesign.csv_table import read_table, write_rows

STATES_FILE = "slope_map_states.csv"
STATES_COLUMNS = ("slope_deg", "branch", "rule", "foot_sha256", *STATE_NAMES)
SLOPE_MAP_COLUMNS = ("slope_deg", "branch", "found", "max_abs_multiplier", "stable",
                     "step_length_m", "step_period_s", "speed_m_s", "max_friction_ratio",
                     "min_real_multiplier")


@dataclass(frozen=True)
class GaitAnalysis(GaitStudy):
    """A `GaitStudy` and the slope map of its gait (module docstring).

    Attributes
    ----------
    slope_map : SlopeMap or None
        The gait over the floor slope (None: not mapped; the files then say so with an empty
        table and no stable range).
    """

    slope_map: SlopeMap | None = None

    @classmethod
    def of(cls, study: GaitStudy, slope_map: SlopeMap | None) -> GaitAnalysis:
        """Attach a slope map to a study."""
        values = {f.name: getattr(study, f.name) for f in fields(GaitStudy)}
        return cls(**values, slope_map=slope_map)

    @property
    def study(self) -> GaitStudy:
        """The plain study (without the slope map)."""
        return GaitStudy(**{f.name: getattr(self, f.name) for f in fields(GaitStudy)})

    @property
    def stable_slope_ranges_deg(self) -> list[list[float]]:
        """Slope ranges with a stable gait ([] when unmapped or nowhere stable)."""
        return self.slope_map.stable_ranges_deg() if self.slope_map is not None else []

    def summary(self) -> dict[str, Any]:
        """Return the ``gait.json`` content: the study's keys and the slope map's."""
        out = super().summary()
        m = self.slope_map
        out["slope_deg"] = None if m is None else m.study_slope_deg
        out["stable_slope_ranges_deg"] = self.stable_slope_ranges_deg
        out["slope_map"] = {} if m is None else {
            "events": list(m.events), "map_calls": m.map_calls, "seconds": m.seconds}
        return out

    def save(self, directory: Path) -> None:
        """Write the study's files, the extended ``gait.json`` and ``slope_map.csv``."""
        super().save(directory)
        text = json.dumps(json_ready(self.summary()), indent=2, allow_nan=False)
        (Path(directory) / "gait.json").write_text(text + "\n", encoding="utf-8")
        rows = [] if self.slope_map is None else [
            {**p.row(), "min_real_multiplier": p.min_real_multiplier}
            for p in self.slope_map.points]
        write_rows(Path(directory) / "slope_map.csv", rows, SLOPE_MAP_COLUMNS,
                   float_format="%.10g")
        warm = [] if self.slope_map is None else self.slope_map.warm_rows()
        write_rows(Path(directory) / STATES_FILE,
                   [{"slope_deg": s, "branch": branch, "rule": rule,
                     "foot_sha256": self.slope_map.foot_sha256 if self.slope_map else "",
                     **dict(zip(STATE_NAMES, state.tolist(), strict=True))}
                    for s, branch, state, rule in warm], STATES_COLUMNS, float_format="%.17g")

    @classmethod
    def load(cls, directory: Path) -> GaitAnalysis:
        """Read what :meth:`save` wrote."""
        directory = Path(directory)
        study = GaitStudy.load(directory)
        info = json.loads((directory / "gait.json").read_text(encoding="utf-8"))
        if info.get("slope_deg") is None:
            return cls.of(study, None)
        table = read_table(directory / "slope_map.csv", SLOPE_MAP_COLUMNS)
        points = tuple(_point({name: table[name][i] for name in SLOPE_MAP_COLUMNS})
                       for i in range(len(table["slope_deg"])))
        rec = info.get("slope_map", {})
        smap = SlopeMap(float(info["slope_deg"]), points, tuple(rec.get("events", ())),
                        int(rec.get("map_calls", 0)), float(rec.get("seconds", 0.0)))
        return cls.of(study, smap)


def _point(row: dict[str, str]) -> GaitPoint:
    """Read a slope-map row back (without the state, which the CSV does not keep).

    ``row``: the fields' text; an empty number is NaN (a row without a gait).
    """
    num = {k: _float(row[k]) for k in SLOPE_MAP_COLUMNS[3:] if k != "stable"}
    return GaitPoint(float(row["slope_deg"]), row["branch"], _bool(row["found"]),
                     _bool(row["stable"]), num["max_abs_multiplier"],
                     num["min_real_multiplier"], num["step_length_m"], num["step_period_s"],
                     num["speed_m_s"], num["max_friction_ratio"])


def _float(text: str) -> float:
    """Read a CSV number (an empty field: NaN)."""
    return float(text) if text else math.nan


def _bool(text: str) -> bool:
    """Read a CSV boolean (``True`` / ``False``)."""
    return text.strip() == "True"


def read_warm_rows(directory: Path) -> tuple[list[tuple[float, str, FloatArray, str]], str]:
    """Return the rows :meth:`GaitAnalysis.save` wrote to ``slope_map_states.csv``, and their foot.

    As ``slope_map(..., warm_rows=, warm_foot=)`` takes them: (slope, branch, state (12,),
    rule) of each found continued row, and the `foot_sha256` they were found on ("" without
    rows). Raises OSError or ValueError (a missing or malformed file, rows of several feet).
    """
    table = read_table(Path(directory) / STATES_FILE, STATES_COLUMNS)
    feet = set(table["foot_sha256"])
    if len(feet) > 1:
        raise ValueError(f"{STATES_FILE}: rows of {len(feet)} feet")
    out = []
    for i, slope in enumerate(table["slope_deg"]):
        state = np.array([float(table[name][i]) for name in STATE_NAMES])
        if table["branch"][i] not in ("period-1", "period-2") or not np.all(np.isfinite(state)) \
                or table["rule"][i] not in ("central", "forward"):
            raise ValueError(f"{STATES_FILE}: row {i + 1} is not a found continued row")
        out.append((float(slope), str(table["branch"][i]), state, str(table["rule"][i])))
    return out, next(iter(feet), "")

"""`GaitAnalysis`: the gait study with its slope map — the artifact of the ``gait`` stage.

It is a `dynamics.GaitStudy` (every field and file of it, so whatever reads a study reads this)
plus the `SlopeMap` (DESIGN §7):

``gait.json``
    the study's keys, and ``slope_deg`` (the study slope), ``stable_slope_ranges_deg`` (list of
    [from, to], deg) and ``slope_map`` (``events``, ``map_calls``, ``seconds``, the grid range).
``slope_map.csv``
    ``slope_deg, branch, found, max_abs_multiplier, stable, step_length_m, step_period_s,
    speed_m_s, max_friction_ratio`` and ``min_real_multiplier`` (the flip indicator).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from dynamics.analysis.study_artifact import GaitStudy, json_ready
from dynamics.design.slope_map import SlopeMap
from dynamics.design.walk_point import GaitPoint
from footdesign.csv_table import read_table, write_rows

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

"""`FootDesign`: the artifact of the ``design`` stage (DESIGN §7 ``design/``).

Files written by :meth:`FootDesign.save` into one directory:

``foot.csv``, ``curvature.csv``, ``rollover.csv``, ``foot.svg``, ``foot.dxf``, ``foot.stl``
    The designed foot, as ``foot/`` writes the fitted one (`footdesign.FootFit.save`; the STL
    extruded to ``width_m``).
``gait.json`` (+ ``forces.csv``, ``steps.csv``, ``portrait.csv``, ``slope_map.csv``)
    Its gait study, with the same keys as ``gait/gait.json`` and its slope-map row at the study
    slope (`dynamics.design.GaitAnalysis`).
``design.json``
    ``found``, ``reason``, ``path_rmse_m``, ``max_path_error_m`` (vs the measured path),
    ``target_max_abs_multiplier``, ``slope_deg``, ``evaluations``, ``seconds``, ``tradeoff``
    (list of {``path_rmse_m``, ``max_abs_multiplier``, ``stable``}), and ``chosen`` (its index),
    ``design_variables`` (named θ), ``anchor`` (rocker radius and centre x, m), ``map_calls``,
    ``segments``, ``multiplier_check``, ``max_friction_ratio``, ``stable_means`` (the verdict's
    definition, `dynamics.design.checked`) and ``rechecked`` (each foot studied: path RMS,
    max |λ|, converged starts of how many, slips, confirmed, reason).
``paths.csv``
    ``x_m, y_m`` of the measured path and the fitted and designed feet's ankles at the samples.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from dynamics.analysis.newton import FloatArray
from dynamics.design.family import FootFamily
from dynamics.design.gait_analysis import GaitAnalysis, json_ready
from dynamics.design.optimise import DesignTrace
from dynamics.design.path_error import ReferencePath, path_error
from footdesign import FootFit, FootProfile
from footdesign.csv_table import float_matrix, read_table, write_table
from footdesign.export import write_stl
from footdesign.fit.project import model_path

STABLE_MEANS = ("re-solved period-1 gait with max |multiplier| <= target, no slip in the loaded "
                "stance, multipliers agreeing two ways within 1e-3; converged perturbed starts "
                "reported and preferred (ties), not required")
"""``design.json`` ``stable_means``: what ``found`` asserts (`dynamics.design.checked`)."""

PATH_COLUMNS = ("measured_x_m", "measured_y_m", "fitted_x_m", "fitted_y_m", "designed_x_m",
                "designed_y_m")


@dataclass(frozen=True)
class FootDesign:
    """A designed foot, its gait and the trade-off that led to it.

    Attributes
    ----------
    found : bool
        Whether the design meets the margin, the friction limit and the bounds and passed its
        re-check.
    reason : str
        Why not ("" when found).
    foot : FootProfile
        The designed foot (the best one found when not ``found``).
    gait : GaitAnalysis
        Its gait study.
    summary : dict
        The ``design.json`` content (module docstring).
    paths : ndarray, shape (n, 6)
        The :data:`PATH_COLUMNS`.
    width_m : float
        Extrusion width of ``foot.stl`` (m).
    """

    found: bool
    reason: str
    foot: FootProfile
    gait: GaitAnalysis
    summary: dict[str, Any] = field(default_factory=dict)
    paths: FloatArray = field(default_factory=lambda: np.empty((0, len(PATH_COLUMNS))))
    width_m: float = 0.05

    def __post_init__(self) -> None:
        if self.found == bool(self.reason):
            raise ValueError("FootDesign: a reason exactly when not found")
        if self.paths.ndim != 2 or self.paths.shape[1] != len(PATH_COLUMNS):
            raise ValueError(f"FootDesign.paths must have {len(PATH_COLUMNS)} columns")
        if not self.width_m > 0:
            raise ValueError("FootDesign.width_m must be positive")

    @classmethod
    def of(cls, *, found: bool, reason: str, family: FootFamily, trace: DesignTrace,
           gait: GaitAnalysis, reference: ReferencePath, target: float,
           multiplier_check: dict[str, float], width_m: float = 0.05,
           rechecked: list[dict[str, object]] | None = None,
           foot: FootProfile | None = None) -> FootDesign:
        """Assemble the artifact from the optimiser's trace and the design's study.

        ``foot`` is the foot that was studied (the member cut to its gait's contact angles,
        `dynamics.design.trim`); by default the family's member itself.
        """
        design = trace.design
        foot = foot if foot is not None else family.foot(design.theta)
        summary = {
            "found": found, "reason": reason,
            "path_rmse_m": design.path.rmse_m, "max_path_error_m": design.path.max_m,
            "target_max_abs_multiplier": target,
            "slope_deg": None if gait.slope_map is None else gait.slope_map.study_slope_deg,
            "evaluations": trace.evaluations, "seconds": trace.seconds,
            "tradeoff": [{"path_rmse_m": p.path.rmse_m,
                          "max_abs_multiplier": p.max_abs_multiplier,
                          "stable": bool(p.max_abs_multiplier < 1.0),
                          "fraction": p.fraction, "max_friction_ratio": p.max_friction_ratio}
                         for p in trace.points],
            "chosen": trace.chosen,
            "design_variables": dict(zip(family.names, map(float, design.theta), strict=True)),
            "anchor": {"radius_m": trace.anchor[0], "centre_x_m": trace.anchor[1]},
            "map_calls": trace.map_calls, "segments": list(trace.segments),
            "multiplier_check": multiplier_check,
            "max_friction_ratio": design.max_friction_ratio,
            "stable_means": STABLE_MEANS,
            "rechecked": list(rechecked or []),
        }
        paths = _paths(family.base, foot, reference)
        return cls(found, reason, foot, gait, summary, paths, width_m)

    def save(self, directory: Path) -> None:
        """Write the ``design/`` files (module docstring) into ``directory``."""
        directory = Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        FootFit.from_profile(self.foot, source="design").save(directory)
        write_stl(self.foot, directory / "foot.stl", width_m=self.width_m)
        self.gait.save(directory)
        text = json.dumps(json_ready(self.summary | {"width_m": self.width_m}), indent=2,
                          allow_nan=False)
        (directory / "design.json").write_text(text + "\n", encoding="utf-8")
        write_table(directory / "paths.csv", dict(zip(PATH_COLUMNS, np.asarray(self.paths).T,
                                                      strict=True)), float_format="%.10g")

    @classmethod
    def load(cls, directory: Path) -> FootDesign:
        """Read what :meth:`save` wrote."""
        directory = Path(directory)
        summary = json.loads((directory / "design.json").read_text(encoding="utf-8"))
        width = float(summary.pop("width_m"))
        foot = FootFit.load(directory).profile
        paths = float_matrix(read_table(directory / "paths.csv", PATH_COLUMNS), PATH_COLUMNS)
        return cls(bool(summary["found"]), str(summary.get("reason") or ""), foot,
                   GaitAnalysis.load(directory), summary, paths, width)


def _paths(fitted: FootProfile, designed: FootProfile, ref: ReferencePath) -> FloatArray:
    """Measured path and both feet's ankles at the samples' angles on their own paths."""
    cols = [ref.x_m, ref.y_m]
    for foot in (fitted, designed):
        err = path_error(foot.table, ref)
        x, y, _, _ = model_path(foot.table, err.offset_m, err.gamma_rad)
        cols += [np.asarray(x, float), np.asarray(y, float)]
    return np.column_stack(cols)

"""The design stage's computation (`pipeline.stages.design_stage`): its start and its artifact.

`run_design` re-solves the gait stage's fixed point and runs `dynamics.design.design_and_check`
from the fitted foot's measured mean path (`reference_path`); `load_foot_design` reads the
``design/`` artifact. Re-exported by `pipeline.stages`.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from dynamics import CompliantBiped, find_limit_cycle
from pipeline.errors import PipelineError
from pipeline.params import DesignParams, GaitParams
from pipeline.runner import ProgressFn

if TYPE_CHECKING:  # the design's and the foot fit's modules: imported where they run
    from dynamics.design import FootDesign, ReferencePath
    from dynamics.design.gait_analysis import GaitAnalysis
    from footdesign import FootFit

MapFn = Any
"""A ``map``-like callable (`pipeline.executor.JobRunner.map`)."""

DESIGN_PHASES = 2
"""The design stage's phases: the trade-off traced, the design re-checked."""


def load_foot_design(directory: Path) -> FootDesign:
    """Read the ``design/`` artifact (`dynamics.design.FootDesign.load`, imported on first use)."""
    from dynamics.design import FootDesign

    return FootDesign.load(directory)


def run_design(foot: FootFit, gait: GaitAnalysis, p: dict[str, Any], map_fn: MapFn,
               progress: ProgressFn) -> FootDesign:
    """Design from the fitted foot's gait (``p``: the design, study and search parts)."""
    from dynamics.design import DesignSettings, design_and_check

    design: DesignParams = p["design"]
    study: GaitParams = p["study"]
    if not gait.found:
        raise PipelineError(f"design: the foot has no gait at the study slope to start from "
                            f"({gait.reason})")
    walker = CompliantBiped(**study.biped_kwargs())
    cycle = find_limit_cycle(walker, foot.profile, gait.fixed_point, settings=p.get("search"))
    if not cycle.found:
        raise PipelineError(f"design: the gait stage's fixed point does not solve again "
                            f"({cycle.reason})")
    settings = DesignSettings(**design.design_kwargs(),
                              friction_coefficient=study.friction_coefficient,
                              friction_normal_fraction=study.friction_normal_fraction)
    phases = iter(range(1, DESIGN_PHASES + 1))
    progress(0, DESIGN_PHASES)
    return design_and_check(
        walker, foot.profile, reference_path(foot), cycle, settings=settings,
        search=p.get("search"), study=study.study_kwargs(), map_fn=map_fn,
        progress=lambda _m: progress(next(phases, DESIGN_PHASES), DESIGN_PHASES),
        width_m=design.width_m,
    )  # fmt: skip


def reference_path(foot: FootFit, samples: int = 60) -> ReferencePath:
    """Return the measured mean path the design follows (a given foot: its own rolling path)."""
    from dynamics.design import ReferencePath

    if foot.path is not None and foot.gamma_rad is not None:
        return ReferencePath(foot.path.x_m, foot.path.y_m, foot.gamma_rad)
    lo, hi = foot.roll_range_rad
    return ReferencePath.of_foot(foot.profile, np.linspace(lo, hi, samples))

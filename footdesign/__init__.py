"""pose2foot ``footdesign``: convex feet, how they roll (Eqs. 7–12), and fitting one to data.

Public API
----------
FootProfile
    An immutable convex foot in CS-2 with its support-function table.
SupportTable
    h(γ), h′(γ), h″(γ) of a convex foot on a uniform grid (exact between nodes).
rollover, RolloverResult
    The ankle path and contact of a foot rolling without slip.
FootError and subclasses
    One-line errors for unusable feet and trajectories.
fit_foot, FitParams, FootFit, FitReport, MeasuredPath, AnklePath
    Inverse rollover (issue 4): the convex foot whose rolling reproduces an ankle path.
fit_foot_stances, FitUncertainty, Plausibility, PlausibilityParams
    The joint robust fit of every stance, its stance bootstrap and plausibility (issue 9).
"""

from typing import TYPE_CHECKING

from footdesign.lazy import lazy_exports

# Eager: the function ``rollover`` shares its module's name, and importing a submodule sets the
# package's attribute of that name, so a lazy ``rollover`` would become the module.
from footdesign.rollover import RolloverResult, rollover

if TYPE_CHECKING:
    from footdesign.errors import (
        FitWarning,
        FootError,
        InvalidProfileError,
        NonConvexProfileError,
        ProfileFileError,
        TrajectoryError,
    )
    from footdesign.fit import (
        AnklePath,
        FitParams,
        FitReport,
        FitUncertainty,
        FootFit,
        MeasuredPath,
        fit_foot,
        fit_foot_stances,
    )
    from footdesign.plausibility import Plausibility, PlausibilityParams
    from footdesign.profile import FootProfile
    from footdesign.support_table import SupportTable, uniform_grid

_EXPORTS = {
    "footdesign.errors": (
        "FitWarning", "FootError", "InvalidProfileError", "NonConvexProfileError",
        "ProfileFileError", "TrajectoryError"
    ),
    "footdesign.fit.params": ("AnklePath", "FitParams", "MeasuredPath"),
    "footdesign.fit.result": ("FitReport", "FootFit"),
    "footdesign.fit.bootstrap": ("FitUncertainty",),
    "footdesign.fit.core": ("fit_foot",),
    "footdesign.fit.stances": ("fit_foot_stances",),
    "footdesign.plausibility": ("Plausibility", "PlausibilityParams"),
    "footdesign.profile": ("FootProfile",),
    "footdesign.support_table": ("SupportTable", "uniform_grid"),
}
"""Where each public name lives: imported on first use (PEP 562), not with the package."""

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = [
    "AnklePath",
    "FitParams",
    "FitReport",
    "FitUncertainty",
    "FitWarning",
    "FootError",
    "FootFit",
    "FootProfile",
    "InvalidProfileError",
    "MeasuredPath",
    "NonConvexProfileError",
    "Plausibility",
    "PlausibilityParams",
    "ProfileFileError",
    "RolloverResult",
    "SupportTable",
    "TrajectoryError",
    "fit_foot",
    "fit_foot_stances",
    "rollover",
    "uniform_grid",
]

"""Where a foot walks and a foot designed to walk stably (issue 10).

slope_map, SlopeMap, SlopeMapSettings, GaitPoint, thread_map, serial_map
    The period-1 gait (and period-2 next to a flip) followed over the floor slope.
GaitAnalysis
    A `dynamics.GaitStudy` with its slope map: the ``gait/`` artifact.
FootFamily, ReferencePath, path_error
    The convex feet around a fitted one, and their distance from the measured ankle path.
design_foot, DesignSettings, DesignTrace, TradeoffPoint
    The trade-off from the fitted foot to stable rockers, and the chosen design.
design_and_check, FootDesign
    The design stage's computation (design, then the full gait study of the design) and its
    artifact (``design/``).
"""

from typing import TYPE_CHECKING

from dynamics.design.path_error import (  # eager: path_error and slope_map share their
    PathError,  # modules' names (a submodule import would shadow a lazy name)
    ReferencePath,
    path_error,
)
from dynamics.design.slope_map import (
    SlopeMap,
    SlopeMapSettings,
    serial_map,
    slope_map,
    thread_map,
)
from dynamics.design.walk_point import GaitPoint
from footdesign.lazy import lazy_exports

if TYPE_CHECKING:
    from dynamics.design.checked import design_and_check, multiplier_check
    from dynamics.design.family import FootFamily
    from dynamics.design.gait_analysis import GaitAnalysis
    from dynamics.design.optimise import DesignSettings, DesignTrace, TradeoffPoint, design_foot
    from dynamics.design.result import FootDesign

_EXPORTS = {
    "dynamics.design.checked": ("design_and_check", "multiplier_check"),
    "dynamics.design.family": ("FootFamily",),
    "dynamics.design.gait_analysis": ("GaitAnalysis",),
    "dynamics.design.optimise": ("DesignSettings", "DesignTrace", "TradeoffPoint", "design_foot"),
    "dynamics.design.result": ("FootDesign",),
}
"""The design's names, imported on first use (PEP 562): the gait stage's slope map does not
import the design's modules (the fit's and the exports' through `FootDesign`)."""

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = [
    "DesignSettings",
    "DesignTrace",
    "FootDesign",
    "FootFamily",
    "GaitAnalysis",
    "GaitPoint",
    "PathError",
    "ReferencePath",
    "SlopeMap",
    "SlopeMapSettings",
    "TradeoffPoint",
    "design_and_check",
    "design_foot",
    "multiplier_check",
    "path_error",
    "serial_map",
    "slope_map",
    "thread_map",
]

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

from dynamics.design.checked import design_and_check, multiplier_check
from dynamics.design.family import FootFamily
from dynamics.design.gait_analysis import GaitAnalysis
from dynamics.design.optimise import DesignSettings, DesignTrace, TradeoffPoint, design_foot
from dynamics.design.path_error import PathError, ReferencePath, path_error
from dynamics.design.result import FootDesign
from dynamics.design.slope_map import (
    SlopeMap,
    SlopeMapSettings,
    serial_map,
    slope_map,
    thread_map,
)
from dynamics.design.walk_point import GaitPoint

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

"""Inverse rollover: the convex foot whose rolling reproduces a measured ankle path (issue 4).

Public API: :func:`fit_foot`, :class:`FitParams`, :class:`FootFit`, :class:`FitReport`,
:class:`AnklePath` (protocol), :class:`MeasuredPath`; and (issue 9) :func:`fit_foot_stances`,
the joint robust fit of every stance with its :class:`FitUncertainty` and plausibility.
"""

from typing import TYPE_CHECKING

from footdesign.lazy import lazy_exports

if TYPE_CHECKING:
    from footdesign.fit.core import fit_foot
    from footdesign.fit.params import AnklePath, FitParams, MeasuredPath
    from footdesign.fit.result import FitReport, FootFit
    from footdesign.fit.stances import fit_foot_stances
    from footdesign.fit.uncertainty import FitUncertainty

_EXPORTS = {
    "footdesign.fit.uncertainty": ("FitUncertainty",),
    "footdesign.fit.core": ("fit_foot",),
    "footdesign.fit.params": ("AnklePath", "FitParams", "MeasuredPath"),
    "footdesign.fit.result": ("FitReport", "FootFit"),
    "footdesign.fit.stances": ("fit_foot_stances",),
}
"""Where each public name lives: imported on first use (PEP 562), not with the package."""

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = ["AnklePath", "FitParams", "FitReport", "FitUncertainty", "FootFit", "MeasuredPath",
           "fit_foot", "fit_foot_stances"]

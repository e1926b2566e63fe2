"""The plausibility check's records: what it reads of a fit and what it says of the foot.

:class:`FitEvidence` (the fit's angles, errors, bootstrap SDs and L/R comparison that
:func:`footdesign.plausibility.assess` reads besides the shape) and :class:`Plausibility` (its
measures and verdict, the plausibility keys of ``fit.json``, DESIGN §7). Both are re-exported
by :mod:`footdesign.plausibility`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from footdesign.plausibility_confidence import LEVELS

FloatArray = NDArray[np.float64]

#: ``fit.json`` keys of the SDs the verdict used (length, ankle height, roll-over radius).
SD_KEYS = ("foot_length_sd_m", "ankle_height_sd_m", "rollover_radius_sd_m")


def _sds(info: dict[str, Any]) -> tuple[float, float, float]:
    """Return the SDs of the verdict read back (NaN: null, or a ``fit.json`` without them)."""
    values = [info.get(key) for key in SD_KEYS]
    out = [math.nan if v is None else float(v) for v in values]
    return out[0], out[1], out[2]


@dataclass(frozen=True, kw_only=True)
class Plausibility:
    """The measures of the check and its verdict (``fit.json``, DESIGN §7).

    Attributes
    ----------
    foot_length_m, ankle_height_m, rollover_radius_m : float
        Heel-to-toe x extent of the profile, ankle above its lowest point, roll-over radius (m).
    heel_xy_m, toe_xy_m : (float, float)
        Heel and toe points in CS-2 (m).
    plausible : bool
        No check of the foot failed (the ends' uncertainty does not count, nor a measure out
        of its range within its uncertainty).
    warnings : tuple of str
        One line per failed check, then one per measure near a limit of its range
        (:func:`footdesign.plausibility_measures.check_range`), then the statements of what the
        data cannot fix (the length; each end, :func:`footdesign.plausibility_ends.end_warnings`).
    confidence : str or None
        ``"good"``, ``"uncertain"`` or ``"poor"``: how far the data pin the foot down
        (:func:`footdesign.plausibility_confidence.judge_confidence`; None: a ``fit.json``
        written before it).
    confidence_reasons : tuple of str
        Why the level is below ``"good"``, one line each.
    measure_sd_m : (float, float, float)
        The 1-SD uncertainties of length, ankle height and roll-over radius the verdict used
        (m; the stance bootstrap's raised to the keypoint-noise floor,
        :func:`footdesign.plausibility_measures.measure_sd_m`; NaN: none, the ranges applied
        as they are). ``fit.json``: ``foot_length_sd_m``, ``ankle_height_sd_m``,
        ``rollover_radius_sd_m`` (null for NaN).
    """

    foot_length_m: float
    ankle_height_m: float
    rollover_radius_m: float
    heel_xy_m: tuple[float, float]
    toe_xy_m: tuple[float, float]
    plausible: bool
    warnings: tuple[str, ...] = field(default=())
    confidence: str | None = None
    confidence_reasons: tuple[str, ...] = field(default=())
    measure_sd_m: tuple[float, float, float] = (math.nan, math.nan, math.nan)

    def __post_init__(self) -> None:
        """Check the confidence level."""
        if self.confidence is not None and self.confidence not in LEVELS:
            raise ValueError(f"Plausibility: confidence {self.confidence!r} not in {LEVELS}")

    def to_json(self) -> dict[str, Any]:
        """Return the plausibility keys of ``fit.json``."""
        return {"foot_length_m": self.foot_length_m, "ankle_height_m": self.ankle_height_m,
                "heel_xy_m": list(self.heel_xy_m), "toe_xy_m": list(self.toe_xy_m),
                "rollover_radius_m": self.rollover_radius_m, "plausible": self.plausible,
                "warnings": list(self.warnings), "confidence": self.confidence,
                "confidence_reasons": list(self.confidence_reasons)} | {
                    key: (v if math.isfinite(v) else None)
                    for key, v in zip(SD_KEYS, self.measure_sd_m, strict=True)}

    @classmethod
    def from_json(cls, info: dict[str, Any]) -> Plausibility | None:
        """Read the keys back (None when ``fit.json`` has none)."""
        if info.get("plausible") is None:
            return None
        return cls(foot_length_m=info["foot_length_m"], ankle_height_m=info["ankle_height_m"],
                   rollover_radius_m=info["rollover_radius_m"],
                   heel_xy_m=tuple(info["heel_xy_m"]), toe_xy_m=tuple(info["toe_xy_m"]),
                   plausible=bool(info["plausible"]), warnings=tuple(info["warnings"]),
                   confidence=info.get("confidence"),
                   confidence_reasons=tuple(info.get("confidence_reasons") or ()),
                   measure_sd_m=_sds(info))


@dataclass(frozen=True, kw_only=True)
class FitEvidence:
    """What the fit adds to the shape: its angles, errors and the L/R comparison.

    Attributes
    ----------
    gamma_rad : (n,) array
        The samples' foot angles (rad).
    rmse_m, free_noise_m : float
        Fit RMS, and the noise one free smooth path through the stances leaves (m; NaN: unknown).
    side_gap_z : float
        Largest |h_L − h_R| over the combined SD (NaN: not compared).
    heel_sd_m, toe_sd_m : float
        Bootstrap SDs of the heel and toe points (m; NaN: no bootstrap).
    stance : (n,) int array, optional
        Each sample's stance (samples of a stance in time order): with it, the length check
        knows which angles only the stances' first and last samples reach
        (:func:`footdesign.plausibility_ends.inner_range_rad`).
    profile_sd_max_m : float
        Largest bootstrap SD of h(γ) (m; NaN: no bootstrap).
    legs : tuple of str
        Each stance's leg (``"L"``/``"R"``/``"?"``; empty: not known), for ``confidence``.
    data_notes : tuple of str
        Statements about the input that bend the foot's geometry (the pipeline passes the
        keypoints stage's non-square pixels), each a reason for ``"uncertain"``.
    keypoint_noise_m : float
        The keypoints' noise SD per coordinate in the stances' metres (the trajectory
        stage's stance ``noise_sd_m``, :func:`footdesign.plausibility_noise.
        stance_keypoint_noise_m`; NaN: unknown, no floor): it sets the least SD of each end
        (:func:`footdesign.plausibility_noise.end_noise_floor_m`) and of each measure
        (:func:`footdesign.plausibility_noise.measure_noise_floor_m`).
    measure_sd_m : (float, float, float)
        The stance bootstrap's SDs of the foot length, ankle height and roll-over radius
        (m; NaN: no bootstrap), :class:`footdesign.fit.uncertainty.FitUncertainty`'s.
    side_end_gap_m : (float, float)
        The left foot's minus the right foot's contact x (m), each side refitted alone, at the
        first and the last foot angle both sides reach (NaN: not compared): for
        ``confidence`` (:meth:`footdesign.plausibility_confidence.EndEvidence.side_sd_m`).
    """

    gamma_rad: FloatArray
    rmse_m: float
    free_noise_m: float
    side_gap_z: float = math.nan
    heel_sd_m: float = math.nan
    toe_sd_m: float = math.nan
    stance: NDArray[np.intp] | None = None
    profile_sd_max_m: float = math.nan
    legs: tuple[str, ...] = ()
    data_notes: tuple[str, ...] = ()
    keypoint_noise_m: float = math.nan
    measure_sd_m: tuple[float, float, float] = (math.nan, math.nan, math.nan)
    side_end_gap_m: tuple[float, float] = (math.nan, math.nan)

"""Inputs of :func:`footdesign.fit_foot`: the measured ankle path and the fit's parameters.

The path is a stance's ankle trajectory in the ground frame (DESIGN §2): x along the ground from
the first sample, y above the ground, and the stance leg's angle θ from the vertical (positive
when the hip is ahead of the ankle). Any object with those three arrays will do (the keypoints
package's ``StanceTrajectories.mean``, say); :class:`MeasuredPath` is the concrete one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

#: Orientation rules (DESIGN §3: the path fixes the foot only up to a rotation about the ankle).
ORIENTATIONS = ("leg_angle", "flat_at_vertical")
#: Rules choosing the roughness penalty's weight.
SMOOTHING_RULES = ("auto", "gcv", "discrepancy")
#: Losses of the joint fit (:func:`footdesign.fit_foot_stances`).
LOSSES = ("huber", "linear")


class AnklePath(Protocol):
    """A stance's ankle path: arrays ``x_m``, ``y_m``, ``leg_angle_rad`` of one shape (n,)."""

    @property
    def x_m(self) -> NDArray[np.float64]:
        """Ankle ground x from the first sample (m), shape (n,)."""
        ...

    @property
    def y_m(self) -> NDArray[np.float64]:
        """Ankle height above the ground (m), shape (n,)."""
        ...

    @property
    def leg_angle_rad(self) -> NDArray[np.float64]:
        """Stance-leg angle θ (rad, DESIGN §2 sign), shape (n,)."""
        ...


@dataclass(frozen=True, eq=False)
class MeasuredPath:
    """A concrete :class:`AnklePath` (for tests and scripts); arrays are copied read-only.

    Attributes
    ----------
    x_m, y_m : (n,) arrays
        Ankle position in the ground frame (m).
    leg_angle_rad : (n,) array
        Stance-leg angle θ (rad).
    """

    x_m: FloatArray
    y_m: FloatArray
    leg_angle_rad: FloatArray

    def __post_init__(self) -> None:
        """Copy the arrays as 1-D float64 and freeze them (shapes are checked by the fit)."""
        for name in ("x_m", "y_m", "leg_angle_rad"):
            arr = np.array(getattr(self, name), dtype=float).ravel()
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @classmethod
    def from_arrays(cls, x_m: ArrayLike, y_m: ArrayLike, leg_angle_rad: ArrayLike) -> MeasuredPath:
        """Build a path from array-likes (m, m, rad)."""
        return cls(np.asarray(x_m, float), np.asarray(y_m, float),
                   np.asarray(leg_angle_rad, float))


@dataclass(frozen=True, kw_only=True)
class FitParams:
    """Parameters of the inverse-rollover fit (built by the pipeline from a TOML table).

    Attributes
    ----------
    knot_spacing_rad : float
        Spacing of the curvature knots in foot angle (rad), rounded to a multiple of the support
        table's 0.05° cell. Default 1°: a sole's curvature changes over tens of degrees (Fig. 5),
        so 1° knots represent it far below the noise, and ~100 unknowns for a stance keep the
        fit well below 1 s. Where the curvature leaves or reaches 0 (the heel and toe edges)
        every table node within one spacing is a knot, so the roll range is resolved to a cell.
    orientation : str
        ``"leg_angle"``: the constant rotation that best matches the measured leg angle (γ = θ,
        DESIGN §2); ``"flat_at_vertical"``: the foot flat (h′(0) = 0) when the leg is vertical.
    smoothing : str
        ``"gcv"`` (generalised cross-validation), ``"discrepancy"`` (residual = noise level) or
        ``"auto"`` (default): the discrepancy principle at the mean's standard error when the
        path carries a stance-to-stance spread (``x_sd_m``, ``y_sd_m``, ``stance_count`` ≥ 2),
        GCV otherwise (:mod:`footdesign.fit.noise` gives the reasons).
    max_iterations : int
        Outer iterations (curvature least squares ↔ foot-angle re-assignment).
    smoothing_iterations : int
        Iterations in which the roughness weight is re-chosen; it is then held fixed, so the
        remaining alternation descends one objective and converges.
    angle_tolerance_rad : float
        Stop when no sample's foot angle moves by more than this (rad).
    detect_pivots : bool
        Choose where rolling begins and ends (the heel and toe edges) by GCV model selection
        (:mod:`footdesign.fit.edges`) before the final iterations; otherwise the curvature's
        own zeros decide.
    min_samples : int
        Fewest samples accepted.
    backward_tolerance_sigma : float
        A backward ankle move larger than this many noise SDs is an error (no rigid foot does it).
    partial_stance_fraction : float
        Joint fit only: a stance whose ankle moves back beyond that tolerance keeps its longest
        consistent run of samples (:func:`footdesign.fit.inverse.rollable_run`) when the run
        holds at least this fraction of them; otherwise the stance is left out.
    loss : str
        Joint fit (:func:`~footdesign.fit_foot_stances`) only: ``"huber"`` (default; Huber's
        loss by reweighting, :mod:`footdesign.fit.robust`) or ``"linear"`` (least squares).
    huber_k : float
        Huber's threshold in robust noise SDs (1.345: 95 % efficiency on Gaussian noise).
    height_offset_sd_m : float
        Prior SD of each stance's own height offset in the joint fit (m): a ground line or a
        local scale a few millimetres off for that stance (default 3 mm).
    support_stances : int
        The joint fit's sole spans the foot angles reached by at least this many stances
        (default 2); beyond, the foot pivots on its heel or toe (one stance's ends, maybe an
        event a frame off, do not make the foot longer).
    max_radius_m : float
        Joint fit: the sole's largest radius of curvature (m; default 1.5 m, 1.5 L). A human
        sole is far flatter nowhere (≈ 0.3 L roll-over, Adamczyk et al. 2006); a larger ρ over
        a degree or two is a spike — a long flat facet the data cannot see.
    pivot_search : bool
        Joint fit: choose where the sole ends (heel and toe pivots beyond) by leave-one-stance-
        out cross-validation when λ is frozen (:mod:`footdesign.fit.pivots`; default on).
    leg_tie : bool
        Joint fit: tie each sample's foot angle to its measured leg angle up to a constant per
        stance, with the SD the residuals give (:mod:`footdesign.fit.leg_tie`; default on):
        the ankle path alone leaves the stretch of the angles nearly free.
    bootstrap_replicates : int
        Stance-bootstrap replicates of the joint fit's uncertainty (0: none); each resamples
        the stances with replacement and refits, warm-started from the full fit.
    bootstrap_iterations : int
        Alternations of each replicate (its λ and knots are the full fit's).
    bootstrap_seed : int
        Seed of the resampling.
    """

    knot_spacing_rad: float = math.radians(1.0)
    orientation: str = "leg_angle"
    smoothing: str = "auto"
    max_iterations: int = 50
    smoothing_iterations: int = 12
    angle_tolerance_rad: float = 1e-5
    detect_pivots: bool = False
    min_samples: int = 10
    backward_tolerance_sigma: float = 6.0
    partial_stance_fraction: float = 0.7
    loss: str = "huber"
    huber_k: float = 1.345
    height_offset_sd_m: float = 0.003
    support_stances: int = 2
    max_radius_m: float = 1.5
    pivot_search: bool = True
    leg_tie: bool = True
    bootstrap_replicates: int = 30
    bootstrap_iterations: int = 4
    bootstrap_seed: int = 0

    def __post_init__(self) -> None:
        """Check choices and ranges (``ValueError`` with the field's name)."""
        if self.orientation not in ORIENTATIONS:
            raise ValueError(f"FitParams.orientation must be one of {ORIENTATIONS}")
        if self.smoothing not in SMOOTHING_RULES:
            raise ValueError(f"FitParams.smoothing must be one of {SMOOTHING_RULES}")
        if not 0.0 < self.knot_spacing_rad <= math.radians(10.0):
            raise ValueError("FitParams.knot_spacing_rad must be in (0, 10°]")
        if min(self.max_iterations, self.smoothing_iterations) < 1 or self.min_samples < 4:
            raise ValueError("FitParams: iteration counts ≥ 1 and min_samples ≥ 4 are required")
        if self.angle_tolerance_rad <= 0.0 or self.backward_tolerance_sigma <= 0.0:
            raise ValueError("FitParams tolerances must be positive")
        if not 0.0 < self.partial_stance_fraction <= 1.0:
            raise ValueError("FitParams.partial_stance_fraction must be in (0, 1]")
        if self.loss not in LOSSES:
            raise ValueError(f"FitParams.loss must be one of {LOSSES}")
        if not (self.huber_k > 0.0 and self.height_offset_sd_m > 0.0 and self.max_radius_m > 0.0):
            raise ValueError("FitParams.huber_k, height_offset_sd_m, max_radius_m must be > 0")
        if self.support_stances < 1 or self.bootstrap_iterations < 1:
            raise ValueError("FitParams.support_stances and bootstrap_iterations must be ≥ 1")
        if self.bootstrap_replicates in (1,) or self.bootstrap_replicates < 0:
            raise ValueError("FitParams.bootstrap_replicates must be 0 (none) or ≥ 2")
        if self.bootstrap_seed < 0:
            raise ValueError("FitParams.bootstrap_seed must be ≥ 0")

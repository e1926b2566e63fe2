"""The ``[gait]`` table's study parameters, with the paper's defaults (Table I, Sec. IV).

The ``[keypoints]`` and ``[trajectory]`` tables map onto `keypoints.params`, ``[foot]`` onto
`footdesign.FitParams`, and ``[gait]`` onto `GaitParams` plus `dynamics.SearchSettings` (see
`pipeline.stages`).
Each is frozen and keyword-only; its fields are the keys of the matching ``--config`` table and
``__post_init__`` checks their physical ranges (`pipeline.config.check_bounds`). These are hashed
into the stages' cache keys, so a field's meaning must not change without a stage version bump.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from pipeline.config import bounded, check_bounds
from pipeline.errors import ConfigError


@dataclass(frozen=True, kw_only=True)
class GaitParams:
    """The Table I compliant biped, friction and the study's sizes (paper Sec. IV).

    Attributes
    ----------
    hip_mass_kg, natural_length_m, slope_deg, damping_n_s_m, stiffness_n_m : float
        Table I M, L_nat, α (negative: downhill), b, k.
    mass_height_m, leg_mass_kg, gravity_m_s2 : float
        Table I l and m, and g.
    friction_coefficient : float
        Static friction μ for the slip verdict (Fig. 7).
    friction_normal_fraction : float
        The verdict covers the stance carrying at least this fraction of the peak normal load
        (`dynamics.analysis.friction`: below it the foot is lifting off, and slides; reported
        apart).
    steps, perturbed_starts : int
        Steps simulated from each perturbed start (Fig. 6: 100 from 4).
    force_steps : int
        Steps over which ground reaction forces are reported (Fig. 7: 5).
    perturbation : float
        Size of each start's offset from the fixed point, as a fraction of the section's
        coordinate scales (`dynamics.study_gait`).
    seed : int
        Seed of the perturbation directions.
    period_two : bool
        Look for a period-2 gait when the period-1 gait is flip-unstable (DESIGN §4).
    slope_map_deg : tuple of float
        The slopes over which the gait is followed (`dynamics.design.slope_map`), deg.
    slope_map_points : int
        Grid slopes over that range (the study slope is added).
    warm_start : bool
        When the gait is computed again with the same parameters (``--force gait``, another
        foot), Newton starts from the previous run's fixed point before the search from the
        seeds (`dynamics.find_limit_cycle` ``warm_start``): a starting point only, checked like
        any other; false: always the search from the seeds.
    """

    hip_mass_kg: float = bounded(80.0, gt=0.0)
    natural_length_m: float = bounded(0.98, gt=0.0)
    slope_deg: float = bounded(-3.0, abs_lt=90.0)
    damping_n_s_m: float = bounded(800.0, ge=0.0)
    stiffness_n_m: float = bounded(25_000.0, gt=0.0)
    mass_height_m: float = bounded(0.0, ge=0.0)
    leg_mass_kg: float = bounded(2.8, gt=0.0)
    gravity_m_s2: float = bounded(9.81, gt=0.0)
    friction_coefficient: float = bounded(0.5, gt=0.0)
    friction_normal_fraction: float = bounded(0.05, gt=0.0, lt=1.0)
    steps: int = bounded(100, ge=1)
    perturbed_starts: int = bounded(4, ge=1)
    force_steps: int = bounded(5, ge=1)
    perturbation: float = bounded(0.1, gt=0.0, lt=1.0)
    seed: int = bounded(0, ge=0)
    period_two: bool = True
    slope_map_deg: tuple[float, float] = (-6.0, -0.25)
    slope_map_points: int = bounded(24, ge=2)
    warm_start: bool = True

    def __post_init__(self) -> None:
        """Check the ranges."""
        check_bounds(self)
        lo, hi = sorted(self.slope_map_deg)
        if not (math.isfinite(lo) and math.isfinite(hi) and -90.0 < lo < hi < 90.0):
            raise ConfigError(f"slope_map_deg = {list(self.slope_map_deg)} is out of range: "
                              "two different slopes within (-90, 90)")

    @property
    def slope_rad(self) -> float:
        """Floor slope α in radians (negative: downhill)."""
        return math.radians(self.slope_deg)

    def biped_kwargs(self) -> dict[str, float]:
        """Keyword arguments of `dynamics.CompliantBiped` (Table I)."""
        return {
            "hip_mass_kg": self.hip_mass_kg,
            "leg_mass_kg": self.leg_mass_kg,
            "natural_length_m": self.natural_length_m,
            "slope_rad": self.slope_rad,
            "damping_n_s_m": self.damping_n_s_m,
            "stiffness_n_m": self.stiffness_n_m,
            "mass_height_m": self.mass_height_m,
            "gravity_m_s2": self.gravity_m_s2,
        }

    def study_kwargs(self) -> dict[str, Any]:
        """Keyword arguments of `dynamics.study_gait` besides walker, foot and progress."""
        return {
            "friction_coefficient": self.friction_coefficient,
            "friction_normal_fraction": self.friction_normal_fraction,
            "n_steps": self.steps,
            "n_starts": self.perturbed_starts,
            "n_force_steps": self.force_steps,
            "perturbation": self.perturbation,
            "seed": self.seed,
            "period_two": self.period_two,
        }


@dataclass(frozen=True, kw_only=True)
class DesignParams:
    """The ``[design]`` table: a foot designed to walk stably (issue 10, `dynamics.design`).

    Attributes
    ----------
    enabled : bool
        Run the ``design`` stage (also ``--design``).
    max_abs_multiplier : float
        The stability margin: the design's largest |Floquet multiplier| at most this.
    foot_length_m, heel_x_min_m, toe_x_max_m : float or None
        Optional bounds on the designed foot: heel-to-toe length, how far back the heel and
        how far forward the toe reach (CS-2 x from the ankle, m).
    width_m : float
        Width of ``foot.stl`` (the outline extruded), m.
    segment_points : int
        Continuation points from the fitted foot to each anchor rocker (the trade-off curve).
    anchor_radii_m, anchor_centres_x_m : tuple of float
        The anchor rockers (radius; centre x from the ankle, + forward), m: every pair is tried.
    """

    enabled: bool = False
    max_abs_multiplier: float = bounded(0.8, gt=0.0, lt=1.0)
    foot_length_m: float | None = bounded(None, gt=0.0)
    heel_x_min_m: float | None = None
    toe_x_max_m: float | None = None
    width_m: float = bounded(0.05, gt=0.0)
    segment_points: int = bounded(10, ge=2)
    anchor_radii_m: tuple[float, float] = (0.3, 0.4)
    anchor_centres_x_m: tuple[float, float] = (-0.02, 0.0)

    def __post_init__(self) -> None:
        """Check the ranges."""
        check_bounds(self)
        if min(self.anchor_radii_m) <= 0.0:
            raise ConfigError(f"anchor_radii_m = {list(self.anchor_radii_m)}: must be positive")

    def design_kwargs(self) -> dict[str, Any]:
        """Keyword arguments of `dynamics.design.DesignSettings` (besides friction)."""
        return {
            "max_abs_multiplier": self.max_abs_multiplier,
            "foot_length_m": self.foot_length_m,
            "heel_x_min_m": self.heel_x_min_m,
            "toe_x_max_m": self.toe_x_max_m,
            "segment_points": self.segment_points,
            "anchor_radii_m": self.anchor_radii_m,
            "anchor_centres_x_m": self.anchor_centres_x_m,
        }

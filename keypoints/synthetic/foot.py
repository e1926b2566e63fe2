"""Human-like synthetic feet in CS-2: heel pivot, small-radius heel, rounded sole, toe rocker.

The sole is built from its radius of curvature ρ(γ) over the tangent angle γ (DESIGN §3:
ρ = h + h″): a heel pivot (ρ = 0) for γ below the roll start, a heel arc of small radius, a
large-radius sole around γ = 0, a toe rocker of medium radius and a toe pivot beyond the roll
end. The contact point is C(γ) = H + ∫ ρ (cos t, sin t) dt from the heel end H, so the foot
length (heel-to-toe x extent) is Σ ρᵢ (sin bᵢ − sin aᵢ); the sole → toe angle is solved in
closed form to give the requested length, and H is placed so that the heel end lies
``heel_back_m`` behind the ankle and the ankle ``ankle_height_m`` above the flat-foot contact.
Shaped like the paper's Fig. 5 (asymmetric about the ankle, the toe raised above the ground).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from keypoints.errors import ParameterError


@dataclass(frozen=True, kw_only=True)
class FootSpec:
    """A human-like foot (defaults: a 0.26 m foot for a 0.98 m leg, paper Fig. 5).

    Parameters
    ----------
    length_m : float
        Heel-to-toe x extent of the sole.
    ankle_height_m : float
        Ankle height above the ground with the foot flat (γ = 0): h(0).
    heel_back_m : float
        How far the heel end lies behind the ankle.
    heel_radius_m, sole_radius_m, toe_radius_m : float
        Radii of curvature of the heel arc, the sole and the toe rocker.
    roll_start_deg : float
        Below this foot angle the foot pivots on its heel end.
    heel_end_deg : float
        Heel arc → sole.
    roll_end_deg : float
        Above this foot angle the foot pivots on its toe tip.
    plantarflexion_deg : float
        The whole foot turned toes-down by this much about the ankle (toe walking: at the leg
        angles of a stance only the toe rocker and the toe tip touch the ground); 0: none.
    """

    length_m: float = 0.26
    ankle_height_m: float = 0.08
    heel_back_m: float = 0.05
    heel_radius_m: float = 0.03
    sole_radius_m: float = 0.6
    toe_radius_m: float = 0.05
    roll_start_deg: float = -30.0
    heel_end_deg: float = -8.0
    roll_end_deg: float = 40.0
    plantarflexion_deg: float = 0.0

    def __post_init__(self) -> None:
        """Check that lengths are positive and the angles ordered."""
        for name in ("length_m", "ankle_height_m", "heel_back_m", "heel_radius_m",
                     "sole_radius_m", "toe_radius_m"):
            if not getattr(self, name) > 0:
                raise ParameterError(f"FootSpec.{name} = {getattr(self, name)} must be > 0")
        if not -90 < self.roll_start_deg < self.heel_end_deg < 0 < self.roll_end_deg < 90:
            raise ParameterError("FootSpec: need -90 < roll_start_deg < heel_end_deg < 0 < "
                                 "roll_end_deg < 90")
        if not self.sole_radius_m > self.toe_radius_m:
            raise ParameterError("FootSpec: the sole radius must exceed the toe rocker's")
        if not 0 <= self.plantarflexion_deg < 90 + self.roll_start_deg:
            raise ParameterError("FootSpec: need 0 <= plantarflexion_deg < 90 + roll_start_deg")

    def angles_rad(self) -> tuple[float, float, float, float]:
        """Return (roll start, heel → sole, sole → toe, roll end) in radians.

        The sole → toe angle makes the x extent equal ``length_m``; `ParameterError` when no
        angle in (heel → sole, roll end) does.
        """
        a, b, d = (math.radians(v) for v in (self.roll_start_deg, self.heel_end_deg,
                                             self.roll_end_deg))
        heel_x = self.heel_radius_m * (math.sin(b) - math.sin(a))
        rest = self.length_m - heel_x + self.sole_radius_m * math.sin(b) \
            - self.toe_radius_m * math.sin(d)
        s = rest / (self.sole_radius_m - self.toe_radius_m)
        if not math.sin(b) < s < math.sin(d):
            raise ParameterError(f"FootSpec: no sole of radius {self.sole_radius_m} m gives a "
                                 f"{self.length_m} m foot with these angles and radii")
        return a, b, math.asin(s), d

    def curvature(self, gamma_rad: np.ndarray) -> np.ndarray:
        """Return ρ(γ) (m), piecewise constant (0 on the heel and toe pivots).

        A foot turned toes-down by δ (``plantarflexion_deg``) has ρ(γ + δ) of the unturned one:
        turning a body by −δ moves its support function h(γ) to h(γ + δ).
        """
        a, b, c, d = self.angles_rad()
        g = np.asarray(gamma_rad, dtype=float) + math.radians(self.plantarflexion_deg)
        return np.select([g < a, g < b, g < c, g <= d],
                         [0.0, self.heel_radius_m, self.sole_radius_m, self.toe_radius_m], 0.0)

    def heel_end_m(self) -> tuple[float, float]:
        """Return the heel end H in CS-2 (m): the heel pivot point."""
        a, b, _, _ = self.angles_rad()
        # the y part of C(0) − H = ∫ ρ (cos t, sin t) dt over the heel arc and the sole to γ = 0
        dy = self.heel_radius_m * (math.cos(a) - math.cos(b)) \
            + self.sole_radius_m * (math.cos(b) - 1.0)
        x, y = -self.heel_back_m, -self.ankle_height_m - dy
        turn = math.radians(self.plantarflexion_deg)  # toes down: clockwise about the ankle
        return (math.cos(turn) * x + math.sin(turn) * y, -math.sin(turn) * x + math.cos(turn) * y)


def human_foot(spec: FootSpec | None = None) -> Any:
    """Build the `footdesign.FootProfile` of a `FootSpec` (the default one when None).

    The curvature is sampled on `footdesign`'s uniform table grid and integrated from the heel
    end (`SupportTable.from_curvature`), so rolling it is exact up to the grid (0.05°).
    """
    from footdesign import FootProfile
    from footdesign.support_table import SupportTable, uniform_grid

    spec = FootSpec() if spec is None else spec
    grid = uniform_grid()
    table = SupportTable.from_curvature(grid, spec.curvature(grid), spec.heel_end_m())
    return FootProfile.from_table(table, kind="support")


#: Named feet: the default human foot, a longer and a shorter one, one with a short heel, the
#: default scaled by 2/3 for a short walker (leg 0.65 m: a child or a small adult), and the
#: fifth round's prosthetic, running shoe, flat, child and toe-walking feet.
FOOT_VARIANTS: dict[str, FootSpec] = {
    "human": FootSpec(),
    "human_long": FootSpec(length_m=0.29, heel_back_m=0.055, ankle_height_m=0.085),
    "human_short": FootSpec(length_m=0.22, heel_back_m=0.045, ankle_height_m=0.07,
                            sole_radius_m=0.5),
    "short_heel": FootSpec(heel_back_m=0.03, heel_radius_m=0.02, roll_start_deg=-25.0),
    "small": FootSpec(length_m=0.173, ankle_height_m=0.053, heel_back_m=0.033,
                      heel_radius_m=0.02, sole_radius_m=0.4, toe_radius_m=0.033),
    # Issue 9's fifth round. A prosthetic-like foot: a stiff rounded heel (6 cm), a flat keel
    # (1.5 m) ending 1° past flat, a short toe lever (165 mm ahead of the ankle, pivot at 25°).
    "prosthetic": FootSpec(length_m=0.22, ankle_height_m=0.085, heel_back_m=0.055,
                           heel_radius_m=0.06, sole_radius_m=1.5, toe_radius_m=0.03,
                           roll_start_deg=-25.0, heel_end_deg=-6.0, roll_end_deg=25.0),
    # A running shoe: a 3 cm thicker heel (the ankle 110 mm up), 29 cm long, a rounder heel.
    "running_shoe": FootSpec(length_m=0.29, ankle_height_m=0.11, heel_back_m=0.065,
                             heel_radius_m=0.04, sole_radius_m=0.7),
    # A very flat foot: a 1.2 m sole from −5° to 6° (roll-over radius 0.53 L over ±12°).
    "flat": FootSpec(sole_radius_m=1.2, heel_end_deg=-5.0, roll_end_deg=30.0),
    # A child's foot (leg 0.5 m): the human foot × 0.51.
    "child": FootSpec(length_m=0.133, ankle_height_m=0.041, heel_back_m=0.026,
                      heel_radius_m=0.015, sole_radius_m=0.3, toe_radius_m=0.026),
    # Toe walking: the human foot turned 35° toes-down (only the toe rocker and tip touch).
    "toe_walking": FootSpec(plantarflexion_deg=35.0),
}

#: The running shoe's keypoints: the heel point on the shoe's heel counter, 35 mm above its
#: end (the sole); the toes as `KEYPOINT_OFFSETS_M`.
SHOE_OFFSETS_M: tuple[tuple[float, float], ...] = ((-0.005, 0.035), (0.0, 0.010),
                                                   (-0.030, 0.012))


#: Where the heel, big toe and small toe keypoints sit (m, CS-2 x forward, y up) from the foot's
#: heel end and toe tip (`foot_keypoints_cs2`).
KEYPOINT_OFFSETS_M: tuple[tuple[float, float], ...] = ((0.0, 0.015), (0.0, 0.010),
                                                       (-0.030, 0.012))
#: Where real detectors put them (OpenPose, MediaPipe), for the default human foot: the heel
#: point on the back of the heel, 10 mm behind its end and 28 mm above the floor at flat foot;
#: the toe points on the toes, not at the tip: the big toe 35 mm behind it and 20 mm above
#: the floor, the small toe 60 mm behind it and 15 mm above (5 mm above the sole there).
DETECTOR_OFFSETS_M: tuple[tuple[float, float], ...] = ((-0.010, 0.0184), (-0.035, -0.0082),
                                                       (-0.060, -0.0132))


def foot_keypoints_cs2(foot: Any, theta_range_rad: tuple[float, float],
                       offsets_m: tuple[tuple[float, float], ...] | None = None) -> np.ndarray:
    """Heel, big toe and small toe keypoints (3, 2) in CS-2, fixed in the foot.

    A foot with heel and toe pivots (a human-like `FootProfile`): the heel keypoint at the back
    of the heel, 15 mm above the heel end; the big toe 10 mm above the toe tip; the small toe
    30 mm behind and 12 mm above it (a shorter toe) (`KEYPOINT_OFFSETS_M`; ``offsets_m``
    replaces them, e.g. `DETECTOR_OFFSETS_M`). A foot that never pivots in stance (a circle
    or an ellipse): the contacts at heel strike, toe-off and 0.1 rad before toe-off, moved by
    ``offsets_m`` when given.

    Parameters
    ----------
    foot : footdesign.FootProfile or ndarray (n, 2)
    theta_range_rad : (float, float)
        Foot angles at heel strike and toe-off.
    offsets_m : ((float, float),) * 3 or None
        Heel, big toe and small toe offsets (m, CS-2) from the heel end, toe tip, toe tip.
    """
    from keypoints.synthetic.rolling import roll

    if hasattr(foot, "roll_range_rad") and foot.kind == "support":
        start, end = foot.roll_range_rad
        heel, toe = (np.asarray(foot.contact_point(g), dtype=float) for g in (start - 0.01,
                                                                               end + 0.01))
        shift = np.asarray(KEYPOINT_OFFSETS_M if offsets_m is None else offsets_m)
        return np.array([heel, toe, toe]) + shift
    lo, hi = theta_range_rad
    points = roll(foot, np.array([lo, hi, hi - 0.1])).contact_cs2_m
    return points if offsets_m is None else points + np.asarray(offsets_m)

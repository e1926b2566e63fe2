"""Rolling without slip: the ankle path and contact of a convex foot over a range of angles.

Implements Eqs. 7–12 through the support function (DESIGN §3): the ankle height is h(γ)
(Eq. 12), the contact C is the tangency point (Eq. 7; an end point while pivoting, Sec. II.D),
and no slip (Eq. 10) moves the contact along the ground by the arc length rolled, so the ankle's
ground x is x_C − h′(γ).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from footdesign.errors import FootError
from footdesign.profile import FootProfile
from footdesign.support_table import SupportTable

if TYPE_CHECKING:
    import pandas as pd

FloatArray = NDArray[np.float64]

MODES = ("heel_pivot", "roll", "toe_pivot")


@dataclass(frozen=True, eq=False)
class RolloverResult:
    """The ankle path and contact of a foot rolling without slip, one row per foot angle.

    Attributes
    ----------
    gamma_rad : (n,) array
        Foot angles (rad), as given.
    ankle_x_m, ankle_y_m : (n,) arrays
        Ankle position in the ground frame (m); the contact is at ground x = 0 at the first
        angle, y is the height above the ground (Eqs. 11–12).
    contact_x_m, contact_y_m : (n,) arrays
        Contact point C in CS-2 (m, Eq. 7).
    phi_c_rad, r_c_m : (n,) arrays
        Polar angle and distance of C from the ankle in CS-2 (Eqs. 8–9).
    arc_length_m : (n,) array
        Sole length rolled since the first angle, = ground distance of the contact (Eq. 10).
    mode : (n,) array of str
        ``heel_pivot``, ``roll`` or ``toe_pivot`` (Sec. II.D).
    gamma_roll_start_rad, gamma_roll_end_rad : float
        Where rolling on the curve begins and ends (the paper's −33° and 38°).
    """

    gamma_rad: FloatArray
    ankle_x_m: FloatArray
    ankle_y_m: FloatArray
    contact_x_m: FloatArray
    contact_y_m: FloatArray
    phi_c_rad: FloatArray
    r_c_m: FloatArray
    arc_length_m: FloatArray
    mode: NDArray[np.str_]
    gamma_roll_start_rad: float
    gamma_roll_end_rad: float

    def __post_init__(self) -> None:
        """Check that every per-angle array has the angles' shape."""
        n = self.gamma_rad.shape
        for name in ("ankle_x_m", "ankle_y_m", "contact_x_m", "contact_y_m", "phi_c_rad",
                     "r_c_m", "arc_length_m", "mode"):
            if getattr(self, name).shape != n:
                raise ValueError(f"RolloverResult.{name} must have shape {n}")

    def columns(self) -> dict[str, NDArray[Any]]:
        """Return the columns of ``foot/rollover.csv`` (DESIGN §7), in file order."""
        return {"gamma_rad": self.gamma_rad, "ankle_x_m": self.ankle_x_m,
                "ankle_y_m": self.ankle_y_m, "contact_x_m": self.contact_x_m,
                "contact_y_m": self.contact_y_m, "mode": self.mode}

    def to_frame(self) -> pd.DataFrame:
        """Return the columns of ``foot/rollover.csv`` (DESIGN §7) as a table."""
        import pandas as pd  # pandas only for a caller who wants a frame

        return pd.DataFrame(self.columns())


def rollover(profile: FootProfile, gamma_rad: ArrayLike) -> RolloverResult:
    """Roll ``profile`` without slip through the foot angles ``gamma_rad`` (Eqs. 7–12).

    Parameters
    ----------
    profile : FootProfile
        The foot.
    gamma_rad : (n,) array_like
        Foot angles (rad) within [−π/2, π/2], in the order rolled (usually increasing).

    Returns
    -------
    RolloverResult

    Raises
    ------
    FootError
        Angles that are not finite or leave [−π/2, π/2].
    """
    g = np.atleast_1d(np.asarray(gamma_rad, dtype=float))
    lo, hi = profile.gamma_range_rad
    if g.ndim != 1 or g.size == 0 or not np.all(np.isfinite(g)):
        raise FootError("rollover: foot angles must be a non-empty 1-D array of finite numbers")
    if np.any(g < lo - 1e-12) or np.any(g > hi + 1e-12):
        raise FootError("rollover: foot angles must lie within [-90°, 90°]")
    table = profile.table
    h, dh, _ = table.support(g)
    cx, cy = table.contact_point(g)
    arc = table.arc_length(g)
    arc = arc - arc[0]
    start, end = profile.roll_range_rad
    mode = np.where(g < start, MODES[0], np.where(g > end, MODES[2], MODES[1]))
    return RolloverResult(
        gamma_rad=g, ankle_x_m=arc - dh, ankle_y_m=h, contact_x_m=cx, contact_y_m=cy,
        phi_c_rad=np.arctan2(cy, cx), r_c_m=np.hypot(cx, cy), arc_length_m=arc,
        mode=mode, gamma_roll_start_rad=start, gamma_roll_end_rad=end,
    )


def rollover_radius_m(profile: FootProfile | SupportTable, gamma_rad: FloatArray) -> float:
    """Radius of the wheel that rolls the centre of pressure as the foot does (m).

    The roll-over shape is the centre of pressure in the leg's frame (Hansen, Childress and
    Knox 2004), here the contact point in CS-2. A wheel of radius R turning through Δγ moves
    its contact by R Δγ along its rim, so R = (contact arc length over the stance's foot
    angles) / (their range) = the mean radius of curvature ρ over the stance: heel and toe
    pivots count as ρ = 0 (the centre of pressure stays put while the leg turns). 0 when the
    stance has no range. ``profile`` may be the support table alone (a bootstrap replicate's).
    """
    lo, hi = float(np.min(gamma_rad)), float(np.max(gamma_rad))
    if hi - lo < 1e-9:
        return 0.0
    table = profile.table if isinstance(profile, FootProfile) else profile
    arc = table.arc_length(np.array([lo, hi]))
    return float((arc[1] - arc[0]) / (hi - lo))

"""The foot's measures and their check against a human range, on the evidence (issue 9, item 7).

:func:`foot_measures_m` gives the three quantities the plausibility check compares with human
references — heel-to-toe length, ankle height, roll-over radius — from a support table, so that
the full fit and every stance-bootstrap replicate (:mod:`footdesign.fit.bootstrap`) are measured
alike. :func:`check_range` decides a measure against its range with its uncertainty:

* inside the range: nothing to say;
* outside it by more than ``margin_sd`` of its SDs, or by more than ``margin_frac`` of the
  limit: implausible (one line, how far out);
* outside it by less: plausible, with a line that the value is near the limit. A value that is
  truly inside the range reads more than 2 SD outside it with probability ≤ 2.3 % (one-sided,
  a normal error): the verdict no longer flips on a change the data cannot tell apart, and the
  ranges themselves are not widened.

The fraction caps what an uncertainty can excuse: the verdict is on the foot that is written
out and built, so a 417 ± 64 mm foot for a 0.98 m leg (39 % beyond the 300 mm limit) is
implausible however little the data pin its length, while the real clip rolled by 2° (a
roll-over radius of 136 ± 36 mm against 147 mm, 7 % below) stays plausible and near. 10 % is
about two SDs of adult foot length about its mean share of stature (a CV of ~5 %).

The SD (:func:`measure_sd_m`) is the stance bootstrap's, raised to the least one the keypoints'
noise allows when it is below it (:func:`footdesign.plausibility_noise.measure_noise_floor_m`):
the trajectory stage's stance paths agree with one another through the one rolling foot it fits
per leg, so the bootstrap over them can state less spread than the keypoints give. Without either
(no bootstrap, no noise estimate) the SD is NaN and the range is applied as it is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from footdesign.rollover import rollover_radius_m
from footdesign.support_table import SupportTable

FloatArray = NDArray[np.float64]

#: What every near-the-limit line holds (:func:`check_range`): how the fit's warnings and the
#: summary's verdict row tell it apart.
NEAR_LIMIT = " is near the human range's "

#: The measures, in the order of every triple of this module.
MEASURES = ("foot length", "ankle height", "roll-over radius")


def foot_measures_m(table: SupportTable, gamma_rad: FloatArray,
                    stance: NDArray[np.intp] | None = None) -> tuple[float, float, float]:
    """Return the foot's length, ankle height and roll-over radius (m).

    Length h(−π/2) + h(π/2), the heel-to-toe x extent of the sole (h(±π/2) = ±x at the toe
    and heel); ankle height h(0), the ankle above the lowest point; the roll-over radius over
    the typical stance's foot angles (:func:`stance_range_rad` of ``gamma_rad``, rad, and
    ``stance``), :func:`footdesign.rollover.rollover_radius_m`. Equal to the x extent and
    −min y of :meth:`footdesign.profile.FootProfile.from_table`'s points to rounding.
    """
    h = table.support(np.array([-0.5 * math.pi, 0.0, 0.5 * math.pi]))[0]
    return float(h[0] + h[2]), float(h[1]), rollover_radius_m(
        table, stance_range_rad(gamma_rad, stance))


def stance_range_rad(gamma_rad: FloatArray, stance: NDArray[np.intp] | None = None
                     ) -> FloatArray:
    """Return the typical stance's first and last foot angles (2,), rad.

    The medians over the stances of each one's first and last sample (samples of a stance in
    time order); without ``stance``, the angles' least and greatest. Not the least and
    greatest of all: the extremes of noisy angles lie beyond every stance's own range, where
    the foot pivots (ρ = 0), and the radius over them came out 14 mm low on the 1.5 mm round
    trip (251 against 265 mm for the true foot itself, seed 0); a stance's first sample is off
    its true angle either way, and the median over the stances is not moved outward.
    """
    g = np.asarray(gamma_rad, dtype=float)
    if stance is None:
        return np.array([float(np.min(g)), float(np.max(g))])
    ends = [(g[stance == s][0], g[stance == s][-1]) for s in np.unique(stance)]
    first, last = np.median(np.array(ends), axis=0)
    return np.array([float(first), float(max(last, first))])


def measure_sd_m(bootstrap_sd_m: float, floor_m: float) -> float:
    """Return the larger of the bootstrap SD and the noise floor, where known (m; NaN: none)."""
    known = [v for v in (bootstrap_sd_m, floor_m) if math.isfinite(v)]
    return max(known) if known else math.nan


@dataclass(frozen=True, kw_only=True)
class HumanRange:
    """A human range as fractions of the leg, and the margin of its check.

    Attributes
    ----------
    lo_l, hi_l : float
        The range / L.
    leg_m : float
        L (m).
    margin_sd : float
        SDs a value must be out by to fail (:func:`check_range`).
    margin_frac : float
        A value out by more than this fraction of the limit fails whatever its SD.
    """

    lo_l: float
    hi_l: float
    leg_m: float
    margin_sd: float
    margin_frac: float = math.inf

    def text(self) -> str:
        """``"147–588 mm (0.15–0.6 L, L = 0.98 m)"``."""
        return (f"{self.lo_l * self.leg_m * 1e3:.0f}–{self.hi_l * self.leg_m * 1e3:.0f} mm "
                f"({self.lo_l:g}–{self.hi_l:g} L, L = {self.leg_m:g} m)")


def check_range(name: str, value_m: float, sd_m: float,
                rng: HumanRange) -> tuple[list[str], list[str]]:
    """Return (failed, near): the lines of a value against its range (see the module notes).

    Parameters
    ----------
    name : str
        The measure, as the lines name it.
    value_m, sd_m : float
        The value and its 1-SD uncertainty (m; NaN SD: the range applied as it is).
    rng : HumanRange
        The range and the margin.

    Returns
    -------
    (list of str, list of str)
        At most one line in one of them: out beyond the margin (failed), or within it (near).
    """
    lo, hi = rng.lo_l * rng.leg_m, rng.hi_l * rng.leg_m
    if lo <= value_m <= hi:
        return [], []
    side, limit = ("below", lo) if value_m < lo else ("above", hi)
    if not math.isfinite(sd_m):
        return [f"{name} {value_m * 1e3:.0f} mm is {side} the human range {rng.text()}"], []
    z = abs(value_m - limit) / sd_m if sd_m > 0.0 else math.inf
    frac = abs(value_m - limit) / limit if limit > 0.0 else math.inf
    digits = 0 if sd_m >= 0.0095 else 1  # "± 15 mm", "± 0.3 mm"
    stated = f"{name} {value_m * 1e3:.0f} ± {sd_m * 1e3:.{digits}f} mm"
    if z > rng.margin_sd:
        return [f"{stated} is {side} the human range {rng.text()}: {z:.1f} SD out, more than "
                f"{rng.margin_sd:g}"], []
    if frac > rng.margin_frac:
        return [f"{stated} is {side} the human range {rng.text()}: {frac:.0%} beyond its "
                f"limit, more than {rng.margin_frac:.0%} ({z:.1f} SD)"], []
    bound = "lower" if side == "below" else "upper"
    return [], [f"{stated}{NEAR_LIMIT}{bound} limit {limit * 1e3:.0f} mm "
                f"({z:.1f} SD {side} it, within {rng.margin_sd:g} SD: plausible)"]

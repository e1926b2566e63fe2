"""What the data cannot fix about a fitted foot: its ends and the length they set (issue 9, item 5).

Statements, not failed checks (:mod:`footdesign.plausibility` uses them): the foot angles every
stance reaches inside its first and last samples and the length they fix; the pivots' spans and
the end warnings (the stance bootstrap's SD, and the ambiguity between a pivot and an arc).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from footdesign.profile import FootProfile

if TYPE_CHECKING:
    from footdesign.plausibility import FitEvidence

FloatArray = NDArray[np.float64]


def inner_range_rad(gamma_rad: FloatArray, stance: NDArray[np.intp]) -> tuple[float, float]:
    """Foot angles every stance reaches with samples other than its first and last (rad).

    [largest second angle, smallest second-to-last angle] over the stances (a stance of fewer
    than three samples counts with all of them). Beyond it each stance's first or last sample
    alone places the foot's end: the end is where the slope of the ankle path at those
    samples puts it (h′ = dy/dγ, DESIGN §3), so one sample's error e over the angle Δγ to its
    neighbour moves the end by ≈ y e / Δγ — 3 mm over 3° at y = 80 mm: 80 mm — and a stance's
    events, known to a frame, may put that sample in the air.
    """
    lows, highs = [], []
    for s in np.unique(stance):
        g = np.sort(gamma_rad[stance == s])
        inner = g[1:-1] if g.size >= 3 else g
        lows.append(float(inner[0]))
        highs.append(float(inner[-1]))
    lo = max(lows)
    return lo, max(min(highs), lo)


def fixed_length_m(profile: FootProfile, gamma_rad: FloatArray,
                   stance: NDArray[np.intp]) -> float:
    """Return the x extent of the contact points over :func:`inner_range_rad` (m).

    The part of the foot's length the stances fix; the rest is placed by their end samples.
    """
    x, _ = profile.contact_point(np.array(inner_range_rad(gamma_rad, stance)))
    return float(np.max(x) - np.min(x))


def pivot_spans_rad(profile: FootProfile, gamma_rad: FloatArray
                    ) -> tuple[tuple[float, float], tuple[float, float]]:
    """Foot angles the data spend on the heel and on the toe pivot, and the ρ next to each.

    A pivot is where the fitted ρ(γ) is 0 (the contact point stays put while the foot turns):
    from the stances' first foot angle to the heel pivot's edge, and from the toe pivot's edge
    to their last (rad; 0: no pivot there). Next to each, the mean ρ of the rolling part over
    the same width (at least 2°) beyond the edge (m).
    """
    if gamma_rad.size == 0 or profile.table is None:
        return (0.0, 0.0), (0.0, 0.0)
    g, rho = profile.table.gamma_rad, profile.table.rho_m
    lo, hi = float(np.min(gamma_rad)), float(np.max(gamma_rad))
    rolling = g[(g >= lo) & (g <= hi) & (rho > _ROLLING_RHO_M)]
    if rolling.size == 0:
        return (0.0, 0.0), (0.0, 0.0)
    spans = (float(rolling[0] - lo), float(hi - rolling[-1]))
    width = [max(s, _NEXT_RAD) for s in spans]
    heel_next = rho[(g >= rolling[0]) & (g <= rolling[0] + width[0])]
    toe_next = rho[(g <= rolling[-1]) & (g >= rolling[-1] - width[1])]
    return spans, (float(np.mean(heel_next)), float(np.mean(toe_next)))


#: ρ above this is rolling, not a pivot (m).
_ROLLING_RHO_M = 1e-6
#: Least width of the rolling part next to a pivot whose mean ρ bounds the end's arc (rad).
_NEXT_RAD = math.radians(2.0)


def end_warnings(evidence: FitEvidence, max_sd_m: float,
                 pivots: tuple[tuple[float, float], tuple[float, float]] = ((0.0, 0.0),
                                                                            (0.0, 0.0))
                 ) -> tuple[str, ...]:
    """One line per end (heel, toe) the data cannot place within ``max_sd_m`` (issue 9, item 5).

    Near heel strike and toe-off a rocker and a pivot move the ankle by ≈ ρ Δγ²/2, under the
    keypoints' noise, while their contact points differ by ρ Δγ: there the data may not place
    the foot's end. Two measures of it, each stated when above ``max_sd_m``: the stance
    bootstrap's SD of the end (its edges chosen again in each replicate,
    :func:`footdesign.fit.replicate.rechoose_edges`), and — what a bootstrap cannot see, as every
    stance shares it — the end's ambiguity: over a pivot of Δγ (``pivots[0]``, heel and toe,
    rad; :func:`pivot_spans_rad`), an arc of radius r departs from the pivot's ankle path by
    r Δγ²/2, so arcs up to r = 2·(2σ)/Δγ² stay within twice the path noise σ
    (``evidence.free_noise_m``), at most the mean ρ of the rolling part next to the pivot
    (``pivots[1]``, m: an end arc rounder than the sole it ends is that sole continued), and
    their end lies up to r Δγ further out along the sole. Saying so is the issue's "clear
    statement that the data cannot give one"; the foot is not implausible.
    """
    lines = []
    noise = evidence.free_noise_m
    spans = pivots[0]
    for name, sd, span, (arc, reach) in (("heel", evidence.heel_sd_m, spans[0],
                                          end_ambiguity_m(noise, pivots, 0)),
                                         ("toe", evidence.toe_sd_m, spans[1],
                                          end_ambiguity_m(noise, pivots, 1))):
        if math.isfinite(sd) and sd > max_sd_m:
            lines.append(f"{name} end uncertain: ±{sd * 1e3:.0f} mm (1 SD over the stance "
                         f"bootstrap, more than {max_sd_m * 1e3:g} mm): the keypoints cannot "
                         "place it")
        elif math.isfinite(reach) and reach > max_sd_m:
            lines.append(f"{name} end uncertain: a pivot through {math.degrees(span):.0f}° and "
                         f"an arc of up to {arc * 1e3:.0f} mm radius roll the ankle "
                         f"alike within the noise ({noise * 1e3:.1f} mm): the end may lie "
                         f"{reach * 1e3:.0f} mm further out")
    return tuple(lines)


def end_ambiguity_m(noise_m: float,
                    pivots: tuple[tuple[float, float], tuple[float, float]],
                    end: int) -> tuple[float, float]:
    """Return the pivot/arc ambiguity at one end (0: heel, 1: toe; :func:`end_warnings`).

    Returns the largest arc radius that rolls the ankle like the pivot within twice the
    path noise, r = min(2·(2σ)/Δγ², the next rolling ρ), and how much further out its end
    lies, r Δγ (m; NaN without a pivot at that end or an unknown noise).
    """
    span, rho = pivots[0][end], pivots[1][end]
    arc = min(4.0 * noise_m / span**2, rho) if span > 0.0 else math.nan
    return arc, (arc * span if math.isfinite(noise_m) else math.nan)

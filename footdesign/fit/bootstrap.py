"""The foot's uncertainty: a bootstrap over stances (issue 9, item 6).

Stances, not samples, are the independent units: a stance's samples share its events, its
scale and its low-pass filter's error. Each replicate draws S stances with replacement and
refits them twice from the full fit (:func:`footdesign.fit.replicate.refit`, warm-started with its
λ and robust weights):

* with the full fit's knots, for the support function h(γ) over the measured foot angles (the
  sole's distance below the ankle in each direction, the quantity the data constrain): the
  spread of the foot given its edges (Efron and Tibshirani 1993, ch. 6), Fig. 5's band and
  the L/R agreement check's SD;
* with the heel and toe edges chosen again (:func:`footdesign.fit.replicate.rechoose_edges`), for
  the heel and toe points. Where the sole ends is the least certain part of the foot, and the
  choice is part of the estimate: with the edges held, the round trips' heel SD was 1.7–3.4 mm
  for errors of 4.4–8.9 mm; chosen again, 8–12 mm (``tests/footdesign/test_fit_targets.py``).

The spreads across replicates are ``fit.json``'s ``uncertainty``: the SD of h(γ), and for the
ends a robust SD, half the 15.9–84.1 % range of each coordinate (the SD of a normal spread). An
end's replicates are not normal: a pivot chosen far off in one replicate of 30 used to double the
SD, and the real clip's heel gave ±66 mm read back from ``stances.csv`` against ±28 mm in memory
(2e-16 rounding moving one choice); the robust SD gives 10–22 mm over four bootstrap seeds on either
route, against 15–66 mm for the SD.

The same replicates, edges chosen again, give the robust SDs of the plausibility check's
measures (:func:`footdesign.plausibility_measures.foot_measures_m`: length, ankle height, and
the roll-over radius over each replicate's own typical stance range, as the full fit's is over
its own), on which :func:`footdesign.plausibility.assess` decides a measure near its human
range.

Every SD is multiplied by :func:`small_sample_factor`, √(S / (S − 1)): a bootstrap over S
stances spreads as the plug-in variance, (S − 1)/S of the unbiased one. Coverage over 20
seeds of the 1.5 mm round trip (``rocker_foot``, 5 stances through −20°..30°), the truth within
±1 / ±2 SD, plug-in → corrected (and the radius over the typical stance range,
:func:`footdesign.plausibility_measures.stance_range_rad`): heel 50/80 → 55/85 %, toe
15/50 → 20/55 %, length 55/65 → 55/75 %, ankle height 60/90 → 65/90 %, radius 40/75 →
75/95 % (its bias −9.7 → +4.6 mm). The toe's error is a bias the bootstrap cannot see: the
stances end at 30°, the true toe rocker at 40°, and the fitted toe lies 7 mm short and 5 mm
low on average; on ``human_like_foot`` (pivots at −33° and 38°, 2 mm) the ends are 23–33 mm
RMS off for SDs of 10–11 mm, its length 44 mm short: where the data stop, only the
plausibility check's ``extrapolated`` and pivot/arc terms speak (radius there: 45/65 →
65/90 %).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from footdesign.fit.joint import JointState, StanceData, support_range, tangents
from footdesign.fit.params import FitParams
from footdesign.fit.replicate import Designs, refit
from footdesign.fit.uncertainty import FitUncertainty
from footdesign.plausibility_measures import foot_measures_m
from footdesign.support_table import SupportTable

FloatArray = NDArray[np.float64]

#: Foot angles at which the band is recorded.
BAND_POINTS = 91
METHOD = "stance bootstrap"


def ends_of(table: SupportTable) -> FloatArray:
    """Heel and toe points of a foot (contacts at −90° and 90°), shape (2, 2), m."""
    x, y = table.contact_point(np.array([-0.5 * math.pi, 0.5 * math.pi]))
    return np.column_stack([x, y])


def robust_sd(samples: FloatArray) -> FloatArray:
    """Half the 15.9–84.1 % range along axis 0: the SD of a normal spread, robust to outliers.

    Parameters
    ----------
    samples : (r, ...) array
        Replicates along axis 0.

    Returns
    -------
    (...) array
        The robust SD of each remaining entry.
    """
    lo, hi = np.percentile(samples, [15.865, 84.135], axis=0)
    return np.asarray(0.5 * (hi - lo))


def small_sample_factor(stances: int) -> float:
    """Return √(S / (S − 1)), by which a bootstrap over S stances understates an SD.

    The bootstrap draws from the S stances as they are: their spread is the plug-in one, with
    divisor S, not the unbiased S − 1, so the bootstrap variance of a mean over stances is
    (S − 1)/S of its unbiased estimate (Efron and Tibshirani 1993, §5.2; Hesterberg 2015,
    "narrowness bias"): 10 % low in SD at five stances, 29 % at two. Every SD of
    `stance_bootstrap` is multiplied by this factor.
    """
    return math.sqrt(stances / (stances - 1.0))


def stance_bootstrap(data: StanceData, full: JointState, params: FitParams) -> FitUncertainty:
    """Resample the stances ``bootstrap_replicates`` times and refit (see the module notes).

    Parameters
    ----------
    data : StanceData
        The stances of the full fit.
    full : JointState
        The full fit (converged or not).
    params : FitParams
        ``bootstrap_replicates``, ``bootstrap_iterations``, ``bootstrap_seed``.

    Returns
    -------
    FitUncertainty
    """
    if data.count < 2:
        return FitUncertainty.none("one stance (a bootstrap over stances needs two)")
    if params.bootstrap_replicates == 0:
        return FitUncertainty.none("bootstrap_replicates = 0")
    rng = np.random.default_rng(params.bootstrap_seed)
    grid = np.linspace(float(full.gamma_rad.min()), float(full.gamma_rad.max()), BAND_POINTS)
    heights, ends, measures = [], [], []
    designs = Designs(full.gamma_rad, support_range(full.gamma_rad, data.stance, data.count,
                                                    params.support_stances, full.weights),
                      full=(data, full.weights, full.scale_m / params.height_offset_sd_m,
                            tangents(full, data)))
    for _ in range(params.bootstrap_replicates):
        pick = [int(k) for k in rng.integers(0, data.count, data.count)]
        given = refit(data, full, pick, params)  # the profile's band: given the edges
        assert given.table is not None
        heights.append(given.table.support(grid)[0])
        state = refit(data, full, pick, params, designs=designs)  # the ends: edges chosen again
        assert state.table is not None
        ends.append(ends_of(state.table))
        measures.append(foot_measures_m(state.table, state.gamma_rad, data.subset(pick)[0].stance))
    inflate = small_sample_factor(data.count)
    h_sd = inflate * np.std(np.array(heights), axis=0, ddof=1)
    end_sd = inflate * np.sqrt(np.sum(robust_sd(np.array(ends)) ** 2, axis=1))
    length_sd, height_sd, radius_sd = (inflate * float(v) for v in robust_sd(np.array(measures)))
    return FitUncertainty(method=METHOD, replicates=params.bootstrap_replicates,
                          heel_sd_m=float(end_sd[0]), toe_sd_m=float(end_sd[1]),
                          profile_sd_max_m=float(h_sd.max()), gamma_rad=grid, h_sd_m=h_sd,
                          foot_length_sd_m=length_sd, ankle_height_sd_m=height_sd,
                          rollover_radius_sd_m=radius_sd)

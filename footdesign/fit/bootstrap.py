"""The foot's uncertainty: a bootstrap over stances (issue 9, item 6).

Stances, not samples, are the independent units: a stance's samples share its events, its
scale and its low-pass filter's error. Each replicate draws S stances with replacement and
refits them twice from the full fit (:func:`footdesign.fit.joint.refit`, warm-started with its
λ and robust weights):

* with the full fit's knots, for the support function h(γ) over the measured foot angles (the
  sole's distance below the ankle in each direction, the quantity the data constrain): the
  spread of the foot given its edges (Efron and Tibshirani 1993, ch. 6), Fig. 5's band and
  the L/R agreement check's SD;
* with the heel and toe edges chosen again (:func:`footdesign.fit.joint.rechoose_edges`), for
  the heel and toe points. Where the sole ends is the least certain part of the foot, and the
  choice is part of the estimate: with the edges held, the round trips' heel SD was 1.7–3.4 mm
  for errors of 4.4–8.9 mm; chosen again, 8–12 mm (``tests/footdesign/test_fit_targets.py``).

The spreads across replicates are ``fit.json``'s ``uncertainty``: the SD of h(γ), and for the
ends a robust SD, half the 15.9–84.1 % range of each coordinate (the SD of a normal spread). An
end's replicates are not normal: a pivot chosen far off in one replicate of 30 used to double the
SD, and the real clip's heel gave ±66 mm read back from ``stances.csv`` against ±28 mm in memory
(2e-16 rounding moving one choice); the robust SD gives 10–22 mm over four bootstrap seeds on either
route, against 15–66 mm for the SD.

A bootstrap over stances cannot see what all of a leg's stances share: its floor line and its
perspective are the same in every stance (the legs' height offsets are 1.0–2.4 mm RMS,
`PlausibilityParams.side_systematic_sd_m`). The stated SDs (``heel_sd_m``, ``toe_sd_m``,
``profile_sd_max_m``) add it in quadrature (:func:`shared_side_sd_m`): each leg's shared error τ is
measured by the left and right feet fitted apart, E|h_L − h_R|² = 2τ² + sd_L² + sd_R² (one leg:
that prior; legs unknown: none; not a floor with two legs, whose noise-free round trips share
nothing, ``tests/footdesign/test_fit_targets.py``). Fitted afresh
(:func:`footdesign.fit.joint.run_joint`), not refitted from the joint fit: a refit keeps the joint
fit's foot angles, and with them its foot (legs scaled 10 % apart,
``tests/footdesign/test_fit_calibration.py``: refitted 0.1 mm apart, fitted afresh 8 mm, the 10 %);
the stance bootstrap's refits share that pinning, so its SD is the foot's spread given the joint
fit's foot angles, a lower bound. The joint foot, the stance-weighted mean of both legs, carries
τ²((S_L/S)² + (S_R/S)²). The band ``h_sd_m`` stays the stance bootstrap's alone (the L/R check
scales it per side and adds the prior itself). Errors both legs share (an uncorrected pixel aspect,
the scale, a leg-angle bias from camera yaw) no part of the data measures; the fuzz calibration
(``tests/benchmarks/bench_stress.py --fuzz``) shows them.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from footdesign.fit.joint import (
    Designs,
    JointState,
    StanceData,
    refit,
    run_joint,
    support_range,
)
from footdesign.fit.params import FitParams
from footdesign.fit.uncertainty import FitUncertainty
from footdesign.plausibility import PlausibilityParams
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


def shared_side_sd_m(data: StanceData, full: JointState, params: FitParams, *,
                     h_sd_m: FloatArray, grid_rad: FloatArray, prior_sd_m: float) -> float:
    """SD of the joint foot's error that each leg's stances share (m; module notes).

    Parameters
    ----------
    data, full, params
        As :func:`stance_bootstrap`.
    h_sd_m, grid_rad : (k,) arrays
        The stance bootstrap's SD of h (m) at foot angles (rad).
    prior_sd_m : float
        The shared SD of one leg alone, nothing to compare it with (m); legs unknown
        (``"?"``): none.

    Returns
    -------
    float
        √(τ² Σ_legs (S_leg / S)²), τ² = max(0, mean over both legs' common angles of
        (|h_L − h_R|² − sd²·S·(1/S_L + 1/S_R)) / 2); τ = ``prior_sd_m`` for one leg, 0 for
        legs unknown.
    """
    legs = sorted(set(data.legs))
    sides = [[s for s in range(data.count) if data.legs[s] == leg] for leg in legs]
    tau2 = prior_sd_m**2 if legs in (["L"], ["R"]) else 0.0  # one leg: the prior
    if legs == ["L", "R"]:
        fits = [run_joint(data.subset(side)[0], params) for side in sides]
        lo = max(float(f.gamma_rad.min()) for f in fits)
        hi = min(float(f.gamma_rad.max()) for f in fits)
        if hi > lo and all(f.table is not None for f in fits):
            g = np.linspace(lo, hi, BAND_POINTS)
            d = fits[0].table.support(g)[0] - fits[1].table.support(g)[0]  # type: ignore[union-attr]
            v = np.interp(g, grid_rad, h_sd_m) ** 2 * data.count * sum(1 / len(s) for s in sides)
            tau2 = max(tau2, 0.5 * float(np.mean(d**2 - v)))
    return math.sqrt(tau2 * sum((len(s) / data.count) ** 2 for s in sides))


def stance_bootstrap(data: StanceData, full: JointState, params: FitParams, *,
                     side_sd_m: float = PlausibilityParams().side_systematic_sd_m
                     ) -> FitUncertainty:
    """Resample the stances ``bootstrap_replicates`` times and refit (see the module notes).

    Parameters
    ----------
    data : StanceData
        The stances of the full fit.
    full : JointState
        The full fit (converged or not).
    params : FitParams
        ``bootstrap_replicates``, ``bootstrap_iterations``, ``bootstrap_seed``.
    side_sd_m : float
        The prior of each leg's shared error (:func:`shared_side_sd_m`; m).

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
    heights, ends = [], []
    designs = Designs(full.gamma_rad, support_range(full.gamma_rad, data.stance, data.count,
                                                    params.support_stances, full.weights))
    for _ in range(params.bootstrap_replicates):
        pick = [int(k) for k in rng.integers(0, data.count, data.count)]
        given = refit(data, full, pick, params)  # the profile's band: given the edges
        assert given.table is not None
        heights.append(given.table.support(grid)[0])
        state = refit(data, full, pick, params, designs=designs)  # the ends: edges chosen again
        assert state.table is not None
        ends.append(ends_of(state.table))
    h_sd = np.std(np.array(heights), axis=0, ddof=1)
    shared2 = shared_side_sd_m(data, full, params, h_sd_m=h_sd, grid_rad=grid,
                               prior_sd_m=side_sd_m) ** 2
    end_sd = np.sqrt(np.sum(robust_sd(np.array(ends)) ** 2, axis=1) + shared2)
    return FitUncertainty(method=METHOD, replicates=params.bootstrap_replicates,
                          heel_sd_m=float(end_sd[0]), toe_sd_m=float(end_sd[1]),
                          profile_sd_max_m=math.sqrt(float(h_sd.max()) ** 2 + shared2),
                          gamma_rad=grid, h_sd_m=h_sd)

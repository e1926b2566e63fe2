"""Where the joint fit's sole ends: heel and toe pivots chosen by cross-validation.

Near the ends of the stance the ankle path hardly tells rolling from pivoting: over a few
degrees a radius of curvature ρ moves the ankle's height by ≈ ρ Δγ²/2 more than a pivot does,
a millimetre or two, so a free ρ there is noise, and its integral — the position of the heel or
toe — can run away by centimetres. Each candidate pair of edges is a model (ρ = 0 before the
heel edge and after the toe edge: the foot pivots there, Sec. II.D), scored by the same
leave-one-stance-out cross-validation that chooses λ (:mod:`footdesign.fit.crossval`), at its
best λ. The search is coordinate-wise over the outer third of the stance's angles at each end,
in ``STEP_DEG`` steps (as :mod:`footdesign.fit.edges` does with GCV for one path); the edge
at the end of the data (no pivot) is always a candidate.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from footdesign.fit import basis, crossval, stacked
from footdesign.support_table import DEFAULT_CELLS

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

#: Candidate edges every this many degrees, over this fraction of the range at each end.
STEP_DEG = 2.0
END_FRACTION = 1.0 / 3.0


def choose_edges(span_rad: FloatArray, score_of: Callable[[basis.Knots], float],
                 spacing_rad: float, *,
                 cache: dict[tuple[float, float], basis.Knots] | None = None) -> basis.Knots:
    """Knots between the heel and toe edges with the best cross-validated score.

    Parameters
    ----------
    span_rad : (2,) array
        The supported range of foot angles (rad).
    score_of : callable
        Knots → the leave-one-stance-out score of the model with those knots (m²).
    spacing_rad : float
        Knot spacing (rad).
    cache : dict, optional
        Knots by (heel, toe) (rad), kept by the caller for every call with the same
        ``span_rad`` and ``spacing_rad`` (the bootstrap's replicates: the same candidates).

    Returns
    -------
    basis.Knots
    """
    lo, hi = float(span_rad[0]), float(span_rad[1])
    reach = END_FRACTION * (hi - lo)
    step = math.radians(STEP_DEG)
    heels = np.arange(lo, lo + reach, step)
    toes = hi - np.arange(0.0, reach, step)

    built = cache if cache is not None else {}

    def knots(heel: float, toe: float) -> basis.Knots:
        if (heel, toe) not in built:
            built[heel, toe] = basis.Knots.covering(np.array([heel, toe]), spacing_rad,
                                                    DEFAULT_CELLS)
        return built[heel, toe]

    scores: dict[bytes, float] = {}  # the heel scan's first model is the toe scan's best

    def scored(k: basis.Knots) -> float:
        key = k.ext_rad.tobytes() + k.index.tobytes()
        if key not in scores:
            scores[key] = score_of(k)
        return scores[key]

    toe = min(toes, key=lambda t: scored(knots(lo, float(t))))
    heel = min(heels, key=lambda h: scored(knots(float(h), float(toe))))
    return knots(float(heel), float(toe))


def scorer(gamma_rad: FloatArray, xy_m: tuple[FloatArray, FloatArray], stance: IntArray, *,
           weights: FloatArray, ridge: float, tangent: FloatArray,
           folds: list[list[int]] | None = None, weight: float | None = None,
           design_of: Callable[[basis.Knots], tuple[FloatArray, FloatArray]] | None = None,
           ) -> Callable[[basis.Knots], float]:
    """Return the score function of :func:`choose_edges` for fixed samples, weights and tangents.

    ``folds`` and ``weight`` are :func:`crossval.score`'s (a bootstrap replicate's: its
    original stances as folds, the full fit's λ); ``design_of`` gives :func:`basis.design` of
    the samples for some knots (a cache shared by the replicates).
    """

    def score_of(knots: basis.Knots) -> float:
        design = design_of(knots) if design_of is not None else None
        problem = stacked.build(knots, gamma_rad, xy_m, stance, weights=weights, ridge=ridge,
                                design=design)
        pen = stacked.roughness_rows(knots, problem.layout, None, 2)
        return crossval.score(problem, pen, tangent, folds=folds, weight=weight)

    return score_of

"""A bootstrap replicate of the joint fit: refitted from the full fit, its edges chosen again.

:func:`refit` refits some stances (a resample, or one leg's) from the full fit's foot angles,
weights and λ (:mod:`footdesign.fit.joint`); with :class:`Designs` the heel and toe edges are
chosen again as the full fit chose them (:func:`rechoose_edges`).
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from footdesign.fit import basis, crossval, joint, pivots, stacked
from footdesign.fit.joint import FloatArray, IntArray, JointState
from footdesign.fit.params import FitParams
from footdesign.fit.stance_data import StanceData


@dataclass(frozen=True, eq=False)
class Designs:
    """:func:`basis.design` of the full fit's samples per knot set, shared by the replicates.

    A replicate's samples are rows of the full fit's, at its foot angles, when its edges are
    chosen among the candidates of the full fit's supported range ``span_rad``: the same knot
    sets in every replicate, each built once (``knot_sets``, by heel and toe angle, rad).
    """

    gamma_rad: FloatArray
    span_rad: FloatArray
    cache: dict[bytes, tuple[FloatArray, FloatArray]] = field(default_factory=dict)
    full: tuple[StanceData, FloatArray, float, FloatArray] | None = None
    blocks: dict[bytes, tuple[stacked.Problem, list[crossval.Block], FloatArray]] = field(
        default_factory=dict)
    knot_sets: dict[tuple[float, float], basis.Knots] = field(default_factory=dict)

    def at(self, knots: basis.Knots, rows: IntArray) -> tuple[FloatArray, FloatArray]:
        """Return the design rows ``rows`` for ``knots`` (computed once per knot set)."""
        ax, ay = self._design(knots)
        return ax[rows], ay[rows]

    def _design(self, knots: basis.Knots) -> tuple[FloatArray, FloatArray]:
        key = knots.ext_rad.tobytes()
        if key not in self.cache:
            self.cache[key] = basis.design(knots, self.gamma_rad)
        return self.cache[key]

    def score(self, knots: basis.Knots, pick: Sequence[int], weight: float) -> float:
        """Return the fixed-λ edge score of the resample ``pick`` (:func:`crossval.resample_score`).

        From the full fit's problem for ``knots`` and its stances' blocks, built once per knot
        set for every replicate; ``full`` = (the full fit's stances, weights, the ridge
        σ / σ_e, its tangents (n, 2)) must be given.
        """
        assert self.full is not None
        data, weights, ridge, tangent = self.full
        key = knots.ext_rad.tobytes()
        if key not in self.blocks:
            problem = stacked.build(knots, self.gamma_rad, (data.x_m, data.y_m), data.stance,
                                    weights=weights, ridge=ridge, design=self._design(knots))
            pen = stacked.roughness_rows(knots, problem.layout, None, joint.ORDER)
            self.blocks[key] = (problem, crossval.stance_blocks(problem), pen)
        problem, blocks, pen = self.blocks[key]
        counts = {s: list(pick).count(s) for s in set(pick)}
        return crossval.resample_score(problem, blocks, counts, pen=pen, weight=weight,
                                       tangent=tangent)


def refit(data: StanceData, full: JointState, pick: Sequence[int], params: FitParams, *,
          designs: Designs | None = None) -> JointState:
    """Refit the stances ``pick`` from the full fit: its angles, weights and λ frozen.

    The knots are the full fit's, unless ``designs`` is given (a bootstrap replicate): then
    the heel and toe edges are chosen again, as the full fit chose them
    (:func:`rechoose_edges`).
    """
    sub, rows = data.subset(pick)
    state = replace(full, gamma_rad=full.gamma_rad[rows], weights=full.weights[rows],
                    frozen=True, iterations=0, converged=False)
    if designs is not None and params.pivot_search:
        rechoose_edges(state, sub, params, pick, span_rad=designs.span_rad,
                       design_of=lambda knots: designs.at(knots, rows), shared=designs)
    while state.iterations < params.bootstrap_iterations and not state.converged:
        joint.step(state, sub, params)
    return state


def rechoose_edges(state: JointState, data: StanceData, params: FitParams,
                   pick: Sequence[int], *, span_rad: FloatArray | None = None,
                   design_of: Callable[[basis.Knots], tuple[FloatArray, FloatArray]] | None = None,
                   shared: Designs | None = None) -> None:
    """Choose the heel and toe edges of a resample again, at the full fit's λ (in place).

    Where the sole ends is the least certain part of the foot (:mod:`footdesign.fit.pivots`):
    a bootstrap that keeps the full fit's edges reports the spread of the foot given them,
    a fraction of the ends' error. The edges are scored by cross-validation over the original
    stances (every copy of one stance left out together: a copy left in would help predict
    its twin) at the full fit's λ, then λ by the same folds (:func:`crossval.choose`). At one
    λ the score is one Cholesky solve per fold; scoring each candidate at its best λ, as the
    full fit does, named every end off by more than 4 mm on the round trips (toe SD 7.0 /
    4.8 / 16.0 mm for errors 6.1 / 4.3 / 7.1 mm) but took 2.2 times as long (2.7 s for five
    stances), past issue 9's 2 s. The candidates span ``span_rad`` (default: the resample's own
    supported range). Nothing changes with fewer than two distinct stances. With ``shared``
    holding the full fit (:class:`Designs` ``full``: ``data`` and ``state`` are then a resample
    of it, ``pick``), each score is summed from the full fit's stances (:meth:`Designs.score`):
    the same score to rounding (4e-9 relative), without building the resample's problem.
    """
    groups = [[k for k, s in enumerate(pick) if s == orig] for orig in sorted(set(pick))]
    if len(groups) < 2 or state.choice is None:
        return
    span = span_rad if span_rad is not None else joint.support_range(
        state.gamma_rad, data.stance, data.count, params.support_stances, state.weights)
    ridge, tangent = state.scale_m / params.height_offset_sd_m, joint.tangents(state, data)
    weight = state.choice.weight
    score_of: Callable[[basis.Knots], float]
    if shared is not None and shared.full is not None:
        score_of = functools.partial(shared.score, pick=pick, weight=weight)
    else:
        score_of = pivots.scorer(state.gamma_rad, (data.x_m, data.y_m), data.stance,
                                 weights=state.weights, ridge=ridge, tangent=tangent,
                                 folds=groups, weight=weight, design_of=design_of)
    cache = shared.knot_sets if shared is not None and span_rad is shared.span_rad else None
    state.knots = pivots.choose_edges(span, score_of, params.knot_spacing_rad, cache=cache)
    state.theta = None
    problem = stacked.build(state.knots, state.gamma_rad, (data.x_m, data.y_m), data.stance,
                            weights=state.weights, ridge=ridge,
                            design=design_of(state.knots) if design_of is not None else None)
    pen = stacked.roughness_rows(state.knots, problem.layout, None, joint.ORDER)
    state.choice = crossval.choose(problem, pen, np.ones(problem.layout.width, dtype=bool),
                                   tangent, groups)

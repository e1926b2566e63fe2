"""The stance bootstrap's edges chosen again (issue 9, items 5–6): the pieces it is built from.

A replicate's heel and toe edges are scored by cross-validation at the full fit's λ, with the
copies of one original stance left out together, on designs cached across replicates.
Each piece must equal what it replaces: a fold of copies the stance left out of the data, the
cache a fresh design; and a replicate that is the data must choose the full fit's edges.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from footdesign.fit import basis, crossval, joint, stacked
from footdesign.fit import replicate as rep
from footdesign.fit.core import single_threaded_blas
from footdesign.fit.params import FitParams
from footdesign.fit.synthetic import rocker_foot, stance_set


@pytest.fixture(scope="module")
def full():
    params = FitParams()
    data, _ = joint.read_stances(stance_set(rocker_foot(), noise_m=0.0015, seed=0), params)
    with single_threaded_blas():
        state = joint.run_joint(data, params)
    return data, state, params


def problem_of(data, state, params, knots=None):
    knots = knots or state.knots
    prob = stacked.build(knots, state.gamma_rad, (data.x_m, data.y_m), data.stance,
                         weights=state.weights, ridge=state.scale_m / params.height_offset_sd_m)
    return prob, stacked.roughness_rows(knots, prob.layout, None, 2)


def test_a_fold_of_copies_scores_as_the_stance_left_out(full):
    # A replicate with stance 0 twice: leaving both copies out trains on stances 1-4, as
    # leaving stance 0 out of the data does, and each copy's error is that stance's: exactly
    # twice the error at any λ (to roundoff). Leaving one copy out lets its twin help predict
    # it (measured 2.5 % less than the stance's own error: one stance in five moves the foot
    # little).
    data, state, params = full
    lam = np.array([state.choice.weight])

    def error(d, st, fold):
        prob, pen = problem_of(d, st, params)
        free = np.ones(prob.layout.width, dtype=bool)
        return float(crossval.fold_error(prob, pen, free, fold, weights=lam,
                                         tangent=joint.tangents(st, d))[0])

    alone = error(data, state, [0])
    sub, rows = data.subset([0, 0, 1, 2, 3, 4])
    twin = replace(state, gamma_rad=state.gamma_rad[rows], weights=state.weights[rows])
    assert error(sub, twin, [0, 1]) == pytest.approx(2.0 * alone, rel=1e-6)
    assert error(sub, twin, [0]) < alone


def test_the_design_cache_gives_the_fresh_design(full):
    data, state, _ = full
    designs = rep.Designs(state.gamma_rad, np.array([-0.3, 0.5]))
    rows = np.array([5, 0, 7, 7, 40])
    knots = basis.Knots.covering(np.array([-0.3, 0.5]), math.radians(1.0), 64)
    for _ in range(2):  # computed, then cached
        ax, ay = designs.at(knots, rows)
        fx, fy = basis.design(knots, state.gamma_rad[rows])
        np.testing.assert_array_equal(ax, fx)
        np.testing.assert_array_equal(ay, fy)
    assert len(designs.cache) == 1


def test_a_replicate_of_distinct_stances_chooses_the_full_fits_edges(full):
    # Every stance once, in order: the replicate is the full fit's data, its edges scored at
    # the full fit's λ where the full fit scored each at its best λ, and at the final foot
    # angles, not those of the freeze: edges within one candidate step (2°; measured 0.6°).
    data, state, params = full
    span = joint.support_range(state.gamma_rad, data.stance, data.count, params.support_stances,
                               state.weights)
    designs = rep.Designs(state.gamma_rad, span)
    replicate = rep.refit(data, state, list(range(data.count)), params, designs=designs)
    for end in (0, -1):
        assert abs(replicate.knots.gamma_rad[end] - state.knots.gamma_rad[end]) <= math.radians(2)


def test_one_distinct_stance_keeps_the_full_fits_knots(full):
    data, state, params = full
    designs = rep.Designs(state.gamma_rad, np.array([-0.3, 0.5]))
    replicate = rep.refit(data, state, [2, 2, 2, 2, 2], params, designs=designs)
    assert replicate.knots is state.knots and not designs.cache


@pytest.mark.parametrize("pick", [[0, 0, 1, 2, 3], [4, 1, 1, 1, 3], [2, 0, 4, 1, 3],
                                  [3, 3, 0, 0, 0]])
def test_a_resamples_score_from_the_full_fits_blocks_is_its_own_problems(full, pick):
    # The bootstrap scores each candidate from the full fit's per-stance normal equations
    # (`Designs.score`); it must equal the fixed-λ score of the resample's own problem
    # (`crossval.score`) to rounding: the folds' normal equations summed in another order and
    # solved by LU, not a Cholesky downdate (measured 4e-9 relative; allowed 1e-7).
    data, state, params = full
    ridge = state.scale_m / params.height_offset_sd_m
    designs = rep.Designs(state.gamma_rad, np.array([-0.3, 0.5]),
                          full=(data, state.weights, ridge, joint.tangents(state, data)))
    sub, rows = data.subset(pick)
    twin = replace(state, gamma_rad=state.gamma_rad[rows], weights=state.weights[rows])
    groups = [[k for k, s in enumerate(pick) if s == o] for o in sorted(set(pick))]
    for edges in ([-0.3, 0.5], [-0.2, 0.42]):
        knots = basis.Knots.covering(np.array(edges), params.knot_spacing_rad, 3600)
        prob, pen = problem_of(sub, twin, params, knots)
        own = crossval.score(prob, pen, joint.tangents(twin, sub), folds=groups,
                             weight=state.choice.weight)
        assert designs.score(knots, pick, state.choice.weight) == pytest.approx(own, rel=1e-7)

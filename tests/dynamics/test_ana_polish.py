"""The fixed point, not the search's path (issue 11): the exact-DG polish after Newton.

Newton stops at a scaled residual below 100·rtol (1e-7), wherever its path took it; the polish
(`dynamics.analysis.newton_polish`) takes an exact-DG Newton step from there, which squares the
error, and evaluates DG at the polished point for the multipliers. Two search paths then give
one fixed point to the computed map's noise floor (~1e-11 scaled on fitted feet, measured on
seven), far inside the 1e-9 asked.
"""

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest

from dynamics import CompliantBiped, DynamicsError, SearchSettings, find_limit_cycle
from dynamics.analysis.newton import FixedPointResult, solve_fixed_point
from dynamics.analysis.newton_polish import polish_fixed_point
from dynamics.analysis.newton_settings import NewtonSettings
from dynamics.analysis.section import Section
from footdesign import FootProfile
from footdesign.support_table import SupportTable

DATA = Path(__file__).parent / "data"
BIPED = CompliantBiped()
SCALE = np.ones(2)


def _smooth(z):
    """A smooth map with the fixed point z* = (1, 2): P(z) = z + A (z − z*) + q(z − z*)."""
    d = z - np.array([1.0, 2.0])
    return z + np.array([[0.5, 0.2], [-0.3, 0.4]]) @ d + 0.3 * np.array([d[0] * d[1], d[0] ** 2])


def _with_dp(z):
    d = z - np.array([1.0, 2.0])
    dq = 0.3 * np.array([[d[1], d[0]], [2 * d[0], 0.0]])
    return _smooth(z), np.eye(2) + np.array([[0.5, 0.2], [-0.3, 0.4]]) + dq


def _converged_at(x):
    r = float(np.max(np.abs(_smooth(x) - x)))
    return FixedPointResult(x, True, r, 3, 10, "converged", history=(1.0, r))


def test_one_exact_step_squares_the_error_of_newtons_point():
    res = _converged_at(np.array([1.0 + 3e-7, 2.0 - 2e-7]))
    out = polish_fixed_point(_with_dp, res, scale=SCALE, steps=1)
    # quadratic: |e1| <= |D²P| |e0|² / σ_min(DP − I) ~ 0.6 · 1e-13 / 0.3, above rounding (1e-16)
    assert np.max(np.abs(out.x - [1.0, 2.0])) <= 1e-12
    assert out.residual <= 1e-12 < res.residual
    assert out.map_calls == res.map_calls + 2 and out.jacobian_exact
    np.testing.assert_allclose(out.jacobian, _with_dp(out.x)[1], rtol=0, atol=0)
    assert out.history == (*res.history, out.residual)


def test_two_newton_points_polish_to_one_fixed_point():
    a = polish_fixed_point(_with_dp, _converged_at(np.array([1.0 + 1e-6, 2.0])), scale=SCALE)
    b = polish_fixed_point(_with_dp, _converged_at(np.array([1.0, 2.0 - 1e-6])), scale=SCALE)
    assert np.max(np.abs(a.x - b.x)) <= 1e-12  # |e0|² ~ 1e-12 · the curvature 0.3 / σ_min


def test_a_known_dp_saves_the_first_call_and_a_failing_map_keeps_newtons_point():
    res = _converged_at(np.array([1.0 + 1e-7, 2.0]))
    known = polish_fixed_point(_with_dp, res, scale=SCALE, start=_with_dp(res.x))
    assert known.map_calls == res.map_calls + 1
    failed = polish_fixed_point(lambda z: None, res, scale=SCALE)
    assert np.array_equal(failed.x, res.x) and not failed.jacobian_exact
    assert failed.map_calls == res.map_calls + 1  # the failed evaluation is counted
    unconverged = dataclasses.replace(res, converged=False)
    assert polish_fixed_point(_with_dp, unconverged, scale=SCALE) is unconverged


def test_newton_from_far_with_a_growing_trust_radius_reaches_the_same_point():
    # the start 6 scaled units away: a radius fixed at 0.5 walks there in ~12 cut steps
    far = np.array([7.0, 2.0])
    fixed = solve_fixed_point(_smooth, far, scale=SCALE, settings=NewtonSettings(tol=1e-12))
    grown = solve_fixed_point(_smooth, far, scale=SCALE,
                              settings=NewtonSettings(tol=1e-12, trust_growth=2.0))
    assert fixed.converged and grown.converged
    assert np.max(np.abs(grown.x - fixed.x)) <= 1e-11
    assert grown.iterations < fixed.iterations


def test_newton_settings_reject_a_shrinking_trust_radius():
    with pytest.raises(ValueError, match="trust_growth"):
        NewtonSettings(trust_growth=0.5)
    with pytest.raises(ValueError, match="stale_trials"):
        NewtonSettings(stale_trials=0)
    with pytest.raises(DynamicsError, match="polish_steps"):
        SearchSettings(polish_steps=-1)


@pytest.fixture(scope="module")
def example_foot():
    return FootProfile.from_csv(DATA / "foot_example_human.csv")


@pytest.fixture(scope="module")
def example_cycle(cycle):
    return cycle  # find_limit_cycle(BIPED, example_foot), shared (conftest)


def test_a_cold_search_and_a_warm_start_give_one_fixed_point(example_foot, example_cycle):
    section = Section(BIPED, example_foot, 1e-9)
    z = section.restrict(example_cycle.state)
    off = section.lift(z + 1e-4 * section.scale * np.random.default_rng(1).uniform(-1, 1, z.size))
    guessed = find_limit_cycle(BIPED, example_foot, warm_start=off)
    unpolished = find_limit_cycle(BIPED, example_foot, warm_start=off,
                                  settings=SearchSettings(polish_steps=0))
    assert guessed.found and unpolished.found and guessed.strategy == "warm start"
    # measured 2e-13 apart (main's unpolished fixed points: 5.6e-11 … 1.2e-8 from the polished)
    assert np.max(np.abs(guessed.state - example_cycle.state)) <= 1e-9
    # Newton stops below 100·rtol; the polished residual is the DG map's noise (5e-12 measured)
    assert example_cycle.residual <= 1e-10 < unpolished.residual <= 1e-7
    # the multipliers' DG is integrated at points 1e-13 apart, so they agree to the DG step's own
    # noise (measured 1.7e-6 abs at most, 2.6e-7 of max |λ| 6.5): the 1e-6 relative
    lam, ref = guessed.multipliers.nontrivial, example_cycle.multipliers.nontrivial
    assert np.max(np.abs(np.sort_complex(lam) - np.sort_complex(ref))) <= 1e-6 * np.max(
        np.abs(ref))


def _human_case_foot():
    table = np.loadtxt(DATA / "foot_human_case_curvature.csv", delimiter=",", skiprows=1)
    heel = json.loads((DATA / "foot_human_case.json").read_text())["heel_xy_m"]
    return FootProfile.from_table(SupportTable.from_curvature(table[:, 0], table[:, 1], heel))


# measured (the default seeds; main before this change in brackets): 41 (56), 45 (48), 57 (58);
# the budget for a gait found from the default seeds is 60
@pytest.mark.parametrize("make", [None, _human_case_foot, lambda: FootProfile.circle(0.1)],
                         ids=["example", "human_case", "circle_0.1"])
def test_the_cold_search_finds_the_gait_in_at_most_60_map_calls(make, cycle):
    # the example: conftest's cold search of foot_example_human.csv (the same call)
    lc = cycle if make is None else find_limit_cycle(BIPED, make())
    assert lc.found and lc.strategy.startswith("direct search")
    assert lc.map_calls <= 60
    assert lc.jacobian_calls == 2  # the polish: DG at Newton's point and at the polished one


def test_a_limit_cycle_from_a_nearby_guess_with_multipliers_in_5_map_calls(example_foot,
                                                                          example_cycle):
    near = dataclasses.replace(BIPED, slope_rad=BIPED.slope_rad - math.radians(0.1))
    lc = find_limit_cycle(near, example_foot, example_cycle.state,
                          settings=SearchSettings(jacobian="exact"))
    assert lc.found and lc.multipliers.matrix is not None
    # every call counted, the DG ones included: the guess and 3 full-Newton steps (all with DG),
    # the plausibility check (a guess is not polished: full Newton's last point is within
    # 1e-11 already); measured 5 on three committed feet
    assert lc.map_calls <= 5 and lc.jacobian_calls >= lc.map_calls - 1

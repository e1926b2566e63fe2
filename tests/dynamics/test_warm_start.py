"""`find_limit_cycle(..., warm_start=)`: Newton from an earlier solution first, the search after.

On the bundled example's fitted foot (the session's `cycle`, found by the search from the
seeds): its own fixed point as the warm start is the same gait bit for bit — the polish's
recorded DG step there is already within its floor — at 1 map call (that step: the multipliers
and the check) against the search's ≈ 50; a warm start from
which Newton cannot reach a gait falls back to the search and still finds it, the attempt
counted.
"""

from pathlib import Path

import numpy as np
import pytest

from dynamics import CompliantBiped, Section, find_limit_cycle
from dynamics.model.state import THETA
from footdesign import FootProfile


@pytest.fixture(scope="module")
def example_foot():
    return FootProfile.from_csv(Path(__file__).parent / "data" / "foot_example_human.csv")


def test_warm_start_at_the_fixed_point_is_the_searched_gait(cycle, example_foot):
    warm = find_limit_cycle(CompliantBiped(), example_foot, warm_start=cycle.state)
    assert warm.found and warm.strategy == "warm start"
    np.testing.assert_array_equal(warm.state, cycle.state)
    np.testing.assert_array_equal(warm.multipliers.nontrivial, cycle.multipliers.nontrivial)
    assert warm.map_calls <= 5 < cycle.map_calls
    assert warm.attempts[0].startswith("warm start: Newton converged in 0 iterations")
    # a polished point is recognised on the polish's own step (one recorded DG step), and the
    # gait's numbers come from that step as the cold search's did: equal to the last bit
    assert warm.map_calls == 1
    assert (warm.step_length_m, warm.step_period_s) == (cycle.step_length_m, cycle.step_period_s)
    assert warm.heel_strike == cycle.heel_strike


def test_a_useless_warm_start_falls_back_to_the_search(cycle, example_foot):
    bad = cycle.state.copy()
    bad[THETA] = 0.6  # the stance leg 34° ahead of the ankle: no step from there
    out = find_limit_cycle(CompliantBiped(), example_foot, warm_start=bad)
    assert out.found and out.strategy.startswith("direct search")
    assert out.attempts[0].startswith("warm start: Newton")
    assert out.map_calls > cycle.map_calls  # the failed attempt is counted
    section = Section(CompliantBiped(), example_foot)
    gap = np.abs(section.restrict(out.state) - section.restrict(cycle.state)) / section.scale
    assert np.max(gap) <= 1e-6  # the same gait (Newton's tolerance: 1e-7 of the scales)

"""What the gait search costs in map calls, and that the cheaper routes find the same gait.

Issue 11 ("Done when"): a gait found from the default seeds in ≤ 60 map calls (Jacobian steps
included), the same fixed point (≤ 1e-8) and multipliers (≤ 1e-6 relative) as the Richardson
route. Map-call counts are deterministic (same seeds, same Newton path), so they are asserted
exactly as bounds.
"""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from dynamics import CompliantBiped, SearchSettings, find_limit_cycle
from dynamics.analysis.newton import solve_fixed_point
from dynamics.analysis.newton_settings import NewtonSettings
from footdesign import FootProfile

DATA = Path(__file__).parent / "data"
BIPED = CompliantBiped()


@pytest.fixture(scope="module")
def example_foot():
    return FootProfile.from_csv(DATA / "foot_example.csv")


@pytest.fixture(scope="module")
def example_cycle(cold_cycle):
    return cold_cycle("foot_example")  # find_limit_cycle(BIPED, example_foot), shared


# measured 60, 31, 41 (a growing trust radius for the seeds' Newton, stale Broyden directions
# refreshed after 2 trials, the polish's last DG step as the plausibility record; before: 54, 31,
# 49 with the walks ranked by their energy balance, 46, 27, 90 in the previous order)
@pytest.mark.parametrize(("name", "budget"), [("foot_example", 60), ("foot_hl12", 60),
                                               ("foot_example_human", 60)])
def test_default_search_finds_the_gait_within_its_map_call_budget(name, budget, cold_cycle):
    lc = cold_cycle(name)  # find_limit_cycle(BIPED, data/<name>.csv), shared (conftest)
    assert lc.found and lc.strategy.startswith("direct search")
    assert lc.map_calls <= budget
    # the polish: DG at Newton's point, one exact Newton step, DG there (the multipliers' DG)
    assert lc.jacobian_calls == 1 + SearchSettings().polish_steps


def test_exact_floquet_agrees_with_richardson(example_foot, example_cycle):
    old = find_limit_cycle(BIPED, example_foot,
                           settings=SearchSettings(floquet="richardson", start_failures=None))
    assert old.found
    # same Newton path: the fixed point does not depend on how the multipliers are computed
    assert np.max(np.abs(example_cycle.state - old.state)) <= 1e-8
    lam, ref = example_cycle.multipliers.nontrivial, old.multipliers.nontrivial
    # DG from the variational equations is within ~1e-7 of Richardson's (test_dyn_monodromy)
    assert np.max(np.abs(lam - ref)) <= 1e-6 * np.max(np.abs(ref))
    assert old.map_calls - example_cycle.map_calls >= 4 * 8 - 1  # 4n Richardson calls saved


def test_multipliers_keep_their_matrix(example_cycle):
    jac = example_cycle.multipliers.matrix
    assert jac is not None and jac.shape == (8, 8)
    eig = np.linalg.eigvals(jac)
    for lam in example_cycle.multipliers.nontrivial:
        assert np.min(np.abs(eig - lam)) <= 1e-12 * max(1.0, abs(lam))


def _near(cycle, delta_deg):
    return dataclasses.replace(BIPED, slope_rad=BIPED.slope_rad + math.radians(delta_deg))


def test_neighbour_jacobian_warm_start_saves_calls_and_finds_the_same_gait(example_foot,
                                                                          example_cycle):
    walker = _near(example_cycle, -0.25)
    cold = find_limit_cycle(walker, example_foot, example_cycle.state)
    warm = find_limit_cycle(walker, example_foot, example_cycle.state,
                            jacobian=example_cycle.multipliers.matrix)
    assert cold.found and warm.found
    assert np.max(np.abs(warm.state - cold.state)) <= 1e-8
    assert warm.map_calls < cold.map_calls


def test_a_wrong_warm_start_jacobian_still_gives_the_gait(example_foot, example_cycle):
    walker = _near(example_cycle, -0.25)
    cold = find_limit_cycle(walker, example_foot, example_cycle.state)
    wrong = find_limit_cycle(walker, example_foot, example_cycle.state, jacobian=np.zeros((8, 8)))
    assert wrong.found, wrong.reason
    assert np.max(np.abs(wrong.state - cold.state)) <= 1e-8


def test_newton_gives_up_after_its_failure_budget():
    # P(z) = z/2 + 1 has its fixed point z = 2 where the map is undefined (z > 1.5): every trial
    # step toward it fails, and the budget stops the line search and Levenberg-Marquardt early
    def fails_beyond(z):
        return None if z[0] > 1.5 else 0.5 * z + 1.0

    capped = solve_fixed_point(fails_beyond, np.array([0.0]),
                               settings=NewtonSettings(max_failed_calls=3))
    free = solve_fixed_point(fails_beyond, np.array([0.0]), settings=NewtonSettings())
    assert not capped.converged and "gave up after 3 failed trial steps" in capped.reason
    assert capped.map_calls < free.map_calls


def test_the_walk_of_least_rate_change_is_newtons_first_start(cycle):
    # the bundled example's foot: the longest walk (seed 4) ran into flight before, the walk
    # that keeps its rates over a step converges first time
    lc = cycle  # find_limit_cycle(BIPED, foot_example_human.csv), shared (conftest)
    newton = [line for line in lc.attempts if line.startswith("direct seed")]
    assert len(newton) == 1 and "converged" in newton[0]


def test_walks_are_ranked_by_the_change_of_their_rates(example_foot):
    from dynamics.analysis.section import Section
    from dynamics.analysis.seeds import rate_positions, walk_seeds

    section = Section(BIPED, example_foot, 1e-9)
    walks, _, _ = walk_seeds(section, 6, enough=6)
    assert len(walks) == 6
    assert all(w.steps < 6 for w in walks)  # an unstable gait: no walk completes every step
    changes = [w.rate_change for w in walks]
    assert changes == sorted(changes)
    best = walks[0]
    image = section(best.z)  # the rate change is that of the best iterate's own step
    rates = rate_positions(section)
    assert np.max(np.abs((image - best.z)[rates] / section.scale[rates])) == pytest.approx(
        best.rate_change, rel=1e-12)


def test_search_settings_reject_unknown_floquet_route():
    from dynamics import DynamicsError

    with pytest.raises(DynamicsError, match="floquet"):
        SearchSettings(floquet="central")
    with pytest.raises(DynamicsError, match="start_failures"):
        SearchSettings(start_failures=0)
    with pytest.raises(DynamicsError, match="ranked_walks"):
        SearchSettings(ranked_walks=0)


def test_a_warm_start_from_another_foots_gait_still_gives_this_foots_gait(example_foot,
                                                                          example_cycle,
                                                                          cold_cycle):
    # an old cache: the gait (and DG) of another fitted foot, same walker and slope
    other = cold_cycle("foot_hl12")  # find_limit_cycle(BIPED, foot_hl12.csv), shared
    assert other.found and np.max(np.abs(other.state - example_cycle.state)) > 1e-3
    warm = find_limit_cycle(BIPED, example_foot, other.state,
                            jacobian=other.multipliers.matrix)
    assert warm.found, warm.reason
    # Newton converges to 100·rtol on the scaled residual: ~1e-9 in the state
    assert np.max(np.abs(warm.state - example_cycle.state)) <= 1e-8
    assert warm.map_calls < example_cycle.map_calls

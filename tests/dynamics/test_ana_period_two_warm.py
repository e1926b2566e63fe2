"""`find_period_two(..., warm_start=)`: Newton from an earlier orbit first, the flip starts after.

The semi-ellipse foot of test_ana_period_two (a flip-unstable period-1 gait with an unstable
period-2 orbit next to it): from the cold search's own orbit, Newton's first evaluation of G∘G
is within tolerance, so the orbit, its steps and its multipliers are the cold search's bit for
bit, for Newton's one G∘G (2 map calls), the two plausibility steps and the multipliers' calls;
a stale hint (the period-1 fixed point itself: Newton stays on the period-1 gait) is rejected
and the search from the flip eigenvector finds the same orbit as without a hint.
"""

import json

import numpy as np
import pytest

from dynamics import CompliantBiped, find_limit_cycle
from dynamics.analysis.period_two import find_period_two, period_two_multipliers
from dynamics.analysis.search import SearchSettings
from dynamics.analysis.section import Section
from footdesign import FootProfile

BIPED = CompliantBiped()
SEMI = FootProfile.semi_ellipse(0.13, 0.07, (0.04, 0.0))
SEMI_GUESS = [0.0, 0.06602, -0.37409, 0.94169, -0.5349, 0.96784, 0.07282, -0.01476, 1.10291,
              -0.46267, -1.05766, 0.41535]  # the period-1 gait, re-found by Newton
SETTINGS = SearchSettings()


@pytest.fixture(scope="module")
def cold():
    cycle = find_limit_cycle(BIPED, SEMI, SEMI_GUESS)
    section = Section(BIPED, SEMI, SETTINGS.rtol)
    p2 = find_period_two(section, cycle.state, settings=SETTINGS,
                         jacobian=cycle.multipliers.matrix)
    assert cycle.found and p2.found, p2.reason
    return cycle, p2, section.tally["map calls"]


def _multiplier_calls(p2):
    section = Section(BIPED, SEMI, SETTINGS.rtol)
    z1, z2 = (section.restrict(s) for s in p2.states)
    period_two_multipliers(section, z1, z2, SETTINGS.floquet_step(), exact=SETTINGS.exact_floquet,
                           tangent_step=SETTINGS.newton().fd_step if SETTINGS.tangent_floquet
                           else None, forward_step=SETTINGS.forward_step)
    return section.tally["map calls"]


def test_the_previous_orbit_gives_the_same_orbit_bit_for_bit(cold):
    cycle, p2, cold_calls = cold
    hint = np.array(json.loads(json.dumps(p2.record()))["states"][0])  # as gait.json keeps it
    section = Section(BIPED, SEMI, SETTINGS.rtol)
    warm = find_period_two(section, cycle.state, settings=SETTINGS,
                           jacobian=cycle.multipliers.matrix, warm_start=hint)
    assert warm.found and warm.warm_start and not p2.warm_start
    np.testing.assert_array_equal(warm.states, p2.states)
    np.testing.assert_array_equal(warm.multipliers.nontrivial, p2.multipliers.nontrivial)
    assert warm.step_lengths_m == p2.step_lengths_m
    assert warm.step_periods_s == p2.step_periods_s
    # one G∘G (2 steps), both steps' plausibility (2), the multipliers: nothing else
    assert section.tally["map calls"] == 4 + _multiplier_calls(p2) < cold_calls
    record = warm.record()
    assert record.pop("warm_start") is True and record.pop("attempts") == 1
    assert record == {k: v for k, v in p2.record().items() if k != "attempts"}


def test_a_stale_hint_falls_back_to_the_flip_starts(cold):
    cycle, p2, cold_calls = cold
    section = Section(BIPED, SEMI, SETTINGS.rtol)
    warm = find_period_two(section, cycle.state, settings=SETTINGS,
                           jacobian=cycle.multipliers.matrix, warm_start=cycle.state)
    assert warm.found and not warm.warm_start
    assert warm.attempts == p2.attempts + 1  # the hint's attempt, then the cold search's
    np.testing.assert_array_equal(warm.states, p2.states)  # the same starts after the hint
    assert section.tally["map calls"] > cold_calls  # the hint's Newton is counted too
    assert "warm_start" not in warm.record()

"""The study's period-2 search from the cycle's own DG: the same orbit for fewer map calls.

`study_gait` hands `find_period_two` the limit cycle's exact DG (`FloquetMultipliers.matrix`)
for the flip direction, instead of n + 1 = 9 forward differences, and takes the orbit's second
state from the first state's plausibility step. The flip vector then differs by the forward
differences' error (~1e-5), which Newton on G∘G removes: the orbit agrees to its tolerance
(100 rtol of the scale) and the multipliers, computed the same way at the same orbit, to that
times their sensitivity (measured on the bundled example's fitted foot: 4e-13 and 7e-9
relative; `foot_example.csv` 4e-12 / 1.4e-8; `foot_hl12.csv` 2e-13 / 3e-9).
"""

import numpy as np
import pytest

from dynamics import CompliantBiped
from dynamics.analysis.limit_cycle import find_limit_cycle
from dynamics.analysis.period_two import find_period_two
from dynamics.analysis.section import Section
from footdesign import FootProfile

SEMI = FootProfile.semi_ellipse(0.13, 0.07, (0.04, 0.0))
SEMI_GUESS = [0.0, 0.06602, -0.37409, 0.94169, -0.5349, 0.96784, 0.07282, -0.01476, 1.10291,
              -0.46267, -1.05766, 0.41535]  # the flip-unstable gait (λ −6.317)


@pytest.fixture(scope="module")
def both():
    biped = CompliantBiped()
    cycle = find_limit_cycle(biped, SEMI, SEMI_GUESS)
    out = []
    for jacobian in (None, cycle.multipliers.matrix):
        section = Section(biped, SEMI, 1e-9)
        out.append((find_period_two(section, cycle.state, jacobian=jacobian), section))
    return cycle, out


def test_the_same_orbit_from_the_cycles_dg(both):
    cycle, ((plain, _), (given, _)) = both
    assert cycle.multipliers.has_flip
    assert plain.found and given.found and plain.attempts == given.attempts
    scale = Section(CompliantBiped(), SEMI, 1e-9).scale
    free = list(Section(CompliantBiped(), SEMI, 1e-9).free)
    assert np.max(np.abs(plain.states[:, free] - given.states[:, free]) / scale) <= 1e-7
    np.testing.assert_allclose(given.multipliers.nontrivial, plain.multipliers.nontrivial,
                               rtol=1e-6, atol=1e-6 * plain.multipliers.max_abs)


def test_the_flip_direction_costs_no_map_call(both):
    _, ((_, plain_section), (_, given_section)) = both
    n = len(plain_section.free)
    assert plain_section.tally["map calls"] - given_section.tally["map calls"] == n + 1

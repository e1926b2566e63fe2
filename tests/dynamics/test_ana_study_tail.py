"""The study's steps next to the fixed point from its exact DG (dynamics.analysis.linear_tail).

Against the same walks integrated step by step: on the stable Table I biped (0.30 m back
rocker, |λ| 0.46) the starts that come back cross the 1e-6 ball after ~25 steps; from there the
linear steps go to z* itself while the integrated ones settle on the computed map's own fixed
point, within Newton's tolerance (100 rtol = 1e-7 of the scale) of z*, so the two agree to that
bound (measured 9.6e-9; the quadratic remainder at 1e-6 is ~1e-12). The portrait of a linear
step is the fixed point's own step: its samples move by the within-step sensitivity times 1e-6,
asserted below 1e-5 rad, rad/s and s (measured 2.8e-7 and 1.3e-7 s; a pixel of Fig. 6 is ~1e-3
of its axes).
"""

import numpy as np
import pytest

from dynamics import CompliantBiped
from dynamics.analysis.limit_cycle import find_limit_cycle
from dynamics.analysis.linear_tail import LINEAR_TOL, LinearTail
from dynamics.analysis.section import Section
from dynamics.analysis.study_runner import _starts, study_gait, walk
from footdesign import FootProfile

BACK_ROCKER = FootProfile.circle(0.3, (-0.02, 0.22))  # the stable biped gait
SEMI = FootProfile.semi_ellipse(0.13, 0.07, (0.04, 0.0))
SEMI_GUESS = [0.0, 0.06602, -0.37409, 0.94169, -0.5349, 0.96784, 0.07282, -0.01476, 1.10291,
              -0.46267, -1.05766, 0.41535]  # the flip-unstable gait (|λ| 6.3)


@pytest.fixture(scope="module")
def stable():
    biped = CompliantBiped()
    cycle = find_limit_cycle(biped, BACK_ROCKER)
    section = Section(biped, BACK_ROCKER, 1e-9)
    tail = LinearTail(section, cycle.state, cycle.multipliers.matrix)
    starts = _starts(section, cycle.state, 4, 0.05, 0)
    pairs = [(walk(section, s, 100, tail=tail), walk(section, s, 100)) for s in starts]
    return section, cycle, pairs


def test_linear_steps_agree_with_integrated_ones(stable):
    section, cycle, pairs = stable
    assert cycle.stable and cycle.max_abs_multiplier == pytest.approx(0.462, abs=1e-3)
    back = [(fast, slow) for fast, slow in pairs if not slow.failure]
    assert len(back) == 3  # test_ana_study: three of the four starts come back
    for fast, slow in back:
        assert fast.failure == "" and fast.states.shape == slow.states.shape == (101, 12)
        assert 60 <= fast.linear_steps <= 86  # 0.46^k · 0.05 ≤ 1e-6 needs k ≥ 14 (and the ball)
        diff = np.array([section.restrict(a) - section.restrict(b)
                         for a, b in zip(fast.states, slow.states, strict=True)])
        assert np.max(np.abs(diff) / section.scale) <= 1e-7
        np.testing.assert_allclose(fast.states[:, [0, 1, 6, 7]], slow.states[:, [0, 1, 6, 7]],
                                   atol=1e-9)  # the ankle: x = 0 and the rolling constraint
        assert fast.portrait.shape == slow.portrait.shape
        np.testing.assert_allclose(fast.portrait[:, [0, 2, 3]], slow.portrait[:, [0, 2, 3]],
                                   atol=1e-5)
        # times: each linear step lasts the fixed point's period, off by ≤ |∇T| · 1e-6 a step
        np.testing.assert_allclose(fast.portrait[:, 1], slow.portrait[:, 1], atol=1e-5)


def test_a_failing_start_fails_the_same_way(stable):
    _, _, pairs = stable
    failed = [(fast, slow) for fast, slow in pairs if slow.failure]
    assert len(failed) == 1
    fast, slow = failed[0]
    assert fast.failure == slow.failure and fast.linear_steps == 0
    np.testing.assert_array_equal(fast.states, slow.states)


def test_no_prediction_outside_the_ball():
    biped = CompliantBiped()
    cycle = find_limit_cycle(biped, SEMI, SEMI_GUESS)
    section = Section(biped, SEMI, 1e-9)
    tail = LinearTail(section, cycle.state, cycle.multipliers.matrix)
    z = section.restrict(cycle.state)
    values, vectors = np.linalg.eig(cycle.multipliers.matrix)
    flip = np.real(vectors[:, np.argmin(values.real)])
    flip = flip / np.max(np.abs(flip / section.scale))  # unit scaled max-norm
    # |λ| 6.3 along the flip: 1e-7 ahead stays inside, 0.5e-6 would leave the 1e-6 ball
    assert tail.step(section.lift(z + 1e-7 * flip)) is not None
    assert tail.step(section.lift(z + 0.5 * LINEAR_TOL * flip)) is None
    assert tail.step(section.lift(z + 2.0 * LINEAR_TOL * flip)) is None


def test_the_study_records_its_linear_steps():
    study = study_gait(CompliantBiped(), BACK_ROCKER, perturbation=0.05, period_two=False)
    steps = study.search["linear_steps"]
    assert len(steps) == 4 and sum(s > 0 for s in steps) == 3
    off = study_gait(CompliantBiped(), BACK_ROCKER, perturbation=0.05, period_two=False,
                     cycle=None, linear_tol=None)
    assert off.search["linear_steps"] == [0, 0, 0, 0]
    assert off.converged == study.converged == 3
    np.testing.assert_allclose(study.steps, off.steps, atol=1e-7)


def test_bad_tails_are_rejected():
    section = Section(CompliantBiped(), BACK_ROCKER, 1e-9)
    with pytest.raises(ValueError, match="DG"):
        LinearTail(section, np.zeros(12), np.eye(4))
    with pytest.raises(ValueError, match="tol"):
        LinearTail(section, np.zeros(12), np.eye(8), tol=0.0)

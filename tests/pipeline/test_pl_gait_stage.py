"""The gait stage outside the integrator (issue 11): overlap and reuse change no result.

On Goswami's compass gait (hip 10 kg, legs 5 kg, a = b = 0.5 m) at −4.75°, where the period-1
gait is flip-unstable and a period-2 gait exists (Goswami et al. 1998; the slope map's own tests
follow it from −3°):

* the study keeps D(G∘G) of its period-2 orbit (`GaitStudy.period_two_matrix`): its eigenvalues
  are the record's multipliers;
* a slope map given that study as a `PeriodTwoSource` — called from the rows' threads, the
  way the gait stage passes its study still running beside the map — gives the rows of a map
  given the record as a dict, period-2 multipliers to Newton's tolerance (the first continued
  orbit starts from that D(G∘G) instead of forward differences: 70 → 16 map calls on the
  bundled example's fitted foot, 8 free coordinates; here, 4 free, where forward differences
  cost 10 calls, the map spends 97 calls against 91);
* a row's friction ratio from the plausibility check's recorded steps equals the one of two
  fresh recorded steps: bit for bit for the period-1 gait (the same steps), to 1e-9 for the
  period-2 orbit (its second step starts from the lifted z₂, the same state to rounding).
"""

import dataclasses
import math
import threading

import numpy as np
import pytest

from dynamics import DynamicsError, RigidWalker, consistent_state, find_limit_cycle, study_gait
from dynamics.analysis.section import Section
from dynamics.design import SlopeMapSettings, slope_map
from dynamics.design.walk_point import friction_ratio, steps_friction_ratio
from footdesign import FootProfile

POINT = FootProfile.point()
GOSWAMI = RigidWalker(hip_mass_kg=10.0, leg_mass_kg=5.0, leg_length_m=1.0,
                      leg_com_from_hip_m=0.5, leg_inertia_kg_m2=0.0,
                      slope_rad=-math.radians(3.0), gravity_m_s2=9.81)
MU = (0.5, 0.05)
SMALL = SlopeMapSettings(slope_range_deg=(-5.0, -4.5), points=3)


@pytest.fixture(scope="module")
def flipped():
    """The compass gait continued from Goswami's fixed point at −3° to −4.75°, and its study."""
    half = 0.2186688 + math.radians(3.0)
    guess = consistent_state(GOSWAMI, POINT, theta_rad=-(0.3233886 - math.radians(3.0)),
                             psi_rad=-half, theta_dot_rad_s=1.0923836, psi_dot_rad_s=-0.3773740)
    cycle = find_limit_cycle(GOSWAMI, POINT, guess)
    for slope in np.linspace(-3.25, -4.75, 7):
        walker = dataclasses.replace(GOSWAMI, slope_rad=math.radians(slope))
        cycle = find_limit_cycle(walker, POINT, cycle.state)
        assert cycle.found, cycle.reason
    assert cycle.multipliers.has_flip
    study = study_gait(walker, POINT, cycle=cycle, n_starts=1, n_steps=2)
    assert study.period_two["found"]
    return walker, cycle, study


def test_the_study_keeps_the_period_two_orbits_jacobian(flipped):
    _, _, study = flipped
    lam = np.linalg.eigvals(study.period_two_matrix)
    recorded = [complex(re, im) for re, im in study.period_two["floquet_multipliers"]]
    assert np.max(np.abs(lam)) == pytest.approx(study.period_two["max_abs_multiplier"],
                                                rel=1e-12)
    for value in recorded:  # each recorded (nontrivial) multiplier is an eigenvalue of it
        assert np.min(np.abs(lam - value)) <= 1e-12 * max(1.0, abs(value))


def test_a_deferred_period_two_source_gives_the_rows_of_the_record(flipped):
    walker, cycle, study = flipped
    given = slope_map(walker, POINT, cycle, settings=SMALL, period_two=study.period_two)
    callers = []

    def source():
        callers.append(threading.current_thread() is threading.main_thread())
        return study.period_two, study.period_two_matrix

    deferred = slope_map(walker, POINT, cycle, settings=SMALL, period_two=source)
    assert [(p.slope_deg, p.branch, p.found, p.stable) for p in deferred.points] == [
        (p.slope_deg, p.branch, p.found, p.stable) for p in given.points]
    assert deferred.events == given.events
    for a, b in zip(deferred.points, given.points, strict=True):
        assert a.max_abs_multiplier == pytest.approx(b.max_abs_multiplier, rel=1e-6, abs=1e-9,
                                                     nan_ok=True)
    assert deferred.at(-4.75, "period-2").max_abs_multiplier == pytest.approx(
        study.period_two["max_abs_multiplier"], rel=1e-12)
    assert not all(callers)  # the rows' threads read it, not only the caller's thread


def test_period_one_friction_from_the_plausibility_step_is_the_same(flipped):
    walker, cycle, _ = flipped
    assert cycle.step is not None and cycle.step.history is not None
    fresh, fresh_calls = friction_ratio(walker, POINT, cycle.state, rtol=1e-9, mu_fraction=MU)
    reused, reused_calls = friction_ratio(walker, POINT, cycle.state, rtol=1e-9,
                                          mu_fraction=MU, first=cycle.step)
    assert reused == fresh  # the same two steps
    assert (fresh_calls, reused_calls) == (2, 1)
    assert math.isfinite(fresh) and fresh > 0


def test_period_two_friction_from_its_two_recorded_steps(flipped):
    walker, cycle, _ = flipped
    from dynamics.analysis.period_two import find_period_two

    p2 = find_period_two(Section(walker, POINT), cycle.state, jacobian=cycle.multipliers.matrix)
    assert p2.found and len(p2.steps) == 2
    fresh, _ = friction_ratio(walker, POINT, p2.states[0], rtol=1e-9, mu_fraction=MU)
    assert steps_friction_ratio(p2.steps, MU) == pytest.approx(fresh, rel=1e-9)
    swapped = steps_friction_ratio(p2.steps[::-1], MU)  # the other step first: another record
    assert math.isfinite(swapped)


@pytest.mark.parametrize("f", [lambda x: math.cos(x) - x, lambda x: x ** 3 - 2 * x - 1,
                               lambda x: (x - 0.3) ** 5, lambda x: math.atan(x - 0.1234),
                               lambda x: math.sin(3 * x) + 0.2])
def test_brent_root_is_scipys_brentq_bit_for_bit(f):
    """The seeds' root finder (`dynamics.analysis.scalar_root`) returns brentq's very float."""
    from scipy.optimize import brentq

    from dynamics.analysis.scalar_root import brent_root

    rng = np.random.default_rng(1)
    compared = 0
    for a, b in zip(-rng.uniform(0.5, 4.0, 60), rng.uniform(0.5, 4.0, 60), strict=True):
        if f(a) * f(b) >= 0:
            continue
        try:
            expected = brentq(f, a, b)
        except RuntimeError:  # a flat root ((x - 0.3)^5): neither converges in 100 iterations
            with pytest.raises(DynamicsError, match="no convergence"):
                brent_root(f, a, b)
        else:
            assert brent_root(f, a, b) == expected
        compared += 1
    assert compared >= 10

"""Period-2 gaits next to flip-unstable period-1 gaits (DESIGN §4: "multipliers, period-2 or none").

The semi-ellipse gait of test_ana_limit_cycle_biped is flip-unstable (−6.317). Newton on G∘G
along its flip eigenvector finds a period-2 orbit — a short, slow step (0.782 m in 1.450 s)
then a long, quick one (0.948 m in 1.024 s) — that is more unstable still (−51.3): no stable
limping gait either. A stable period-1 gait has no flip direction, and the search says so.
"""

import json
import math

import numpy as np
import pytest

from dynamics import CompliantBiped, RigidWalker
from dynamics.analysis.limit_cycle import find_limit_cycle
from dynamics.analysis.period_two import (
    PeriodTwo,
    PeriodTwoSettings,
    find_period_two,
    flip_direction,
    period_two_multipliers,
)
from dynamics.analysis.search import SearchSettings
from dynamics.analysis.section import Section
from footdesign import FootProfile

BIPED = CompliantBiped()
SEMI = FootProfile.semi_ellipse(0.13, 0.07, (0.04, 0.0))
SEMI_GUESS = [0.0, 0.06602, -0.37409, 0.94169, -0.5349, 0.96784, 0.07282, -0.01476, 1.10291,
              -0.46267, -1.05766, 0.41535]  # the period-1 gait, re-found by Newton
GOSWAMI = RigidWalker(hip_mass_kg=10.0, leg_mass_kg=5.0, leg_length_m=1.0,
                      leg_com_from_hip_m=0.5, leg_inertia_kg_m2=0.0,
                      slope_rad=math.radians(-3.0), gravity_m_s2=9.81)


@pytest.fixture(scope="module")
def semi():
    section = Section(BIPED, SEMI)
    cycle = find_limit_cycle(BIPED, SEMI, SEMI_GUESS)
    return section, cycle, find_period_two(section, cycle.state)


def test_semi_ellipse_has_an_unstable_period_two_gait(semi):
    _, cycle, p2 = semi
    assert cycle.found and cycle.multipliers.nontrivial[0].real == pytest.approx(-6.317, abs=1e-3)
    assert p2.found and not p2.stable, p2.reason
    # Newton on G∘G converges to 1e-10 of the scales here and different starts agree to 1e-9
    # relative: lengths and periods to the 5 digits quoted (rtol 2e-5); the multiplier of a
    # map this unstable, from a Richardson-extrapolated Jacobian, to 1e-3.
    np.testing.assert_allclose(p2.step_lengths_m, (0.78246, 0.94762), rtol=2e-5)
    np.testing.assert_allclose(p2.step_periods_s, (1.44955, 1.02391), rtol=2e-5)
    assert p2.multipliers.nontrivial[0].real == pytest.approx(-51.31, rel=1e-3)
    assert p2.multipliers.nontrivial.size == 4 and p2.multipliers.structural.size == 4


def test_the_orbit_closes_after_two_distinct_steps(semi):
    section, _, p2 = semi
    z1, z2 = (section.restrict(s) for s in p2.states)
    scaled = section.scale
    assert np.max(np.abs((section(z1) - z2) / scaled)) < 1e-6  # the stored second state
    assert np.max(np.abs((section(z2) - z1) / scaled)) < 1e-6  # and back: G∘G(z₁) = z₁
    assert np.max(np.abs((z2 - z1) / scaled)) > 1.0  # not the period-1 gait (separation 3.2)


def test_multipliers_do_not_depend_on_which_step_starts_the_orbit(semi):
    # DG(z₂)DG(z₁) and DG(z₁)DG(z₂) are similar matrices: the same eigenvalues, up to the
    # finite-difference error of each factor (Richardson: ~1e-8 relative here).
    section, _, p2 = semi
    z1, z2 = (section.restrict(s) for s in p2.states)
    other = period_two_multipliers(section, z2, z1, SearchSettings().floquet_step(),
                                   exact=SearchSettings().exact_floquet)  # as the search did
    np.testing.assert_allclose(other.nontrivial[:2], p2.multipliers.nontrivial[:2], rtol=1e-6)


def test_stable_gait_has_no_flip_direction():
    section = Section(GOSWAMI, FootProfile.point())
    cycle = find_limit_cycle(GOSWAMI, FootProfile.point())
    assert cycle.stable
    assert flip_direction(section, section.restrict(cycle.state), SearchSettings()) is None
    p2 = find_period_two(section, cycle.state)
    assert not p2.found and "no real multiplier below -1" in p2.reason
    assert p2.record() == {"found": False, "stable": False, "attempts": 0,
                           "reason": p2.reason}


def test_record_is_json_ready(semi):
    _, _, p2 = semi
    rec = json.loads(json.dumps(p2.record(), allow_nan=False))
    assert rec["found"] is True and rec["stable"] is False
    assert len(rec["states"]) == 2 and len(rec["states"][0]) == 12
    assert rec["max_abs_multiplier"] == pytest.approx(abs(p2.multipliers.nontrivial[0]))


def test_settings_and_result_validation():
    with pytest.raises(ValueError, match="positive amplitudes"):
        PeriodTwoSettings(amplitudes=())
    with pytest.raises(ValueError, match="reason exactly when not found"):
        PeriodTwo(False, "")

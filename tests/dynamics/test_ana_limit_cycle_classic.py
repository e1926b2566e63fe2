"""find_limit_cycle on the classic walkers of DESIGN §5: Garcia's simplest walker, Goswami's
compass gait. Reference numbers live here only."""

import dataclasses
import math
import re

import numpy as np
import pytest

from dynamics import RigidWalker
from dynamics.analysis.limit_cycle import continue_limit_cycle, find_limit_cycle
from dynamics.analysis.search import SearchSettings, floquet_at
from dynamics.analysis.section import Section
from footdesign import FootProfile

POINT = FootProfile.point()
GOSWAMI = RigidWalker(hip_mass_kg=10.0, leg_mass_kg=5.0, leg_length_m=1.0,
                      leg_com_from_hip_m=0.5, leg_inertia_kg_m2=0.0,
                      slope_rad=math.radians(-3.0), gravity_m_s2=9.81)
BETA = 1e-6  # Garcia's m/M -> 0 limit; the fixed point moves by ~0.15 * beta rad


def garcia(beta=BETA):
    return RigidWalker(hip_mass_kg=1.0, leg_mass_kg=beta, leg_length_m=1.0,
                       leg_com_from_hip_m=1.0, leg_inertia_kg_m2=0.0, slope_rad=-0.009,
                       gravity_m_s2=1.0)


@pytest.fixture(scope="module")
def goswami_cycle():
    return find_limit_cycle(GOSWAMI, POINT)


@pytest.fixture(scope="module")
def garcia_cycle():
    return find_limit_cycle(garcia(), POINT, settings=SearchSettings(rtol=1e-10))


def test_goswami_heel_strike_state_period_and_length(goswami_cycle):
    lc = goswami_cycle
    assert lc.found and lc.stable, lc.attempts
    hs = lc.heel_strike
    # Goswami's angles are from the vertical; ours from the slope normal (3 deg apart).
    tilt = math.radians(3.0)
    assert hs["stance_angle_rad"] == pytest.approx(-(0.2186688 + tilt), abs=2e-6)
    assert hs["swing_angle_rad"] == pytest.approx(-(0.3233886 - tilt), abs=2e-6)
    assert hs["stance_rate_rad_s"] == pytest.approx(1.0923836, abs=2e-6)
    assert abs(hs["swing_rate_rad_s"]) == pytest.approx(0.3773740, abs=2e-6)
    assert lc.step_period_s == pytest.approx(0.734346, abs=2e-6)
    assert lc.step_length_m == pytest.approx(0.535445, abs=2e-6)
    assert lc.speed_m_s == pytest.approx(0.535445 / 0.734346, abs=1e-5)
    # the fixed point is the heel-strike state (instantaneous double support, x_A1 = 0)
    np.testing.assert_allclose(lc.state[[2, 4, 8, 10]],
                               [hs[k] for k in ("stance_angle_rad", "swing_angle_rad",
                                                "stance_rate_rad_s", "swing_rate_rad_s")],
                               atol=1e-7)


def test_goswami_multipliers(goswami_cycle):
    fm = goswami_cycle.multipliers
    got = sorted(fm.nontrivial, key=lambda z: (z.imag, z.real))
    want = sorted([-0.19973 + 0.54448j, -0.19973 - 0.54448j, 0.13157 + 0j],
                  key=lambda z: (z.imag, z.real))
    np.testing.assert_allclose(got, want, atol=2e-5)  # the reference has 5 digits
    # one structural zero: both feet are on the ground at heel strike
    assert fm.structural.size == 1 and abs(fm.structural[0]) < 1e-4
    assert goswami_cycle.max_abs_multiplier == pytest.approx(0.5800, abs=1e-4)


def test_multipliers_do_not_depend_on_the_fd_step(goswami_cycle):
    section = Section(GOSWAMI, POINT, 1e-10)
    z = section.restrict(goswami_cycle.state)
    spectra = [np.sort_complex(floquet_at(section, z, h).nontrivial) for h in (3e-3, 1e-3, 3e-4)]
    # Richardson-extrapolated central differences: O(h^4) (3e-6 at h = 3e-3) + noise
    # rtol/h ~ 1e-7 at h = 3e-4: a tenfold change of the step moves the multipliers < 1e-5
    np.testing.assert_allclose(spectra[0], spectra[2], atol=1e-5)
    np.testing.assert_allclose(spectra[1], spectra[2], atol=1e-5)


def test_garcia_long_period_gait_without_a_guess(garcia_cycle):
    lc = garcia_cycle
    assert lc.found and lc.stable, lc.attempts
    # Garcia's convention: stance angle positive after heel strike, decreasing; ours opposite.
    assert lc.heel_strike["stance_angle_rad"] == pytest.approx(-0.20031090049483, abs=5e-7)
    assert lc.heel_strike["stance_rate_rad_s"] == pytest.approx(0.19983247291764, abs=5e-7)
    # inter-leg angle phi = 2 theta: the legs are symmetric about the slope normal
    assert lc.heel_strike["swing_angle_rad"] == pytest.approx(lc.heel_strike["stance_angle_rad"],
                                                              abs=1e-8)
    assert lc.step_period_s == pytest.approx(3.88246, abs=1e-4)


def test_garcia_multipliers(garcia_cycle):
    fm = garcia_cycle.multipliers
    pair = fm.nontrivial[np.abs(fm.nontrivial.imag) > 0.1]
    assert pair.size == 2
    z = pair[pair.imag > 0][0]
    # An independent scipy computation of Garcia's own 2-D map (theta, theta_dot; rtol 1e-12,
    # central differences) gives -0.19010 + 0.55760i, which this matches to 1e-4; DESIGN §5
    # quotes -0.19121 + 0.55633i, 1.3e-3 away from both, hence the looser second check.
    assert z == pytest.approx(-0.19010 + 0.55760j, abs=1e-4)
    assert z == pytest.approx(-0.19120868949940 + 0.55633363687106j, abs=2e-3)
    assert abs(z) == pytest.approx(0.588, abs=2e-3)
    # with m/M -> 0 the swing leg carries no dynamics of its own: the 3rd multiplier vanishes
    assert abs(fm.nontrivial[-1]) < 1e-3 and abs(fm.structural[0]) < 1e-4


def test_garcia_short_period_gait_from_a_guess_is_unstable():
    guess = np.zeros(12)
    guess[[2, 3, 4, 5, 8, 10]] = -0.1939, 1.0, -0.1939, 1.0, 0.2039, -0.19
    lc = find_limit_cycle(garcia(), POINT, guess, settings=SearchSettings(rtol=1e-10))
    assert lc.found and not lc.stable
    # this branch moves ~0.56 * beta rad with m/M (measured at beta = 1e-4): 2e-6 covers it
    assert lc.heel_strike["stance_angle_rad"] == pytest.approx(-0.19393736960624, abs=2e-6)
    assert lc.heel_strike["stance_rate_rad_s"] == pytest.approx(0.20386692731962, abs=2e-6)
    assert lc.max_abs_multiplier == pytest.approx(4.0, abs=0.05)


def test_a_walker_that_cannot_walk_gives_a_reason():
    uphill = RigidWalker(hip_mass_kg=10.0, leg_mass_kg=5.0, leg_length_m=1.0,
                         leg_com_from_hip_m=0.5, slope_rad=math.radians(3.0), gravity_m_s2=9.81)
    lc = find_limit_cycle(uphill, POINT, settings=SearchSettings(morph=False, slope=False,
                                                                 search_further=True))
    assert not lc.found and not lc.stable and lc.reason.startswith("no plausible")
    assert np.isnan(lc.state).all() and math.isnan(lc.max_abs_multiplier)
    # every seed was walked (a few climb a step or two on their initial energy), the best
    # walks were handed to Newton, and the log says so
    assert "of 48 seeds complete a step" in lc.attempts[0] and len(lc.attempts) >= 2
    # the reason says how every seed and every Newton start ended, with numbers
    assert "direct search at 3 deg: " in lc.reason
    assert re.search(r"first-step failures: [a-z_]+ \d+(, [a-z_]+ \d+)*\)", lc.reason)
    # (four Newton starts: with the exact Jacobian one reaches the standing-still fixed point,
    # step length 0, and is rejected as spurious; with finite differences all four stall)
    ended = lc.reason.count("no convergence (") + lc.reason.count("rejected: spurious")
    assert ended == 4 and "residual " in lc.reason
    assert lc.strategy == "" and math.isnan(lc.residual)


def test_slope_continuation_lands_on_the_directly_found_gait(goswami_cycle):
    steeper = dataclasses.replace(GOSWAMI, slope_rad=math.radians(-4.0))
    lc = continue_limit_cycle(goswami_cycle, lambda a: (dataclasses.replace(GOSWAMI, slope_rad=a),
                                                        POINT),
                              GOSWAMI.slope_rad, steeper.slope_rad)
    direct = find_limit_cycle(steeper, POINT)
    assert lc.found and direct.found
    np.testing.assert_allclose(lc.state, direct.state, atol=1e-7)
    assert lc.step_length_m > goswami_cycle.step_length_m  # steeper slope, longer steps
    assert any("parameter continuation: completed" in a for a in lc.attempts)


def test_continuation_into_a_slope_without_a_gait_reports_it(goswami_cycle):
    lc = continue_limit_cycle(goswami_cycle, lambda a: (dataclasses.replace(GOSWAMI, slope_rad=a),
                                                        POINT),
                              GOSWAMI.slope_rad, math.radians(2.0))  # uphill: no passive gait
    assert not lc.found and lc.reason.startswith("continuation failed")

"""Issue 9, item 5's targets on round trips: known human-like foot → stances → recovered foot.

The truth is footdesign.fit.synthetic.rocker_foot (heel pivot, 3 cm heel arc to −8°, 0.6 m sole
to 12°, 5 cm toe rocker to 40°), rolled by 5 stances (footdesign.fit.synthetic.stance_set) and
measured as keypoints.synthetic.compare.compare_foot measures the generator's cases: the profile
over the touched angles, the contact points at heel strike and toe-off ("heel and toe ends"),
and where the fitted foot starts and stops rolling (ρ > 0), clipped to the touched range.

Without noise the smooth ρ(γ) follows the jumps 30 mm → 0.6 m → 50 mm: the ends come back to
hundredths of a millimetre and the roll range exactly, so the model is not what limits the
ends (a family of circular arcs with free breaks was tried on these round trips and on the
generator's cases, and was worse: ARCHITECTURE §footdesign.fit). At 1.5 mm noise the ends are
what the data barely hold: a 5 cm toe rocker and a pivot differ by ≈ ρ Δγ²/2 in the ankle's
path, well under the noise, while their contact points differ by ρ Δγ, centimetres. The
issue's 4 mm and 2° are then not met (strict xfails with the measured numbers), and the fit
says so: the stance bootstrap, its heel and toe edges chosen again in each replicate, gives
the ends' SDs, and an end whose SD exceeds 4 mm is named in the plausibility warnings.
"""

import math
import warnings
from types import SimpleNamespace

import numpy as np
import pytest

from footdesign import FitWarning, fit_foot_stances
from footdesign.fit.synthetic import rocker_foot, stance_set
from keypoints.synthetic.compare import compare_foot

TRUTH = rocker_foot()


def compared(noise_m, seed, range_deg, **clean):
    fit = fit_foot_stances(stance_set(TRUTH, noise_m=noise_m, seed=seed, **clean),
                           bootstrap_replicates=0)
    truth = SimpleNamespace(foot=TRUTH, theta_range_rad=tuple(np.radians(range_deg)))
    return compare_foot(fit.profile, truth)


@pytest.mark.parametrize("seed", range(3))
def test_noise_free_stances_give_the_foot_back(seed):
    # Exact positions and leg angles, each stance's events ±1° (jitter): compared over
    # −19°..29°, inside what two stances reach. Measured: profile 0.01 mm, ends 0.0 mm, roll
    # range exact; bounds: a tenth of the 1° knot spacing's worth of the sole (0.6 m × 0.1° ≈
    # 1 mm) would already be a model error, so 0.5 mm and 0.5°.
    c = compared(0.0, seed, (-19.0, 29.0), leg_noise_deg=0.0, leg_offset_deg=0.0)
    assert c.profile_rms_m < 0.1e-3
    assert c.heel_error_m < 0.5e-3 and c.toe_error_m < 0.5e-3
    assert abs(c.roll_start_error_rad) < math.radians(0.5)
    assert abs(c.roll_end_error_rad) < math.radians(0.5)


@pytest.fixture(scope="module")
def noisy():
    """1.5 mm noise per coordinate, leg angle 1° noise and 1° offset per stance."""
    return {seed: compared(0.0015, seed, (-20.0, 30.0)) for seed in range(3)}


@pytest.mark.parametrize("seed", range(3))
def test_profile_within_2_mm_at_1_5_mm_noise(noisy, seed):
    # issue 9 target; measured 1.88, 0.77, 1.38 mm (the fit's fixed point with the leg-angle
    # tie, footdesign.fit.leg_tie; seeds 0-23 mean 1.43 mm, the untied fixed point 1.89 mm)
    assert noisy[seed].profile_rms_m < 2e-3


@pytest.mark.xfail(strict=True, reason="issue 9's 4 mm not met at 1.5 mm noise: heel 3.0, 8.3, "
                   "15.0 mm, toe 5.0, 1.0, 5.6 mm (seeds 0-2)")
@pytest.mark.parametrize("seed", range(3))
def test_ends_within_4_mm_at_1_5_mm_noise(noisy, seed):
    assert max(noisy[seed].heel_error_m, noisy[seed].toe_error_m) < 4e-3


@pytest.mark.xfail(strict=True, reason="issue 9's 2° not met at 1.5 mm noise: roll starts "
                   "10.3, 6.6, 3.8° late and ends 15.7, 3.8, 3.8° early (seeds 0-2): the fit "
                   "pivots where the 3 cm heel arc and 5 cm toe rocker roll")
@pytest.mark.parametrize("seed", range(3))
def test_roll_range_within_2_deg_at_1_5_mm_noise(noisy, seed):
    c = noisy[seed]
    assert max(abs(c.roll_start_error_rad), abs(c.roll_end_error_rad)) < math.radians(2.0)


def uncertain_ends(fit):
    return {w.split(" end uncertain")[0] for w in fit.plausibility.warnings
            if " end uncertain: " in w}


@pytest.mark.parametrize("seed", range(3))
def test_clean_round_trips_state_no_uncertain_end(seed):
    # Noise-free: the bootstrap's end SDs measured 0.0-0.1 mm; the warning stays quiet.
    with warnings.catch_warnings():
        warnings.simplefilter("error", FitWarning)
        fit = fit_foot_stances(stance_set(TRUTH, noise_m=0.0, seed=seed, leg_noise_deg=0.0,
                                          leg_offset_deg=0.0))
    assert fit.uncertainty.heel_sd_m < 0.5e-3 and fit.uncertainty.toe_sd_m < 0.5e-3
    assert uncertain_ends(fit) == set()


@pytest.fixture(scope="module")
def noisy_bootstrapped(rocker_fit):
    """The noisy round trips with their 30-replicate bootstrap, and their comparison."""
    out = {}
    for seed in range(3):
        fit = rocker_fit(seed)
        truth = SimpleNamespace(foot=TRUTH, theta_range_rad=tuple(np.radians((-20.0, 30.0))))
        out[seed] = fit, compare_foot(fit.profile, truth)
    return out


@pytest.mark.parametrize("seed", range(3))
def test_a_heel_end_off_by_more_than_4_mm_is_stated(noisy_bootstrapped, seed):
    # Measured: heel 3.0, 8.3, 15.0 mm off; its robust bootstrap SD 3.6, 4.8, 19.4 mm (all
    # three named). Asserted: a heel more than 4 mm off is named, and its SD is not below half
    # its error (one SD covers a normal error 68 % of the time; half an SD of margin for 30
    # replicates and 3 seeds).
    fit, c = noisy_bootstrapped[seed]
    assert c.heel_error_m <= 4e-3 or "heel" in uncertain_ends(fit)
    assert fit.uncertainty.heel_sd_m > 0.5 * c.heel_error_m


@pytest.mark.parametrize("seed", range(3))
def test_a_toe_end_off_by_more_than_4_mm_is_stated(noisy_bootstrapped, seed):
    # seed 2: toe 5.6 mm off, robust SD 13.5 mm, named by the bootstrap; seed 0: toe 5.0 mm
    # off with SD 1.4 mm (the bootstrap misses the fit's bias to a toe pivot, which every
    # stance shares), named by the pivot's ambiguity (`plausibility.end_warnings`); seed 1:
    # 1.0 mm
    fit, c = noisy_bootstrapped[seed]
    assert c.toe_error_m <= 4e-3 or "toe" in uncertain_ends(fit)

"""The keypoint-noise floor of the foot's ends (issue 9, item 7: a foot said "good" must be good).

Fuzz draw 2012 (`bench_stress.py --fuzz 30 --seed 2000`) was "good" with a foot 163 mm for
220: its stance bootstrap stated the ends to 0.9 / 2.2 mm while its keypoints were 10 mm
apart (the trajectory stage's shared rolling foot makes the stance paths agree). The floor
(`footdesign.plausibility_noise.end_noise_floor_m`) is what the keypoints allow; the tests check
it against an independent computation, its scaling, its geometry and a Monte Carlo, then the
reason it gives (`footdesign.plausibility_confidence`) where it must fire and where it must not.
"""

import math
import warnings

import numpy as np
import pytest

from footdesign import fit_foot_stances
from footdesign.fit.synthetic import rocker_foot, stance_set
from footdesign.plausibility import FitEvidence, assess
from footdesign.plausibility_confidence import ConfidenceInputs, EndEvidence, judge_confidence
from footdesign.plausibility_noise import (
    FOOT_KEYPOINTS,
    end_noise_floor_m,
    fused_noise_m,
    stance_keypoint_noise_m,
)

BOUNDS = {"end_sd_max_m": 0.004, "profile_sd_max_m": 0.002, "poor_length_sd_m": 0.0375,
          "poor_profile_sd_m": 0.0174}
#: Draw 2012's sample count and span, spread evenly: 150 over 50° of foot angle (11 stances of
#: 12–14 frames at 25 fps; its own samples, denser mid-stance, gave a floor of 6.1 / 5.9 mm).
GAMMA_2012 = np.radians(np.linspace(-30.0, 20.0, 150))


def reference_floor(gamma_rad, sigma_m):
    """The floor computed apart: numpy's unscaled covariance of h = a γ² + b γ + c."""
    _, cov = np.polyfit(gamma_rad, np.zeros_like(gamma_rad), 2, cov="unscaled")
    out = []
    for g in (gamma_rad.min(), gamma_rad.max()):
        row = math.sin(g) * np.array([g * g, g, 1.0]) + math.cos(g) * np.array([2 * g, 1.0, 0.0])
        out.append(fused_noise_m(sigma_m) * math.sqrt(row @ cov @ row))
    return tuple(out)


def test_the_floor_matches_an_independent_least_squares():
    rng = np.random.default_rng(3)
    gamma = np.sort(rng.uniform(-0.4, 0.5, 120))
    # Same linear algebra in other coordinates (γ, not the scaled u): equal to rounding.
    assert end_noise_floor_m(gamma, 0.01) == pytest.approx(reference_floor(gamma, 0.01),
                                                           rel=1e-8)


def test_the_floor_scales_with_the_noise_and_the_samples():
    base = end_noise_floor_m(GAMMA_2012, 0.01)
    # Linear in σ; four times the samples at the same angles: half the SD (exactly).
    assert end_noise_floor_m(GAMMA_2012, 0.02) == pytest.approx(tuple(2 * b for b in base),
                                                                rel=1e-12)
    assert end_noise_floor_m(np.tile(GAMMA_2012, 4), 0.01) == pytest.approx(
        tuple(b / 2 for b in base), rel=1e-9)
    # Fewer keypoints per frame: larger by √(4/2).
    assert end_noise_floor_m(GAMMA_2012, 0.01, keypoints=2) == pytest.approx(
        tuple(b * math.sqrt(2) for b in base), rel=1e-12)


def test_draw_2012s_noise_puts_the_floor_above_the_target():
    # 9.95 mm per coordinate (its stances' median noise_sd_m), 150 even samples over 50°:
    # 4.27 / 4.48 mm, above issue 9's 4 mm even spread evenly (its own samples: 6.1 / 5.9 mm)
    heel, toe = end_noise_floor_m(GAMMA_2012, 0.00995)
    assert heel == pytest.approx(reference_floor(GAMMA_2012, 0.00995)[0], rel=1e-8)
    assert min(heel, toe) > 0.004
    # ... and 1 mm keypoints (draw 2000 had 1.3 mm) leave it at a tenth: 0.43 / 0.45 mm
    assert max(end_noise_floor_m(GAMMA_2012, 0.001)) == pytest.approx(max(heel, toe) / 9.95)


def test_the_contact_x_is_h_sin_plus_h_prime_cos():
    # The identity the floor rests on (DESIGN §3), on the rocker foot's contact points.
    foot = rocker_foot()
    gamma = np.radians(np.linspace(-20.0, 30.0, 11))
    h, dh, _ = foot.support(gamma)
    x, _ = foot.contact_point(gamma)
    assert np.allclose(h * np.sin(gamma) + dh * np.cos(gamma), x, atol=1e-6)


def test_the_floor_is_the_sd_of_a_quadratic_fit():
    # Monte Carlo: heights with noise σ/√8 about a quadratic h, fitted by least squares, the
    # end's x_C = h sin γ + h′ cos γ; 4000 draws: the SD's own SD is 1/√8000 ≈ 1.1 %, 5 %
    # is 4.5 of it.
    rng = np.random.default_rng(7)
    sigma = 0.01
    coef = np.array([0.02, 0.01, 0.07])
    clean = np.polyval(coef, GAMMA_2012)
    noisy = clean + fused_noise_m(sigma) * rng.standard_normal((4000, GAMMA_2012.size))
    fits = np.polyfit(GAMMA_2012, noisy.T, 2)
    g = GAMMA_2012[-1]
    x_c = (np.sin(g) * (fits[0] * g * g + fits[1] * g + fits[2])
           + np.cos(g) * (2 * fits[0] * g + fits[1]))
    assert float(np.std(x_c)) == pytest.approx(end_noise_floor_m(GAMMA_2012, sigma)[1],
                                               rel=0.05)


def test_no_noise_or_too_few_angles_gives_no_floor():
    assert all(math.isnan(v) for v in end_noise_floor_m(GAMMA_2012, math.nan))
    assert all(math.isnan(v) for v in end_noise_floor_m(np.array([0.0, 0.1, 0.2]), 0.01))


def test_the_stances_noise_is_their_median():
    assert stance_keypoint_noise_m([0.009, 0.010, 0.030, math.nan]) == pytest.approx(0.010)
    assert math.isnan(stance_keypoint_noise_m([math.nan]))
    assert fused_noise_m(0.008) == pytest.approx(0.008 / math.sqrt(2 * FOOT_KEYPOINTS))


def judged(boot_mm, floor_mm):
    ends = tuple(EndEvidence(name=n, bootstrap_sd_m=boot_mm / 1e3, extrapolated_m=0.0,
                             ambiguity_m=0.0, noise_floor_m=floor_mm / 1e3)
                 for n in ("heel", "toe"))
    inputs = ConfidenceInputs(failed_checks=(), ends=(ends[0], ends[1]),
                              profile_sd_max_m=0.001, legs=("L", "R") * 3)
    return judge_confidence(inputs, **BOUNDS)


def test_a_floor_above_the_target_makes_the_foot_uncertain():
    # draw 2012's numbers: bootstrap 0.9 mm, floor 6.1 mm → the end is ±6.1 mm > 4 mm
    level = judged(0.9, 6.1)
    assert level.level == "uncertain"
    assert level.reasons[0] == ("heel end ±6.1 mm (1 SD: keypoint-noise floor 6.1 mm (the "
                                "stance bootstrap's 0.9 mm is below what the keypoints "
                                "allow), extrapolated 0.0 mm, pivot/arc 0.0 mm) is more than "
                                "4.0 mm")


def test_a_floor_below_the_target_leaves_the_foot_good():
    assert judged(0.9, 3.0).level == "good"
    assert judged(0.9, math.nan).level == "good"  # noise unknown: no floor
    # a floor below the bootstrap changes nothing, the line says "bootstrap"
    level = judged(5.0, 3.0)
    assert level.reasons[0].startswith("heel end ±5.0 mm (1 SD: bootstrap 5.0 mm, ")


def test_a_huge_floor_is_poor():
    # √2 · 30 mm = 42 mm of length > 37.5 mm: the data cannot tell a short foot from a long one
    assert judged(1.0, 30.0).level == "poor"


def fitted(noise_m):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fit = fit_foot_stances(stance_set(rocker_foot(), noise_m=0.0003, seed=0))
    info, u = fit.fit_json(), fit.uncertainty
    assert fit.gamma_rad is not None and u is not None and u.heel_sd_m is not None
    assert u.toe_sd_m is not None and u.profile_sd_max_m is not None
    evidence = FitEvidence(gamma_rad=fit.gamma_rad, rmse_m=info["rmse_m"],
                           free_noise_m=info["free_noise_m"], heel_sd_m=u.heel_sd_m,
                           toe_sd_m=u.toe_sd_m, stance=fit.stance,
                           profile_sd_max_m=u.profile_sd_max_m, keypoint_noise_m=noise_m)
    return assess(fit.profile, evidence)


def test_the_clean_round_trip_stays_good_with_its_noise():
    # The rocker round trip (`test_fit_confidence`, 0.3 mm, good): keypoints of 0.3 mm give a
    # floor of 0.13 mm (150 samples over 52°), below its bootstrap (0.5 / 2.0 mm): unchanged.
    assert (fitted(0.0003).confidence, fitted(math.nan).confidence) == ("good", "good")


def test_the_same_paths_from_noisy_keypoints_are_uncertain():
    # The same smooth paths said to come from 20 mm keypoints (draw 2012 had 10 mm): the
    # floor, 9.0 / 8.5 mm (linear in σ: 0.13 mm × 20 / 0.3), exceeds 4 mm at both ends.
    verdict = fitted(0.02)
    assert verdict.confidence == "uncertain"
    assert sum("keypoint-noise floor" in r for r in verdict.confidence_reasons) == 2

"""The plausibility check (issue 9, item 7): the measures, and warnings on wrong inputs.

The human-like truth (footdesign.fit.synthetic.rocker_foot) is 239 mm heel to toe with the ankle
80 mm up; rolled through −20°..30° its contact moves like a wheel of radius 0.265 m (0.27 L):
plausible for L = 0.98 m. A wrong --leg-length-m scales every metre (here by 0.5: the stances'
x and y halved), someone running in place rolls through a few degrees only, and stances that
are not one rigid foot (different feet mixed) fit far worse than their own noise.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from footdesign import FootProfile, PlausibilityParams, fit_foot_stances
from footdesign.fit.params import MeasuredPath
from footdesign.fit.synthetic import rocker_foot, stance_set
from footdesign.path_noise import free_path_noise_m
from footdesign.plausibility import (
    FitEvidence,
    assess,
    fixed_length_m,
    inner_range_rad,
)
from footdesign.rollover import rollover_radius_m

TRUTH = rocker_foot()
STANCE = np.radians(np.linspace(-20.0, 30.0, 200))


def scaled(paths, factor):
    return [MeasuredPath(p.x_m * factor, p.y_m * factor, p.leg_angle_rad) for p in paths]


def test_rollover_radius_of_a_circle_and_of_a_pivot():
    # A circle of radius r rolls its contact r dγ per dγ: R = r exactly.
    assert rollover_radius_m(FootProfile.circle(0.3), STANCE) == pytest.approx(0.3, rel=1e-3)
    assert rollover_radius_m(FootProfile.point(), STANCE) == 0.0


def test_the_truth_is_plausible():
    evidence = FitEvidence(gamma_rad=STANCE, rmse_m=1e-3, free_noise_m=1e-3)
    verdict = assess(TRUTH, evidence)
    assert verdict.plausible and verdict.warnings == ()
    assert verdict.foot_length_m == pytest.approx(0.2385, abs=1e-3)
    assert verdict.ankle_height_m == pytest.approx(0.08, abs=1e-3)
    assert verdict.rollover_radius_m == pytest.approx(0.265, abs=2e-3)


def test_a_fitted_human_foot_is_plausible(rocker_fit):
    fit = rocker_fit(0)
    info = fit.fit_json()
    assert info["plausible"] is True, info["warnings"]
    assert info["foot_length_m"] == pytest.approx(0.2385, abs=0.025)
    assert info["ankle_height_m"] == pytest.approx(0.08, abs=0.003)
    assert info["toe_xy_m"][0] > info["heel_xy_m"][0]


def test_a_wrong_leg_length_is_flagged():
    paths = scaled(stance_set(TRUTH, noise_m=0.001, seed=1), 0.5)  # --leg-length-m half
    info = fit_foot_stances(paths, bootstrap_replicates=0).fit_json()
    assert info["plausible"] is False
    text = " | ".join(info["warnings"])
    assert "foot length" in text and "below the human range" in text
    assert "ankle height" in text


def test_running_in_place_is_flagged():
    # The stance leg turns a few degrees only, the ankle hardly moves forward.
    paths = stance_set(TRUTH, noise_m=0.001, range_deg=(-2.0, 3.0), jitter_deg=0.3, seed=2)
    info = fit_foot_stances(paths, bootstrap_replicates=0).fit_json()
    assert info["plausible"] is False
    assert any(w.startswith("foot length") for w in info["warnings"])


def test_stances_of_different_feet_are_flagged():
    left = stance_set(TRUTH, noise_m=0.001, stances=3, seed=3)
    big = rocker_foot(ankle_height_m=0.11, heel_back_m=0.07)
    right = stance_set(big, noise_m=0.001, stances=3, seed=4)
    paths = [p for pair in zip(left, right, strict=True) for p in pair]  # L, R, L, R, ...
    stances = [type("Stance", (), {"x_m": p.x_m, "y_m": p.y_m, "leg_angle_rad": p.leg_angle_rad,
                                   "leg": "LR"[k % 2], "index": k})()
               for k, p in enumerate(paths)]
    info = fit_foot_stances(stances).fit_json()
    assert info["plausible"] is False
    text = " | ".join(info["warnings"])
    assert "left and right feet differ" in text or "do not roll one rigid foot" in text


def test_free_path_noise_recovers_white_noise():
    rng = np.random.default_rng(0)
    g = np.sort(rng.uniform(-0.3, 0.5, 200))
    x = 0.08 * g + 0.002 * rng.standard_normal(g.size)
    y = 0.08 + 0.02 * g**2 + 0.002 * rng.standard_normal(g.size)
    # 400 values, 16 fitted: the SD estimate is good to ≈ 1/√(2·384) ≈ 4 %; 15 % allowed
    assert free_path_noise_m(g, x, y) == pytest.approx(0.002, rel=0.15)


def test_the_references_scale_with_the_leg():
    evidence = FitEvidence(gamma_rad=STANCE, rmse_m=1e-3, free_noise_m=1e-3)
    short_leg = replace(PlausibilityParams(), reference_leg_length_m=0.5)
    verdict = assess(TRUTH, evidence, short_leg)
    assert not verdict.plausible
    assert any("above the human range" in w for w in verdict.warnings)
    with pytest.raises(ValueError, match="min < max"):
        PlausibilityParams(foot_length_min_l=0.4)


def test_a_fit_much_worse_than_its_noise_is_flagged():
    evidence = FitEvidence(gamma_rad=STANCE, rmse_m=5e-3, free_noise_m=1e-3)
    verdict = assess(TRUTH, evidence)
    assert not verdict.plausible
    assert "5.0 times the noise" in verdict.warnings[0]
    assert math.isnan(FitEvidence(gamma_rad=STANCE, rmse_m=0.0, free_noise_m=0.0).side_gap_z)


def test_an_end_the_data_cannot_place_is_stated_but_not_implausible():
    # Issue 9: "a clear statement that the data cannot give one". The threshold is the
    # issue's 4 mm for the ends (PlausibilityParams.end_sd_max_m): an SD above it names the end.
    loose = FitEvidence(gamma_rad=STANCE, rmse_m=1e-3, free_noise_m=1e-3, heel_sd_m=0.0035,
                        toe_sd_m=0.021)
    verdict = assess(TRUTH, loose)
    assert verdict.plausible  # a statement about the data, not the foot
    assert verdict.warnings == ("toe end uncertain: ±21 mm (1 SD over the stance bootstrap, "
                                "more than 4 mm): the keypoints cannot place it",)
    both = assess(TRUTH, replace(loose, heel_sd_m=0.0041), PlausibilityParams())
    assert [w.split(" end uncertain")[0] for w in both.warnings] == ["heel", "toe"]
    tight = assess(TRUTH, loose, PlausibilityParams(end_sd_max_m=0.03))
    assert tight.warnings == ()  # and no bootstrap (NaN SDs) says nothing either
    assert assess(TRUTH, FitEvidence(gamma_rad=STANCE, rmse_m=1e-3,
                                     free_noise_m=1e-3)).warnings == ()
    with pytest.raises(ValueError, match="end_sd_max_m"):
        PlausibilityParams(end_sd_max_m=0.0)


def stances_of(*angles_deg):
    """Foot angles (rad) and stance labels of stances given as lists of angles (deg)."""
    g = np.radians(np.concatenate([np.asarray(a, dtype=float) for a in angles_deg]))
    return g, np.concatenate([np.full(len(a), k) for k, a in enumerate(angles_deg)])


def test_the_inner_range_leaves_out_each_stances_first_and_last_angle():
    g, st = stances_of([-20, -12, 0, 25, 30], [18, -15, -9, 5, 28], [-3, 10])
    # second lowest angles -12, -9 (and -3 of the two-sample stance); second highest 25, 18
    lo, hi = np.degrees(inner_range_rad(g, st))
    assert (lo, hi) == pytest.approx((-3.0, 10.0))
    g, st = stances_of([-20, -12, 0, 25, 30], [18, -15, -9, 5, 28])
    assert np.degrees(inner_range_rad(g, st)) == pytest.approx((-9.0, 18.0))
    # a circle of radius r centred at the ankle touches at x = r sin γ
    assert fixed_length_m(FootProfile.circle(0.1), g, st) == pytest.approx(
        0.1 * (math.sin(math.radians(18.0)) + math.sin(math.radians(9.0))), rel=1e-3)


def test_a_length_only_the_end_samples_place_is_stated_not_implausible():
    # Issue 9: "a foot whose length the data cannot fix must say so without calling a
    # plausible walker implausible". The truth is 239 mm long, its contact points over
    # −10°..20° 216 mm apart; for L = 0.74 m the human range ends at 0.306 L = 226 mm.
    leg = PlausibilityParams(reference_leg_length_m=0.74)
    inner = np.linspace(-10.0, 20.0, 8)
    g, st = stances_of(*[[-20.0, *inner, 30.0]] * 3)
    verdict = assess(TRUTH, FitEvidence(gamma_rad=g, rmse_m=1e-3, free_noise_m=1e-3,
                                        stance=st), leg)
    assert verdict.plausible
    assert verdict.warnings[0].startswith("foot length uncertain: 239 mm")
    assert "the part the stances fix, 216 mm" in verdict.warnings[0]
    # the same foot, stances that reach its ends with their inner samples: implausible
    g, st = stances_of(*[np.linspace(-20.0, 30.0, 50)] * 3)
    dense = assess(TRUTH, FitEvidence(gamma_rad=g, rmse_m=1e-3, free_noise_m=1e-3,
                                      stance=st), leg)
    assert not dense.plausible
    assert dense.warnings[0].startswith("foot length fixed by the stances 228 mm is above")
    # without stance labels the whole length is judged, as before
    assert not assess(TRUTH, FitEvidence(gamma_rad=g, rmse_m=1e-3, free_noise_m=1e-3),
                      leg).plausible

"""The plausibility verdict on the evidence (issue 9, item 7): a measure out of its human range
is implausible only beyond ``range_margin_sd`` (2) of its SDs; within them the foot is plausible
with a warning that it is near the limit (footdesign.plausibility_measures).

The SDs are the stance bootstrap's (edges chosen again in each replicate) raised to the
keypoint-noise floor. Wrong inputs still fail, out beyond their SDs (measured with the
bootstrap on, 30 replicates, seed 0): a halved --leg-length-m, length 114 ± 4 mm (8.6 SD below
150 mm), ankle height 40 ± 0.3 mm (30.6 SD below 50 mm), radius 125 ± 4 mm (5.2 SD); a person
running in place, length 99 ± 15 mm (3.5 SD below; its radius 775 ± 109 mm, 1.7 SD above
588 mm, is only near); a sole really too round, radius 89 ± 9 mm (6.5 SD below 147 mm).
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from footdesign import PlausibilityParams, fit_foot_stances
from footdesign.fit.bootstrap import small_sample_factor
from footdesign.fit.params import MeasuredPath
from footdesign.fit.synthetic import rocker_foot, stance_set
from footdesign.plausibility import FitEvidence, assess
from footdesign.plausibility_measures import (
    HumanRange,
    check_range,
    foot_measures_m,
    stance_range_rad,
)
from footdesign.plausibility_noise import measure_noise_floor_m

TRUTH = rocker_foot()
STANCE = np.radians(np.linspace(-20.0, 30.0, 200))
LEG = 0.98
#: A sole too round for a human foot: 0.15 m under the ankle instead of 0.6 m (the truth's
#: contact rolls like a wheel of 85 mm over −20°..30°, 0.087 L; 82 mm long).
ROUND = rocker_foot(pieces=((-35.0, -8.0, 0.03), (-8.0, 12.0, 0.15), (12.0, 70.0, 0.12)),
                    heel_back_m=0.12)


def sd_out(line: str) -> float:
    """The "… : 6.5 SD out, more than 2" of a failed line."""
    return float(line.rsplit(": ", maxsplit=1)[-1].split(" SD out", maxsplit=1)[0])


def test_the_measures_of_the_table_are_those_of_the_points():
    length, height, radius = foot_measures_m(TRUTH.table, STANCE)
    assert length == pytest.approx(float(np.ptp(TRUTH.xy_m[:, 0])), abs=1e-9)
    assert height == pytest.approx(-float(TRUTH.xy_m[:, 1].min()), abs=1e-9)
    assert radius == pytest.approx(0.265, abs=2e-3)  # as test_fit_plausibility's


def test_the_rule_on_a_range():
    rng = HumanRange(lo_l=0.15, hi_l=0.6, leg_m=LEG, margin_sd=2.0)  # 147–588 mm
    assert check_range("roll-over radius", 0.158, 0.015, rng) == ([], [])
    failed, near = check_range("roll-over radius", 0.136, 0.015, rng)
    assert failed == []  # 11 mm below, 0.7 SD: the data cannot say it is out
    assert near == ["roll-over radius 136 ± 15 mm is near the human range's lower limit 147 mm "
                    "(0.7 SD below it, within 2 SD: plausible)"]
    failed, near = check_range("roll-over radius", 0.136, 0.005, rng)
    assert near == [] and sd_out(failed[0]) == pytest.approx(2.2, abs=0.05)
    assert failed[0].startswith("roll-over radius 136 ± 5.0 mm is below the human range 147–")
    failed, _ = check_range("roll-over radius", 0.6, 0.005, rng)  # 12 mm above: 2.4 SD
    assert "is above the human range" in failed[0] and sd_out(failed[0]) == pytest.approx(2.4)
    # without an SD the range is applied as it is, in the old words
    assert check_range("roll-over radius", 0.146, math.nan, rng)[0] == [
        "roll-over radius 146 mm is below the human range 147–588 mm (0.15–0.6 L, L = 0.98 m)"]


def test_the_noise_floor_of_the_measures():
    # σ_kp = 8 mm over 4 keypoints: 2.83 mm per frame; 200 samples on a quadratic in u
    length, height, radius = measure_noise_floor_m(STANCE, 0.008)
    assert 0.0 < height < length < radius  # h(0) inside the range; ρ needs h″: the least sure
    # the radius' row is (1, 0, 1/3 + 2/half²): its variance is exact for evenly spread angles
    u = np.linspace(-1.0, 1.0, 200)
    design = np.column_stack([np.ones_like(u), u, u * u])
    row = np.array([1.0, 0.0, 1.0 / 3.0 + 2.0 / (0.5 * np.ptp(STANCE)) ** 2])
    expected = 0.008 / math.sqrt(8) * math.sqrt(row @ np.linalg.inv(design.T @ design) @ row)
    assert radius == pytest.approx(expected, rel=1e-9)
    assert all(math.isnan(v) for v in measure_noise_floor_m(STANCE, math.nan))


@pytest.fixture(scope="module")
def fitted(rocker_fit):
    """Seed 0 of the 1.5 mm round trip (the shared `rocker_fit`, `conftest.py`)."""
    return rocker_fit(0)


def test_a_foot_near_a_limit_is_plausible_with_a_warning(fitted):
    # The fitted human foot, judged against a roll-over range whose lower limit sits 1 and 3
    # of its own bootstrap SDs above its radius: near (plausible, said) and out (implausible).
    verdict = fitted.plausibility
    radius, sd = verdict.rollover_radius_m, verdict.measure_sd_m[2]
    # measured 260 ± 9.2 mm, the truth 265 mm (0.5 SD); it was 242 ± 5.2 (4.4 SD off) over
    # the extremes of all the foot angles and with the plug-in bootstrap SD
    assert verdict.plausible and 0.001 < sd < 0.03
    assert abs(radius - 0.265) < 2.0 * sd
    evidence = FitEvidence(gamma_rad=fitted.gamma_rad, rmse_m=fitted.report.rmse_m,
                           free_noise_m=fitted.report.free_noise_m, stance=fitted.stance,
                           measure_sd_m=verdict.measure_sd_m)
    near = assess(fitted.profile, evidence, _radius_limit(radius + sd))
    assert near.plausible
    (line,) = [w for w in near.warnings if w.startswith("roll-over radius")]
    assert "is near the human range's lower limit" in line and "(1.0 SD below it" in line
    assert near.confidence != "good" and line in near.confidence_reasons
    out = assess(fitted.profile, evidence, _radius_limit(radius + 3.0 * sd))
    assert not out.plausible and sd_out(out.warnings[0]) == pytest.approx(3.0, abs=0.05)
    assert out.confidence == "poor"


def _radius_limit(limit_m: float) -> PlausibilityParams:
    return replace(PlausibilityParams(), rollover_radius_min_l=limit_m / LEG)


def test_a_foot_out_beyond_its_uncertainty_is_implausible():
    fit = fit_foot_stances(stance_set(ROUND, noise_m=0.002, seed=0))
    info = fit.fit_json()
    assert info["plausible"] is False
    (line,) = [w for w in info["warnings"] if w.startswith("roll-over radius")]
    assert "below the human range" in line and sd_out(line) > 4.0  # measured 6.5 SD
    # no noise floor given: the verdict's SD is the bootstrap's
    assert info["rollover_radius_sd_m"] == fit.uncertainty.rollover_radius_sd_m
    assert tuple(info["uncertainty"]) == ("method", "replicates", "heel_sd_m", "toe_sd_m",
                                          "profile_sd_max_m")  # DESIGN §7's keys kept


def test_a_wrong_leg_length_is_far_out_in_sds():
    paths = [MeasuredPath(p.x_m * 0.5, p.y_m * 0.5, p.leg_angle_rad)
             for p in stance_set(TRUTH, noise_m=0.001, seed=1)]
    info = fit_foot_stances(paths).fit_json()
    assert info["plausible"] is False
    length = next(w for w in info["warnings"] if w.startswith("foot length"))
    height = next(w for w in info["warnings"] if w.startswith("ankle height"))
    assert sd_out(length) > 4.0 and sd_out(height) > 4.0


def test_running_in_place_is_far_out_in_sds():
    paths = stance_set(TRUTH, noise_m=0.001, range_deg=(-2.0, 3.0), jitter_deg=0.3, seed=2)
    info = fit_foot_stances(paths).fit_json()
    assert info["plausible"] is False
    length = next(w for w in info["warnings"] if w.startswith("foot length"))
    assert sd_out(length) > 2.0  # a failed line, beyond the margin (measured 3.5 SD)


def test_an_uncertainty_excuses_only_a_small_excursion():
    """Beyond ``margin_frac`` of the limit a value fails however large its SD: fuzz draw 2's
    417 ± 64 mm foot (39 % above 300 mm, 1.8 SD) is implausible; 136 ± 36 mm against 147 mm
    (7 % below) stays near."""
    rng = HumanRange(lo_l=0.153, hi_l=0.306, leg_m=LEG, margin_sd=2.0, margin_frac=0.1)
    failed, near = check_range("foot length", 0.417, 0.064, rng)
    assert near == [] and "39% beyond its limit, more than 10%" in failed[0]
    radius = HumanRange(lo_l=0.15, hi_l=0.6, leg_m=LEG, margin_sd=2.0, margin_frac=0.1)
    assert check_range("roll-over radius", 0.136, 0.036, radius)[0] == []
    assert check_range("roll-over radius", 0.131, 0.036, radius)[0] != []  # 10.9 % below


def test_the_radius_is_over_the_typical_stance_not_the_extreme_angles():
    # five stances through −20°..30° ± 1°, their angles 1° noisy: the extremes of all reach
    # beyond every stance's range, where the foot pivots (ρ = 0), and the true foot's radius
    # over them is 251 mm, not its 265; over the medians of the stances' first and last
    # samples it is the truth's to within the stances' own jitter
    rng = np.random.default_rng(0)
    stance = np.repeat(np.arange(5), 30)
    ends = np.radians(np.array([-20.0, 30.0]) + rng.normal(0.0, 1.0, (5, 2)))
    gamma = np.concatenate([np.linspace(a, b, 30) for a, b in ends])
    gamma = gamma + np.radians(rng.normal(0.0, 1.0, gamma.size))
    typical = stance_range_rad(gamma, stance)
    assert np.degrees(typical) == pytest.approx([-20.0, 30.0], abs=1.5)  # 1°/√5 and noise
    assert foot_measures_m(TRUTH.table, gamma, stance)[2] == pytest.approx(0.265, abs=4e-3)
    assert foot_measures_m(TRUTH.table, gamma)[2] < 0.258  # over the extremes: low


def test_the_bootstrap_sds_are_corrected_for_few_stances():
    assert small_sample_factor(5) == pytest.approx(math.sqrt(1.25))  # 10 % at five stances
    assert small_sample_factor(2) == pytest.approx(math.sqrt(2.0))

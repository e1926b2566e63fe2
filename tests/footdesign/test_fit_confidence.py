"""``fit.json`` ``confidence`` (issue 9): how far the data pin the fitted foot down.

The bounds are issue 9's targets (ends 4 mm, profile 2 mm, 1 SD) and, for ``"poor"``, a quarter
of the human ranges' widths × L (0.153 L of foot length: 37.5 mm at L = 0.98 m; 0.071 L of
ankle height: 17.4 mm). The round trips use the rocker foot of `footdesign.fit.synthetic`
(heel and toe pivots, a rounded sole), its stances rolled through −20°..30°.
"""

import math
import warnings
from dataclasses import dataclass, replace

import numpy as np
import pytest

from footdesign import FootFit, fit_foot_stances
from footdesign.fit.synthetic import rocker_foot, stance_set
from footdesign.plausibility import FitEvidence, Plausibility, assess
from footdesign.plausibility_confidence import (
    MIN_STANCES,
    Confidence,
    ConfidenceInputs,
    EndEvidence,
    judge_confidence,
    side_noise_factor,
)

TRUTH = rocker_foot()
BOUNDS = {"end_sd_max_m": 0.004, "profile_sd_max_m": 0.002, "poor_length_sd_m": 0.0375,
          "poor_profile_sd_m": 0.0174}


@dataclass(frozen=True)
class LegStance:
    """A stance with its leg, as `keypoints.Stance` gives it."""

    x_m: np.ndarray
    y_m: np.ndarray
    leg_angle_rad: np.ndarray
    leg: str


def with_legs(paths, legs):
    return [LegStance(p.x_m, p.y_m, p.leg_angle_rad, leg) for p, leg in zip(paths, legs,
                                                                            strict=True)]


def fit_quietly(stances, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return fit_foot_stances(stances, **kwargs).fit_json()


def end(name, sd_mm, ext_mm=0.0, amb_mm=0.0):
    return EndEvidence(name=name, bootstrap_sd_m=sd_mm / 1e3, extrapolated_m=ext_mm / 1e3,
                       ambiguity_m=amb_mm / 1e3)


def judged(heel=(1.0,), toe=(1.0,), profile_mm=1.0, legs=("L", "R") * 3, failed=(), notes=()):
    inputs = ConfidenceInputs(failed_checks=failed, ends=(end("heel", *heel), end("toe", *toe)),
                              profile_sd_max_m=profile_mm / 1e3, legs=legs, data_notes=notes)
    return judge_confidence(inputs, **BOUNDS)


def test_an_end_adds_its_measures_in_quadrature():
    # 3 mm bootstrap, nothing extrapolated, an 8 mm pivot/arc reach (half: 1 SD): 5 mm.
    assert end("heel", 3.0, 0.0, 8.0).sd_m() == pytest.approx(0.005, rel=1e-12)
    assert end("toe", 1.0, 2.0, math.nan).sd_m() == pytest.approx(math.sqrt(5) / 1e3)


def test_the_sides_gap_beyond_their_noise_is_halved():
    # 12 mm apart, 2 mm statistical SD × √(6 (1/3 + 1/3)) = 4 mm of it noise: ½ √(144 − 16).
    factor = side_noise_factor(("L", "R") * 3)
    assert factor == pytest.approx(2.0, rel=1e-12)
    heel = EndEvidence(name="heel", bootstrap_sd_m=0.002, extrapolated_m=0.0, ambiguity_m=0.0,
                       side_gap_m=-0.012, side_noise_factor=factor)
    assert heel.side_sd_m() == pytest.approx(0.5 * math.sqrt(128.0) / 1e3, rel=1e-12)
    assert heel.sd_m() == pytest.approx(math.sqrt(4.0 + 32.0) / 1e3, rel=1e-12)
    # Within the sides' own noise (3 mm < 4 mm): nothing shared is seen; not compared: NaN.
    assert replace(heel, side_gap_m=0.003).side_sd_m() == 0.0
    assert math.isnan(replace(heel, side_gap_m=math.nan).side_sd_m())
    assert replace(heel, side_gap_m=math.nan).sd_m() == pytest.approx(0.002, rel=1e-12)
    assert math.isnan(side_noise_factor(("L", "L", "?")))


def test_a_sides_gap_makes_a_good_end_uncertain_and_says_so():
    # no_heel seed 1: bootstrap 2.1 mm under a 2.6 mm floor, the feet fitted apart 31 mm
    # apart at the heel: ±16 mm, where the stated ±3.8 mm left it good (true error 36 mm).
    heel = EndEvidence(name="heel", bootstrap_sd_m=0.0021, extrapolated_m=0.0,
                       ambiguity_m=0.0056, noise_floor_m=0.0026, side_gap_m=-0.031,
                       side_noise_factor=side_noise_factor(("R", "L") * 3 + ("R",)))
    inputs = ConfidenceInputs(failed_checks=(), ends=(heel, end("toe", 1.0)),
                              profile_sd_max_m=0.0015, legs=("R", "L") * 3 + ("R",))
    level = judge_confidence(inputs, **BOUNDS)
    assert level.level == "uncertain"
    assert len(level.reasons) == 1 and level.reasons[0].startswith("heel end ±16 mm")
    assert "left–right 15 mm (the feet fitted apart 31 mm apart)" in level.reasons[0]
    good = replace(heel, side_gap_m=math.nan)
    assert judge_confidence(replace(inputs, ends=(good, end("toe", 1.0))),
                            **BOUNDS).level == "good"
    # Heels 80 mm apart (mediapipe_no_small_toe seed 1, the foot's heel 11 mm off): ±40 mm,
    # over the 37.5 mm poor bound, but one difference is too unsure an SD to call it poor.
    wide = replace(heel, side_gap_m=0.080)
    assert wide.sd_m() > BOUNDS["poor_length_sd_m"]
    assert judge_confidence(replace(inputs, ends=(wide, end("toe", 1.0))),
                            **BOUNDS).level == "uncertain"


def bent(path, depth_m):
    """``path`` with its ankle heights lowered by ``depth_m`` (u²) toward both ends of its roll."""
    angle = path.leg_angle_rad
    u = (angle - 0.5 * (angle.max() + angle.min())) / (0.5 * np.ptp(angle))
    return replace(path, y_m=path.y_m - depth_m * u**2)


def test_one_legs_bent_heights_make_the_ends_uncertain():
    # crossing seed 0: the stance heights 2–4 mm low toward both ends of the roll, a bias each
    # leg's rolling fit gives all its stances, so the stance bootstrap does not see it. Here the
    # right leg's heights bend 3 mm: the feet fitted apart disagree at the ends (toes 8.1 mm
    # apart), the resampled stances mix the bent and the unbent and both ends' bootstrap SDs
    # pass 4 mm (heel 10, toe 4.2 mm, √(6/5) × the plug-in ones). The toes' gap is then within
    # the sides' own noise, 2 × 4.2 mm (before the small-sample factor, 2 × 3.9 mm: a 1.2 mm
    # left–right share). The unbent set (the clean round trip's, one stance more) stays good.
    paths = with_legs(stance_set(TRUTH, noise_m=0.0003, seed=0, stances=6), "LRLRLR")
    clean = fit_quietly(paths)
    assert (clean["confidence"], clean["confidence_reasons"]) == ("good", [])
    info = fit_quietly([bent(p, 0.003) if p.leg == "R" else p for p in paths])
    assert info["plausible"] is True
    lines = [r for r in info["confidence_reasons"] if r.startswith(("heel end", "toe end"))]
    assert info["confidence"] == "uncertain" and len(lines) == 2, info["confidence_reasons"]
    assert all("is more than 4.0 mm" in r for r in lines)


def test_all_within_the_targets_is_good():
    assert judged() == Confidence(level="good", reasons=())


def test_each_reason_names_its_quantity_and_bound():
    level = judged(heel=(3.0, 0.0, 8.0), profile_mm=2.5, legs=("L", "L", "L", "R"),
                   notes=("pixels look non-square: pixel aspect 1.33",))
    assert level.level == "uncertain"
    assert any(r.startswith("heel end ±5.0 mm") and "more than 4.0 mm" in r
               for r in level.reasons)
    assert any(r.startswith("profile ±2.5 mm") for r in level.reasons)
    assert any(r.startswith(f"4 stances (fewer than {MIN_STANCES})") for r in level.reasons)
    assert any(r.startswith("1 right stance") for r in level.reasons)
    assert "input: pixels look non-square: pixel aspect 1.33" in level.reasons
    assert len(level.reasons) == 5


def test_a_huge_sd_is_poor():
    # Length: √(30² + 30²) = 42 mm > 37.5 mm; profile 20 mm > 17.4 mm.
    assert judged(heel=(30.0,), toe=(30.0,)).level == "poor"
    assert judged(profile_mm=20.0).level == "poor"
    # Just under either bound: uncertain, not poor.
    assert judged(heel=(26.0,), toe=(26.0,), profile_mm=17.0).level == "uncertain"


def test_an_implausible_foot_is_poor_with_its_check():
    level = judged(failed=("foot length 27 mm is below the human range",))
    assert level == Confidence(level="poor",
                               reasons=("implausible: foot length 27 mm is below the human "
                                        "range",))


def test_a_poor_foot_keeps_the_inputs_note():
    # fuzz draw 2000 (4:3 pixels shown 16:9): the foot was poor by its roll-over radius and
    # the summary's confidence row said only "poor", the stretched x that caused it unsaid
    note = "pixels look non-square: pixel aspect 1.31"
    level = judged(failed=("roll-over radius 635 mm is above the human range",), notes=(note,))
    assert level.level == "poor"
    assert level.reasons[-1] == f"input: {note}"


def test_no_bootstrap_is_uncertain():
    level = judged(heel=(math.nan,), toe=(math.nan,), profile_mm=math.nan, legs=("L",))
    assert level.level == "uncertain"
    assert any(r.startswith("no stance bootstrap") for r in level.reasons)


def test_a_clean_round_trip_is_good():
    # 0.3 mm noise (measured: bootstrap SDs 0.5–2.1 mm, profile ≤ 1.2 mm; the pivot/arc reach
    # ≈ 5 mm, 2.5 mm as 1 SD): every end within 4 mm. The warnings still state the 5 mm reach.
    for seed in (0, 1):
        info = fit_quietly(with_legs(stance_set(TRUTH, noise_m=0.0003, seed=seed),
                                     "LRLRL"))
        assert info["plausible"] is True
        assert (info["confidence"], info["confidence_reasons"]) == ("good", [])


def test_one_stance_a_side_is_uncertain():
    info = fit_quietly(with_legs(stance_set(TRUTH, noise_m=0.0003, seed=0), "LLLLR"))
    assert info["confidence"] == "uncertain"
    assert [r for r in info["confidence_reasons"] if r.startswith("1 right stance")]


def test_few_stances_are_uncertain():
    info = fit_quietly(stance_set(TRUTH, noise_m=0.0003, seed=0, stances=3))
    assert info["confidence"] == "uncertain"
    assert info["confidence_reasons"][0].startswith("3 stances (fewer than 5)")


def test_a_short_roll_range_is_uncertain_at_its_ends():
    # Rolled through −8°..12° only, while the true sole rolls −25°..40°: the fit's heel and
    # toe lie where each stance's first and last samples alone put them (measured: heel
    # 26 mm extrapolated, toe 17 mm bootstrap SD).
    info = fit_quietly(stance_set(TRUTH, noise_m=0.0005, seed=0, range_deg=(-8.0, 12.0)))
    assert info["plausible"] is True
    assert info["confidence"] == "uncertain"
    ends = [r for r in info["confidence_reasons"] if " end ±" in r]
    assert ends and all("is more than 4.0 mm" in r for r in ends)


def test_a_data_note_keeps_a_clean_fit_from_good():
    note = "pixels look non-square: pixel aspect 1.3379"
    info = fit_quietly(with_legs(stance_set(TRUTH, noise_m=0.0003, seed=0), "LRLRL"),
                       data_notes=(note,))
    assert (info["confidence"], info["confidence_reasons"]) == ("uncertain", [f"input: {note}"])


def test_the_level_survives_the_files(tmp_path, rocker_fit):
    fit = rocker_fit(0)
    fit.save(tmp_path)
    again = FootFit.load(tmp_path).plausibility
    assert again is not None and fit.plausibility is not None
    assert (again.confidence, again.confidence_reasons) == (fit.plausibility.confidence,
                                                            fit.plausibility.confidence_reasons)


def test_a_fit_json_without_the_keys_reads_as_none():
    verdict = assess(TRUTH, FitEvidence(gamma_rad=np.radians(np.linspace(-20, 30, 50)),
                                        rmse_m=1e-3, free_noise_m=1e-3))
    info = verdict.to_json()
    del info["confidence"], info["confidence_reasons"]
    old = Plausibility.from_json(info)
    assert old is not None and old.confidence is None and old.confidence_reasons == ()
    with pytest.raises(ValueError, match="confidence"):
        Plausibility.from_json({**info, "confidence": "fine"})

"""``fit.json`` ``confidence`` (issue 9): how far the data pin the fitted foot down.

The bounds are issue 9's targets (ends 4 mm, profile 2 mm, 1 SD) and, for ``"poor"``, a quarter
of the human ranges' widths × L (0.153 L of foot length: 37.5 mm at L = 0.98 m; 0.071 L of
ankle height: 17.4 mm). The round trips use the rocker foot of `footdesign.fit.synthetic`
(heel and toe pivots, a rounded sole), its stances rolled through −20°..30°.
"""

import math
import warnings
from dataclasses import dataclass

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


def test_the_level_survives_the_files(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fit = fit_foot_stances(stance_set(TRUTH, noise_m=0.0015, seed=0))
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

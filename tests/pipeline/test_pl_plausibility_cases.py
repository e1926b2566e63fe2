"""End to end: the generator's cases → run-pipeline --until foot → the foot against the truth.

keypoints.synthetic.cases writes OpenPose frames of a walker on a known human-like foot (0.26 m,
ankle 80 mm, heel arc, 0.6 m sole, toe rocker; paper Fig. 5) or on a 0.1 m circle, with the
conditions of issue 9. The fitted foot is compared with the truth's support function over the
foot angles the stances touched (truth.json ``theta_range_rad``).

Measured (seed 0, the joint fit with the leg-angle tie): profile shape (RMS of the height error
less its mean) 0.65-0.97 mm, the mean +0.4 to +1.8 mm (the trajectory stage's stance heights sit
that far off the truth: upstream of the fit;
on human_foot its left stances are 6 mm low, its right ones 1 mm, which the L/R check flags);
heel and toe points 3.0-20.1 mm off (issue 9's 4 mm is NOT met; noise-free the same fit follows
the jump from the 3 cm heel arc to the 0.6 m sole exactly, tests/footdesign/test_fit_targets.py;
fitted to the true ankle paths human_foot's ends are 1.4 / 3.0 mm off, so most of it is the
trajectory stage's stance heights). The fit names the ends it cannot place (the last test).
The tolerances below are those measurements with a margin for the noise of one seed (a
profile SD of 1-2 mm per the bootstrap); what is asserted is what the fit achieves today.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import keypoints.synthetic as ks
from footdesign import FootFit, FootProfile
from keypoints.synthetic.cases import case
from keypoints.synthetic.compare import FootComparison, compare_foot
from pipeline.cli import app

HUMAN_CASES = ("human_foot", "noise_2", "everything")


def run_case(root: Path, name: str) -> tuple[FootFit, dict, FootComparison]:
    folder = root / name
    sequence = ks.generate(case(name))
    ks.write_openpose(sequence, folder)
    result = CliRunner().invoke(app, [str(folder), "--data-dir", str(root / "data"),
                                      "--until", "foot", "-q"])
    assert result.exit_code == 0, result.output
    truth = json.loads((folder / "truth.json").read_text(encoding="utf-8"))
    fit = FootFit.load(root / "data" / name / "foot")
    return fit, truth, compare_foot(fit.profile, sequence.truth)


def height_errors(fit: FootFit, truth: dict) -> np.ndarray:
    """Truth minus fit of h(γ) over the touched foot angles (m), 300 points."""
    true_foot = FootProfile.from_points(np.array(truth["foot_xy_m"]))
    lo, hi = truth["theta_range_rad"]
    g = np.linspace(max(lo, fit.gamma_rad.min()), min(hi, fit.gamma_rad.max()), 300)
    return np.asarray(true_foot.support(g)[0] - fit.profile.support(g)[0])


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, tuple[FootFit, dict, FootComparison]]:
    root = tmp_path_factory.mktemp("cases")
    return {name: run_case(root, name) for name in (*HUMAN_CASES, "circle")}


@pytest.mark.parametrize("name", HUMAN_CASES)
def test_human_foot_profile_from_keypoints(runs, name):
    fit, truth, _ = runs[name]
    dh = height_errors(fit, truth)
    assert np.sqrt(np.mean((dh - dh.mean()) ** 2)) < 2e-3  # shape: issue 9 target 2 mm
    assert abs(dh.mean()) < 4e-3  # the stances' height bias, upstream (measured 1-3 mm)
    assert fit.report.stance_count >= 5


@pytest.mark.parametrize("name", HUMAN_CASES)
def test_human_foot_measures(runs, name):
    fit, truth, _ = runs[name]
    info = fit.fit_json()
    assert info["ankle_height_m"] == pytest.approx(truth["foot"]["ankle_height_m"], abs=8e-3)
    # the length of what touched the ground plus the pivots (measured 0.22-0.27 m of 0.26 m)
    assert info["foot_length_m"] == pytest.approx(truth["foot"]["foot_length_m"], abs=0.045)
    # a human foot's length, height and roll-over radius are never what is flagged here; the
    # left/right check may be (human_foot: the trajectory stage's left stances sit 5-6 mm
    # lower than its right ones, 7 combined SDs: a true warning about the input)
    assert not [w for w in info["warnings"]
                if w.startswith(("foot length", "ankle height", "roll-over radius"))]


def test_circle_foot_is_recovered_and_called_implausible(runs):
    fit, truth, _ = runs["circle"]
    dh = height_errors(fit, truth)
    assert np.sqrt(np.mean((dh - dh.mean()) ** 2)) < 2e-3
    info = fit.fit_json()
    assert info["plausible"] is False  # a 0.1 m circle is no human foot: 75 mm of it touches
    assert any(w.startswith("foot length") for w in info["warnings"])


# Issue 9, item 5's targets as keypoints.synthetic.compare.compare_foot measures them: the
# distance of the true contact points over the touched angles to the fitted profile (its
# absolute height included, so the trajectory stage's 1-8 mm stance height bias counts), the
# contact points at heel strike and toe-off, and where rolling starts and stops (clipped to
# the touched range). Measured (seed 0, the joint fit with the leg-angle tie): profile 1.97 /
# 7.96 / 6.09 mm, heel 16.0 / 5.1 / 20.1 mm, toe 3.0 / 19.7 / 16.6 mm, roll range start +2.0 /
# +6.5 / +1.8°, end -5.4 / -12.6 / -8.5° (human_foot / noise_2 / everything; without the tie,
# the step test's early stop: profile 1.95 / 7.22 / 6.43 mm, heel 16.0 / 5.7 / 19.3 mm, toe
# 2.9 / 18.5 / 17.2 mm, the same roll range). What limits the ends is the noise, not the model:
# tests/footdesign/test_fit_targets.py (noise-free round trips come back exactly).
PROFILE_MISSED = {"noise_2": "7.96 mm (a stance height bias upstream)",
                  "everything": "6.09 mm (a stance height bias upstream)"}


def _xfail_unless(met: dict[str, str], what: str) -> list:
    return [pytest.param(n, marks=pytest.mark.xfail(strict=True, reason=f"{what}: {met[n]}"))
            if n in met else n for n in HUMAN_CASES]


@pytest.mark.parametrize("name", _xfail_unless(PROFILE_MISSED, "profile 2 mm not met"))
def test_issue_target_profile_within_2_mm(runs, name):
    assert runs[name][2].profile_rms_m < 2e-3


ENDS_MISSED = {"human_foot": "heel 16.0 mm, toe 3.0 mm", "noise_2": "heel 5.1 mm, toe 19.7 mm",
               "everything": "heel 20.1 mm, toe 16.6 mm"}


@pytest.mark.parametrize("name", _xfail_unless(ENDS_MISSED, "ends 4 mm not met"))
def test_issue_target_ends_within_4_mm(runs, name):
    c = runs[name][2]
    assert max(c.heel_error_m, c.toe_error_m) < 4e-3


ROLL_MISSED = {"human_foot": "start +2.0°, end -5.4°", "noise_2": "start +6.5°, end -12.6°",
               "everything": "start +1.8°, end -8.5°"}


@pytest.mark.parametrize("name", _xfail_unless(ROLL_MISSED, "roll range 2° not met"))
def test_issue_target_roll_range_within_2_deg(runs, name):
    c = runs[name][2]
    assert max(abs(c.roll_start_error_rad), abs(c.roll_end_error_rad)) < np.radians(2.0)


# Where the ends are missed, the fit says so (issue 9: "or a clear statement that the data
# cannot give one"): an end whose stance-bootstrap SD (edges chosen again in each replicate)
# exceeds 4 mm, or whose pivot an arc could replace by more than 4 mm within the noise (a bias
# every stance shares, which the bootstrap cannot see), is named in fit.json's warnings, and
# stances whose left and right feet disagree beyond their bootstrap SDs and 1.5 mm each of
# shared floor error are named by the L/R check. Asserted: every end more than 10 mm off is
# named, or the L/R check flags the input. (Before the L/R check counted the legs' shared floor
# error it called the identical feet of these cases different, 3-21 SD, which "named" them.)
# (noise_2's toe, 19.7 mm off, is now named: a pivot through 17° that an arc could replace;
# without the tie it rolled to the data's last angle, 18.5 mm off, unnamed.)
END_UNSTATED: dict[str, str] = {}


@pytest.mark.parametrize("name", _xfail_unless(END_UNSTATED, "an end far off unstated"))
def test_an_end_far_off_is_stated(runs, name):
    fit, _, c = runs[name]
    lines = fit.fit_json()["warnings"]
    named = {w.split(" end uncertain")[0] for w in lines if " end uncertain: " in w}
    sides = any(w.startswith("left and right feet differ") for w in lines)
    for end, error in (("heel", c.heel_error_m), ("toe", c.toe_error_m)):
        assert error <= 0.010 or end in named or sides, (end, error, lines)

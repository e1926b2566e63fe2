"""A stance whose labels jump to the other foot for a few frames keeps the part a foot can roll.

`footdesign.fit.stance_data.read_stances` cuts such a stance to its longest run of samples
that never falls behind its running maximum by more than the noise allows
(`inverse.rollable_run`), when that run holds `partial_stance_fraction` of the samples; the
real clip's second stance is the case (its last 3 samples on the passing swing foot).
"""

from types import SimpleNamespace

import numpy as np
import pytest

from footdesign import FitParams, fit_foot_stances
from footdesign.fit import inverse
from footdesign.fit.params import MeasuredPath
from footdesign.fit.stance_data import read_stances
from footdesign.fit.synthetic import rocker_foot, stance_set
from keypoints.synthetic.compare import compare_foot

PARAMS = FitParams()
SIGMA_M = 0.001  # tolerance 6 σ = 6 mm


@pytest.mark.parametrize(("x_mm", "run"), [
    ([0, 5, 10, 15, 20, 25], slice(0, 6)),          # forward all along
    ([0, 5, 10, 15, 20, 4, 2], slice(0, 5)),        # back 16 mm at the tail
    ([30, 28, 0, 5, 10, 15, 20], slice(2, 7)),      # the head 30 mm ahead (other foot)
    ([0, 5, 10, 6, 12, 18], slice(0, 6)),           # back 4 mm: within the noise
])
def test_rollable_run(x_mm, run):
    assert inverse.rollable_run(np.array(x_mm) * 1e-3, SIGMA_M, PARAMS) == run


def _stuck_tail(stance: MeasuredPath, samples: int, back_m: float) -> MeasuredPath:
    """The last ``samples`` of a stance on the other foot: ``back_m`` behind, 5 cm up."""
    x, y = np.array(stance.x_m), np.array(stance.y_m)
    x[-samples:] -= back_m
    y[-samples:] += 0.05
    return MeasuredPath(x, y, np.array(stance.leg_angle_rad))


def test_a_stuck_tail_is_cut_and_the_foot_comes_back():
    clean = stance_set(rocker_foot(), noise_m=0.0015, seed=0)
    stuck = [_stuck_tail(clean[1], 4, 0.06), *clean[:1], *clean[2:]]
    data, notes = read_stances(stuck, PARAMS)
    assert data.count == 5
    assert np.count_nonzero(data.stance == 0) == 26  # 30 samples, the 4 stuck ones cut
    assert notes == [notes[0]] and notes[0].startswith("stance 0: samples 26–29 of 30 left out")
    s = clean[1]
    by_hand = [MeasuredPath(s.x_m[:26], s.y_m[:26], s.leg_angle_rad[:26]), *clean[:1], *clean[2:]]
    fits = [fit_foot_stances(st, bootstrap_replicates=0) for st in (stuck, by_hand)]
    # exactly the fit of the stance cut by hand: nothing of the stuck samples is left
    gamma = np.linspace(-1.0, 1.0, 201)
    np.testing.assert_allclose(fits[0].profile.support(gamma)[0],
                               fits[1].profile.support(gamma)[0], rtol=0, atol=1e-12)
    truth = SimpleNamespace(foot=rocker_foot(), theta_range_rad=tuple(np.radians((-20, 30))))
    # at 1.5 mm noise the profile is 1.0-2.9 mm from the truth over seeds 0-2 with or without
    # 4 samples cut (the fit's own spread); left in, 60 mm-back samples would be far beyond
    assert compare_foot(fits[0].profile, truth).profile_rms_m < 4e-3


def test_a_stance_mostly_on_the_other_foot_is_left_out():
    clean = stance_set(rocker_foot(), noise_m=0.0015, seed=0)
    stuck = [_stuck_tail(clean[1], 15, 0.06), *clean[:1], *clean[2:]]  # half of it
    data, notes = read_stances(stuck, PARAMS)
    assert data.count == 4
    assert notes[0].startswith("stance 0 left out: ankle path: the ankle moves backwards")


def test_partial_stance_fraction_is_checked():
    with pytest.raises(ValueError, match="partial_stance_fraction"):
        FitParams(partial_stance_fraction=0.0)

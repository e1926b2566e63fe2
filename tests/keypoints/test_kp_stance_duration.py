"""A frame rate that makes the stances no walk's is said (whole-pipeline QA: a wrong --fps)."""

import warnings

import pytest

from keypoints.trajectory.statements import STANCE_S, warn_stance_durations


def test_walking_stances_are_quiet():
    """Stances of 0.45–1.2 s (fast to slow walking) say nothing."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warn_stance_durations([0.45, 0.62, 0.7], 30.0)
        warn_stance_durations([1.1, 1.2, 1.15], 30.0)


@pytest.mark.parametrize("durations_s", [[0.21, 0.2, 0.22], [2.5, 2.4]])
def test_stances_no_walk_has_name_the_frame_rate(durations_s):
    """A 30 fps clip read at 60 fps halves its stances (0.7 → 0.35 s is still a walk; 0.42 →
    0.21 is not), read at 10 fps triples them: outside `STANCE_S`, said with the rate."""
    assert not STANCE_S[0] <= sorted(durations_s)[len(durations_s) // 2] <= STANCE_S[1]
    with pytest.warns(UserWarning, match=r"median\) at 60 fps.*--fps"):
        warn_stance_durations(durations_s, 60.0)

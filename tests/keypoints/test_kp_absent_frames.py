"""Absent frames (issue 9, item 8): a tracker that lost them, a decoder that skipped them, files
deleted. Missing samples must cost information, not stances: a stance whose heel strike or
toe-off is next to a short hole is still complete (`footfalls._swing_seen`, up to
`footfalls._EVENT_GAP_S` of unseen samples).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import keypoints as kp
from keypoints.synthetic import generate, write_openpose
from keypoints.synthetic.cases import case
from keypoints.synthetic.compare import compare
from keypoints.trajectory.footfalls import _EVENT_GAP_S, _swing_seen


def test_a_short_hole_next_to_an_event_leaves_the_stance_complete() -> None:
    """``swing`` = 3 samples of both feet seen are needed next to an event (0.1 s at 30 fps);
    up to 4 unseen samples among them (0.15 s at 30 fps) only make the event that uncertain.
    Too few samples left (the data's edge) or a longer hole still cut the stance."""
    gap = int(np.floor(_EVENT_GAP_S * 30.0 + 1e-9))
    assert gap == 4
    seen = np.ones(20, dtype=bool)
    assert _swing_seen(seen, 3, gap)
    assert _swing_seen(np.r_[False, False, True, False, False, seen], 3, gap)  # 4 unseen
    assert not _swing_seen(np.r_[[False] * 5, seen], 3, gap)  # 5 unseen in a row
    assert not _swing_seen(seen[:2], 3, gap)  # the data end two samples after the event
    assert not _swing_seen(np.r_[True, True, [False] * 10], 3, gap)  # the foot leaves the view


@pytest.mark.parametrize("seed", [0, 1])
def test_a_quarter_of_the_frames_absent_loses_no_stance(seed: int, tmp_path: Path) -> None:
    """The base human-like walker with the walker missing from 25 % of its frames at random:
    every complete stance found and none invented, events within 0.1 s (seed 1 lost one of
    its 3 left stances before: one foot unseen for one sample 0.1 s from an event)."""
    spec = replace(case("human_foot", seed), frame_dropout=0.25)
    seq = generate(spec)
    write_openpose(seq, tmp_path)
    tracks = kp.track_walker(kp.read_openpose(tmp_path, fps=spec.fps), kp.CleanParams())
    traj = kp.extract_trajectories(
        tracks, kp.TrajectoryParams(subject_leg_length_m=spec.leg_length_m))
    c = compare(traj, seq.truth, tolerance_s=0.1)
    assert c.n_found == c.n_matched == c.n_true == 7


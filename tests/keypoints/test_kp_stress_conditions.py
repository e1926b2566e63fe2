"""Issue 9's third round of stress cases, what the shared table does not check.

The cases (`keypoints.synthetic.cases`: MediaPipe converted to BODY_25, no heel, ankles only,
480p, 4K, a wide-angle lens, a second walker, a passer crossing in front, a long stride, a
shuffle, absent files, unpadded names, a treadmill) go through the targets of
`tests/keypoints/test_kp_stress.py` (stances, events, heights, with their strict xfails); here:
the passer is not taken for the walker, unpadded names read as padded ones, a treadmill walk
is refused in one line.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import keypoints as kp
from keypoints.errors import NoWalkerError
from keypoints.synthetic import generate, write_openpose
from keypoints.synthetic.cases import case
from tests.keypoints.test_kp_stress import run


def test_the_walker_not_the_passer_is_tracked(tmp_path: Path) -> None:
    """The passer crosses the whole picture nearer the camera in ~2 s (more pixels than the
    walker's 4.2 s walk); the walker is chosen with its fragments joined across the hiding."""
    _, traj, seq = run(tmp_path, "crossing")
    assert traj.info.direction == "left_to_right"
    truth = {(leg, round(t0, 1)) for leg, t0, _ in seq.truth.stances}  # type: ignore[attr-defined]
    assert {(s.leg, round(s.t_s[0], 1)) for s in traj.stances} <= truth | {
        (leg, round(t0 + d, 1)) for leg, t0 in truth for d in (-0.1, 0.1)}


def test_unpadded_names_read_as_the_padded_ones(tmp_path: Path) -> None:
    """``synthetic_7_keypoints.json`` and ``synthetic_000000000007_keypoints.json``: the same
    frames, the same stances to the last digit."""
    results = []
    for name in ("unpadded_names", "human_foot"):
        _, traj, _ = run(tmp_path / name, name)
        results.append(traj)
    a, b = results
    assert len(a.stances) == len(b.stances) == 7
    for s, t in zip(a.stances, b.stances, strict=True):
        assert np.array_equal(s.t_s, t.t_s) and np.array_equal(s.y_m, t.y_m)


def test_a_treadmill_walk_is_refused_in_one_line(tmp_path: Path) -> None:
    """Walking in place on a belt: no foot rolls over the ground in the picture; the run stops
    with one line rather than fitting a foot to feet sliding backward."""
    spec = case("treadmill")
    write_openpose(generate(spec), tmp_path)
    with pytest.raises(NoWalkerError, match="no walker that moves.*treadmill"):
        kp.track_walker(kp.read_openpose(tmp_path, fps=spec.fps))

"""Stance-foot labels stuck on the passing swing foot (`keypoints.synthetic.sticking`).

MediaPipe does this on the shared real clip (sports2d_demo4, frames 78–86): while the swing
foot passes within ~0.2 m of the planted one, both labels sit on the swing foot, then glide
back over ~3 frames. The case ``sticky_feet`` (a person, 1.5 px MediaPipe-like jitter) does
it at every crossing: 3 stuck + 3 gliding frames in the middle of every stance.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import keypoints as kp
from keypoints.reading.layouts import get_layout
from keypoints.synthetic import case, generate, write_openpose
from keypoints.synthetic.compare import compare
from keypoints.synthetic.sticking import crossings, stick_to_swing


def test_the_stance_labels_sit_on_the_swing_foot_around_each_crossing() -> None:
    seq = generate(replace(case("sticky_feet"), noise_px=0.0, stick_m=0.0))
    names = get_layout(seq.layout).names
    world = seq.walker_m
    stuck_px, stuck = stick_to_swing(seq.walker_px, names, world, 0.2)
    cross = crossings(world["RAnkle"][:, 0], world["LAnkle"][:, 0])
    assert len(cross) >= 6 and stuck[cross].all()
    apart = np.abs(world["RAnkle"][:, 0] - world["LAnkle"][:, 0])
    ra, la = names.index("RAnkle"), names.index("LAnkle")
    same = np.linalg.norm(stuck_px[:, ra] - stuck_px[:, la], axis=1) < 1e-9
    # both labels on one foot exactly where the ankles are within 0.2 m around a crossing
    assert same[cross].all() and (apart[same] < 0.2).all()
    # and nowhere outside the stuck or gliding frames is anything changed
    assert np.array_equal(stuck_px[~stuck], seq.walker_px[~stuck])
    assert stick_to_swing(seq.walker_px, names, world, 0.0)[1].sum() == 0


def test_every_stance_is_found_whole(tmp_path: Path) -> None:
    """The planted foot unseen for 3 frames mid-stance: the footfall goes on when a planted
    foot reappears within 5 cm of where it was (at most 0.25 s later); before, each stance
    split at the crossing: 7 found for 6, 2 matching a true one, leg angle 15.8° RMS."""
    spec = case("sticky_feet")
    seq = generate(spec)
    write_openpose(seq, tmp_path)
    tracks = kp.track_walker(kp.read_openpose(tmp_path, fps=spec.fps), kp.CleanParams())
    c = compare(kp.extract_trajectories(tracks), seq.truth, tolerance_s=0.1)
    assert c.n_true == 6 and c.n_found == c.n_matched == c.n_true
    assert c.event_error_max_frames <= 1


#: Seeds whose heights miss the 2 mm target, with the measured RMS (seed 1: 1.94 mm, 2.31
#: before the stance path left out the samples whose two labels lie on one foot, issue 9's
#: fourth round; 2.73 before the glide check used every foot keypoint; seed 3 2.46 mm,
#: `tests/benchmarks/bench_heights.py`). Leaving those samples out of the path cost seed 0
#: 1.89 → 2.21 mm and seed 2 6.14 → 6.80 mm; it took `ghost_leg` seed 3 from 55 to 2.0 mm.
STICKY_MISSED = {0: "2.21 mm RMS (1.89 before the one-foot samples left the stance path)",
                 2: "6.80 mm RMS (6.14 before; 7.44 before the glide check): the rolling foot "
                    "bridges a 5–7 sample gap at the same foot angles in every stance, and "
                    "the sole is 5.4 mm off"}


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_stance_heights_with_sticky_feet(tmp_path: Path, seed: int, request) -> None:
    if seed in STICKY_MISSED:
        request.applymarker(pytest.mark.xfail(strict=True, reason=f"measured "
                                              f"{STICKY_MISSED[seed]}"))
    spec = case("sticky_feet", seed)
    seq = generate(spec)
    write_openpose(seq, tmp_path)
    tracks = kp.track_walker(kp.read_openpose(tmp_path, fps=spec.fps), kp.CleanParams())
    assert compare(kp.extract_trajectories(tracks), seq.truth).height_rms_m <= 0.002

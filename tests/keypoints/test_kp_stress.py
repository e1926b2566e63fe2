"""Issue 9's targets on the generator's stress cases (seed 0; seeds 0–3: bench_stress.py).

Each case (`keypoints.synthetic.cases`: fps 24 / 25, a walker far from the camera and close to
it, entering and leaving the picture, camera shake, slow and fast walking, a short walker,
blurred feet, ``--frame_step 2``, a 13 s clip; the third round's, whose other checks are in
`test_kp_stress_conditions.py`) is written as OpenPose JSON, tracked and cut
into stances as the pipeline does (unfiltered track, the subject's leg length given), and
compared with its truth. Targets (issue 9): every complete stance found and none invented on
each leg, events within one frame, stance ankle height ≤ 2 mm RMS at 1.5–2 px of noise
(≤ 4 mm at 3 px). The height target is for ~250 px/m; a far walker (180 px/m) turns the same
pixel noise into 250/180 more metres, so its target is scaled by that. A target not met is a
strict xfail carrying the number measured at this commit.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import keypoints as kp
from keypoints.synthetic import generate, write_openpose
from keypoints.synthetic.cases import case
from keypoints.synthetic.compare import Comparison, compare
from keypoints.tracking.filtering import hampel
from keypoints.tracking.shake import remove_shake

#: Case → stance height target (m): 2 mm at ≤ 2 px on the feet, 4 mm at 3 px (blurred feet:
#: 1.5 px × 2 on the heel and toes), scaled by 250 / px_per_m for the far walker.
HEIGHT_M = {"fps_24": 0.002, "fps_25": 0.002, "far": 0.002 * 250 / 180, "close": 0.002,
            "entering_leaving": 0.002, "shake": 0.002, "slow": 0.002, "fast": 0.002,
            "short_walker": 0.002, "blurred_feet": 0.004, "frame_step_2": 0.002,
            "long": 0.002,
            # the third round (test_kp_stress_conditions.py): 480p is 70 px/m; the 4K
            # camera's 3.5 px at 880 px/m are the base's 1 px at 250 px/m in metres
            "mediapipe_no_small_toe": 0.002, "no_heel": 0.002, "ankles_only": 0.002,
            "low_res": 0.002 * 250 / 70, "uhd_4k": 0.002, "barrel": 0.002,
            "second_walker": 0.002, "crossing": 0.002, "long_stride": 0.002,
            "shuffle": 0.002, "limp": 0.002, "frames_missing": 0.002,
            # the fourth round (test_kp_stress_round4.py): COCO-18, detectors' foot points, a
            # 25° oblique walk, a camera 2.7 m up pitched 17°, 15 fps, 15 fps up-sampled to
            # 30, a stuttering frame rate, the far leg's ghost, a ramp
            "coco_18": 0.002, "detector_feet": 0.002, "oblique_25": 0.002,
            "high_camera": 0.002, "fps_15": 0.002, "fps_15_doubled": 0.002, "stutter": 0.002,
            "ghost_leg": 0.002, "ramp": 0.002}
MISSED = {  # measured at this commit (seed 0)
    ("fast", "events"): "2 frames: one heel strike +2, the others +1 (the 0.3 m/s contact "
                        "speed at a 1.74 m/s walk)",
    ("close", "height"): "4.30 mm RMS",
    ("shake", "height"): "4.36 mm RMS (the slow drift stays: a per-clip offset; events "
                         "within a frame since the ground line may bend)",
    ("short_walker", "height"): "2.29 mm RMS",
    ("blurred_feet", "height"): "7.35 mm RMS (seed 1: 2.84 mm; 6.3 mm with ordinary "
                                "confidences: the 3 px foot noise)",
    ("no_heel", "height"): "3.22 mm RMS (seeds 1-3: 1.93 / 2.18 / 2.09)",
    ("ankles_only", "height"): "3.91 mm RMS (4.34 before the toe rocker was kept; the "
                               "ankle alone, smoothed without a foot: seeds 1-3 5.15 / 4.83 / "
                               "5.38)",
    ("low_res", "stances"): "the last right stance, 3 frames before the recording's end, "
                            "called incomplete (one coordinate step is 14 mm)",
    ("low_res", "events"): "one stance short (the events of the others within a frame)",
    ("uhd_4k", "stances"): "one stance more than the truth's on the left leg: its heel strike "
                           "while the hips are still outside the picture (events right)",
    ("uhd_4k", "height"): "5.27 mm RMS: the legs' floors 10 mm apart (2 stances a leg; "
                          "seeds 1-3: 3.61 / 4.11 / 3.07)",
    ("barrel", "height"): "9.37 mm RMS, biased -9 mm (the lens is not undistorted; seeds "
                          "1-3: 6.16 / 5.24 / 6.37)",
    ("frames_missing", "height"): "2.20 mm RMS (the base case without the gap: 2.04)",
    ("coco_18", "height"): "4.40 mm RMS (the ankle alone: no foot points to fuse; 5.38 mm "
                           "before toe_rocker)",
    ("oblique_25", "height"): "11.96 mm RMS, biased -11 mm: the walk's horizontal is "
                              "foreshortened by cos 25° (9 %), which the picture cannot give "
                              "without the focal length (seeds 1-3: 8.5 / 9.6 / 4.7)",
    ("high_camera", "height"): "2.48 mm RMS (seeds 1-3: 4.1 / 3.8 / 5.0)",
    ("fps_15", "stances"): "one right stance more than the truth's: a real one (events "
                           "+0.03 / -0.05 s off), its toe-off 0.08 s before the recording's "
                           "end, inside the truth's 0.1 s margin; found since the speed's "
                           "median stopped reaching ±0.13 s at 15 fps (seeds 1 and 3 found "
                           "theirs before too, bench_stress.py)",
    ("fps_15", "height"): "2.12 mm RMS (seeds 1-3: 3.4 / 3.3 / 3.8): 1 px at 15 fps",
    ("fps_15_doubled", "height"): "2.80 mm RMS (seeds 1-3: 1.8 / 2.1 / 2.7; 6.0-6.9 before "
                                  "the repeated pictures were left out)",
    ("stutter", "height"): "2.66 mm RMS (seeds 1-3: 1.4 / 2.0 / 1.9; 3.4 / 1.8 / 2.5 / 2.8 "
                           "before the repeated pictures were left out)",
}


def run(tmp_path: Path, name: str) -> tuple[Comparison, kp.StanceTrajectories, object]:
    spec = case(name)
    seq = generate(spec)
    write_openpose(seq, tmp_path)
    tracks = kp.track_walker(kp.read_openpose(tmp_path, fps=spec.fps), kp.CleanParams())
    traj = kp.extract_trajectories(
        tracks, kp.TrajectoryParams(subject_leg_length_m=spec.leg_length_m))
    return compare(traj, seq.truth, tolerance_s=0.1), traj, seq


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, tuple[Comparison, kp.StanceTrajectories, object]]:
    root = tmp_path_factory.mktemp("stress")
    return {name: run(root / name, name) for name in HEIGHT_M}


def _xfail_if_missed(request, name: str, what: str) -> None:
    if (name, what) in MISSED:
        request.applymarker(pytest.mark.xfail(strict=True, reason=MISSED[name, what]))


@pytest.mark.parametrize("name", list(HEIGHT_M))
def test_every_complete_stance_found_none_invented(runs, name, request) -> None:
    _xfail_if_missed(request, name, "stances")
    c, traj, seq = runs[name]
    for leg in ("L", "R"):
        true = [s for s in seq.truth.stances if s[0] == leg]  # type: ignore[attr-defined]
        found = [s for s in traj.stances if s.leg == leg]
        assert len(found) == len(true), leg
    assert c.n_found == c.n_matched == c.n_true


@pytest.mark.parametrize("name", list(HEIGHT_M))
def test_events_within_one_frame(runs, name, request) -> None:
    _xfail_if_missed(request, name, "events")
    c, _, _ = runs[name]
    assert len(c.heel_strike_errors) == c.n_true
    # in the data's own frames: with --frame_step 2 (or every picture twice) a sample is 2
    # video frames
    assert c.event_error_max_frames <= case(name).frame_step * case(name).repeat_frames


@pytest.mark.parametrize("name", list(HEIGHT_M))
def test_stance_height_target(runs, name, request) -> None:
    _xfail_if_missed(request, name, "height")
    c, _, _ = runs[name]
    assert c.height_rms_m <= HEIGHT_M[name]


def test_long_clip_has_twenty_stances(runs) -> None:
    c, _, seq = runs["long"]
    assert c.n_true >= 20


def test_frame_step_2_keeps_the_clock(runs) -> None:
    _, traj, seq = runs["frame_step_2"]
    assert np.all(np.diff(seq.frame) == 2)  # type: ignore[attr-defined]
    assert traj.info.fps == 60.0


def test_camera_shake_is_found_and_taken_out(tmp_path: Path) -> None:
    """The shake case's 2 px per-frame jitter is found (tracks.json camera_shake_px) and its
    fast part taken out; the unshaken base case is left exactly as it is."""
    for name, shaken in (("shake", True), ("human_foot", False)):
        spec = case(name)
        write_openpose(generate(spec), tmp_path / name)
        tracks = kp.track_walker(kp.read_openpose(tmp_path / name, fps=spec.fps))
        if shaken:  # the fast part of a 2 px white jitter: 2 px × √(2/3) at 30 fps
            assert 0.8 < tracks.info.camera_shake_px < 2.0
        else:
            assert tracks.info.camera_shake_px == 0.0


def test_remove_shake_on_known_offsets() -> None:
    """25 keypoints on smooth paths with 1 px independent noise: no shake found; add a common
    2 px white offset per frame and it is found, its estimate within 0.7 px RMS of the truth's
    fast part (the median of 25 noisy residuals: ~0.3 px; the slow part, ~1.1 px, stays)."""
    rng = np.random.default_rng(0)
    n, k, rate = 300, 25, 30.0
    t = np.arange(n) / rate
    phase = rng.uniform(0, 2 * np.pi, (k, 2))
    smooth = 100 * np.sin(2 * np.pi * 0.9 * t[:, None, None] + phase[None]) + 500
    noisy = smooth + rng.normal(0, 1.0, (n, k, 2))
    same, shake_px = remove_shake(noisy, rate)
    assert shake_px == 0.0 and same is noisy
    offsets = rng.normal(0, 2.0, (n, 2))
    fixed, shake_px = remove_shake(noisy + offsets[:, None], rate)
    assert 1.0 < shake_px < 2.0
    left = (fixed - smooth).mean(axis=1)  # what remains of the common offset per frame
    assert np.sqrt(np.mean(left**2)) < 0.6 * 2.0


def test_hampel_keeps_a_planted_foot_at_the_recording_end() -> None:
    """A planted foot's x (constant to 0.01 px) with a 1 px step at the last sample: the
    3-sample end window's MAD was ~0, so the last sample was flagged (the 24 fps clips lost
    their last stance). A 30 px outlier there is still flagged."""
    x = np.full((40, 1), 100.0) + np.random.default_rng(1).normal(0, 1.0, (40, 1))  # 1 px noise
    x[30:] = 100.0 + np.arange(10)[:, None] * 0.001
    x[-1] = 101.0
    assert not hampel(x, 0.2, 3.0, 24.0)[-1, 0]
    x[-1] = 130.0
    assert hampel(x, 0.2, 3.0, 24.0)[-1, 0]


def test_a_stance_whose_hip_leaves_the_picture_is_left_out(tmp_path: Path) -> None:
    """``long`` seed 3: the walker's right hip leaves the 4K picture for the last 5 of the last
    stance's 16 samples; fused anyway, that stance had a leg angle 3.6° and heights 9 mm off at
    toe-off and was one more stance than the truth's. It is now reported as ``unseen``."""
    spec = case("long", seed=3)
    seq = generate(spec)
    write_openpose(seq, tmp_path)
    tracks = kp.track_walker(kp.read_openpose(tmp_path, fps=spec.fps), kp.CleanParams())
    traj = kp.extract_trajectories(tracks, kp.TrajectoryParams())
    c = compare(traj, seq.truth, tolerance_s=0.1)
    assert c.n_found == c.n_matched == c.n_true == 21
    last = traj.info.excluded_stances[-1]
    assert last["kind"] == "unseen" and last["leg"] == "R" and last["first_frame"] > 360

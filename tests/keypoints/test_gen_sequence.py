"""Synthetic sequences: the case catalogue, perspective and depth, truth, jitter, swaps."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from keypoints.errors import ParameterError
from keypoints.reading.layouts import get_layout
from keypoints.synthetic import CASES, CameraSpec, case, generate, roll, write_openpose
from keypoints.synthetic.corruption import Jitter

NAMES = get_layout("BODY_25").names


@pytest.mark.parametrize("layout", ["COCO_18", "BODY_25B", "HALPE_26"])
def test_other_layouts_are_written(layout: str, tmp_path: Path) -> None:
    from keypoints.reading.reader import read_openpose

    seq = generate(replace(case("everything"), layout=layout, duration_s=1.0))
    write_openpose(seq, tmp_path)
    assert seq.walker_px.shape[1] == get_layout(layout).count
    assert np.isfinite(seq.walker_px).all()
    raw = read_openpose(tmp_path, fps=seq.fps)  # the layout is recognised from the files
    assert raw.layout.name == layout and len(raw.frame) == len(seq.frame)


@pytest.mark.parametrize("name", CASES)
def test_every_case_generates_complete_stances_on_both_legs(name: str) -> None:
    seq = generate(case(name, seed=1))
    truth = seq.truth
    legs = [e.leg for e in truth.events]
    assert len(legs) >= 4 and legs.count("L") >= 2 and legs.count("R") >= 2
    if not case(name).crosser:  # a passer hides a stance's events: that stance is out
        assert all(a.leg != b.leg for a, b in zip(truth.events, truth.events[1:], strict=False))
    for e in truth.events:  # frames are the nearest to the event times
        assert abs(e.heel_strike_frame - e.heel_strike_s * seq.fps) <= 0.5
        assert abs(e.toe_off_frame - e.toe_off_s * seq.fps) <= 0.5
    assert len(seq.people) == len(seq.frame)
    assert len(truth.px_per_m_frame["L"]) == len(seq.walker_px)  # every video frame
    assert 1 <= len(seq.walker_px) - seq.frame[-1] <= case(name).frame_step
    first, count = case(name).gap_frames
    assert not np.isin(seq.frame, np.arange(first, first + count)).any()
    camera, names = case(name).camera, get_layout(case(name).layout).names
    for e in truth.events:  # the stances are in the picture
        legs = [names.index(e.leg + p) for p in ("Hip", "Knee", "Ankle", "Heel", "BigToe")
                if e.leg + p in names]
        frames = slice(e.heel_strike_frame, e.toe_off_frame + 1)
        assert camera.inside(seq.walker_px[frames][:, legs]).all()


def test_unknown_case_is_refused() -> None:
    with pytest.raises(ParameterError, match="unknown synthetic case"):
        case("moonwalk")


@pytest.mark.parametrize(("name", "dt_s"), [("human_foot", 0.02), ("knee_flexion", 1e-3),
                                            ("variable_speed", 1e-3)])
def test_truth_events_are_where_the_lowest_point_meets_the_ground(name: str, dt_s: float
                                                                  ) -> None:
    truth = generate(case(name)).truth  # straight legs lift the foot off tangentially
    for e in truth.events:
        for t, inside in ((e.heel_strike_s - dt_s, False), (e.heel_strike_s + dt_s, True),
                          (e.toe_off_s - dt_s, True), (e.toe_off_s + dt_s, False)):
            ankle, _ = truth.sagittal(e.leg, np.array([t]))
            gamma = truth.foot_angle(e.leg, np.array([t]))
            lowest = ankle[0, 1] - roll(truth.foot, gamma).ankle_y_m[0]
            if inside:
                assert abs(lowest) < 1e-9
            else:
                assert lowest > 1e-7  # off the ground just outside the stance


def _depth_m(camera: CameraSpec, points_m: np.ndarray) -> np.ndarray:
    """Distance of world points from the camera along its optical axis."""
    import cv2

    rvec, tvec, _ = camera.matrices()
    return np.asarray((cv2.Rodrigues(rvec)[0] @ points_m.T).T[:, 2] + tvec[2])


def test_scale_changes_along_a_yawed_walk_as_the_depth_does() -> None:
    spec = case("approaching")  # yaw 8°, 4 m away: the walker approaches the camera
    seq = generate(spec)
    truth = seq.truth
    for side in ("L", "R"):
        scale = truth.px_per_m_frame[side]
        depth = _depth_m(spec.camera, seq.walker_m[side + "Knee"])
        angle = truth.leg_angle(side, seq.frame / seq.fps)
        mids = [e.heel_strike_frame + int(np.argmin(np.abs(
            angle[e.heel_strike_frame:e.toe_off_frame]))) for e in truth.events if e.leg == side]
        # mid-stance: a vertical leg (|θ| ≤ 1.1° at 30 fps), so the camera's yaw (about the
        # vertical) leaves its depth constant and px/m = f / depth up to the leg's tilt:
        # |X/Z| ≤ 0.6 · sin 8° · sin 1.1° ≈ 0.15 %
        assert np.all(np.abs(angle[mids]) < np.radians(1.2))
        expected = spec.camera.px_per_m * spec.camera.distance_m / depth[mids]
        np.testing.assert_allclose(scale[mids], expected, rtol=2e-3)
        assert scale[mids[-1]] / scale[mids[0]] > 1.1  # it really changes along the walk


def test_near_leg_looks_bigger_than_the_far_leg() -> None:
    spec = replace(case("depth"), camera=CameraSpec(distance_m=4.0, px_per_m=450.0))
    truth = generate(spec).truth
    near, far = (truth.px_per_m_frame[s] for s in ("R", "L"))  # right leg toward the camera
    ratio = (4.0 + 0.1) / (4.0 - 0.1)
    np.testing.assert_allclose(near / far, ratio, rtol=2e-3)


def test_standing_and_backward_segments_hold_no_stance() -> None:
    seq = generate(case("standing_walking"))
    truth = seq.truth
    kinds = [k for k, _, _ in truth.segments]
    assert kinds == ["stand", "walk", "stand", "back"]
    walk = next((a, b) for k, a, b in truth.segments if k == "walk")
    for e in truth.events:
        assert walk[0] <= e.heel_strike_frame and e.toe_off_frame <= walk[1] + 1
    for k, a, b in truth.segments:  # standing: the ankles do not move
        if k == "stand":
            ankle = seq.walker_m["RAnkle"][a:b + 1]
            assert b - a >= 10 and np.ptp(ankle[:, 0]) < 1e-3
    back = next((a, b) for k, a, b in truth.segments if k == "back")
    x = seq.walker_m["MidHip"][back[0] + 12:back[1], 0]
    assert np.all(np.diff(x) < 0)  # walking back toward −X (direction +1)


def test_turning_walker_comes_back_the_other_way_round() -> None:
    seq = generate(replace(case("turning"), leg_depth_m=0.1))
    truth = seq.truth
    assert [k for k, _, _ in truth.segments] == ["walk", "stand", "turn", "stand", "walk"]
    directions = [e.direction for e in truth.events]
    assert directions[0] == 1 and directions[-1] == -1 and directions.count(-1) >= 2
    hip = seq.walker_m["MidHip"][:, 0]
    assert hip[len(hip) // 2] > hip[0] + 1.0 and hip[-1] < hip[len(hip) // 2] - 1.0
    # turned by π about the vertical: the right leg, the near one at first, ends on the far side
    assert seq.walker_m["RHip"][0, 2] > 0 > seq.walker_m["RHip"][-1, 2]
    for e in truth.events:  # stances keep rolling forward along the walk (ground frame)
        path = truth.stance_path(e, seq.fps)
        assert path["x_m"][-1] > 0.05


def test_treadmill_feet_slide_back_in_the_picture() -> None:
    seq = generate(case("treadmill"))  # a person walking in place on a 1.15 m/s belt
    hip = seq.walker_px[:, NAMES.index("MidHip"), 0]
    assert np.ptp(hip) < 0.1 * 250  # the walker stays within 10 cm in the picture
    for e in seq.truth.events:
        ankle = seq.walker_px[e.heel_strike_frame:e.toe_off_frame + 1,
                              NAMES.index(e.leg + "Ankle"), 0]
        # the belt carries the stance foot back 1.15 m/s · 0.61 s ≈ 0.7 m, rolling only ~0.1 m on
        assert ankle[-1] - ankle[0] < -0.5 * 250


def test_heavy_tailed_jitter_has_the_requested_spread() -> None:
    rng = np.random.default_rng(3)
    jitter = Jitter(sd_px=2.0, foot_factor=1.5, tail_dof=3.0)
    noise = jitter.sample((40000, len(NAMES), 2), NAMES, rng)
    body = noise[:, NAMES.index("Nose")].ravel()
    foot = noise[:, NAMES.index("LHeel")].ravel()
    # Student t, ν = 3, scaled to SD σ: median |x| = 0.7649 σ / √3 (1.6 % s.e. at n = 80 000)
    mad = 0.7649 * 2.0 / np.sqrt(3.0)
    assert np.median(np.abs(body)) == pytest.approx(mad, rel=0.03)
    assert np.median(np.abs(foot)) == pytest.approx(1.5 * mad, rel=0.03)
    assert np.mean(np.abs(body) > 4 * 2.0) > 5 * 6.3e-5  # tails far above a Gaussian's


def test_swaps_start_where_the_legs_cross() -> None:
    seq = generate(case("swaps", seed=2))
    assert seq.truth.swapped_frames > 3
    ra, la = NAMES.index("RAnkle"), NAMES.index("LAnkle")
    written = np.stack([p[0] for p in seq.people])  # one person, no bystander
    swapped = np.linalg.norm(written[:, ra, :2] - seq.walker_px[:, la], axis=1) < 20
    assert swapped.sum() >= seq.truth.swapped_frames * 0.5  # feet-only and whole-leg runs
    gap = np.abs(seq.walker_m["RAnkle"][:, 0] - seq.walker_m["LAnkle"][:, 0])
    starts = np.flatnonzero(swapped & ~np.concatenate([[False], swapped[:-1]]))
    assert np.all(gap[starts] < 0.12)


def test_truth_json_holds_events_paths_scale_and_foot(tmp_path: Path) -> None:
    seq = generate(case("everything"))
    write_openpose(seq, tmp_path)
    truth = json.loads((tmp_path / "truth.json").read_text())
    assert truth["frames"] == len(seq.frame) and truth["fps"] == 30.0
    stance = truth["stances"][0]
    assert {"leg", "heel_strike_frame", "toe_off_frame", "frame", "x_m", "y_m",
            "leg_angle_rad"} <= set(stance)
    assert stance["frame"][0] >= stance["heel_strike_frame"] - 1
    assert stance["x_m"][-1] > 0.05 and min(stance["y_m"]) > 0.05
    assert len(truth["px_per_m_frame"]["R"]) == len(seq.frame)
    scales = [s["px_per_m"] for s in truth["stances"]]
    assert np.ptp(scales) > 5.0 and all(s["px_per_m_sd"] > 0 for s in truth["stances"])
    foot = truth["foot"]
    assert foot["foot_length_m"] == pytest.approx(0.26, abs=1e-3)
    assert foot["ankle_height_m"] == pytest.approx(0.08, abs=1e-3)
    heel = np.array(foot["keypoints_cs2_m"]["Heel"])  # 15 mm above the heel end
    np.testing.assert_allclose(heel - foot["heel_xy_m"], [0.0, 0.015], atol=1e-4)
    assert truth["segments"] == [{"kind": "walk", "first_frame": 0,
                                  "last_frame": len(seq.frame) - 1}]

"""The generator's fourth-round conditions (issue 9): each does what its spec says.

Camera pitch, OpenPose's normalised coordinates, repeated and stuttering frames, the far leg's
"ghost" on the near leg, a panning camera, a ramp, and the detectors' foot keypoints.
"""

from __future__ import annotations

import numpy as np

from keypoints.reading.layouts import get_layout
from keypoints.synthetic import CameraSpec, case, generate
from keypoints.synthetic.cases import variant_foot
from keypoints.synthetic.foot import DETECTOR_OFFSETS_M, foot_keypoints_cs2
from keypoints.synthetic.frames import shown_frames
from keypoints.synthetic.rolling import profile_points
from keypoints.synthetic.writer import scale_keypoints

NAMES = get_layout("BODY_25").names


def test_a_pitched_camera_sees_the_legs_floors_apart() -> None:
    """Floor points 0.1 m either side of the walking line, 6 m away: a level camera 0.9 m up
    sees them f h 0.2 / (d² - 0.01) = 7.5 px apart in height, one pitched 17° down from 2.7 m
    2.6 × as far (the floor seen at a steeper angle), the hip still at the picture's centre."""
    level = CameraSpec(px_per_m=250.0)
    high = CameraSpec(px_per_m=250.0, pitch_rad=np.radians(17.0),
                      height_m=0.9 + 6.0 * np.tan(np.radians(17.0)))
    points = np.array([[0.0, 0.0, 0.1], [0.0, 0.0, -0.1], [0.0, 0.9, 0.0]])
    gaps = []
    for cam in (level, high):
        px = cam.project(points)
        gaps.append(px[0, 1] - px[1, 1])
        assert np.allclose(px[2], [960.0, 540.0], atol=1e-6)
    assert abs(gaps[0] - 1500 * 0.9 * 0.2 / (36 - 0.01)) < 1e-6
    assert 2.3 < gaps[1] / gaps[0] < 2.9


def test_normalised_coordinates_as_openpose_scales_them() -> None:
    """--keypoint_scale 3: x / width, y / height; 4: into [-1, 1]; missing points stay 0, 0, 0."""
    points = np.array([[[960.0, 540.0, 0.9], [1920.0, 0.0, 0.5], [0.0, 0.0, 0.0]]])
    three = scale_keypoints(points, 3, (1920, 1080))
    four = scale_keypoints(points, 4, (1920, 1080))
    assert np.allclose(three[0, :, :2], [[0.5, 0.5], [1.0, 0.0], [0.0, 0.0]])
    assert np.allclose(four[0, :, :2], [[0.0, 0.0], [1.0, -1.0], [0.0, 0.0]])
    assert np.array_equal(three[..., 2], points[..., 2])


def test_repeated_and_stuttering_frames() -> None:
    """Up-sampled 15 → 30 fps: frames 2k and 2k + 1 show the same picture; a stutter repeats
    the previous picture at about its rate, never running ahead."""
    rng = np.random.default_rng(0)
    assert np.array_equal(shown_frames(6, 2, 0.0, rng), [0, 0, 2, 2, 4, 4])
    shown = shown_frames(2000, 1, 0.08, rng)
    assert np.all(shown <= np.arange(2000)) and np.all(np.diff(shown) >= 0)
    assert abs(np.mean(shown != np.arange(2000)) - 0.08) < 0.02
    seq = generate(case("fps_15_doubled"))
    for a, b in zip(seq.people[0::2], seq.people[1::2], strict=False):
        assert np.array_equal(a, b)


def test_the_ghost_leg_lies_on_the_near_leg() -> None:
    """At each crossing the far leg's knee and foot take the near leg's pixels for 3-8
    frames, its hip does not."""
    spec = case("ghost_leg")
    seq = generate(spec)
    person = seq.people[0]
    assert person.shape[0] >= 1
    far_near = [("LAnkle", "RAnkle"), ("RAnkle", "LAnkle")]
    same = np.zeros(len(seq.people), dtype=bool)
    walker = [next(p for p in people if abs(p[NAMES.index("MidHip"), 0]
                                            - seq.walker_px[i, NAMES.index("MidHip"), 0]) < 30)
              for i, people in enumerate(seq.people) if len(people)]
    assert len(walker) == len(seq.people)
    for i, p in enumerate(walker):
        ankles = [np.hypot(*(p[NAMES.index(a), :2] - p[NAMES.index(b), :2])) for a, b in far_near]
        same[i] = min(ankles) < 12.0 and all(p[NAMES.index(a), 2] > 0 for a, _ in far_near)
    runs = np.diff(np.flatnonzero(np.diff(np.concatenate([[0], same.astype(int), [0]]))))
    ghosts = runs[0::2]
    assert len(ghosts) >= 5 and ghosts.min() >= 2 and ghosts.max() <= 9


def test_a_panning_camera_keeps_the_hip_near_the_centre() -> None:
    """Following the hip with a 0.3 s lag: the hip stays within ~1/6 of the picture of its
    centre while the walk crosses 4.8 m (1200 px) of floor."""
    seq = generate(case("panning"))
    hip_x = seq.walker_px[:, NAMES.index("MidHip"), 0]
    assert np.nanmax(np.abs(hip_x - 960.0)) < 320.0
    still = generate(case("human_foot")).walker_px[:, NAMES.index("MidHip"), 0]
    assert np.ptp(still) > 1000.0


def test_the_ramp_rises_and_the_trunk_stays_upright() -> None:
    """4°: the lowest foot point's height grows 70 mm per metre along the walk; neck above
    hip; the walker's ramp-frame paths are the level walk's."""
    seq = generate(case("ramp"))
    level = generate(case("human_foot"))
    feet = np.stack([seq.walker_m[n] for n in ("LHeel", "RHeel", "LBigToe", "RBigToe")])
    low = feet[..., 1].min(axis=0)
    x = feet[np.argmin(feet[..., 1], axis=0), np.arange(feet.shape[1]), 0]
    slope = np.polyfit(x, low, 1)[0]
    assert abs(slope - np.tan(np.radians(4.0))) < 0.01
    lean = seq.walker_m["Neck"][:, 0] - seq.walker_m["MidHip"][:, 0]
    assert np.abs(lean).max() < 1e-9
    d_ramp = seq.walker_m["RAnkle"] - seq.walker_m["RHip"]
    d_level = level.walker_m["RAnkle"] - level.walker_m["RHip"]
    assert np.allclose(np.linalg.norm(d_ramp, axis=1), np.linalg.norm(d_level, axis=1))


def test_detector_foot_points_sit_where_detectors_put_them() -> None:
    """At flat foot the heel point 28 mm above the floor and behind the heel, the toe points
    15-20 mm above it and above the sole (not on it)."""
    foot = variant_foot("human")
    xy = profile_points(foot)
    floor = xy[:, 1].min()
    heel, big, small = foot_keypoints_cs2(foot, (-0.3, 0.3), DETECTOR_OFFSETS_M)
    assert heel[0] < xy[:, 0].min() and abs(heel[1] - floor - 0.028) < 1e-3
    for point, above in ((big, 0.020), (small, 0.015)):
        assert abs(point[1] - floor - above) < 1e-3
        sole = xy[np.argmin(np.abs(xy[:, 0] - point[0])), 1]
        assert point[1] - sole > 0.004

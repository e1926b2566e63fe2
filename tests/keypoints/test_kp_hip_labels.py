"""The hips follow a whole-leg label swap (`keypoints.trajectory.hip_labels`, issue 9).

A stance measured from the other leg's hip leans by the hips' image offset over the leg's
image length: 2–4° near the picture's edge for a yawed camera 4–6 m away (fuzz draw 1047).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import keypoints as kp
import keypoints.synthetic as ks
import keypoints.trajectory.extract as extract
from keypoints.stage import track_square_walker
from keypoints.synthetic.camera import CameraSpec
from keypoints.synthetic.cases import case
from keypoints.trajectory.ground import horizon_slope
from keypoints.trajectory.hip_labels import hips_swapped, swap_hips
from keypoints.trajectory.legs import LegPoints

_LEG_PARTS = ("Hip", "Knee", "Ankle", "Heel", "BigToe", "SmallToe")


def _legs(right_hip: np.ndarray, left_hip: np.ndarray, near: int = 0) -> dict[str, LegPoints]:
    """Two legs with the given hips (image-up px); shanks 100 px, the near one's 4 % longer.

    ``near``: +1 the right leg is the near one, −1 the left, 0 neither (equal shanks). The
    shanks jitter by 2 px a frame.
    """
    n = len(right_hip)
    rng = np.random.default_rng(7)

    def leg(hip: np.ndarray, longer: bool) -> LegPoints:
        knee = hip - [0.0, 100.0]
        shank = (104.0 if longer else 100.0) + rng.normal(0, 2.0, n)
        ankle = knee - np.column_stack([np.zeros(n), shank])
        return LegPoints(hip=hip, knee=knee, ankle=ankle, contacts=ankle[:, None],
                         contacts_raw=ankle[:, None], contact_names=("Ankle",),
                         confidence={"hip": np.ones(n), "ankle": np.ones(n)})

    return {"R": leg(right_hip, near > 0), "L": leg(left_hip, near < 0)}


def _walk(n: int = 200, noise_px: float = 2.0, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Right and left hips of a walk across a 2560 px picture: the offset linear in column.

    The offset is the perspective's: (u − u₀) · 2Z / D with 2Z / D = 0.02 and u₀ = 1075 px, and
    0.8 px up (the hips above the camera height), each hip jittered by ``noise_px``.
    """
    rng = np.random.default_rng(seed)
    u = np.linspace(1700.0, 400.0, n)
    centre = np.column_stack([u, np.full(n, -300.0)])
    half = 0.5 * np.column_stack([0.02 * (u - 1075.0), np.full(n, 0.8)])
    return (centre + half + rng.normal(0, noise_px, (n, 2)),
            centre - half + rng.normal(0, noise_px, (n, 2)))


def test_whole_leg_swap_found_and_lower_only_swap_left() -> None:
    right, left = _walk()
    whole = np.zeros(200, dtype=bool)
    whole[20:70] = True  # the tracker swapped the whole legs here: the hips too
    alone = np.zeros(200, dtype=bool)
    alone[:20] = True  # swapped before the first footfall relabels the lower legs (draw 1047)
    swapped = whole | alone
    r = np.where(swapped[:, None], left, right)
    lf = np.where(swapped[:, None], right, left)
    found = hips_swapped(_legs(r, lf))
    # the frames whose offset is within 3 noise SDs (near the crossing at u₀) may stay
    size = np.abs(0.02 * (np.linspace(1700.0, 400.0, 200) - 1075.0))
    clear = size > 6 * 2.0
    assert np.array_equal(found[clear], swapped[clear]) and not found[~swapped].any()
    # the right leg is the near one here (d's column grows with the column; its shank the
    # longer): the sign from the camera, not from a vote of the labels; facings fitted apart
    near = hips_swapped(_legs(r, lf, near=1))
    turned = hips_swapped(_legs(r, lf, near=1), np.arange(200) >= 160)
    assert np.array_equal(near[clear], swapped[clear])
    assert np.array_equal(turned[clear], swapped[clear])
    wrong = hips_swapped(_legs(r, lf, near=-1))
    assert np.array_equal(wrong[clear], ~swapped[clear])  # the camera's sign decides
    fixed = swap_hips(_legs(r, lf), found)
    assert np.allclose(fixed["R"].hip, right) and np.allclose(fixed["L"].hip, left)


def test_coincident_hips_are_left_alone() -> None:
    right, _ = _walk(noise_px=0.0)
    assert not hips_swapped(_legs(right, right.copy())).any()  # a mid-hip layout
    noisy_r, noisy_l = _walk(seed=3)
    same = np.column_stack([noisy_r[:, 0] - 0.5 * 0.02 * (noisy_r[:, 0] - 1075.0), noisy_r[:, 1]])
    jitter = np.random.default_rng(4).normal(0, 2.0, same.shape)
    assert not hips_swapped(_legs(same, same + jitter)).any()  # offset in the noise


def _whole_leg_swap(tracks: kp.KeypointTracks, frames: slice) -> kp.KeypointTracks:
    """Return the track with every leg keypoint's L/R label exchanged over ``frames``."""
    arrays = {k: getattr(tracks, k).copy() for k in ("xy_px", "xy_raw_px", "confidence",
                                                     "filled")}
    for part in _LEG_PARTS:
        i, j = tracks.names.index("L" + part), tracks.names.index("R" + part)
        for a in arrays.values():
            a[frames, i], a[frames, j] = a[frames, j].copy(), a[frames, i].copy()
    return replace(tracks, **arrays)


def _stance_biases_deg(traj: kp.StanceTrajectories, truth: ks.Truth) -> np.ndarray:
    """Per stance: the mean leg-angle error (°)."""
    return np.array([math.degrees(float(np.mean(s.leg_angle_rad - truth.leg_angle(s.leg, s.t_s))))
                     for s in traj.stances])


@pytest.fixture(scope="module")
def yawed(tmp_path_factory: pytest.TempPathFactory) -> tuple[kp.KeypointTracks, ks.Sequence,
                                                             kp.TrajectoryParams]:
    """A close yawed camera, the legs 8 cm off the line: the hips 10–20 px apart at the edges."""
    spec = replace(case("human_foot"), leg_depth_m=0.08, noise_px=1.5,
                   camera=CameraSpec(yaw_rad=np.radians(8.0), distance_m=4.0, px_per_m=360.0,
                                     image_size_px=(2560, 1440)))
    sequence = ks.generate(spec)
    folder = Path(tmp_path_factory.mktemp("hips"))
    ks.write_openpose(sequence, folder)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        tracks = track_square_walker(kp.read_openpose(folder, fps=spec.fps))
    return tracks, sequence, kp.TrajectoryParams(subject_leg_length_m=spec.leg_length_m)


def test_round_trip_whole_leg_swap(yawed: tuple[kp.KeypointTracks, ks.Sequence,
                                                kp.TrajectoryParams],
                                   monkeypatch: pytest.MonkeyPatch) -> None:
    """The first 40 % of the frames swapped whole: every stance's leg angle as without it.

    Tolerance 0.3° per stance against the same extraction without the swap: the swap only
    changes which samples the relabelling and the fusion see (hip jitter 1.5 px on a ~320 px
    leg over ~20 samples: 0.06° per stance mean). Without the hips following, the swapped
    stances lean by their hips' offset (> 1°), which is what the test checks it can see.
    """
    tracks, sequence, params = yawed
    truth = sequence.truth
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        clean = _stance_biases_deg(kp.extract_trajectories(tracks, params), truth)
        swapped = _whole_leg_swap(tracks, slice(0, int(0.4 * len(tracks.frame))))
        fixed = _stance_biases_deg(kp.extract_trajectories(swapped, params), truth)
        monkeypatch.setattr(extract, "hips_swapped",
                            lambda legs, reverse: np.zeros(len(reverse), dtype=bool))
        before = _stance_biases_deg(kp.extract_trajectories(swapped, params), truth)
    assert len(clean) == len(fixed) == len(before) >= 4
    assert np.abs(fixed - clean).max() <= 0.3
    assert np.abs(before - clean).max() > 1.0


def _image_up_line(cam: CameraSpec, height_m: float) -> tuple[float, float]:
    """(angle rad, offset px) of the image-up line of the walking plane's height ``height_m``."""
    pts = cam.project(np.array([[x, height_m, 0.0] for x in (-1.5, 1.5)])) * [1.0, -1.0]
    slope = (pts[1, 1] - pts[0, 1]) / (pts[1, 0] - pts[0, 0])
    return math.atan(slope), float(pts[0, 1] - slope * pts[0, 0])


def test_horizon_through_the_two_vanishing_points() -> None:
    """Exact on a pinhole camera: the horizon's angle is the roll's whatever the lines' heights."""
    cam = CameraSpec(yaw_rad=np.radians(8.0), roll_rad=np.radians(2.0), height_m=0.7,
                     distance_m=5.0, px_per_m=250.0)
    across = cam.project(np.array([[0.0, 0.7, -1e7]]))[0] * [1.0, -1.0]
    floor, hip = _image_up_line(cam, 0.0), _image_up_line(cam, 0.95)
    level = horizon_slope(floor[0], floor[1], hip[0], hip[1], across)
    truth = _image_up_line(cam, 0.7)[0]  # the line at the camera's height is the horizon
    assert level == pytest.approx(truth, abs=1e-6)
    assert abs(hip[0] - truth) > np.radians(0.3)  # the hip's path is not level with the camera
    # parallel floor and hip lines (no yaw): the horizon is parallel to them
    flat = replace(cam, yaw_rad=0.0)
    f, h = _image_up_line(flat, 0.0), _image_up_line(flat, 0.95)
    point = flat.project(np.array([[0.0, 0.7, -1e7]]))[0] * [1.0, -1.0]
    assert horizon_slope(f[0], f[1], h[0], h[1], point) == pytest.approx(f[0], abs=1e-9)


def test_round_trip_camera_below_the_hip(tmp_path: Path, monkeypatch: pytest.MonkeyPatch
                                         ) -> None:
    """A yawed camera at 0.6 m: the leg angle's shared bias gone (the hip path is no horizon).

    Taking the hip's path as level with the camera leaves a lean of (H − hip height) ·
    tan(yaw) / D ≈ (0.6 − 0.95) · 0.158 / 4, 0.8° (measured 0.96°), the same in every stance
    (no bootstrap over stances sees it). Placed by the hips' vanishing point, the mean over
    the stances is within 0.25° of the truth: the vanishing point's error (its row from the
    hips' offsets, ~1 px of d_y over ~150 frames at 1.5 px jitter: 5–10 px at ~600 px from
    the walker) over the walk's vanishing point distance (f / tan yaw ≈ 9000 px) is a few
    hundredths of a degree; the rest is the noise's (0.06° per stance) and the lens's.
    """
    spec = replace(case("human_foot"), leg_depth_m=0.08, noise_px=1.5,
                   camera=CameraSpec(yaw_rad=np.radians(9.0), distance_m=4.0, px_per_m=360.0,
                                     height_m=0.6, image_size_px=(2560, 1440)))
    sequence = ks.generate(spec)
    ks.write_openpose(sequence, tmp_path)
    params = kp.TrajectoryParams(subject_leg_length_m=spec.leg_length_m)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        tracks = track_square_walker(kp.read_openpose(tmp_path, fps=spec.fps))
        fixed = _stance_biases_deg(kp.extract_trajectories(tracks, params), sequence.truth)
        monkeypatch.setattr(extract, "depth_vanishing_px", lambda legs, frames: None)
        before = _stance_biases_deg(kp.extract_trajectories(tracks, params), sequence.truth)
    assert len(fixed) >= 4
    assert abs(float(np.mean(fixed))) <= 0.25
    assert abs(float(np.mean(before))) > 0.5  # 0.96° (its sign: the walk's and the yaw's)

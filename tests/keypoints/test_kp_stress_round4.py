"""Issue 9's fourth round: what the shared stress targets (test_kp_stress.py) do not check.

OpenPose's normalised coordinates (``--keypoint_scale 3`` / ``4``) read as the pixel clip;
repeated pictures (a 15 fps clip up-sampled to 30, a stuttering frame rate) left out; the far
leg's "ghost" on the near leg does not pull the stance foot's path; a camera panning to follow
the walker is refused in one line instead of fitted.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

import keypoints as kp
from keypoints.reading.normalised import common_ratio, leg_aspect_ratio
from keypoints.reading.repeats import repeated_files
from keypoints.synthetic import generate, write_openpose
from keypoints.synthetic.cases import case
from keypoints.trajectory.camera_motion import check_fixed_camera
from keypoints.trajectory.foot_state import one_foot
from keypoints.trajectory.reidentify import reidentify
from keypoints.trajectory.statements import warn_without_toes


def _read(folder: Path, name: str) -> kp.RawFrames:
    spec = case(name)
    write_openpose(generate(spec), folder)
    with pytest.warns(UserWarning):
        return kp.read_openpose(folder, fps=spec.fps)


def _stances(raw: kp.RawFrames) -> kp.StanceTrajectories:
    return kp.extract_trajectories(kp.track_walker(raw), kp.TrajectoryParams())


@pytest.fixture(scope="module")
def normalised(tmp_path_factory) -> dict[str, kp.RawFrames]:
    root = tmp_path_factory.mktemp("round4")
    out = {name: _read(root / name, name) for name in ("normalised_01", "normalised_pm1")}
    spec = case("human_foot")
    write_openpose(generate(spec), root / "pixels")
    out["pixels"] = kp.read_openpose(root / "pixels", fps=spec.fps)
    return out


@pytest.mark.parametrize("name", ["normalised_01", "normalised_pm1"])
def test_normalised_coordinates_are_put_back_on_pixels(normalised, name) -> None:
    """x / 1920, y / 1080 (or into [-1, 1]): the 16:9 ratio is found from the leg segments
    and on the nominal 1080 px picture (the video's) every keypoint is where the pixel clip
    has it, within 0.002 px (6 significant digits)."""
    raw, pixels = normalised[name], normalised["pixels"]
    assert "16:9" in raw.source_notes[0]
    assert np.array_equal(np.isnan(raw.points), np.isnan(pixels.points))
    assert np.nanmax(np.abs(raw.points - pixels.points)) < 2e-3


def test_normalised_coordinates_give_the_pixel_clips_stances(normalised) -> None:
    """The same events, heights within 0.05 mm."""
    traj, pixels = (_stances(normalised[k]) for k in ("normalised_01", "pixels"))
    assert [(e["leg"], e["heel_strike_frame"], e["toe_off_frame"])
            for e in traj.info.stance_events] == \
        [(e["leg"], e["heel_strike_frame"], e["toe_off_frame"])
         for e in pixels.info.stance_events]
    for a, b in zip(traj.stances, pixels.stances, strict=True):
        assert np.max(np.abs(a.y_m - b.y_m)) < 5e-5


def test_the_aspect_ratio_comes_from_the_leg_segments(normalised) -> None:
    """Squeezing x by 0.75 (a 4:3 picture's ratio against 1:1) is undone to the 4:3 ratio."""
    raw = normalised["pixels"]
    points = raw.points.copy()
    points[..., 0] /= 1920.0
    points[..., 1] /= 1080.0
    assert common_ratio(leg_aspect_ratio(points, raw.layout))[1] == "16:9"
    points[..., 0] *= 1920.0 / 1440.0
    assert common_ratio(leg_aspect_ratio(points, raw.layout))[1] == "4:3"


def test_repeated_pictures_are_left_out(tmp_path: Path) -> None:
    """15 fps up-sampled to 30: every odd frame repeats the even one before it; those 63 are
    left out and counted, the samples then 2 frames apart (a 15 fps clock on frame numbers)."""
    raw = _read(tmp_path, "fps_15_doubled")
    assert raw.repeated == tuple(range(1, 126, 2))
    tracks = kp.track_walker(raw)
    assert tracks.info.repeated_frames == 63 and tracks.info.frame_step == 2


def test_repeated_files_ignore_the_people_order() -> None:
    """The same people in another order repeat; one value changed, or no people, do not."""
    a = np.arange(12.0).reshape(2, 6)
    changed = a[::-1].copy()
    changed[0, 0] += 0.001
    flags = repeated_files([a, a[::-1].copy(), changed, np.zeros((0, 0)), np.zeros((0, 0))])
    assert flags.tolist() == [False, True, False, False, False]


def test_both_labels_on_one_foot() -> None:
    """Two labels within 5 cm (12.5 px at 250 px/m) on the median of their points are one
    foot; a swing foot passing 20 cm above is two."""
    planted = np.array([[100.0, 0.0], [160.0, 0.0], [150.0, 2.0]])
    same = planted + 2.0
    lifted = planted + [10.0, 50.0]
    contacts = np.stack([np.stack([planted, same]), np.stack([planted, lifted])])  # (2,2,P,2)
    ankles = contacts[:, :, 0] + [20.0, 20.0]
    assert one_foot(contacts, ankles, 12.5).tolist() == [True, False]


def test_a_ghost_does_not_pull_the_stance_path() -> None:
    """18 samples of a planted ankle rolling 10 px forward; in 8 of them both labels lie on
    the swing foot passing at 35 px per sample (the far leg's ghost). The path is fitted
    without them: they are dropped, the others keep the planted label."""
    m = 18
    t = np.arange(m, dtype=float)
    planted = np.column_stack([500 + 10 * (t / m) ** 2, np.full(m, 100.0)])
    swing = np.column_stack([300 + 35 * t, 130 + 5 * np.cos(t)])
    ankles = np.stack([planted, swing])  # labels: 0 planted, 1 swing
    ghost = slice(5, 13)
    ankles[0, ghost] = ankles[1, ghost] + 0.5
    side, dropped = reidentify(np.zeros(m, dtype=int), ankles, leg_px=245.0)
    assert dropped[ghost].all() and not dropped[:5].any() and not dropped[13:].any()
    assert (side[~dropped] == 0).all()


def test_a_panning_camera_is_refused(tmp_path: Path) -> None:
    """Following 40 % of the way: the planted feet slide back at ~0.4 × the walk, said in one
    line; following all the way: the walker does not travel in the picture, and the message
    names the panning camera."""
    for name, error, text in (("panning_lag", kp.CameraMotionError, "the camera moves"),
                              ("panning", kp.NoWalkerError, "panning")):
        spec = case(name)
        write_openpose(generate(spec), tmp_path / name)
        raw = kp.read_openpose(tmp_path / name, fps=spec.fps)
        with pytest.raises(error, match=text):
            _stances(raw)


def test_fixed_camera_drift_rule() -> None:
    """A fixed camera's planted keypoints move forward only: +0.03 m/s passes; 0.2 m/s back at
    a 1.15 m/s walk (17 %) is a moving camera."""
    check_fixed_camera(0.03, 1.15)
    check_fixed_camera(float("nan"), 1.15)
    with pytest.raises(kp.CameraMotionError, match="17%"):
        check_fixed_camera(-0.2, 1.15)


def test_without_toe_points_the_ankle_toe_off_is_said() -> None:
    """COCO-18 (or converters' zeros for the feet): toe-off comes from the ankle's rolling path
    (`toe_rocker`) and the foot's front from the ankle alone: said in a warning, with or
    without a heel point; with toes nothing is said."""
    with pytest.warns(UserWarning, match="no toe keypoints.*ankle leaves its rolling path"):
        warn_without_toes(("Ankle",), "COCO_18")
    with pytest.warns(UserWarning, match="BODY_25: no toe keypoints.*front is inferred"):
        warn_without_toes(("Heel",), "BODY_25")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warn_without_toes(("Heel", "BigToe", "SmallToe"), "BODY_25")

"""Reading OpenPose folders: naming, keys, layouts, missing points, frame rate, bad input."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pytest

import keypoints as kp
from keypoints.synthetic import SequenceSpec, generate, write_openpose


def _frame(path: Path, people: list[list[float]], key: str = "pose_keypoints_2d") -> None:
    path.write_text(json.dumps({"version": 1.3, "people": [{key: p} for p in people]}))


def _person(count: int = 25, value: float = 100.0) -> list[float]:
    """A flat OpenPose array (not a plausible body: pass the layout where it matters)."""
    return [v for i in range(count) for v in (value + i, 2 * value + i, 0.9)]


def _short(folder: Path, **spec: object) -> Path:
    write_openpose(generate(SequenceSpec(duration_s=1.0, **spec)), folder)  # type: ignore[arg-type]
    return folder


def test_reads_files_in_frame_order_with_gaps_kept(tmp_path: Path) -> None:
    for index in (4, 0, 2, 10):  # frame_step 2, a missing frame 6–8
        _frame(tmp_path / f"clip_{index:012d}_keypoints.json", [_person()])
    (tmp_path / "notes.txt").write_text("ignored")
    raw = kp.read_openpose(tmp_path, fps=25.0, layout="BODY_25")
    assert raw.frame.tolist() == [0, 2, 4, 10]
    assert raw.frame_step == 2
    assert raw.points.shape == (4, 25, 3) and raw.layout.name == "BODY_25"
    assert raw.fps == 25.0 and raw.fps_source == "argument"


def test_the_frame_step_comes_from_the_frames_with_a_person(tmp_path: Path) -> None:
    """Files 0–5 without a person, then one in every second file (a 15 fps clip up-sampled to
    30 whose repeats were left out): the samples are 2 frames apart, not 1."""
    for index in range(6):
        _frame(tmp_path / f"clip_{index:012d}_keypoints.json", [])
    for index in (6, 8, 10, 12):
        _frame(tmp_path / f"clip_{index:012d}_keypoints.json", [_person(value=100.0 + index)])
    raw = kp.read_openpose(tmp_path, fps=30.0, layout="BODY_25")
    assert raw.frame.tolist() == [0, 1, 2, 3, 4, 5, 6, 8, 10, 12]
    assert raw.frame_step == 2


@pytest.mark.parametrize("key", ["pose_keypoints_2d", "pose_keypoints", "body_parts"])
def test_all_keypoint_keys(tmp_path: Path, key: str) -> None:
    _frame(tmp_path / f"v_{0:012d}_keypoints.json", [_person()], key=key)
    raw = kp.read_openpose(tmp_path, fps=30.0)
    assert raw.points[0, 3].tolist() == [103.0, 203.0, pytest.approx(0.9)]


def test_missing_and_low_confidence_become_nan_once(tmp_path: Path) -> None:
    person = _person()
    person[0:3] = [0.0, 0.0, 0.0]
    person[5] = 0.05  # keypoint 1 below the 0.1 default
    _frame(tmp_path / f"v_{0:012d}_keypoints.json", [person])
    raw = kp.read_openpose(tmp_path, fps=30.0)
    assert np.isnan(raw.points[0, 0]).all() and np.isnan(raw.points[0, 1]).all()
    assert np.isfinite(raw.points[0, 2]).all()
    kept = kp.read_openpose(tmp_path, fps=30.0, min_confidence=0.01)
    assert np.isfinite(kept.points[0, 1]).all()


def test_progress_callback(tmp_path: Path) -> None:
    folder = _short(tmp_path / "f")
    calls: list[tuple[int, int]] = []
    kp.read_openpose(folder, fps=30.0, progress=lambda done, total: calls.append((done, total)))
    assert calls[-1] == (30, 30) and all(t == 30 for _, t in calls)


@pytest.mark.parametrize("layout", ["BODY_25", "COCO_18", "BODY_25B", "HALPE_26", "COCO_17"])
def test_layout_detected_by_name(tmp_path: Path, layout: str) -> None:
    folder = _short(tmp_path / "f", layout=layout)
    raw = kp.read_openpose(folder, fps=30.0)
    assert raw.layout.name == layout
    hips = raw.points[:, raw.layout.index("LHip"), 1]
    ankles = raw.points[:, raw.layout.index("LAnkle"), 1]
    assert np.nanmedian(ankles - hips) > 200  # looked up by name: ankles below hips


def test_forced_layout_and_its_mismatch(tmp_path: Path) -> None:
    folder = _short(tmp_path / "f", layout="BODY_25B")
    assert kp.read_openpose(folder, fps=30.0, layout="body_25b").layout.name == "BODY_25B"
    with pytest.raises(kp.KeypointCountError, match="layout COCO_18 has 18"):
        kp.read_openpose(folder, fps=30.0, layout="COCO-18")
    with pytest.raises(kp.LayoutError, match="unknown layout"):
        kp.read_openpose(folder, fps=30.0, layout="MPII")


def test_default_fps_warns(tmp_path: Path) -> None:
    _frame(tmp_path / f"v_{0:012d}_keypoints.json", [_person()])
    with pytest.warns(UserWarning, match="assuming 30 fps"):
        raw = kp.read_openpose(tmp_path)
    assert raw.fps == 30.0 and raw.fps_source == "default"


def test_fps_from_video(tmp_path: Path) -> None:
    import cv2

    video = tmp_path / "clip.avi"
    writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"MJPG"), 25.0, (64, 48))
    for _ in range(5):
        writer.write(np.zeros((48, 64, 3), dtype=np.uint8))
    writer.release()
    folder = tmp_path / "f"
    folder.mkdir()
    _frame(folder / f"v_{0:012d}_keypoints.json", [_person()])
    raw = kp.read_openpose(folder, video=video)
    assert raw.fps == pytest.approx(25.0) and raw.fps_source == "video:clip.avi"
    with pytest.raises(kp.FrameRateError, match="video file not found"):
        kp.read_openpose(folder, video=tmp_path / "none.mp4")
    (tmp_path / "bad.mp4").write_text("not a video")
    with pytest.raises(kp.FrameRateError, match="bad.mp4"):
        kp.read_openpose(folder, video=tmp_path / "bad.mp4")
    with pytest.raises(kp.FrameRateError, match="positive"):
        kp.read_openpose(folder, fps=-1.0)


def test_missing_empty_and_unnamed_folders(tmp_path: Path) -> None:
    with pytest.raises(kp.InputFolderError, match="not found"):
        kp.read_openpose(tmp_path / "nope", fps=30.0)
    with pytest.raises(kp.InputFolderError, match="is empty"):
        kp.read_openpose(tmp_path, fps=30.0)
    (tmp_path / "frame1.json").write_text("{}")
    with pytest.raises(kp.InputFolderError, match="_keypoints.json"):
        kp.read_openpose(tmp_path, fps=30.0)


def test_two_videos_in_one_folder(tmp_path: Path) -> None:
    _frame(tmp_path / f"a_{0:012d}_keypoints.json", [_person()])
    _frame(tmp_path / f"b_{0:012d}_keypoints.json", [_person()])
    with pytest.raises(kp.InputFolderError, match="several videos"):
        kp.read_openpose(tmp_path, fps=30.0)


def test_truncated_frame_skipped_with_warning_or_fatal(tmp_path: Path) -> None:
    folder = _short(tmp_path / "f")
    bad = folder / f"synthetic_{7:012d}_keypoints.json"
    bad.write_text(bad.read_text()[:50])
    with pytest.warns(UserWarning, match=bad.name):
        raw = kp.read_openpose(folder, fps=30.0)
    assert raw.skipped == (bad.name,) and 7 not in raw.frame.tolist()
    tracks = kp.track_walker(raw)
    assert tracks.info.frames_read == 29 and tracks.info.frames_skipped == 1
    with pytest.raises(kp.FrameFileError, match=bad.name):
        kp.read_openpose(folder, fps=30.0, strict=True)
    bad.write_text('{"no_people": 1}')
    with pytest.raises(kp.FrameFileError, match="not an OpenPose frame"):
        kp.read_openpose(folder, fps=30.0, strict=True)


def test_a_frame_of_another_keypoint_count_is_skipped_and_named(tmp_path: Path) -> None:
    for i in (0, 2):
        _frame(tmp_path / f"v_{i:012d}_keypoints.json", [_person()])
    _frame(tmp_path / f"v_{1:012d}_keypoints.json", [_person(24)])
    name = f"v_{1:012d}_keypoints.json"
    with pytest.warns(UserWarning, match=f"skipped .*{name}: 72 values per person, expected 75"):
        raw = kp.read_openpose(tmp_path, fps=30.0, layout="BODY_25")
    assert raw.skipped == (name,) and raw.frame.tolist() == [0, 2]
    with pytest.raises(kp.KeypointCountError, match=name):
        kp.read_openpose(tmp_path, fps=30.0, strict=True)
    other = tmp_path / "other"
    other.mkdir()
    _frame(other / f"v_{0:012d}_keypoints.json", [_person(20)])
    with pytest.raises(kp.KeypointCountError, match="20 keypoints"):
        kp.read_openpose(other, fps=30.0)


def test_people_of_one_frame_with_different_lengths_skip_that_frame(tmp_path: Path) -> None:
    for i in (0, 2):
        _frame(tmp_path / f"v_{i:012d}_keypoints.json", [_person(18)])
    bad = f"v_{1:012d}_keypoints.json"
    _frame(tmp_path / bad, [_person(15), _person(18)])
    with pytest.warns(UserWarning, match=rf"{bad}: .*different lengths \(45, 54 values\)"):
        raw = kp.read_openpose(tmp_path, fps=30.0)
    assert raw.skipped == (bad,) and raw.layout.name == "COCO_18"
    with pytest.raises(kp.FrameFileError, match=r"different lengths \(45, 54 values\)"):
        kp.read_openpose(tmp_path, fps=30.0, strict=True)
    _frame(tmp_path / bad, [[1.0, 2.0, 0.9, 4.0]])
    with pytest.warns(UserWarning, match="4 values, not a multiple of 3"):
        assert kp.read_openpose(tmp_path, fps=30.0).skipped == (bad,)


def test_a_file_is_not_a_folder(tmp_path: Path) -> None:
    path = tmp_path / "frames.json"
    path.write_text("{}")
    with pytest.raises(kp.InputFolderError, match="is a file, not a folder"):
        kp.read_openpose(path, fps=30.0)


def test_no_person_in_any_frame(tmp_path: Path) -> None:
    for i in range(3):
        _frame(tmp_path / f"v_{i:012d}_keypoints.json", [])
    with pytest.raises(kp.NoPersonError, match="no person in any of 3 frames"):
        kp.read_openpose(tmp_path, fps=30.0)


def test_params_reject_bad_values_and_unknown_keys() -> None:
    assert kp.ReadParams.from_dict({"fps": 50.0}).fps == 50.0
    with pytest.raises(kp.ParameterError, match="unknown key"):
        kp.FilterParams.from_dict({"cutof_hz": 5.0})
    with pytest.raises(kp.ParameterError, match="CleanParams: unknown key.* cutoff_hz"):
        kp.CleanParams.from_dict({"cutoff_hz": 5.0})  # the low-pass is FilterParams'
    assert kp.FilterParams.from_dict({"cutoff_hz": 5.0}).cutoff_hz == 5.0
    with pytest.raises(kp.ParameterError, match=r"FilterParams.cutoff_hz must be > 0"):
        kp.FilterParams(cutoff_hz=0.0)
    with pytest.raises(kp.ParameterError, match="FilterParams.filter"):
        kp.FilterParams(filter="median")
    with pytest.raises(kp.ParameterError, match="CleanParams.max_gap_s"):
        kp.CleanParams(max_gap_s=0.0)
    with pytest.raises(kp.ParameterError, match="min_confidence"):
        kp.ReadParams(min_confidence=1.5)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert kp.TrajectoryParams(px_per_m=100.0).px_per_m == 100.0


def test_non_numeric_or_null_keypoints_are_a_bad_frame(tmp_path: Path) -> None:
    _frame(tmp_path / f"v_{0:012d}_keypoints.json", [_person()])
    _frame(tmp_path / f"v_{1:012d}_keypoints.json", [["a"] * 75])  # type: ignore[list-item]
    _frame(tmp_path / f"v_{2:012d}_keypoints.json", [None])  # type: ignore[list-item]
    with pytest.warns(UserWarning, match="not an OpenPose frame"):
        raw = kp.read_openpose(tmp_path, fps=30.0, layout="BODY_25")
    assert raw.skipped == (f"v_{1:012d}_keypoints.json", f"v_{2:012d}_keypoints.json")

"""Bad OpenPose input through the CLI: one line, exit code 2, cached results kept."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np

from keypoints.synthetic import example_spec, generate, write_openpose
from pipeline.cli import app


def frame_files(folder: Path) -> list[Path]:
    return sorted(folder.glob("*_keypoints.json"))


def run(runner, tmp_path: Path, *args: str):
    return runner.invoke(app, ["--data-dir", str(tmp_path / "data"), *args])


def assert_one_line_error(result, *fragments: str) -> None:
    assert result.exit_code == 2, result.output
    lines = result.stderr.strip().splitlines()
    assert lines[-1].startswith("error: "), result.stderr
    assert sum(line.startswith("error: ") for line in lines) == 1
    assert "Traceback" not in result.output
    for fragment in fragments:
        assert fragment in lines[-1], lines[-1]


def test_corrupt_frame_is_skipped_with_a_warning(runner, tmp_path, example_copy):
    broken = frame_files(example_copy)[40]
    broken.write_text('{"version":1.3,"people":[{"pose_keypoints_2d":[1,2')
    result = run(runner, tmp_path, str(example_copy), "--until", "trajectory")
    assert result.exit_code == 0, result.output
    warnings = [line for line in result.stderr.splitlines() if line.startswith("warning: ")]
    assert any(broken.name in line for line in warnings), result.stderr
    info = json.loads((tmp_path / "data" / "walk" / "keypoints" / "tracks.json").read_text())
    assert info["skipped_files"] == [broken.name]
    assert "1 skipped" in result.stdout


def test_corrupt_frame_is_fatal_with_strict_and_keeps_the_cache(runner, tmp_path, example_copy):
    first = run(runner, tmp_path, str(example_copy), "--until", "trajectory")
    assert first.exit_code == 0, first.output
    manifest = tmp_path / "data" / "walk" / "keypoints" / "manifest.json"
    before = manifest.read_text()
    broken = frame_files(example_copy)[40]
    broken.write_text("not json at all")
    result = run(runner, tmp_path, str(example_copy), "--strict", "--until", "trajectory")
    assert_one_line_error(result, broken.name)
    assert manifest.read_text() == before
    assert (tmp_path / "data" / "walk" / "trajectory" / "stances.csv").is_file()


def test_folder_without_openpose_files(runner, tmp_path):
    folder = tmp_path / "notes"
    folder.mkdir()
    (folder / "readme.txt").write_text("no frames here")
    assert_one_line_error(run(runner, tmp_path, str(folder)), "notes")


def test_no_person_in_any_frame(runner, tmp_path, example_copy):
    for path in frame_files(example_copy):
        path.write_text('{"version":1.3,"people":[]}')
    assert_one_line_error(run(runner, tmp_path, str(example_copy)), "no person")


def test_no_walker(runner, tmp_path, example_copy):
    files = frame_files(example_copy)
    still = files[0].read_text()
    for path in files:
        path.write_text(still)
    assert_one_line_error(run(runner, tmp_path, str(example_copy)), "no walker")


def test_no_complete_stance(runner, tmp_path, example_copy):
    files = frame_files(example_copy)  # stances: R 0.22-0.82 s, L 0.82-1.42 s, ... at 30 fps
    for path in files[:8] + files[41:]:  # keep 0.27-1.33 s: walking, but no stance complete
        path.unlink()
    assert_one_line_error(run(runner, tmp_path, str(example_copy)), "no complete stance")


def test_trajectory_no_rigid_foot_can_produce(runner, tmp_path):
    """The feet slide backwards during every stance: no foot rolling forward does that.

    The whole foot slides (ankle, heel, toes): an ankle keypoint sliding alone is outvoted by
    the rigid foot's other keypoints (the stance fusion), which is what it is for. Planted feet
    sliding back faster than a tenth of the walker's speed are what a camera panning after the
    walker shows too, so the trajectory stage refuses them (`keypoints.trajectory.camera_motion`)
    with one line, and the keypoints stage's result is kept as it was.
    """
    spec = replace(example_spec(0), bystander=False, swap_rate=0.0, frame_dropout=0.0)
    sequence = generate(spec)
    truth = sequence.truth
    feet = {"R": [11, 22, 23, 24], "L": [14, 19, 20, 21]}  # BODY_25 ankle, toes, heel
    t_s = sequence.frame / sequence.fps
    for leg, start_s, end_s in truth.stances:
        inside = np.flatnonzero((t_s >= start_s) & (t_s <= end_s))
        for k in inside:  # 0.4 m/s backwards, against the ~0.1 m/s of rolling
            people = sequence.people[k]
            for j in feet[leg]:
                moved = people[:, j, 2] > 0
                people[moved, j, 0] -= 0.4 * (t_s[k] - start_s) * truth.px_per_m
    folder = write_openpose(sequence, tmp_path / "moonwalk")
    first = run(runner, tmp_path, str(folder), "--until", "keypoints")
    assert first.exit_code == 0, first.output
    kept = (tmp_path / "data" / "moonwalk" / "keypoints" / "manifest.json").read_text()
    result = run(runner, tmp_path, str(folder))
    assert_one_line_error(result, "backward")
    assert (tmp_path / "data" / "moonwalk" / "keypoints" / "manifest.json").read_text() == kept
    assert not (tmp_path / "data" / "moonwalk" / "trajectory").exists()
    assert not (tmp_path / "data" / "moonwalk" / "foot").exists()


def write_video(path: Path, frames: int) -> Path:
    import cv2

    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), 30.0, (64, 48))
    for _ in range(frames):
        writer.write(np.full((48, 64, 3), 90, np.uint8))
    writer.release()
    return path


def test_video_shorter_than_the_keypoints_fails_before_any_stage(runner, tmp_path, example_copy):
    video = write_video(tmp_path / "short.avi", 40)  # the example's frames are 0..107
    result = run(runner, tmp_path, str(example_copy), "--video", str(video))
    assert_one_line_error(
        result, f"--video {video}: 40 frames, but the keypoint files go up to frame 107 (108"
    )
    assert not (tmp_path / "data").exists()


def test_video_as_long_as_the_keypoints_is_accepted(runner, tmp_path, example_copy):
    video = write_video(tmp_path / "walk.avi", 108)
    result = run(runner, tmp_path, str(example_copy), "--video", str(video), "--until", "keypoints")
    assert result.exit_code == 0, result.output
    info = json.loads((tmp_path / "data" / "walk" / "keypoints" / "tracks.json").read_text())
    assert info["fps_source"] == "video:walk.avi"


def test_video_without_keypoint_dir_or_with_foot_is_a_usage_error(runner, tmp_path):
    video = write_video(tmp_path / "walk.avi", 10)
    assert_one_line_error(
        run(runner, tmp_path, "--video", str(video)),
        f"--video {video}: give the KEYPOINT_DIR",
        "bundled example",
    )
    foot = tmp_path / "foot.csv"
    foot.write_text("x_m,y_m\n0,0\n")
    assert_one_line_error(
        run(runner, tmp_path, "--foot", str(foot), "--video", str(video)),
        f"--video {video}: not used with --foot",
    )
    assert not (tmp_path / "data").exists()


def test_a_file_given_as_keypoint_dir(runner, tmp_path, example_copy):
    frame = frame_files(example_copy)[0]
    assert_one_line_error(run(runner, tmp_path, str(frame)), f"{frame}: is a file, not a folder")


def test_people_of_one_frame_with_different_lengths(runner, tmp_path, example_copy):
    """Issue 9 item 7: that frame is skipped and named (fatal only with --strict)."""
    path = frame_files(example_copy)[40]
    data = json.loads(path.read_text())
    data["people"][0]["pose_keypoints_2d"] = data["people"][0]["pose_keypoints_2d"][:54]
    path.write_text(json.dumps(data))
    assert len(data["people"]) == 2  # the walker and the bystander
    result = run(runner, tmp_path, str(example_copy), "--until", "keypoints")
    assert result.exit_code == 0, result.output
    warned = [line for line in result.stderr.splitlines() if line.startswith("warning: ")]
    assert any(path.name in line and "different lengths (54, 75 values)" in line
               for line in warned), result.stderr
    info = json.loads((tmp_path / "data" / "walk" / "keypoints" / "tracks.json").read_text())
    assert info["skipped_files"] == [path.name]
    assert_one_line_error(
        run(runner, tmp_path, str(example_copy), "--strict", "--until", "keypoints"),
        path.name, "different lengths (54, 75 values)",
    )


def test_a_folder_given_as_video_or_foot_is_named(runner, tmp_path, example_copy):
    folder = tmp_path / "clip.avi"
    folder.mkdir()
    for args in (["--video", str(folder), str(example_copy)], ["--foot", str(folder)]):
        assert_one_line_error(run(runner, tmp_path, *args), str(folder), "is a folder, not a file")

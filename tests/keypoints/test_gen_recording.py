"""The generator's third round of recording conditions (issue 9): what the pose estimator, the
video and the scene may be — absent foot points, a coarse pixel grid, barrel distortion, other
people walking, absent frame files and unpadded file names."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from keypoints.reading.layouts import get_layout
from keypoints.reading.reader import list_frame_files, read_openpose
from keypoints.synthetic import CameraSpec, case, generate, write_openpose

NAMES = get_layout("BODY_25").names


def test_absent_points_are_written_missing_on_every_person() -> None:
    seq = generate(replace(case("mediapipe_no_small_toe"), bystander=True, duration_s=1.0))
    cols = [NAMES.index("LSmallToe"), NAMES.index("RSmallToe")]
    for people in seq.people:
        assert (people[:, cols] == 0).all()
        assert (people[:, NAMES.index("LHeel"), 2] > 0).any()


def test_quantised_coordinates_sit_on_the_grid() -> None:
    seq = generate(replace(case("low_res"), quantise_px=2.0, duration_s=1.0))
    xy = np.concatenate([p[p[..., 2] > 0][:, :2] for p in seq.people])
    assert np.array_equal(xy, 2.0 * np.round(xy / 2.0))


def test_barrel_distortion_bows_the_ground_line() -> None:
    """A line on the ground across the picture: straight through a pinhole, bowed by k1 < 0.

    k1 = −0.2 on normalised coordinates; at the picture's edge (x/z ≈ 0.96, y/z = 0.26)
    the radial factor is 1 + k1 r² ≈ 0.80 against ≈ 0.99 at the centre: the ends rise by
    ~20 % of their 260 px below the centre, ≈ 45 px, the centre by ~3 px."""
    ground = np.column_stack([np.linspace(-3.0, 3.0, 61), np.zeros(61), np.zeros(61)])
    straight = CameraSpec(distance_m=3.5, px_per_m=1000 / 3.5)
    bent = replace(straight, k1=-0.2)
    y0, y1 = straight.project(ground)[:, 1], bent.project(ground)[:, 1]
    assert np.ptp(y0) < 1e-6
    sag = y1[30] - 0.5 * (y1[0] + y1[-1])
    assert 30.0 < sag < 60.0
    far = np.array([[30.0, 0.0, 0.0]])  # past the fold: not folded back into the picture
    assert np.isnan(bent.project(far)).all()


def test_passer_hides_the_walker_legs_for_ten_to_twenty_frames() -> None:
    seq = generate(case("crossing"))
    runs = []
    for part in ("LAnkle", "RAnkle"):
        j = NAMES.index(part)
        hidden = [f for f, people in enumerate(seq.people)
                  if not any(q[j, 2] > 0 and np.hypot(*(q[j, :2] - seq.walker_px[f, j])) < 15
                             for q in people)]
        assert np.ptp(hidden) == len(hidden) - 1  # one run (no dropouts in this case)
        runs.append(len(hidden))
    assert 10 <= max(runs) <= 20


def test_absent_files_and_unpadded_names_round_trip(tmp_path: Path) -> None:
    seq = generate(replace(case("frames_missing"), name_digits=0))
    write_openpose(seq, tmp_path)
    files, index = list_frame_files(tmp_path)
    assert files[0].name == "synthetic_0_keypoints.json"
    assert np.array_equal(index, seq.frame) and 60 not in index and 68 in index
    raw = read_openpose(tmp_path, fps=seq.fps)
    assert np.array_equal(raw.frame, seq.frame) and raw.frame_step == 1


def test_a_limp_makes_the_right_stance_twenty_percent_longer() -> None:
    """λ = 0.26 slows the right stance's gait time; the left stance's double supports lie in
    the right's too: (T + D)(1 + λ) / ((T − D) + 2D(1 + λ)) = 0.61 · 1.26 / 0.641 = 1.20."""
    seq = generate(case("limp"))
    length = {leg: [t1 - t0 for lg, t0, t1 in seq.truth.stances if lg == leg] for leg in "LR"}
    ratio = np.mean(length["R"]) / np.mean(length["L"])
    assert abs(ratio - 1.2) < 0.005  # 1 ms integration grid over 0.64 s stances
    assert np.ptp(length["R"]) < 0.003 and np.ptp(length["L"]) < 0.003

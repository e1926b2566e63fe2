"""Benchmark of the keypoints stages (pytest-benchmark): frames/s and memory at 300 and 30,000.

Issue 9: the keypoints + trajectory + foot stages together (read, track, smooth, stances, the
joint foot fit with its stance bootstrap) on 300 and 3,000 frames of a walker with the
human-like foot (``test_bench_keypoints_trajectory_foot``).
Measured on the shared 2-core machine: 1.2–1.6 s at 300 frames (unchanged); at 3,000 frames
106 s before the rolling fit's block-sparse long-clip path, 12 s after (the dense SVD trust-region
step, cubic in the leg's stance count, was 70 s of it). Those were of a chain without the pixel
aspect's check and on the low-passed track; the chain now runs the stages' own calls. Its CPU
seconds per stage through the pipeline (keypoints / trajectory / foot, load 5–8 on the 2 cores,
±30 %), before → after the exact speed-ups (docs/ARCHITECTURE.md, "Exact speed-ups"): 300 frames
1.1–1.4 / 2.1–2.3 / 9.7 → 0.8 / 2.0 / 8.8; 3,000 frames (one BLAS thread) 6.3–7.3 / 25.6–26.5
→ 6.1–8.8 / 16.1–22.1, foot 69 → 62 (threaded; the foot stage unchanged).

Run with ``pytest tests/benchmarks/bench_keypoints.py`` (a path given explicitly is collected
although the default options ignore tests/benchmarks). The numbers go to ``extra_info``:
``frames_per_s`` and ``peak_mb`` (tracemalloc peak of one untimed run). The synthetic walker is
filmed from very far with a long lens (still 300 px/m) so that a 1000 s walk stays a side view.
Nothing here asserts a time.
"""

from __future__ import annotations

import math
import tracemalloc
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

import keypoints as kp
from footdesign import fit_foot_stances
from footdesign.plausibility_noise import stance_keypoint_noise_m
from keypoints.stage import track_square_walker
from keypoints.synthetic import CameraSpec, SequenceSpec, generate, write_openpose
from keypoints.synthetic.foot import human_foot

SIZES = (300, 30_000)
FPS = 30.0


@pytest.fixture(scope="module")
def folders(tmp_path_factory: pytest.TempPathFactory) -> dict[int, Path]:
    out = {}
    for n in SIZES:
        folder = tmp_path_factory.mktemp(f"frames_{n}")
        spec = SequenceSpec(duration_s=n / FPS, fps=FPS, seed=0,
                            camera=CameraSpec(distance_m=1.0e5))
        write_openpose(generate(spec), folder)
        out[n] = folder
    return out


def _peak_mb(func: Callable[[], Any]) -> float:
    tracemalloc.start()
    try:
        func()
        return tracemalloc.get_traced_memory()[1] / 1e6
    finally:
        tracemalloc.stop()


def _record(benchmark: Any, frames: int, func: Callable[[], Any]) -> Any:
    rounds = 5 if frames <= 1000 else 1
    result = benchmark.pedantic(func, rounds=rounds, iterations=1, warmup_rounds=1)
    benchmark.extra_info["frames"] = frames
    if benchmark.stats is not None:  # None with --benchmark-disable
        benchmark.extra_info["frames_per_s"] = round(frames / benchmark.stats.stats.mean)
    benchmark.extra_info["peak_mb"] = round(_peak_mb(func), 1)
    return result


@pytest.mark.parametrize("frames", SIZES)
def test_bench_stage_keypoints(benchmark: Any, folders: dict[int, Path], frames: int) -> None:
    """Stage ``keypoints``: read the JSON folder, track, pick the walker, swaps, clean."""
    tracks = _record(benchmark, frames,
                     lambda: kp.load_tracks(folders[frames], kp.ReadParams(fps=FPS)))
    assert len(tracks.frame) > 0.9 * frames


@pytest.mark.parametrize("frames", SIZES)
def test_bench_read_only(benchmark: Any, folders: dict[int, Path], frames: int) -> None:
    """The JSON parsing part of stage ``keypoints`` alone."""
    raw = _record(benchmark, frames, lambda: kp.read_openpose(folders[frames], fps=FPS))
    assert len(raw.frame) == frames


@pytest.mark.parametrize("frames", SIZES)
def test_bench_stage_trajectory(benchmark: Any, folders: dict[int, Path], frames: int) -> None:
    """Stage ``trajectory``: ground, scale, stances, mean."""
    tracks = kp.load_tracks(folders[frames], kp.ReadParams(fps=FPS))
    traj = _record(benchmark, frames, lambda: kp.extract_trajectories(tracks))
    assert traj.info.stance_count >= frames / FPS / 0.6 - 3


@pytest.mark.parametrize("frames", SIZES)
def test_bench_save_tracks(benchmark: Any, folders: dict[int, Path], frames: int,
                           tmp_path: Path) -> None:
    """Writing ``tracks.csv`` (frames × 25 rows) and ``tracks.json``."""
    tracks = kp.load_tracks(folders[frames], kp.ReadParams(fps=FPS))
    _record(benchmark, frames, lambda: tracks.save(tmp_path))
    assert (tmp_path / "tracks.csv").stat().st_size > 0


CHAIN_SIZES = (300, 3000)


@pytest.fixture(scope="module")
def human_folders(tmp_path_factory: pytest.TempPathFactory) -> dict[int, Path]:
    out = {}
    for n in CHAIN_SIZES:
        folder = tmp_path_factory.mktemp(f"human_{n}")
        spec = SequenceSpec(duration_s=n / FPS, fps=FPS, seed=0, foot=human_foot(),
                            camera=CameraSpec(distance_m=1.0e5))
        write_openpose(generate(spec), folder)
        out[n] = folder
    return out


def _chain(folder: Path) -> Any:
    """Stages keypoints, trajectory and foot as the pipeline runs them (no disk cache).

    `pipeline.stages`: the keypoints stage tracks with the pixel aspect's check
    (`track_square_walker`), the trajectory stage fuses the stances from the track that is not
    low-passed, the foot stage gets the stances' keypoint noise.
    """
    tracks = track_square_walker(kp.read_input(folder, kp.ReadParams(fps=FPS)))
    traj = kp.extract_trajectories(tracks)
    noise = stance_keypoint_noise_m([float(e.get("noise_sd_m", math.nan))
                                     for e in traj.info.stance_events])
    return fit_foot_stances(traj.stances, keypoint_noise_m=noise)


@pytest.mark.parametrize("frames", CHAIN_SIZES)
def test_bench_keypoints_trajectory_foot(benchmark: Any, human_folders: dict[int, Path],
                                         frames: int) -> None:
    """Stages ``keypoints`` + ``trajectory`` + ``foot`` (with the bootstrap) together."""
    fit = _record(benchmark, frames, lambda: _chain(human_folders[frames]))
    assert fit.report.stance_count >= frames / FPS / 0.6 - 3

"""Issue 9's fifth round: detector errors that persist over frames, files out of time order.

A detector's error persists over frames (AR(1), 0.1 s): the third differences see 0.3–0.45 of
its SD, so the rolling foot was rejected as misfitting and the heights fell back to the free
fit's keypoint line (17–29 mm off); each frame's own rigid pose sees it all. Files renamed by
a user (unpadded names sorted as text) are refused in one line instead of fitted. Points held
at their last value (OpenPose's tracking) are removed and bridged: a held toe on the floor
kept toe-offs 3 frames late. Toe walking starts every stance on the toes: no heel contact
is invented.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest

import keypoints as kp
from keypoints.synthetic import Sequence, generate, write_openpose
from keypoints.synthetic.cases import case
from keypoints.synthetic.compare import event_errors, height_rms_m
from keypoints.synthetic.habits import ar1, lexicographic_names
from keypoints.tracking.held import gaps_holding, held_points
from keypoints.trajectory.rigid_pose import frame_residuals, rotate
from keypoints.trajectory.rigid_spline import pooled_difference_noise_sd

SHAPE_M = np.array([[0.0, 0.0], [-0.06, -0.06], [0.17, -0.07], [0.14, -0.07]])


def _rolling_foot_points(rng: np.random.Generator, n: int, sd_m: float, corr_frames: float
                         ) -> np.ndarray:
    """A rigid 4-point foot turning through 40° and moving 0.3 m, AR(1) noise (n, 4, 2)."""
    gamma = np.linspace(-0.35, 0.35, n)
    ankle = np.column_stack([np.linspace(0.0, 0.3, n), 0.08 + 0.01 * np.sin(3 * gamma)])
    clean = ankle[:, None] + rotate(SHAPE_M, gamma)
    return clean + sd_m * ar1(rng.normal(size=clean.shape), corr_frames)


def test_ar1_keeps_the_variance_and_correlates_as_asked() -> None:
    """Stationary SD 1 and lag-1 correlation exp(−1/3): 20 000 samples, SE ≈ 0.01 each."""
    e = ar1(np.random.default_rng(0).normal(size=(20000, 4)), 3.0)
    assert np.std(e) == pytest.approx(1.0, abs=0.04)
    lag1 = np.mean(e[1:] * e[:-1]) / np.mean(e * e)
    assert lag1 == pytest.approx(math.exp(-1 / 3), abs=0.02)


@pytest.mark.parametrize("corr_frames", [0.0, 3.0, 9.0])
def test_each_frames_own_pose_sees_correlated_noise(corr_frames: float) -> None:
    """The per-frame rigid residuals give σ whatever the correlation; third differences do not.

    8 stances × 30 frames × 4 points: 1920 residual coordinates less 720 pose parameters; the
    corrected MAD's SE ≈ 1.17 / √1200 ≈ 3.4 %, so 12 % is 3.5 SE (the noise is Gaussian).
    Third differences: 0.43 σ expected at a = exp(−1/3) (20 − 30a + 12a² − 2a³ over 20).
    """
    rng = np.random.default_rng(1)
    sd = 0.004
    stances = [_rolling_foot_points(rng, 30, sd, corr_frames) for _ in range(8)]
    parts = [frame_residuals(p, np.ones(p.shape[:2], dtype=bool), SHAPE_M) for p in stances]
    resid = np.concatenate([r for r, _ in parts])
    dof = sum(d for _, d in parts)
    frame_sd = 1.4826 * np.median(np.abs(resid)) * np.sqrt(resid.size / (resid.size - dof))
    assert frame_sd == pytest.approx(sd, rel=0.12)
    diff_sd, _ = pooled_difference_noise_sd([p[:, k, c] for p in stances for k in range(4)
                                             for c in range(2)])
    if corr_frames == 3.0:
        a = math.exp(-1 / 3)
        expected = math.sqrt((20 - 30 * a + 12 * a**2 - 2 * a**3) / 20)
        assert diff_sd / sd == pytest.approx(expected, abs=0.08)


def _run(name: str, seed: int, folder: Path) -> tuple[kp.KeypointTracks, kp.StanceTrajectories,
                                                     Sequence]:
    """Write a case, read it, track it and extract its stances (warnings silenced)."""
    spec = case(name, seed)
    sequence = generate(spec)
    write_openpose(sequence, folder)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        tracks = kp.track_walker(kp.read_openpose(folder, fps=spec.fps))
        return tracks, kp.extract_trajectories(tracks), sequence


@pytest.fixture(scope="module")
def correlated(tmp_path_factory) -> tuple[kp.StanceTrajectories, object]:
    """`correlated_30` seed 1: 2 px t jitter (3 px on the feet), 0.1 s correlation, 30 fps."""
    _, traj, sequence = _run("correlated_30", 1, tmp_path_factory.mktemp("correlated"))
    return traj, sequence.truth


def test_correlated_noise_keeps_the_rolling_foot(correlated) -> None:
    """Every stance found, each leg's rolling foot kept (before: rejected, 23.5 mm)."""
    traj, truth = correlated
    assert len(traj.stances) == len(truth.stances) == 7
    assert {e["smoothing"] for e in traj.info.stance_events} == {"rigid_rolling"}


def test_correlated_noise_heights_within_the_3px_target(correlated) -> None:
    """Issue 9's 4 mm at 3 px (the foot points' SD here): 3.41 mm measured."""
    traj, truth = correlated
    assert height_rms_m(traj, truth) < 4e-3


@pytest.mark.xfail(strict=True, reason="correlated_60 seed 1: 6.66 mm, the legs biased "
                   "−3 to −9 mm low (noise-induced, seen also on white 3 px at 60 fps: 5.5 mm)")
def test_correlated_noise_at_60fps_within_the_3px_target(tmp_path: Path) -> None:
    _, traj, sequence = _run("correlated_60", 1, tmp_path)
    assert height_rms_m(traj, sequence.truth) < 4e-3


def test_lexicographic_renaming() -> None:
    """Unpadded 0–11 sorted as text: 0, 1, 10, 11, 2, 3, …, 9."""
    index = lexicographic_names(np.arange(12))
    order = np.argsort(index)
    assert order.tolist() == [0, 1, 10, 11, 2, 3, 4, 5, 6, 7, 8, 9]


def test_renamed_files_are_refused(tmp_path: Path) -> None:
    """Files renamed out of time order: one line naming the cause (before: exit 0, 86 mm)."""
    spec = case("renamed")
    write_openpose(generate(spec), tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        raw = kp.read_openpose(tmp_path, fps=spec.fps)
    with pytest.raises(kp.FrameOrderError, match="frames out of order.*numbered in time order"):
        kp.track_walker(raw)


def test_held_points_are_exact_repeats_off_the_grid() -> None:
    """Copies of a held point go; its first (real) value stays; a 1 px grid keeps its repeats."""
    rng = np.random.default_rng(2)
    xy = rng.normal(0.0, 1.5, (20, 2, 2)) + 100.0
    xy[6:9, 0] = xy[5, 0]  # point 0 lost at frame 6 and held for 3 frames
    xy[12, 1] = np.nan  # point 1 missing: its next value is no copy
    held = held_points(xy)
    assert np.flatnonzero(held[:, 0]).tolist() == [6, 7, 8]
    assert not held[:, 1].any()
    assert not held_points(np.round(xy)).any()  # on the pixel grid: repeats are data


def test_a_held_gap_is_bridged_whole() -> None:
    """A missing run holding a held sample is one gap (an outlier removed next to a hold)."""
    missing = np.array([0, 1, 1, 1, 0, 1, 0], dtype=bool)[:, None]
    held = np.array([0, 0, 1, 1, 0, 0, 0], dtype=bool)[:, None]
    assert gaps_holding(missing, held)[:, 0].tolist() == [False, True, True, True, False,
                                                          False, False]


@pytest.fixture(scope="module")
def held(tmp_path_factory) -> tuple[kp.KeypointTracks, kp.StanceTrajectories, Sequence]:
    """`held_points` seed 0: 2 % of points a frame held 2–5 frames, 1.5 px t jitter."""
    return _run("held_points", 0, tmp_path_factory.mktemp("held"))


def test_held_points_events_within_a_frame(held) -> None:
    """Every stance found, events within one frame (before: toe-offs 3 frames late)."""
    tracks, traj, sequence = held
    assert tracks.info.held_points > 200  # 241: every copy the generator wrote
    hs, to = event_errors(traj, sequence.truth, sequence.fps)
    assert len(hs) == len(sequence.truth.events) == 7
    assert max(map(abs, hs + to)) <= 1


@pytest.mark.xfail(strict=True, reason="held_points seed 0: 2.67 mm (noise_1.5 without holds "
                   "1.43 mm): the bridged holds are straight lines")
def test_held_points_heights_within_the_2mm_target(held) -> None:
    _, traj, sequence = held
    assert height_rms_m(traj, sequence.truth) < 2e-3


def test_toe_walking_invents_no_heel_contact(tmp_path: Path) -> None:
    """Toe walking (the foot turned 35° toes-down, seed 0): every stance starts on the toes.

    The heel strike is a toe reaching the ground, never the heel; events within one frame.
    """
    _, traj, sequence = _run("toe_walking", 0, tmp_path)
    methods = {e["heel_strike_method"] for e in traj.info.stance_events}
    assert methods and all("toe reaches the ground" in m for m in methods)
    hs, to = event_errors(traj, sequence.truth, sequence.fps)
    assert len(hs) == len(sequence.truth.events) == 6
    assert max(map(abs, hs + to)) <= 1

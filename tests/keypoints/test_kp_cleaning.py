"""Tracking, walker selection, swap correction and filtering."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import keypoints as kp
from keypoints.synthetic import SequenceSpec, generate, write_openpose
from keypoints.tracking.filtering import fill_gaps, grid_step, hampel, lowpass
from keypoints.tracking.swaps import correct_swaps, residual_scale_px2
from keypoints.tracking.tracking import assign_tracks


def _legs(n: int = 240, rate: float = 60.0, seed: int = 0) -> np.ndarray:
    """Two ankles (points 0, 1) and two knees (2, 3) moving out of phase, px, with noise."""
    t = np.arange(n) / rate
    phase = 2 * np.pi * t
    left = np.column_stack([150 * t + 60 * np.sin(phase), 500 + 15 * np.cos(phase)])
    right = np.column_stack([150 * t - 60 * np.sin(phase), 500 - 15 * np.cos(phase)])
    pts = np.stack([left, right, left + [0, -150], right + [0, -150]], axis=1)
    return pts + np.random.default_rng(seed).normal(0, 1.5, pts.shape)


def test_viterbi_undoes_random_swaps_and_counts_them() -> None:
    truth = _legs()
    rng = np.random.default_rng(1)
    swapped = rng.random(len(truth)) < 0.15
    data = truth.copy()
    data[swapped] = truth[swapped][:, [1, 0, 3, 2]]
    data[rng.random(data.shape[:2]) < 0.1] = np.nan  # single points missing
    data[[50, 51, 52, 120]] = np.nan  # whole frames missing
    fixed, mask = correct_swaps(data, [[(0, 1), (2, 3)]], prior=1.0)
    seen = np.isfinite(data).all(axis=(1, 2))
    assert np.allclose(fixed[seen], truth[seen])
    visible = np.isfinite(data[:, :, 0]).any(axis=1)
    assert np.array_equal(mask[visible], swapped[visible])


def test_viterbi_prefers_labels_as_read_when_nothing_decides() -> None:
    data = np.full((10, 2, 2), np.nan)
    data[:, 0] = [1.0, 2.0]
    fixed, mask = correct_swaps(data, [[(0, 1)]], prior=1.0)
    assert not mask.any() and np.allclose(fixed[:, 0], [1.0, 2.0])


def test_leg_labels_are_not_linked_across_a_long_hole() -> None:
    """No leg seen for 25 frames (0.42 s at 60 fps): extrapolating the swinging legs across
    it costs less with every label before it swapped (measured: all 100 frames), so the
    labels as read win only when the hole links nothing (``max_hole``)."""
    data = _legs()
    data[100:125] = np.nan
    _, linked = correct_swaps(data, [[(0, 1), (2, 3)]], prior=1.0)
    _, unlinked = correct_swaps(data, [[(0, 1), (2, 3)]], prior=1.0, max_hole=4)
    assert linked.sum() == 100  # the defect this guards against
    assert not unlinked.any()


def test_hampel_flags_spikes_only() -> None:
    t = np.arange(300) / 30.0
    signal = np.column_stack([30 * np.sin(2 * np.pi * 0.3 * t)])
    signal += np.random.default_rng(0).normal(0, 1.0, signal.shape)
    spiky = signal.copy()
    spiky[[40, 150, 151]] += 60.0
    flags = hampel(spiky, 0.2, 3.0, 30.0)[:, 0]
    assert flags[[40, 150, 151]].all()
    assert flags.sum() <= 3 + 6  # a few 3σ false alarms at most (1 %)


def test_hampel_does_not_flag_a_coarse_pixel_grid() -> None:
    """A still point with 0.7 px noise rounded to whole pixels (a 480p video) sits on one
    value over many 7-sample windows: MAD 0, so every 1 px wobble was an outlier (150 of
    600 flagged without the floor). With the MAD floored at half the grid step it flags
    about what it flags on the same noise off the grid (26 of 600: a 7-sample window's own
    false alarms), and still the 5 px spike; off the grid the floor is ~0.06 σ√2."""
    rng = np.random.default_rng(0)
    noisy = 300.0 + rng.normal(0.0, 0.7, (600, 1))
    grid = np.round(noisy)
    grid[300, 0] += 5.0
    flags = hampel(grid, 0.2, 3.0, 30.0)
    assert flags[300, 0]
    assert flags.sum() <= hampel(noisy, 0.2, 3.0, 30.0).sum() <= 30
    assert grid_step(grid)[0] == 1.0 and grid_step(noisy)[0] < 0.1


def test_fill_gaps_only_short_interior_runs() -> None:
    col = np.arange(20, dtype=float)
    col[[3, 4, 5]] = np.nan  # 3 samples: filled
    col[[9, 10, 11, 12]] = np.nan  # 4 samples: kept
    col[[0]] = np.nan  # leading: kept
    out, filled = fill_gaps(col[:, None], max_gap=3)
    assert np.allclose(out[[3, 4, 5], 0], [3, 4, 5])
    assert np.isnan(out[[0, 9, 10, 11, 12], 0]).all()
    assert filled[:, 0].sum() == 3


@pytest.mark.parametrize("method", ["butterworth", "savgol"])
def test_lowpass_keeps_gait_band_and_removes_noise(method: str) -> None:
    t = np.arange(600) / 60.0
    slow = np.sin(2 * np.pi * 1.0 * t)
    fast = 0.5 * np.sin(2 * np.pi * 20.0 * t)
    values = np.column_stack([slow + fast])
    values[300:310] = np.nan  # two runs, filtered separately
    out = lowpass(values, 60.0, method=method, cutoff_hz=6.0)
    good = np.isfinite(values[:, 0])
    inner = good & (np.abs(np.arange(600) - 305) > 30) & (np.arange(600) > 30) & (
        np.arange(600) < 570)
    assert np.isnan(out[300:310]).all()
    assert np.abs(out[inner, 0] - slow[inner]).max() < (0.02 if method == "butterworth" else 0.2)


def test_cutoff_above_nyquist_is_an_error() -> None:
    with pytest.raises(kp.ParameterError, match="Nyquist"):
        lowpass(np.zeros((50, 1)), 10.0, cutoff_hz=6.0)


def test_tracks_follow_people_in_shuffled_order() -> None:
    n = 50
    walker = np.stack([np.column_stack([10.0 * i + np.arange(25), 300 + 10 * np.arange(25)])
                       for i in range(n)])
    stander = walker[:1].repeat(n, axis=0) + [600.0, 0.0]
    points, owner = [], []
    rng = np.random.default_rng(0)
    for i in range(n):
        pair = [walker[i], stander[i]][:: 1 if rng.random() < 0.5 else -1]
        for p in pair:
            points.append(np.column_stack([p, np.ones(25)]))
            owner.append(i)
    track = assign_tracks(np.array(points), np.array(owner), np.arange(n), 0.5, 15)
    first_is_walker = np.array([p[0, 0] < 600 for p in points])
    assert len(set(track[first_is_walker].tolist())) == 1
    assert len(set(track[~first_is_walker].tolist())) == 1


def test_bystander_alone_is_no_walker(tmp_path: Path) -> None:
    seq = generate(SequenceSpec(duration_s=1.0, frame_dropout=0.0))
    # the bystander stands still at x = 0.8 m, 7.5 m from the camera: 960 + 0.8 · 240 px
    stander = [p[[int(np.argmin(np.abs(np.nanmedian(p[:, :, 0], axis=1) - 1152)))]]
               for p in seq.people]
    write_openpose(type(seq)(seq.frame, stander, seq.layout, seq.fps, seq.truth, seq.walker_px),
                   tmp_path)
    raw = kp.read_openpose(tmp_path, fps=30.0)
    with pytest.raises(kp.NoWalkerError, match="no walker that moves"):
        kp.track_walker(raw)


def test_walker_chosen_with_reason(tmp_path: Path) -> None:
    write_openpose(generate(SequenceSpec(duration_s=2.0, seed=3)), tmp_path)
    tracks = kp.load_tracks(tmp_path, kp.ReadParams(fps=30.0))
    assert tracks.info.n_tracks == 2
    assert tracks.info.selection_reason.startswith(f"track {tracks.info.track}: travels")
    hip_x = tracks.point("MidHip")[:, 0]
    assert np.nanmax(hip_x) - np.nanmin(hip_x) > 400  # the walker, not the bystander


def _lower_and_whole_swaps(truth: np.ndarray, rate: float, seed: int = 3
                           ) -> tuple[np.ndarray, np.ndarray]:
    """`_legs` with whole-leg and ankle-only swaps in a fraction `rate` of frames each."""
    rng = np.random.default_rng(seed)
    whole = rng.random(len(truth)) < rate
    lower = ~whole & (rng.random(len(truth)) < rate)
    data = truth.copy()
    data[whole] = truth[whole][:, [1, 0, 3, 2]]
    data[lower] = truth[lower][:, [1, 0, 2, 3]]
    return data, whole | lower


def test_lower_leg_only_swaps_leave_the_upper_leg_alone() -> None:
    truth = _legs(seed=2)  # 0, 1: ankles (lower chain); 2, 3: knees (upper chain)
    data, swapped = _lower_and_whole_swaps(truth, 0.08)
    fixed, mask = correct_swaps(data, [[(2, 3)], [(0, 1)]], prior=0.05, partial_prior=4.0)
    assert np.allclose(fixed, truth)
    assert np.array_equal(mask, swapped)


@pytest.mark.parametrize("rate", [0.0, 0.2])
def test_the_residual_scale_is_the_noise_whatever_the_swaps(rate: float) -> None:
    """1.5 px noise per coordinate: a second difference has variance 6 × 1.5² per coordinate,
    27 px² in 2-D (the smooth motion adds < 1 px²). Tolerance 15 %: 3 SEs of the median of
    ~960 exponential residuals (1 / (ln 2 √960) = 4.7 %). Isolated swaps in 20 % of the frames
    leave it alone (with the labels as read: ×90)."""
    data, _ = _lower_and_whole_swaps(_legs(seed=2), rate)
    assert residual_scale_px2(data, [(2, 3), (0, 1)]) == pytest.approx(27.0, rel=0.15)


@pytest.mark.parametrize("factor", [0.01, 100.0])
def test_the_swap_correction_is_the_same_at_any_picture_size(factor: float) -> None:
    """Costs over the sequence's own residual scale: the same frames corrected at ×0.01 and
    ×100 (with the former px² priors, ×0.01 corrected 24 of the 37 swapped frames)."""
    truth = _legs(seed=2)
    data, swapped = _lower_and_whole_swaps(truth, 0.08)
    fixed, mask = correct_swaps(factor * data, [[(2, 3)], [(0, 1)]], prior=0.05,
                                partial_prior=4.0)
    assert np.allclose(fixed, factor * truth)
    assert np.array_equal(mask, swapped)


def test_walker_lost_for_a_second_is_joined_again(tmp_path: Path) -> None:
    seq = generate(SequenceSpec(duration_s=7.2, seed=5, frame_dropout=0.0))
    lost = (seq.frame >= 90) & (seq.frame < 120)  # 1 s without the walker: > max_lost_s
    walker_x = seq.walker_px[:, 0, 0]
    people = [p[np.abs(p[:, 0, 0] - walker_x[i]) > 50] if lost[i] else p
              for i, p in enumerate(seq.people)]
    write_openpose(type(seq)(seq.frame, people, seq.layout, seq.fps, seq.truth, seq.walker_px),
                   tmp_path)
    raw = kp.read_openpose(tmp_path, fps=30.0)
    alone = kp.track_walker(raw, kp.CleanParams(merge_gap_s=0.6))
    joined = kp.track_walker(raw)
    assert "fragment(s) joined" in joined.info.selection_reason
    assert "joined" not in alone.info.selection_reason
    assert len(joined.frame) > len(alone.frame) + 60
    assert np.isnan(joined.xy_px[(joined.frame >= 90) & (joined.frame < 120)]).all()
    traj = kp.extract_trajectories(joined)
    assert traj.info.stance_count >= 8  # stances on both sides of the loss

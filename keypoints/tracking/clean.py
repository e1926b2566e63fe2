"""Stage ``keypoints``: from the raw frames to the walker's cleaned track.

Tracking, walker selection (`keypoints.tracking.tracking`) and fragment joining
(`keypoints.tracking.fragments`), the files' time order checked (`time_order`), held
keypoints removed (`held`), swap correction over the whole sequence
(`keypoints.tracking.swaps`; upper and lower legs jointly), a camera shake taken out
(`keypoints.tracking.shake`: the per-frame offset all keypoints share), then Hampel outliers
→ NaN and gaps ≤ ``max_gap_s`` interpolated (`keypoints.tracking.filtering`). No low-pass:
that is `smooth_tracks`, whose cut-off then changes the trajectories without re-tracking.
"""

from __future__ import annotations

import warnings
from dataclasses import replace

import numpy as np

from keypoints.params import CleanParams
from keypoints.reading.layouts import SWAP_CHAINS
from keypoints.reading.reader import RawFrames
from keypoints.tracking.filtering import fill_gaps, hampel
from keypoints.tracking.fragments import choose_walker
from keypoints.tracking.held import gaps_holding, held_points
from keypoints.tracking.other_walks import describe_other_walks, other_walks
from keypoints.tracking.shake import remove_shake
from keypoints.tracking.swaps import correct_swaps
from keypoints.tracking.time_order import check_time_order, interlopers
from keypoints.tracking.tracking import Selection, assign_tracks, select_walker
from keypoints.tracking.tracks import NO_FILTER, KeypointTracks, TrackInfo

#: Held runs up to this many frames are bridged at any frame rate (0.2 s at 30 fps, where the
#: bridge was measured; OpenPose holds a lost point 2–5 frames, a count and not a time).
HELD_FRAMES = 6


def walker_grid(raw: RawFrames, track_of: np.ndarray, track: int) -> tuple[np.ndarray,
                                                                            np.ndarray]:
    """Put one track's people on a regular frame grid.

    Returns
    -------
    frame : ndarray of int, shape (n,)
        From the track's first to last frame in steps of ``raw.frame_step``.
    points : ndarray, shape (n, K, 3)
        NaN in the frames where the track has no person.
    """
    mine = np.flatnonzero(track_of == track)
    frames = raw.frame[raw.person_file[mine]]
    step = raw.frame_step
    grid = np.arange(frames[0], frames[-1] + 1, step, dtype=np.int64)
    points = np.full((len(grid), raw.points.shape[1], 3), np.nan)
    points[(frames - frames[0]) // step] = raw.points[mine]
    return grid, points


def clean_xy(xy: np.ndarray, rate_hz: float, params: CleanParams,
             held: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, int]:
    """Hampel outliers → NaN, then short gaps interpolated, of (n, K, 2) keypoints (px).

    Parameters
    ----------
    xy : ndarray, shape (n, K, 2)
        Keypoints on a regular grid, NaN where missing.
    rate_hz : float
        Sampling rate of the grid.
    params : CleanParams
        ``hampel_window_s``, ``hampel_sigmas``, ``max_gap_s`` and ``max_held_s``.
    held : ndarray of bool, shape (n, K), optional
        Held points removed (NaN in ``xy``): their runs are bridged up to ``max_held_s``.

    Returns
    -------
    cleaned : ndarray, shape (n, K, 2)
    filled : ndarray of bool, shape (n, K)
        Where either coordinate was interpolated.
    outliers : int
        Number of coordinates the Hampel filter rejected.
    """
    n, k, _ = xy.shape
    flat = xy.reshape(n, 2 * k)
    bad = hampel(flat, params.hampel_window_s, params.hampel_sigmas, rate_hz)
    flat = np.where(bad, np.nan, flat)
    max_gap = int(np.floor(params.max_gap_s * rate_hz + 1e-9))
    filled_flat, was_filled = fill_gaps(flat, max_gap)
    if held is not None and held.any():
        bridged, _ = fill_gaps(flat, held_gap_frames(params.max_held_s, rate_hz))
        take = gaps_holding(np.isnan(filled_flat), np.repeat(held, 2, axis=1)) & \
            np.isfinite(bridged)
        filled_flat[take], was_filled = bridged[take], was_filled | take
    flat = filled_flat
    filled = np.asarray(was_filled.reshape(n, k, 2).any(axis=2))
    return flat.reshape(n, k, 2), filled, int(bad.sum())


def held_gap_frames(max_held_s: float, rate_hz: float) -> int:
    """Return the longest held run (frames) bridged: ``max_held_s``, at least `HELD_FRAMES`.

    A tracker holds a lost point for a count of frames (OpenPose: 2–5), not a time: at
    24 fps 0.2 s is 4 frames and a 5-frame hold split the stance it fell in (issue 9, sixth
    stress round: 2 of 3 stances of a leg lost). At 30 fps and above nothing changes.
    """
    return max(int(np.floor(max_held_s * rate_hz + 1e-9)), HELD_FRAMES)


def track_walker(raw: RawFrames, params: CleanParams | None = None) -> KeypointTracks:
    """Track people, pick the walker, correct swaps and clean (stage ``keypoints``).

    Parameters
    ----------
    raw : RawFrames
        From `read_openpose`.
    params : CleanParams, optional
        Defaults: 0.5-height gate, 3-sigma Hampel over 0.2 s, 0.12 s gaps.

    Returns
    -------
    KeypointTracks
        Not low-passed (``info.filter == "none"``): `smooth_tracks` does that.

    Raises
    ------
    NoWalkerError
        No track moves far enough.
    FrameOrderError
        The walker jumps between neighbouring files: frames out of time order
        (`keypoints.tracking.time_order`).
    """
    params = params or CleanParams()
    track_of = assign_tracks(raw.points, raw.person_file, raw.frame, params.gate_heights,
                             params.max_lost_s * raw.fps)
    sel = select_walker(raw.points, track_of, raw.person_file, raw.fps,
                        params.min_travel_heights)
    track_of, walker, joined = choose_walker(raw.points, track_of, raw.frame[raw.person_file],
                                             first=sel.track, movers=list(sel.movers),
                                             max_gap_frames=params.merge_gap_s * raw.fps)
    if walker != sel.track:
        sel = replace(sel, track=walker, reason=f"track {walker} (with its fragments: seen "
                      f"longest, or as long and nearer) over {sel.reason}")
    if joined:
        sel = replace(sel, reason=f"{sel.reason}; {joined} later/earlier fragment(s) joined")
    walks, reach = other_walks(raw.points, track_of, raw.frame[raw.person_file], sel.track,
                               fps=raw.fps)
    if walks:
        warnings.warn(describe_other_walks(walks, reach), stacklevel=2)
    frame, points = walker_grid(raw, track_of, sel.track)
    held = held_points(points[..., :2])
    points[held] = np.nan
    check_time_order(frame, points[..., :2], raw.fps, loners=raw.frame[
        interlopers(track_of, raw.person_file, sel.track)])
    chains = [raw.layout.leg_pairs(chain) for chain in SWAP_CHAINS]
    rate = raw.fps / raw.frame_step
    points, swapped = correct_swaps(points, chains, params.swap_prior,
                                    params.partial_swap_prior,
                                    max_hole=max(params.max_gap_s * rate, 1.0))
    n_swaps = int(swapped.sum())
    shake_px = 0.0
    if raw.source_kind == "openpose":  # 3-D markers: no camera
        points[..., :2], shake_px = remove_shake(points[..., :2], rate)
    cleaned, filled, outliers = clean_xy(points[..., :2], rate, params, held)
    info = replace(_info(raw, sel, n_swaps, outliers), camera_shake_px=shake_px,
                   held_points=int(held.sum()))
    return KeypointTracks(frame=frame, t_s=frame / raw.fps, xy_px=cleaned,
                          xy_raw_px=points[..., :2], confidence=points[..., 2],
                          filled=filled, names=raw.layout.names, info=info)


def _info(raw: RawFrames, sel: Selection, n_swaps: int, outliers: int) -> TrackInfo:
    """Collect the metadata written to ``tracks.json``."""
    return TrackInfo(layout=raw.layout.name, fps=raw.fps, fps_source=raw.fps_source,
                     track=sel.track, selection_reason=sel.reason, n_tracks=sel.n_tracks,
                     swaps_corrected=n_swaps, outliers=outliers, frames_read=len(raw.frame),
                     skipped_files=raw.skipped, frame_step=raw.frame_step,
                     filter=NO_FILTER, suspect_values=raw.suspect.as_dict(),
                     source_kind=raw.source_kind, source_px_per_m=raw.source_px_per_m,
                     source_notes=raw.source_notes, repeated_frames=len(raw.repeated))

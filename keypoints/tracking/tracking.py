"""Track people across frames and pick the walker.

Each frame's people are assigned to the open tracks by `scipy.optimize.linear_sum_assignment`
on the distance between a person's centre and the track's predicted centre (constant velocity),
gated at a fraction of the person's height. The walker is the track whose x covers the widest
span of the picture (ties: the longest): the range of its centre's x after a running median,
not the net travel, so that a walk there and back (net travel ≈ 0) is still a walk.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from keypoints.errors import NoWalkerError
from keypoints.nanstats import nanmax, nanmedian, nanmedian_last_axis, nanmin

_INFEASIBLE = 1e12
_TRAVEL_MEDIAN_S = 0.5  # running median of a track's x before its range: about a step


@dataclass
class _Track:
    """State of one open track (mutable, internal to `assign_tracks`; plain floats: fast)."""

    ident: int
    x: float
    y: float
    vx: float
    vy: float
    last_frame: int
    height: float


def person_centres(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Robust centre (median of the keypoints, px) and height (y extent, px) of each person.

    Parameters
    ----------
    points : ndarray, shape (n_people, K, 3)

    Returns
    -------
    centre : ndarray, shape (n_people, 2)
    height : ndarray, shape (n_people,)
    """
    centre = nanmedian_last_axis(np.moveaxis(points[..., :2], 1, -1))
    height = nanmax(points[..., 1], axis=1) - nanmin(points[..., 1], axis=1)
    return centre, height


def assign_tracks(points: np.ndarray, person_file: np.ndarray, frame: np.ndarray,
                  gate_heights: float, max_lost_frames: float) -> np.ndarray:
    """Give every person a track number.

    Parameters
    ----------
    points : ndarray, shape (n_people, K, 3)
    person_file : ndarray of int, shape (n_people,)
        File position of each person (non-decreasing).
    frame : ndarray of int, shape (n_files,)
        Frame index of each file.
    gate_heights : float
        Gate in person heights.
    max_lost_frames : float
        Tracks unseen for more frames than this are closed.

    Returns
    -------
    ndarray of int, shape (n_people,)
        Track number of each person, numbered in order of appearance.
    """
    centre, height = person_centres(points)
    seen = np.isfinite(centre).all(axis=1)
    xs, ys, hs = centre[:, 0].tolist(), centre[:, 1].tolist(), height.tolist()
    frames = frame[person_file].tolist()
    track_of = np.full(len(points), -1, dtype=np.int64)
    starts = np.searchsorted(person_file, np.arange(len(frame) + 1)).tolist()
    tracks: list[_Track] = []
    count = 0
    for file in range(len(frame)):
        now = int(frame[file])
        people = [p for p in range(starts[file], starts[file + 1]) if seen[p]]
        tracks = [t for t in tracks if now - t.last_frame <= max_lost_frames]
        pairs = _match(tracks, [(xs[p], ys[p], hs[p]) for p in people], now, gate_heights)
        for ti, pi in pairs:
            _update(tracks[ti], xs[people[pi]], ys[people[pi]], hs[people[pi]], now)
            track_of[people[pi]] = tracks[ti].ident
        taken = {pi for _, pi in pairs}
        for pi, person in enumerate(people):
            if pi not in taken:
                tracks.append(_Track(count, xs[person], ys[person], 0.0, 0.0, frames[person],
                                     hs[person]))
                track_of[person] = count
                count += 1
    return track_of


def _match(tracks: list[_Track], people: list[tuple[float, float, float]], now: int,
           gate: float) -> list[tuple[int, int]]:
    """Return the (track, person) pairs of the optimal gated assignment.

    Cost: distance from the track's constant-velocity prediction to the person's centre; pairs
    farther than ``gate`` times the larger of the two heights are not allowed. Leaving a track
    or a person unmatched costs half the gate at its own height, so a pair is made only where
    that is cheaper than leaving both out: a gated assignment that must match as many pairs as
    it can gives a hidden walker's track to the passer in front and the passer's to the
    walker's last visible keypoints (a person crossing in front).
    """
    if not tracks or not people:
        return []
    cost = np.array([[_gated(t, p, now, gate) for p in people] for t in tracks])
    if len(tracks) == 1 and len(people) == 1:
        return [(0, 0)] if cost[0, 0] < _INFEASIBLE else []
    n_t, n_p = cost.shape
    alone_t = [0.5 * gate * t.height for t in tracks]
    alone_p = [0.5 * gate * (p[2] if math.isfinite(p[2]) else 0.0) for p in people]
    full = np.full((n_t + n_p, n_p + n_t), _INFEASIBLE)
    full[:n_t, :n_p] = cost
    full[np.arange(n_t), n_p + np.arange(n_t)] = alone_t
    full[n_t + np.arange(n_p), np.arange(n_p)] = alone_p
    full[n_t:, n_p:] = 0.0
    rows, cols = linear_sum_assignment(full)
    return [(int(r), int(c)) for r, c in zip(rows, cols, strict=True)
            if r < n_t and c < n_p and cost[r, c] < _INFEASIBLE]


def _gated(track: _Track, person: tuple[float, float, float], now: int, gate: float) -> float:
    """Return the distance (px) between prediction and person, or `_INFEASIBLE` past the gate."""
    steps = now - track.last_frame
    dist = math.hypot(track.x + track.vx * steps - person[0],
                      track.y + track.vy * steps - person[1])
    size = max(track.height, person[2]) if math.isfinite(person[2]) else track.height
    return dist if dist <= gate * size else _INFEASIBLE


def _update(track: _Track, x: float, y: float, height: float, now: int) -> None:
    """Move a track to a new detection (velocity in px per frame)."""
    step = max(now - track.last_frame, 1)
    track.vx, track.vy = (x - track.x) / step, (y - track.y) / step
    track.x, track.y, track.last_frame = x, y, now
    if math.isfinite(height):
        track.height = height


@dataclass(frozen=True)
class Selection:
    """The chosen walker track and why.

    Attributes
    ----------
    track : int
        Track number.
    reason : str
        One sentence: travel and duration of the chosen track and of the runner-up.
    n_tracks : int
        How many tracks there were.
    movers : tuple of int
        The tracks that travel at least the minimum, widest first (``track`` first).
    """

    track: int
    reason: str
    n_tracks: int
    movers: tuple[int, ...] = ()


def select_walker(points: np.ndarray, track_of: np.ndarray, person_file: np.ndarray,
                  fps: float, min_travel_heights: float) -> Selection:
    """Pick the track whose x spans the widest range (ties: the longest).

    Travel is the range (max − min) of the track's centre x after a running median over
    `_TRAVEL_MEDIAN_S` (`travel_range_px`): a walk there and back travels its whole span
    although it ends where it started, while keypoint jitter, a stray detection or a
    bystander swaying in place add next to nothing. `NoWalkerError` if no track travels at
    least ``min_travel_heights`` of its median height.
    """
    centre, height = person_centres(points)
    half = max(int(round(0.5 * _TRAVEL_MEDIAN_S * fps)), 1)
    stats = [_track_stats(centre[track_of == k, 0], height[track_of == k],
                          person_file[track_of == k], half)
             for k in range(int(track_of.max()) + 1)]
    order = sorted(range(len(stats)), key=lambda k: (stats[k][0], stats[k][1]), reverse=True)
    best = order[0]
    travel, files, body = stats[best]
    if not travel >= min_travel_heights * body:
        raise NoWalkerError(f"no walker that moves: the furthest track travels {travel:.0f} px, "
                            f"less than {min_travel_heights:g} of its height ({body:.0f} px); "
                            f"standing, walking in place or on a treadmill, or filmed by a camera "
                            f"panning to follow the walker (a fixed camera is needed): the feet "
                            f"must roll over the ground in the picture")
    reason = (f"track {best}: travels {travel:.0f} px over {files / fps:.2f} s "
              f"({files} frames)")
    if len(order) > 1:
        t2, f2, _ = stats[order[1]]
        reason += f"; runner-up track {order[1]}: {t2:.0f} px over {f2 / fps:.2f} s"
    movers = tuple(k for k in order if stats[k][0] >= min_travel_heights * stats[k][2])
    return Selection(track=best, reason=reason, n_tracks=len(stats), movers=movers)


def travel_range_px(x_px: np.ndarray, half: int) -> float:
    """Return the range (px) of x after a (2·half + 1)-sample running median, 0 if unseen.

    Parameters
    ----------
    x_px : ndarray, shape (n,)
        A track's centre x in frame order, NaN where unseen (dropped before the median).
    half : int
        Half-width of the running median in samples, at most a tenth of the track's seen
        samples (at least 1): a short clip's median must not eat its walk.
    """
    x = x_px[np.isfinite(x_px)]
    if len(x) < 2:
        return 0.0
    half = min(half, max(len(x) // 10, 1), (len(x) - 1) // 2)
    if half >= 1:
        x = np.median(np.lib.stride_tricks.sliding_window_view(x, 2 * half + 1), axis=-1)
    return float(x.max() - x.min())


def _track_stats(x: np.ndarray, height: np.ndarray, files: np.ndarray, half: int
                 ) -> tuple[float, int, float]:
    """Return (travel px, number of frames, median height px) of one track."""
    return travel_range_px(x, half), len(np.unique(files)), float(nanmedian(height))

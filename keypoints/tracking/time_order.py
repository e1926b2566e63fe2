"""Are the frames in time order? The walker's body does not jump between neighbouring files.

A user who renamed the frame files (sorted as text, then renumbered: 0, 1, 10, 100, …, 11)
or joined exported parts in the wrong order hands the reader a sequence whose file index no
longer follows time; nothing in a file says so. Between two files the walker's body moves
at the walk's speed: the median displacement over the keypoints seen in both (the trunk's;
a swinging foot or a swapped label moves further, dropouts and the border do not shift a
median) stays below ``max_speed_heights_s`` body heights a second, 5 (8.5 m/s for a 1.7 m
person: a sprint). A few such jumps are a wrong join of fragments or a detector's glitch;
more than ``max_jumps`` are frames out of order.
"""

from __future__ import annotations

import numpy as np

from keypoints.errors import FrameOrderError
from keypoints.nanstats import nanmax, nanmedian, nanmin


def body_jumps(frame: np.ndarray, points: np.ndarray, fps: float, *,
               max_speed_heights_s: float = 5.0) -> np.ndarray:
    """Return the samples i where the body moves faster than allowed from sample i to i + 1.

    Parameters
    ----------
    frame : ndarray of int, shape (n,)
        Frame index of each sample (increasing).
    points : ndarray, shape (n, K, 2)
        One person's keypoints (px), NaN where missing.
    fps : float
        Frames per second of the index (Hz).
    max_speed_heights_s : float
        The fastest body speed, in body heights (the median y extent, px) per second.

    Returns
    -------
    ndarray of int
        Samples i (of consecutive samples both seen in at least 3 common keypoints).
    """
    height = float(nanmedian(nanmax(points[..., 1], axis=1) - nanmin(points[..., 1], axis=1)))
    if not np.isfinite(height) or height <= 0:
        return np.zeros(0, dtype=int)
    step = np.linalg.norm(np.diff(points, axis=0), axis=-1)  # (n − 1, K)
    common = np.isfinite(step).sum(axis=1) >= 3
    moved = np.full(len(step), np.nan)
    moved[common] = nanmedian(step[common], axis=1)
    speed = moved / (np.diff(frame) / fps) / height
    return np.flatnonzero(np.nan_to_num(speed) > max_speed_heights_s)


def interlopers(track_of: np.ndarray, person_file: np.ndarray, walker: int) -> np.ndarray:
    """Files (indices into the file list) where the walker is elsewhere for one file only.

    The walker's track is in the files before and after, not in this one, and the file holds
    a person of a track seen only in such one-file holes of the walker's: the walker at another
    moment, as when unpadded names sorted as text put file 3 between 29 and 30 (the tracker
    links those strays into a track of their own). A bystander or a passer is also seen beside
    the walker; a walker missing from a file leaves a hole with no one else in it.

    Parameters
    ----------
    track_of : ndarray of int, shape (n_people,)
        Each detection's track (`tracking.assign_tracks`).
    person_file : ndarray of int, shape (n_people,)
        Each detection's file (index into the file list).
    walker : int
        The walker's track.
    """
    n_files = int(person_file.max()) + 1 if person_file.size else 0
    mine = np.zeros(n_files + 2, dtype=bool)
    mine[person_file[track_of == walker] + 1] = True
    hole = np.concatenate([[False], ~mine[1:-1] & mine[:-2] & mine[2:], [False]])
    in_hole = hole[person_file + 1]
    strays = [k for k in np.unique(track_of) if k != walker and in_hole[track_of == k].all()]
    return np.unique(person_file[np.isin(track_of, strays)])


def check_time_order(frame: np.ndarray, points: np.ndarray, fps: float, *,
                     loners: np.ndarray | None = None, max_breaks: int = 2,
                     max_speed_heights_s: float = 5.0) -> None:
    """Raise `FrameOrderError` when the walker's track breaks more than ``max_breaks`` times.

    A break is a jump between neighbouring files (`body_jumps`) or an interloper file
    (`interlopers`).

    Parameters
    ----------
    frame, points, fps, max_speed_heights_s
        As `body_jumps` (the walker's track on its frame grid).
    loners : ndarray of int, optional
        The interlopers' frame indices.
    max_breaks : int
        Breaks tolerated (a detector's glitch, a wrong join of fragments).
    """
    jumps = body_jumps(frame, points, fps, max_speed_heights_s=max_speed_heights_s)
    loners = np.zeros(0, dtype=int) if loners is None else loners
    if len(jumps) + len(loners) > max_breaks:
        shown = [f"{frame[i]}→{frame[i + 1]}" for i in jumps[:3]] + [str(f) for f in loners[:3]]
        raise FrameOrderError(
            f"frames out of order: the walker's track breaks {len(jumps) + len(loners)} times "
            f"between neighbouring files (at {', '.join(shown)}): it jumps faster than "
            f"{max_speed_heights_s:g} body heights a second ({len(jumps)}) or is somewhere "
            f"else for one file ({len(loners)}); are the files numbered in time order "
            "(renamed, or parts joined in the wrong order)?")

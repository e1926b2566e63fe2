"""Join the walker's track fragments across losses of detection longer than the track gap.

A person unseen for more than ``max_lost_s`` (occluded by the bystander, or missed by OpenPose)
comes back as a new track. After the walker is chosen, tracks that continue it in time — no
overlap, within ``merge_gap_s``, and starting where the walker's constant-velocity motion
predicts (within one body height) — are relabelled as the walker.
"""

from __future__ import annotations

import numpy as np

from keypoints.nanstats import nanmedian
from keypoints.tracking.tracking import person_centres

_VELOCITY_SAMPLES = 5
_GATE_HEIGHTS = 1.0
_ALIKE = 0.8  # two people seen this long alike: the nearer is the subject


def _end_motion(frames: np.ndarray, centre: np.ndarray, at_end: bool
                ) -> tuple[int, np.ndarray, np.ndarray]:
    """Return (frame, centre, velocity px/frame) at one end of a track, frames increasing."""
    k = min(_VELOCITY_SAMPLES, len(frames) - 1)
    if at_end:
        i, j = len(frames) - 1, len(frames) - 1 - k
    else:
        i, j = 0, k
    step = frames[i] - frames[j]
    velocity = (centre[i] - centre[j]) / step if step else np.zeros(2)
    return int(frames[i]), centre[i], velocity


def _joins(frames: np.ndarray, centre: np.ndarray, other_frames: np.ndarray,
           other_centre: np.ndarray, *, max_gap: float, gate_px: float) -> bool:
    """Whether the other track continues this one just after its end or before its start."""
    if other_frames[0] > frames[-1]:
        frame, at, velocity = _end_motion(frames, centre, at_end=True)
        gap, target = other_frames[0] - frame, other_centre[0]
    elif other_frames[-1] < frames[0]:
        frame, at, velocity = _end_motion(frames, centre, at_end=False)
        gap, target = other_frames[-1] - frame, other_centre[-1]
    else:
        return False
    predicted = at + velocity * gap
    return bool(abs(gap) <= max_gap and np.linalg.norm(predicted - target) <= gate_px)


def merge_fragments(points: np.ndarray, track_of: np.ndarray, person_frame: np.ndarray,
                    walker: int, max_gap_frames: float) -> tuple[np.ndarray, int]:
    """Relabel as ``walker`` the tracks that continue it across a loss of detection.

    Parameters
    ----------
    points : ndarray, shape (n_people, K, 3)
    track_of : ndarray of int, shape (n_people,)
        From `keypoints.tracking.tracking.assign_tracks`.
    person_frame : ndarray of int, shape (n_people,)
        Frame index of each person (non-decreasing).
    walker : int
        The chosen track.
    max_gap_frames : float
        Longest loss bridged.

    Returns
    -------
    track_of : ndarray of int, shape (n_people,)
    joined : int
        Number of fragments joined.
    """
    centre, height = person_centres(points)
    out = track_of.copy()
    joined = 0
    candidates = [k for k in np.unique(track_of).tolist() if k != walker]
    while candidates:
        mine = out == walker
        gate = _GATE_HEIGHTS * float(nanmedian(height[mine]))
        match = next((k for k in candidates
                      if _joins(person_frame[mine], centre[mine], person_frame[out == k],
                                centre[out == k], max_gap=max_gap_frames, gate_px=gate)),
                     None)
        if match is None:
            break
        out[out == match] = walker
        candidates.remove(match)
        joined += 1
    return out, joined


def choose_walker(points: np.ndarray, track_of: np.ndarray, person_frame: np.ndarray, *,
                  first: int, movers: list[int], max_gap_frames: float,
                  alike: float = _ALIKE) -> tuple[np.ndarray, int, int]:
    """Pick the walker among the tracks that move, each with its fragments joined.

    A passer near the camera crosses more pixels in less time than the subject, and a walker
    hidden behind it comes back as a new track: the widest travel of single tracks picks the
    passer. So each moving track is first joined with its fragments (`merge_fragments`); the
    one seen longest wins, and among those seen within ``alike`` of the longest the tallest
    (the person the camera was set up for is the nearer one; ties: ``first``, the widest
    single travel).

    Parameters
    ----------
    points, track_of, person_frame, max_gap_frames
        As `merge_fragments`.
    first : int
        The track of the widest travel (`select_walker`).
    movers : list of int
        The tracks that travel at least the minimum (``first`` among them).
    alike : float
        Durations at least this fraction of the longest count as equal.

    Returns
    -------
    track_of : ndarray of int, shape (n_people,)
        With the chosen walker's fragments relabelled.
    walker : int
    joined : int
        Fragments joined.
    """
    _, height = person_centres(points)
    best = (first, *merge_fragments(points, track_of, person_frame, first, max_gap_frames))
    options = [best] + [(k, *merge_fragments(points, track_of, person_frame, k, max_gap_frames))
                        for k in movers if k != first]

    def seen(option: tuple[int, np.ndarray, int]) -> int:
        return len(np.unique(person_frame[option[1] == option[0]]))

    longest = max(seen(o) for o in options)
    close = [o for o in options if seen(o) >= alike * longest]
    walker, out, joined = max(close, key=lambda o: float(nanmedian(height[o[1] == o[0]])))
    return out, walker, joined

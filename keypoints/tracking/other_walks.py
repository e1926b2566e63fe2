"""Other walks left out: a track that walks as far as the walker, at another time.

One run uses one walker's track (`keypoints.tracking.fragments`); a track separated from it by
more than the fragment gap is not joined. When such a track walks comparably far (a second
pass across the picture after a long turn off-screen, two takes in one folder), its stances
are silently lost: the shared real clip played twice used 5 stances of its 10 and said so only
in ``selection_reason`` (issue 9, item 8). `other_walks` names those tracks, and
`track_walker` warns of them.
"""

from __future__ import annotations

import numpy as np

from keypoints.tracking.tracking import _TRAVEL_MEDIAN_S, person_centres, travel_range_px

#: A track not overlapping the walker in time and travelling at least this fraction of the
#: walker's travel is another walk (a bystander shuffling in place travels next to nothing).
MIN_TRAVEL_FRACTION = 0.5


def other_walks(points: np.ndarray, track_of: np.ndarray, frame_of: np.ndarray, walker: int,
                *, fps: float, min_fraction: float = MIN_TRAVEL_FRACTION
                ) -> tuple[list[tuple[int, int, int, float]], float]:
    """Find the tracks that walk at least `min_fraction` of the walker's travel at other times.

    Parameters
    ----------
    points : ndarray, shape (n_people, K, 3)
        Every detected person (px).
    track_of : ndarray of int, shape (n_people,)
        Each person's track, the walker's fragments already relabelled as ``walker``.
    frame_of : ndarray of int, shape (n_people,)
        Each person's frame index.
    walker : int
        The chosen track.
    fps : float
        Frame rate (Hz): the running median of `travel_range_px` spans about a step, as the
        walker's selection's does.
    min_fraction : float
        Least travel, as a fraction of the walker's.

    Returns
    -------
    walks : list of (track, first frame, last frame, travel px)
        In time order; empty when there is none.
    walker_travel_px : float
        The walker's own travel.
    """
    half = max(int(round(0.5 * _TRAVEL_MEDIAN_S * fps)), 1)
    centre, _ = person_centres(points)
    mine = track_of == walker
    lo, hi = int(frame_of[mine].min()), int(frame_of[mine].max())
    reach = travel_range_px(centre[mine, 0], half)
    found = []
    for k in np.unique(track_of[~mine]).tolist():
        own = track_of == k
        first, last = int(frame_of[own].min()), int(frame_of[own].max())
        travel = travel_range_px(centre[own, 0], half)
        if (last < lo or first > hi) and travel >= min_fraction * reach > 0:
            found.append((int(k), first, last, travel))
    return sorted(found, key=lambda t: t[1]), reach


def describe_other_walks(walks: list[tuple[int, int, int, float]], walker_travel_px: float
                         ) -> str:
    """Say in one line which walks were left out and what to do."""
    parts = ", ".join(f"frames {a}–{b} ({t:.0f} px)" for _, a, b, t in walks)
    return (f"{len(walks)} other walk(s) at other times left out ({parts}; the walker used "
            f"travels {walker_travel_px:.0f} px): one run uses one walk, the longest seen; "
            f"split the folder to use the other(s)")

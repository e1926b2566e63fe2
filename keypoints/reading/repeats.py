"""Repeated pictures: frame files whose keypoints are the previous file's, value for value.

A pose estimator run twice on the same picture gives the same keypoints to the last digit;
two pictures of a moving scene never do (25 keypoints × 3 values of every person). A video
up-sampled by repeating frames (15 → 30 fps) or a variable frame rate made constant (a phone:
now and then a frame repeats the previous one and the moment between is lost) shows the same
picture at two frame times: the second is a wrong time for those keypoints (a stance foot
"stops" for a frame, a moving one jumps). Such files are left out, their frames become gaps
(the tracking's gap filling interpolates them in time), and the count is said.
"""

from __future__ import annotations

import warnings

import numpy as np


def _rows_sorted(people: np.ndarray) -> np.ndarray:
    """Return the people (n, 3K) in a fixed order (a file's people order is arbitrary)."""
    return people[np.lexsort(people.T[::-1])] if len(people) > 1 else people


def repeated_files(arrays: list[np.ndarray]) -> np.ndarray:
    """Return which files (bool, one per file) repeat the previous file's people exactly.

    Parameters
    ----------
    arrays : list of ndarray, each (n_people, 3K)
        Each file's people as read, in frame order (a file without people repeats nothing).
        When every file repeats the first, none is flagged: one picture throughout is no
        video of a walk, and leaving out all but one file would only hide it.
    """
    out = np.zeros(len(arrays), dtype=bool)
    for i in range(1, len(arrays)):
        a, b = arrays[i], arrays[i - 1]
        out[i] = bool(len(a)) and a.shape == b.shape and \
            np.array_equal(_rows_sorted(a), _rows_sorted(b))
    with_people = np.flatnonzero([len(a) > 0 for a in arrays])
    if len(with_people) > 1 and out[with_people[1:]].all():
        out[:] = False  # one picture throughout (a still, a hand-made file): nothing to drop
    return out


def warn_repeated(source: str, frames: np.ndarray, total: int) -> None:
    """One warning naming how many of ``total`` frames repeated the previous picture."""
    if len(frames):
        first = ", ".join(map(str, frames[:5].tolist())) + (", …" if len(frames) > 5 else "")
        warnings.warn(f"{source}: {len(frames)} of {total} frames repeat the previous frame's "
                      f"keypoints exactly (frames {first}: a repeated picture, an up-sampled "
                      f"or variable-frame-rate video): left out, their times are the "
                      f"previous frame's", stacklevel=3)

"""Which moment of the walk each written frame shows: up-sampled and stuttering videos.

- **Up-sampled** (``repeat``): a 15 fps clip converted to 30 fps by repeating every frame: the
  pose estimator sees the same picture twice and gives the same keypoints.
- **Stutter** (``duplicate_rate``): a phone's variable frame rate converted to a constant one:
  now and then a frame repeats the previous picture and its own moment is lost (a duplicated
  and a dropped frame together).
"""

from __future__ import annotations

import numpy as np


def shown_frames(n: int, repeat: int, duplicate_rate: float,
                 rng: np.random.Generator) -> np.ndarray:
    """Return, for each of ``n`` video frames, the frame (n,) of the scene it shows.

    Parameters
    ----------
    n : int
        Frames in the video.
    repeat : int
        Each picture is shown this many times in a row (1: none repeated).
    duplicate_rate : float
        Probability that a frame shows the previous frame's picture instead of its own.
    rng : numpy Generator
    """
    shown = np.arange(n) - np.arange(n) % max(repeat, 1)
    if duplicate_rate > 0:
        dup = np.flatnonzero(rng.random(n) < duplicate_rate)
        dup = dup[dup > 0]
        shown[dup] = shown[dup - 1]
    return shown

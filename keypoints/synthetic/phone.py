"""What a phone clip adds to a still camera's: variable frame timing, a rolling shutter, zoom.

- **Variable frame rate** (VFR): a phone records each frame when its exposure is done, so the
  frame instants wander about the nominal grid; the decoder and OpenPose still write one file
  per frame, and the user gives the nominal ``--fps``. Here frame i is taken at
  ``(i + u_i) / fps`` with u_i uniform in ±``jitter`` (0.1: ±10 % of a frame), drawn from its
  own generator so the other draws of a seed stay the same.
- **Rolling shutter**: a CMOS sensor reads its rows one after the other over ``readout_s``
  (20–33 ms on phones), top to bottom, so a point in row y is seen ``readout_s · y / H`` after
  the frame's first row: a moving foot is skewed, the swing foot most.
- **Zoom**: a user pinching while filming: the picture scales about its centre, linearly in
  time by ``zoom`` over the clip (0.1: 10 % larger at the end).

Non-square pixels (an anamorphic 4:3 picture stretched to 16:9) are `CameraSpec.pixel_aspect`.
"""

from __future__ import annotations

import numpy as np

#: Offset of the seed of the frame-timing generator (a separate stream, so that adding VFR to a
#: spec does not change its noise, dropouts and swaps).
_TIMING_STREAM = 7_919


def frame_instants_s(n: int, fps: float, jitter: float, seed: int) -> np.ndarray:
    """Return the instants (s) the n frames are taken: ``(i + u_i) / fps``, |u_i| ≤ jitter.

    Parameters
    ----------
    n : int
        Frames.
    fps : float
        Nominal frame rate (Hz).
    jitter : float
        Half-width of the uniform timing error, in frames (0: the nominal grid). Below 0.5 the
        frames stay in time order.
    seed : int
        The sequence's seed (its own stream, `_TIMING_STREAM`).

    Returns
    -------
    ndarray, shape (n,)
    """
    t = np.arange(n) / fps
    if jitter <= 0:
        return t
    rng = np.random.default_rng([seed, _TIMING_STREAM])
    return t + rng.uniform(-jitter, jitter, n) / fps


def rolling_shutter(early_px: np.ndarray, late_px: np.ndarray, height_px: float
                    ) -> np.ndarray:
    """Blend each point between its projections at the frame's first and last row read.

    Parameters
    ----------
    early_px, late_px : ndarray, shape (n, K, 2)
        The points projected at the frame's instant and ``readout_s`` later (px).
    height_px : float
        The picture's height: row y is read at the fraction y / height of the readout.

    Returns
    -------
    ndarray, shape (n, K, 2)
        The points as the sensor records them (linear in time over the readout; the row is
        the early point's, clipped to the picture).
    """
    fraction = np.clip(early_px[..., 1:2] / height_px, 0.0, 1.0)
    return np.asarray(early_px + fraction * (late_px - early_px))


def zoomed(points_px: np.ndarray, t_s: np.ndarray, zoom: float,
           size_px: tuple[int, int]) -> np.ndarray:
    """Scale each frame's points (n, K, 2) about the picture's centre by 1 + zoom · t / t_end."""
    if not zoom:
        return points_px
    factor = 1.0 + zoom * (t_s - t_s[0]) / max(float(t_s[-1] - t_s[0]), 1e-9)
    centre = 0.5 * np.asarray(size_px, dtype=float)
    return np.asarray(centre + factor[:, None, None] * (points_px - centre))

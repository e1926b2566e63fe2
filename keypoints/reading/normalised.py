"""Normalised keypoint coordinates (OpenPose ``--keypoint_scale 3`` or ``4``) back to pixels.

With ``--keypoint_scale 3`` OpenPose writes x / width and y / height, in [0, 1]; with ``4``
the same mapped to [−1, 1]. No pixel coordinate of a real picture lies within ±1.05 of the
origin for every keypoint, so such files are recognised. Their two axes are scaled by
different lengths (a 16:9 picture squeezes x by 1080/1920 against y): read as pixels, every
leg segment would change length as it turns, and heights, angles and the foot would be
wrong. The picture's aspect ratio comes from the video when one is given; else it is the
ratio that keeps the thigh, shank and foot segments their own lengths as they rotate (the
median absolute spread of each segment's log length, summed, is smallest), taken to the
nearest common video ratio (16:9, 4:3, 1:1, 3:4, 9:16) within 8 %. The coordinates are then
put on a picture ``NOMINAL_HEIGHT_PX`` high (the metres come from the leg length, not from
the pixel size), and the note says so.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from keypoints.reading.layouts import Layout

NOMINAL_HEIGHT_PX = 1080.0
_BOUND = 1.05  # normalised coordinates: every one within this of 0 (a keypoint just outside)
_COMMON = {"16:9": 16 / 9, "4:3": 4 / 3, "1:1": 1.0, "3:4": 3 / 4, "9:16": 9 / 16}
_SNAP = 0.08
_SEGMENTS = (("Hip", "Knee"), ("Knee", "Ankle"), ("Heel", "BigToe"), ("Ankle", "Heel"))
_GRID = np.exp(np.linspace(np.log(0.25), np.log(4.0), 801))


def is_normalised(points: np.ndarray) -> bool:
    """Whether every seen coordinate (points (N, K, 3), NaN missing) lies within ±1.05."""
    xy = points[..., :2]
    seen = xy[np.isfinite(xy)]
    return bool(seen.size) and float(np.max(np.abs(seen))) <= _BOUND


def leg_aspect_ratio(points: np.ndarray, layout: Layout) -> float:
    """Return the width / height ratio that keeps the leg and foot segments their lengths (see top).

    Parameters
    ----------
    points : ndarray, shape (N, K, 3)
        Normalised keypoints of every person, NaN where missing.
    layout : Layout
    """
    cost = np.zeros(len(_GRID))
    for side in "LR":
        for a, b in _SEGMENTS:
            if not (layout.has(side + a) and layout.has(side + b)):
                continue
            d = points[:, layout.index(side + a), :2] - points[:, layout.index(side + b), :2]
            d = d[np.isfinite(d).all(axis=1) & (np.abs(d).sum(axis=1) > 0)]
            if len(d) < 10:
                continue
            log_len = 0.5 * np.log((_GRID[:, None] * d[None, :, 0]) ** 2 + d[None, :, 1] ** 2)
            cost += np.median(np.abs(log_len - np.median(log_len, axis=1, keepdims=True)), axis=1)
    return float(_GRID[int(np.argmin(cost))]) if cost.any() else 16 / 9


def common_ratio(estimate: float) -> tuple[float, str]:
    """Return the nearest common video ratio within 8 % (log), else the estimate: (ratio, name)."""
    name, ratio = min(_COMMON.items(), key=lambda kv: abs(math.log(kv[1] / estimate)))
    if abs(math.log(ratio / estimate)) <= _SNAP:
        return ratio, name
    return estimate, f"{estimate:.3f}:1"


def video_size_px(video: Path) -> tuple[int, int] | None:
    """(width, height) of a video read with OpenCV, or None when it cannot be read."""
    import cv2

    capture = cv2.VideoCapture(str(video))
    try:
        size = (int(capture.get(cv2.CAP_PROP_FRAME_WIDTH)),
                int(capture.get(cv2.CAP_PROP_FRAME_HEIGHT))) if capture.isOpened() else (0, 0)
    finally:
        capture.release()
    return size if min(size) > 0 else None


def to_pixels(points: np.ndarray, layout: Layout, video: Path | str | None = None
              ) -> tuple[np.ndarray, str | None]:
    """Return the keypoints in pixels and a note, or them unchanged and None (not normalised).

    Parameters
    ----------
    points : ndarray, shape (N, K, 3)
        x, y, confidence; NaN where missing.
    layout : Layout
    video : path, optional
        The source video: its frame size gives the ratio (and the pixel size).
    """
    if not is_normalised(points):
        return points, None
    size = video_size_px(Path(video)) if video is not None else None
    if size is not None:
        width, height = float(size[0]), float(size[1])
        how = f"the video's {size[0]} × {size[1]} px"
    else:
        estimate = leg_aspect_ratio(points, layout)
        ratio, name = common_ratio(estimate)
        height, width = NOMINAL_HEIGHT_PX, NOMINAL_HEIGHT_PX * ratio
        how = (f"aspect ratio {name} (the leg segments' lengths give {estimate:.2f}), on a "
               f"{width:.0f} × {height:.0f} px picture")
    out = points.copy()
    signed = bool(np.nanmin(points[..., :2]) < 0)  # --keypoint_scale 4: [-1, 1]
    shift = 1.0 if signed else 0.0
    span = 2.0 if signed else 1.0
    out[..., 0] = (points[..., 0] + shift) / span * width
    out[..., 1] = (points[..., 1] + shift) / span * height
    scale = 4 if signed else 3
    return out, (f"normalised coordinates (OpenPose --keypoint_scale {scale}) put back on "
                 f"pixels with {how}")

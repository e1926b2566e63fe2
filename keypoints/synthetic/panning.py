"""A camera that pans to follow the walker (handheld): the whole picture moves, per frame.

The camera turns about its centre (yaw) toward the walker's hip with a first-order lag, plus a
handheld wobble (a random walk, low-passed by the same lag). ``follow`` = 1 keeps the hip near
the picture's centre: a stance foot is then not still in the image, it moves back at about the
walking speed. `Projector` projects per frame with that frame's yaw; a fixed camera is one
`CameraSpec.project` call.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from keypoints.synthetic.camera import CameraSpec

_LAG_S = 0.3  # the operator's reaction time constant
_WOBBLE_RAD_S = 0.02  # handheld: random-walk yaw rate SD per √s


def pan_yaw_rad(hip_x_m: np.ndarray, cam: CameraSpec, fps: float, follow: float,
                rng: np.random.Generator) -> np.ndarray:
    """Return the camera's yaw (n,) rad per frame, panning after the hip.

    Parameters
    ----------
    hip_x_m : ndarray, shape (n,)
        The walker's hip X (world, m) per frame.
    cam : CameraSpec
        The camera at rest (its own ``yaw_rad`` is where it starts from).
    fps : float
        Frame rate (Hz).
    follow : float
        Fraction of the angle to the hip the operator turns through (1: keeps it centred).
    rng : numpy Generator
    """
    aim = cam.aim_x_m()
    target = cam.yaw_rad - follow * np.arctan2(hip_x_m - aim, cam.distance_m)
    gain = 1.0 - np.exp(-1.0 / (fps * _LAG_S))
    wobble = np.cumsum(rng.normal(0.0, _WOBBLE_RAD_S / np.sqrt(fps), len(hip_x_m)))
    yaw = np.empty(len(hip_x_m))
    yaw[0] = target[0]
    for i in range(1, len(yaw)):
        yaw[i] = yaw[i - 1] + gain * (target[i] - yaw[i - 1])
    return yaw + wobble - wobble[0]


@dataclass(frozen=True)
class Projector:
    """Projects the walker's points with a fixed camera, or one yaw per frame (panning).

    Parameters
    ----------
    cam : CameraSpec
    yaw_rad : ndarray (n,) or None
        Per-frame yaw (`pan_yaw_rad`); None: the camera is still.
    """

    cam: CameraSpec
    yaw_rad: np.ndarray | None = None

    def project(self, points_m: np.ndarray) -> np.ndarray:
        """Project per-frame world points (n, ..., 3) to pixels (n, ..., 2)."""
        if self.yaw_rad is None:
            return self.cam.project(points_m)
        return np.stack([replace(self.cam, yaw_rad=float(y)).project(p)
                         for y, p in zip(self.yaw_rad, points_m, strict=True)])

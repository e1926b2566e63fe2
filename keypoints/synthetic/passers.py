"""Other people walking: a second walker in the same direction, a passer crossing in front.

- **A second walker** (``SequenceSpec.second_walker``) walks the same way behind the walking
  line (``SECOND_DEPTH_M`` farther from the camera), with another gait (shorter legs, quicker
  steps), centred where the camera looks at mid-recording: it starts behind the walker in the
  picture and overtakes it, so for a while it is hidden behind the walker's body.
- **A passer** (``SequenceSpec.crosser``) walks the other way between the camera and the walker
  (``CROSSER_DEPTH_M`` nearer), lined up with the walker's hip in the picture at mid-recording:
  for a dozen frames its body hides the walker's legs.

A person hides the points of a farther one that fall inside its silhouette: its trunk's image
box (neck, shoulders, hips) padded by ``_PAD_M`` of body at its own scale across and reaching
from the head to the lowest keypoint; a pose estimator does not see them.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from keypoints.synthetic.body import walker_points
from keypoints.synthetic.camera import CameraSpec
from keypoints.synthetic.gait import Gait, GaitSpec

SECOND_DEPTH_M = 1.2
CROSSER_DEPTH_M = 4.0  # 2 m from the camera: across the picture in ~2 s
_PAD_M = 0.3  # half a body across, arms and a leg's stride included
_TRUNK = ("Neck", "RShoulder", "LShoulder", "MidHip", "RHip", "LHip")
_BODY_M = 1.7  # head top to the feet, for the box's pad


def _person_m(gait: Gait, t_s: np.ndarray, direction: int, *, z_m: float, centre_x_m: float,
              mid: int) -> dict[str, np.ndarray]:
    """Return a person's keypoints (m, 3 each) walking at depth ``z_m``.

    The hip is at ``centre_x_m`` at frame ``mid``.
    """
    points = walker_points(gait, t_s + 0.17 * gait.spec.step_s, direction, 0.0, z0_m=z_m)
    shift = centre_x_m - float(points["MidHip"][mid, 0])
    return {name: p + [shift, 0.0, 0.0] for name, p in points.items()}


def passer_gait(walker: GaitSpec) -> Gait:
    """Return the other people's gait: 0.9 of the walker's leg, 0.85 of its step time."""
    return Gait(replace(walker, leg_length_m=0.9 * walker.leg_length_m,
                        step_s=0.85 * walker.step_s))


def second_walker_m(walker: GaitSpec, t_s: np.ndarray, direction: int, cam: CameraSpec
                    ) -> dict[str, np.ndarray]:
    """Return the second walker's keypoints (m, 3 each): the same way, farther, centred."""
    return _person_m(passer_gait(walker), t_s, direction, z_m=-SECOND_DEPTH_M,
                     centre_x_m=cam.aim_x_m(), mid=len(t_s) // 2)


def crosser_m(walker: GaitSpec, t_s: np.ndarray, direction: int, cam: CameraSpec,
              walker_hip_m: np.ndarray) -> dict[str, np.ndarray]:
    """Return the passer's keypoints (m, 3 each): the other way, nearer.

    In front of the walker's hip at mid-recording (on the same camera ray).
    """
    mid = len(t_s) // 2
    eye = np.array([0.0, cam.height_m, cam.distance_m])  # the camera centre (it yaws there)
    ray = walker_hip_m[mid] - eye
    at = eye + ray * (CROSSER_DEPTH_M - eye[2]) / ray[2]
    return _person_m(passer_gait(walker), t_s, -direction, z_m=CROSSER_DEPTH_M,
                     centre_x_m=float(at[0]), mid=mid)


def hidden_by(front_px: np.ndarray, back_px: np.ndarray, names: tuple[str, ...]
              ) -> np.ndarray:
    """Which points of a farther person (n, K, 2) fall inside a nearer one's silhouette.

    Parameters
    ----------
    front_px : ndarray, shape (n, K, 2)
        The nearer person's clean keypoints (px); NaN where not projected.
    back_px : ndarray, shape (n, K, 2)
        The farther person's keypoints (px).
    names : tuple of str
        The K keypoint names.

    Returns
    -------
    ndarray of bool, shape (n, K)
    """
    trunk = front_px[:, [names.index(p) for p in _TRUNK if p in names]]
    top, bottom = np.fmin.reduce(front_px[..., 1], axis=1), np.fmax.reduce(front_px[..., 1],
                                                                           axis=1)
    left, right = np.fmin.reduce(trunk[..., 0], axis=1), np.fmax.reduce(trunk[..., 0], axis=1)
    with np.errstate(invalid="ignore"):
        pad = _PAD_M * (bottom - top) / _BODY_M
        across = (back_px[..., 0] >= (left - pad)[:, None]) & \
            (back_px[..., 0] <= (right + pad)[:, None])
        along = (back_px[..., 1] >= top[:, None]) & (back_px[..., 1] <= bottom[:, None])
    return np.asarray(across & along)

"""Pinhole camera (OpenCV `cv2.projectPoints`) with yaw, pitch, roll, distance, height, distortion.

Barrel distortion is a wide action camera's: radial k1 < 0, so straight lines bow across the
picture. A camera pitched down (mounted high, looking at the walker) sees the floor as a plane at
an angle: the near and far legs' footfalls lie at different image heights.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, kw_only=True)
class CameraSpec:
    """A camera looking at the walker's sagittal plane (Z = 0) from Z = distance.

    Parameters
    ----------
    distance_m : float
        Distance from the camera centre to the sagittal plane.
    px_per_m : float
        Image scale on that plane without yaw; the focal length is px_per_m · distance.
    height_m : float
        Camera height above the ground.
    yaw_rad, roll_rad : float
        Rotation about the camera's vertical axis and about its optical axis.
    pitch_rad : float
        Rotation about the camera's horizontal axis, positive looking down (a high camera:
        give it ``height_m`` = hip height + distance · tan(pitch) to keep the walker centred).
    image_size_px : tuple of int
        (width, height); the principal point is the centre.
    k1 : float
        Radial distortion (OpenCV's first coefficient, on normalised coordinates x/z, y/z):
        a wide action camera has k1 ≈ −0.2. Where the radial map folds back
        (r² ≥ 1 / (3 |k1|), beyond the picture of a real lens) points are NaN.
    pixel_aspect : float
        Width over height of a pixel as the pose estimator sees it: x is stretched by this
        about the picture's centre (an anamorphic 4:3 picture shown 16:9: 4/3); 1: square.
    """

    distance_m: float = 6.0
    px_per_m: float = 300.0
    height_m: float = 0.9
    yaw_rad: float = 0.0
    roll_rad: float = 0.0
    pitch_rad: float = 0.0
    image_size_px: tuple[int, int] = (1920, 1080)
    k1: float = 0.0
    pixel_aspect: float = 1.0

    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return (rvec, tvec, camera matrix) for `cv2.projectPoints`."""
        import cv2

        base = np.diag([1.0, -1.0, -1.0])  # world X, Y up, Z toward camera → camera axes
        cy, sy = np.cos(self.yaw_rad), np.sin(self.yaw_rad)
        cr, sr = np.cos(self.roll_rad), np.sin(self.roll_rad)
        yaw = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
        roll = np.array([[cr, -sr, 0], [sr, cr, 0], [0, 0, 1]])
        cp, sp = np.cos(self.pitch_rad), np.sin(self.pitch_rad)
        pitch = np.array([[1, 0, 0], [0, cp, -sp], [0, sp, cp]])
        rot = roll @ pitch @ yaw @ base
        centre = np.array([0.0, self.height_m, self.distance_m])
        rvec, _ = cv2.Rodrigues(rot)
        focal = self.px_per_m * self.distance_m
        w, h = self.image_size_px
        matrix = np.array([[focal, 0, w / 2], [0, focal, h / 2], [0, 0, 1]])
        return rvec, -rot @ centre, matrix

    def project(self, points_m: np.ndarray) -> np.ndarray:
        """Project world points (..., 3) to pixels (..., 2); NaN behind the camera."""
        import cv2

        rvec, tvec, matrix = self.matrices()
        flat = points_m.reshape(-1, 3).astype(np.float64)
        dist = np.array([self.k1, 0.0, 0.0, 0.0]) if self.k1 else None
        image, _ = cv2.projectPoints(flat, rvec, tvec, matrix, dist)
        cam = (cv2.Rodrigues(rvec)[0] @ flat.T).T + tvec.ravel()
        image = image.reshape(-1, 2)
        image[cam[:, 2] <= 0] = np.nan
        if self.k1 < 0:  # beyond the fold the radial map turns back into the picture
            with np.errstate(invalid="ignore", divide="ignore"):
                r2 = (cam[:, 0] ** 2 + cam[:, 1] ** 2) / cam[:, 2] ** 2
            image[~(r2 < 1.0 / (3.0 * abs(self.k1)))] = np.nan
        if self.pixel_aspect != 1.0:
            centre = 0.5 * self.image_size_px[0]
            image[:, 0] = centre + self.pixel_aspect * (image[:, 0] - centre)
        return image.reshape(*points_m.shape[:-1], 2)

    def aim_x_m(self) -> float:
        """Return the X (m) of the walking line (Z = 0, camera height) at the image centre.

        0 without yaw; a yawed camera looks at the walk off its origin, and a walker centred
        there stays in the picture.
        """
        from scipy.optimize import brentq

        def column(x: float) -> float:
            u = self.project(np.array([[x, self.height_m, 0.0]]))[0, 0]
            return float(u - self.image_size_px[0] / 2)

        span = 0.9 * self.distance_m
        return float(brentq(column, -span, span, xtol=1e-9)) if self.yaw_rad else 0.0

    def inside(self, points_px: np.ndarray) -> np.ndarray:
        """Whether image points (..., 2) lie inside the picture (NaN: outside)."""
        w, h = self.image_size_px
        x, y = points_px[..., 0], points_px[..., 1]
        with np.errstate(invalid="ignore"):
            return np.asarray((x >= 0) & (x < w) & (y >= 0) & (y < h))

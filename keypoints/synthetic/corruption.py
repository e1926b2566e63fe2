"""What a pose estimator does to clean keypoints: jitter, dropouts, left/right swaps.

Jitter is Gaussian or, like MediaPipe's, heavy-tailed (Student t with ν degrees of freedom,
scaled to the requested SD), heavier on the foot points. Swaps exchange the left and right
labels of whole legs or of the feet only (ankle, heel, toes) for runs of 1–3 frames, starting
anywhere or, as in side views, only where the legs cross (mid-swing).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from keypoints.errors import ParameterError
from keypoints.synthetic.habits import ar1

_SWAP_PARTS = ("Hip", "Knee", "Ankle", "Heel", "BigToe", "SmallToe")
FOOT_POINTS = ("LHeel", "LBigToe", "LSmallToe", "RHeel", "RBigToe", "RSmallToe")


@dataclass(frozen=True, kw_only=True)
class Jitter:
    """Keypoint noise.

    Parameters
    ----------
    sd_px : float
        Standard deviation of each coordinate's noise (body points).
    foot_factor : float
        Multiplier of ``sd_px`` on the heel and toe keypoints.
    tail_dof : float or None
        Degrees of freedom ν > 2 of a Student t noise (heavy tails); None: Gaussian.
    corr_frames : float
        Correlation time of each coordinate's error in frames (AR(1), `habits.ar1`: the
        lag-k correlation exp(−k / corr_frames)); 0: white, independent frame to frame.
    """

    sd_px: float = 1.5
    foot_factor: float = 1.0
    tail_dof: float | None = None
    corr_frames: float = 0.0

    def __post_init__(self) -> None:
        """Check the ranges."""
        if self.sd_px < 0 or self.foot_factor < 0 or self.corr_frames < 0:
            raise ParameterError("Jitter: sd_px, foot_factor and corr_frames must be >= 0")
        if self.tail_dof is not None and not self.tail_dof > 2:
            raise ParameterError("Jitter: tail_dof must be > 2 (finite variance) or None")

    def sample(self, shape: tuple[int, ...], names: tuple[str, ...],
               rng: np.random.Generator) -> np.ndarray:
        """Noise (px) of shape (n, K, 2) for keypoints ``names`` (K of them), frames first."""
        if self.tail_dof is None:
            unit = rng.normal(0.0, 1.0, shape)
        else:
            nu = self.tail_dof
            unit = rng.standard_t(nu, shape) * np.sqrt((nu - 2) / nu)
        unit = ar1(unit, self.corr_frames)
        scale = np.array([self.foot_factor if n in FOOT_POINTS else 1.0 for n in names])
        return np.asarray(unit * self.sd_px * scale[:, None])


def swap_mask(n: int, rate: float, rng: np.random.Generator,
              allowed: np.ndarray | None = None) -> np.ndarray:
    """Frames with swapped labels: runs of 1–3 frames starting with probability ``rate``.

    Parameters
    ----------
    n : int
        Frames.
    rate : float
        Probability that a run starts at a frame.
    allowed : ndarray of bool, shape (n,), optional
        Frames where a run may start (e.g. where the legs cross).
    """
    mask = np.zeros(n, dtype=bool)
    starts = rng.random(n) < rate
    if allowed is not None:
        starts &= allowed
    for start in np.flatnonzero(starts):
        mask[start:start + int(rng.integers(1, 4))] = True
    return mask


def apply_swaps(points: np.ndarray, names: tuple[str, ...], whole: np.ndarray,
                feet: np.ndarray) -> np.ndarray:
    """Exchange left and right legs (frames ``whole``) or feet only (frames ``feet``)."""
    out = _swap(points, names, whole, _SWAP_PARTS)
    return _swap(out, names, feet, _SWAP_PARTS[2:])


def _swap(points: np.ndarray, names: tuple[str, ...], frames: np.ndarray,
          parts: tuple[str, ...]) -> np.ndarray:
    """Exchange the left and right keypoints ``parts`` in ``frames``."""
    out = points.copy()
    for part in parts:
        if "L" + part in names and "R" + part in names:
            li, ri = names.index("L" + part), names.index("R" + part)
            out[frames, li], out[frames, ri] = points[frames, ri], points[frames, li]
    return out


def corrupt(points_px: np.ndarray, names: tuple[str, ...], jitter: Jitter, dropout: float,
            rng: np.random.Generator) -> np.ndarray:
    """Add jitter and a confidence; dropped and unprojectable keypoints become 0, 0, 0.

    Parameters
    ----------
    points_px : ndarray, shape (n, K, 2)
    names : tuple of str
        The K keypoint names.
    jitter : Jitter
    dropout : float
        Probability that a keypoint is missing.
    rng : numpy Generator

    Returns
    -------
    ndarray, shape (n, K, 3)
        x_px, y_px, confidence.
    """
    noisy = points_px + jitter.sample(points_px.shape, names, rng)
    conf = rng.uniform(0.5, 0.95, points_px.shape[:-1])
    out = np.concatenate([noisy, conf[..., None]], axis=-1)
    drop = (rng.random(points_px.shape[:-1]) < dropout) | ~np.isfinite(noisy).all(axis=-1)
    out[drop] = 0.0
    return out

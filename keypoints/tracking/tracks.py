"""`KeypointTracks`: the walker's cleaned keypoints (artifact of stage ``keypoints``).

The stage's artifact is not low-passed (``info.filter == NO_FILTER``); `smooth_tracks` returns
a low-passed copy, its ``info.filter`` naming the filter.

Files: ``tracks.csv`` (DESIGN §7: ``frame, t_s, track, keypoint, x_px, y_px, confidence`` plus
``x_raw_px, y_raw_px, filled``) and ``tracks.json`` (metadata).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Self

import numpy as np
import pandas as pd

from keypoints.artifact_io import check_shape, read_csv, read_json, write_csv, write_json
from keypoints.errors import ArtifactError
from keypoints.reading.layouts import get_layout

CSV_NAME = "tracks.csv"
JSON_NAME = "tracks.json"
NO_FILTER = "none"
"""``TrackInfo.filter`` of a track that is not low-passed (the ``keypoints`` stage's)."""
_COLUMNS = ("frame", "t_s", "track", "keypoint", "x_px", "y_px", "confidence", "x_raw_px",
            "y_raw_px", "filled")


@dataclass(frozen=True)
class TrackInfo:
    """How the track was obtained (written to ``tracks.json``).

    Attributes
    ----------
    layout : str
        Keypoint layout name.
    fps : float
        Frame rate in Hz; ``fps_source``: ``argument``, ``video:<name>`` or ``default``.
    fps_source : str
    track : int
        The chosen track's number; ``selection_reason`` says why, ``n_tracks`` of how many.
    selection_reason : str
    n_tracks : int
    swaps_corrected : int
        Frames whose leg labels were swapped back.
    outliers : int
        Coordinates rejected by the Hampel filter.
    frames_read : int
        Frame files read; ``skipped_files`` the unreadable ones skipped.
    skipped_files : tuple of str
    frame_step : int
        Frame-index step between samples.
    filter : str
        Low-pass method and settings, e.g. ``butterworth 6 Hz order 4``; `NO_FILTER` (``none``)
        for the ``keypoints`` stage's track.
    suspect_values : dict of str to int
        Suspect keypoints made missing at read time, by kind (``negative_confidence``,
        ``non_finite``, ``absurd_coordinate``) and the ``frames`` holding them.
    source_kind : str
        ``openpose`` (2-D keypoints, perspective) or ``trc`` / ``c3d`` (3-D markers projected on
        the sagittal plane: no perspective, the scale ``source_px_per_m`` known).
    source_px_per_m : float or None
        Pseudo-pixels per metre of a 3-D source; None for 2-D.
    source_notes : tuple of str
        How a 3-D source was mapped (markers, units, vertical, walking direction).
    camera_shake_px : float
        RMS (px) of the per-frame image offset shared by all keypoints that was taken out
        (`keypoints.tracking.shake`); 0.0: no camera shake found.
    repeated_frames : int
        Frame files left out because they repeat the previous file's keypoints exactly (a
        repeated picture: an up-sampled or variable-frame-rate video,
        `keypoints.reading.repeats`).
    held_points : int
        The walker's keypoints removed because they repeat the previous frame's exactly (a
        lost point held at its last value by the pose estimator, `keypoints.tracking.held`).
    """

    layout: str
    fps: float
    fps_source: str
    track: int
    selection_reason: str
    n_tracks: int
    swaps_corrected: int
    outliers: int
    frames_read: int
    skipped_files: tuple[str, ...]
    frame_step: int
    filter: str
    suspect_values: dict[str, int] = field(default_factory=dict)
    source_kind: str = "openpose"
    source_px_per_m: float | None = None
    source_notes: tuple[str, ...] = ()
    camera_shake_px: float = 0.0
    repeated_frames: int = 0
    held_points: int = 0

    @property
    def frames_skipped(self) -> int:
        """Number of unreadable frame files skipped."""
        return len(self.skipped_files)


@dataclass(frozen=True)
class KeypointTracks:
    """The walker's keypoints on a regular frame grid.

    Attributes
    ----------
    frame : ndarray of int, shape (n,)
        Frame index (regular grid, step ``info.frame_step``).
    t_s : ndarray, shape (n,)
        Time, frame / fps.
    xy_px : ndarray, shape (n, K, 2)
        Cleaned keypoints (swaps corrected, outliers removed, gaps ≤ max_gap_s filled, and
        low-passed unless ``info.filter`` is `NO_FILTER`), image frame, px; NaN where missing.
    xy_raw_px : ndarray, shape (n, K, 2)
        As read, after swap correction and with held points removed only.
    confidence : ndarray, shape (n, K)
        OpenPose confidence (NaN where missing).
    filled : ndarray of bool, shape (n, K)
        True where the cleaned value was interpolated (missing or outlier in the raw data).
    names : tuple of str
        Keypoint names, length K.
    info : TrackInfo
    """

    frame: np.ndarray
    t_s: np.ndarray
    xy_px: np.ndarray
    xy_raw_px: np.ndarray
    confidence: np.ndarray
    filled: np.ndarray
    names: tuple[str, ...]
    info: TrackInfo = field(repr=False)

    def __post_init__(self) -> None:
        n, k = len(self.frame), len(self.names)
        check_shape("frame", self.frame, (n,))
        check_shape("t_s", self.t_s, (n,))
        for name in ("xy_px", "xy_raw_px"):
            check_shape(name, getattr(self, name), (n, k, 2))
        check_shape("confidence", self.confidence, (n, k))
        check_shape("filled", self.filled, (n, k))
        if n < 2 or np.any(np.diff(self.frame) <= 0):
            raise ArtifactError("KeypointTracks: frames must be at least 2 and increasing")
        if not self.info.fps > 0:
            raise ArtifactError(f"KeypointTracks: fps must be > 0, got {self.info.fps}")
        if get_layout(self.info.layout).names != self.names:
            raise ArtifactError(f"KeypointTracks: names do not match layout {self.info.layout}")

    @property
    def rate_hz(self) -> float:
        """Sampling rate of the grid, fps / frame_step."""
        return self.info.fps / self.info.frame_step

    def point(self, name: str) -> np.ndarray:
        """Return the cleaned track of one keypoint, shape (n, 2), px."""
        return self.xy_px[:, self.names.index(name)]

    def save(self, directory: Path) -> None:
        """Write ``tracks.csv`` and ``tracks.json`` into ``directory``."""
        directory.mkdir(parents=True, exist_ok=True)
        n, k = len(self.frame), len(self.names)
        write_csv(directory / CSV_NAME, {
            "frame": np.repeat(self.frame, k), "t_s": np.repeat(self.t_s, k),
            "track": self.info.track, "keypoint": np.tile(np.array(self.names), n),
            "x_px": self.xy_px[..., 0].ravel(), "y_px": self.xy_px[..., 1].ravel(),
            "confidence": self.confidence.ravel(), "x_raw_px": self.xy_raw_px[..., 0].ravel(),
            "y_raw_px": self.xy_raw_px[..., 1].ravel(), "filled": self.filled.ravel(),
        })
        write_json(directory / JSON_NAME, {**asdict(self.info), "keypoints": list(self.names)})

    @classmethod
    def load(cls, directory: Path) -> Self:
        """Read an artifact written by `save`."""
        meta = read_json(directory / JSON_NAME)
        names = tuple(meta.pop("keypoints", ()))
        try:
            info = TrackInfo(**{**meta, "skipped_files": tuple(meta["skipped_files"]),
                                "source_notes": tuple(meta.get("source_notes", ()))})
        except (TypeError, KeyError) as exc:
            raise ArtifactError(f"{directory / JSON_NAME}: bad metadata ({exc})") from None
        table = read_csv(directory / CSV_NAME, _COLUMNS)
        return cls(**_arrays_from_table(table, names, directory / CSV_NAME), names=names,
                   info=info)


def _arrays_from_table(table: pd.DataFrame, names: tuple[str, ...], path: Path
                       ) -> dict[str, np.ndarray]:
    """Rebuild the (n, K) arrays from the tidy table."""
    frames, row = np.unique(table["frame"].to_numpy(), return_inverse=True)
    lookup = {name: i for i, name in enumerate(names)}
    col = table["keypoint"].map(lookup).to_numpy()
    if np.any(pd.isna(col)) or len(table) != len(frames) * len(names):
        raise ArtifactError(f"{path}: rows do not form a frame × keypoint grid")
    col = col.astype(np.int64)

    def grid(values: str, dtype: type = float) -> np.ndarray:
        out: np.ndarray = np.empty((len(frames), len(names)), dtype=dtype)
        out[row, col] = table[values].to_numpy(dtype=dtype)
        return out

    t_s = np.empty(len(frames))
    t_s[row] = table["t_s"].to_numpy(dtype=float)
    return {
        "frame": frames.astype(np.int64), "t_s": t_s,
        "xy_px": np.stack([grid("x_px"), grid("y_px")], axis=-1),
        "xy_raw_px": np.stack([grid("x_raw_px"), grid("y_raw_px")], axis=-1),
        "confidence": grid("confidence"), "filled": grid("filled", bool),
    }

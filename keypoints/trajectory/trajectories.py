"""`StanceTrajectories`: per-stance ankle paths and their mean (artifact of stage ``trajectory``).

Files (DESIGN §7): ``stances.csv`` (``stance, leg, t_s, x_m, y_m, leg_angle_rad``), ``mean.csv``
(``phase, x_m, y_m, leg_angle_rad, x_sd_m, y_sd_m`` plus ``leg_angle_sd_rad``) and
``trajectory.json`` (scale, direction, ground line, stance count, filter).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any, Self

import numpy as np
import pandas as pd

from keypoints.artifact_io import FLOAT_FORMAT, check_shape, read_csv, read_json, write_json
from keypoints.errors import ArtifactError

STANCES_CSV = "stances.csv"
MEAN_CSV = "mean.csv"
JSON_NAME = "trajectory.json"
_STANCE_COLUMNS = ("stance", "leg", "t_s", "x_m", "y_m", "leg_angle_rad")
_MEAN_COLUMNS = ("phase", "x_m", "y_m", "leg_angle_rad", "x_sd_m", "y_sd_m", "leg_angle_sd_rad")


@dataclass(frozen=True)
class Stance:
    """One complete stance: the ankle in the ground frame and the stance-leg angle.

    Attributes
    ----------
    index : int
        Stance number, in order of heel strike.
    leg : str
        ``"L"`` or ``"R"``.
    t_s : ndarray, shape (m,)
        Sample times, heel strike first, toe-off last.
    x_m : ndarray, shape (m,)
        Ankle x along the walk from the stance's first sample.
    y_m : ndarray, shape (m,)
        Ankle height above the ground.
    leg_angle_rad : ndarray, shape (m,)
        Hip–ankle line from the ground normal, positive with the hip ahead (DESIGN §2).
    """

    index: int
    leg: str
    t_s: np.ndarray
    x_m: np.ndarray
    y_m: np.ndarray
    leg_angle_rad: np.ndarray

    def __post_init__(self) -> None:
        m = len(self.t_s)
        for name in ("x_m", "y_m", "leg_angle_rad"):
            check_shape(f"stance {self.index} {name}", getattr(self, name), (m,))
        if m < 2 or np.any(np.diff(self.t_s) <= 0) or self.leg not in ("L", "R"):
            raise ArtifactError(f"stance {self.index}: needs ≥ 2 increasing times, leg L or R")

    @property
    def duration_s(self) -> float:
        """Time from heel strike to toe-off."""
        return float(self.t_s[-1] - self.t_s[0])


@dataclass(frozen=True)
class MeanTrajectory:
    """The stances resampled on stance phase 0..1 and averaged (the input of ``fit_foot``).

    Attributes
    ----------
    phase : ndarray, shape (p,)
        0 at heel strike, 1 at toe-off.
    x_m, y_m, leg_angle_rad : ndarray, shape (p,)
        Mean ankle x (from heel strike), height and leg angle.
    x_sd_m, y_sd_m, leg_angle_sd_rad : ndarray, shape (p,)
        Standard deviation across stances (0 with one stance).
    stance_count : int
        Stances averaged (≥ 1; `StanceTrajectories` sets it to its own count), so that
        ``fit_foot`` can take sd/√stance_count as the mean's standard error.
    """

    phase: np.ndarray
    x_m: np.ndarray
    y_m: np.ndarray
    leg_angle_rad: np.ndarray
    x_sd_m: np.ndarray
    y_sd_m: np.ndarray
    leg_angle_sd_rad: np.ndarray
    stance_count: int = 1

    def __post_init__(self) -> None:
        p = len(self.phase)
        for name in _MEAN_COLUMNS[1:]:
            check_shape(f"mean {name}", getattr(self, name), (p,))
        if p < 2 or np.any(np.diff(self.phase) <= 0):
            raise ArtifactError("mean trajectory: phase must have ≥ 2 increasing values")
        if self.stance_count < 1:
            raise ArtifactError("mean trajectory: stance_count must be ≥ 1")


@dataclass(frozen=True)
class TrajectoryInfo:
    """How the trajectories were obtained (``trajectory.json``).

    Attributes
    ----------
    px_per_m : float
        Image scale (mean over legs when scaled per leg).
    px_per_m_by_leg : dict of str to float
    scale_method : str
        How the scale was chosen, e.g. ``stance leg length → robot leg length 0.98 m``.
    leg_length_px_by_leg : dict of str to float
        Median stance-leg (hip–ankle) length in px.
    direction : str
        ``left_to_right`` or ``right_to_left``: the direction most stances used walk in (a
        tie: the first stance's). Each stance is mirrored by its own direction (its
        ``stance_events`` ``direction``) so x is forward; a clip walked there and back uses
        the forward stances of both ways (`stances_by_direction`), and ``ground_slope_rad``
        and ``vertical_tilt_rad`` are signed in this direction's frame.
    ground_slope_rad : float
        Ground line angle in the image removed by the rotation.
    ground_offset_px : dict of str to float
        Ground intercepts per leg (forward-up px).
    ground_points : int
        Contact samples in the ground fit.
    stance_count : int
    filter : str
        The low-pass of the track (``none``: the trajectory stage reads the unfiltered track)
        and how each stance was smoothed within itself, e.g. ``none; within each stance:
        rigid_foot``.
    fps : float
    stance_events : list of dict
        Per stance used: ``stance``, ``leg``, ``direction``, ``heel_strike_frame``,
        ``toe_off_frame`` (frame numbers), ``heel_strike_method`` and ``toe_off_method`` (which
        rule decided and on which foot point), ``zeni_heel_strike_offset_frames`` and
        ``zeni_toe_off_offset_frames`` (Zeni et al. 2008 minus the decided event; null when
        Zeni's extreme is unclear or the layout has no heel/toe), ``px_per_m`` (the stance's
        own scale), ``noise_sd_m``, ``smoothing``, ``footfall_floor_m`` (the footfall's own
        floor above the leg's ground line, 0 when consistent with it; `local_ground`) and
        ``nonrigid_samples_dropped`` (foot keypoint samples no rigid foot gives;
        `rigid_consistency`), ``off_contact_samples_cut`` ([first, last]: 0 or 1 sample cut at
        the heel-strike and the toe-off end, taken with the foot in the air; `contact_ends`).
    excluded_stances : list of dict
        Footfalls left out: ``leg``, ``kind`` (``backward``, ``standing``, ``shuffle``,
        ``incomplete``; ``unseen``: walking forward, but its ankle or hip seen in too few
        samples to fuse; ``border``: shorter than a stance and cut by the edge of the seen
        data, the picture's or the recording's; ``short``: planted, inside the seen data,
        for under ``min_stance_s``), ``first_frame``, ``last_frame``, in frame order.
    scale_spread : float
        (max − min) / median of the stances' px per m.
    vertical_tilt_rad : float
        Lean of the true vertical from the ground line's normal, taken out by a shear (the
        floor line's perspective tilt under a yawed camera; `with_vertical`).
    stances_by_direction : dict of str to int
        How many stances used walk ``left_to_right`` and ``right_to_left``.
    """

    px_per_m: float
    px_per_m_by_leg: dict[str, float]
    scale_method: str
    leg_length_px_by_leg: dict[str, float]
    direction: str
    ground_slope_rad: float
    ground_offset_px: dict[str, float]
    ground_points: int
    stance_count: int
    filter: str
    fps: float
    stance_events: list[dict[str, Any]] = field(default_factory=list)
    excluded_stances: list[dict[str, Any]] = field(default_factory=list)
    scale_spread: float = 0.0
    vertical_tilt_rad: float = 0.0
    stances_by_direction: dict[str, int] = field(default_factory=dict)


def mean_trajectory(stances: tuple[Stance, ...], n_phase: int) -> MeanTrajectory:
    """Resample every stance on phase 0..1 (linear in time) and average.

    x is taken from each stance's heel-strike sample, so the mean starts at x = 0.
    """
    phase = np.linspace(0.0, 1.0, n_phase)
    curves = []
    for s in stances:
        ph = (s.t_s - s.t_s[0]) / (s.t_s[-1] - s.t_s[0])
        good = np.isfinite(s.x_m) & np.isfinite(s.y_m) & np.isfinite(s.leg_angle_rad)
        curves.append([np.interp(phase, ph[good], v[good])
                       for v in (s.x_m, s.y_m, s.leg_angle_rad)])
    stack = np.array(curves)  # (stances, 3, p)
    mean = stack.mean(axis=0)
    sd = stack.std(axis=0, ddof=1) if len(stances) > 1 else np.zeros_like(mean)
    return MeanTrajectory(phase=phase, x_m=mean[0], y_m=mean[1], leg_angle_rad=mean[2],
                          x_sd_m=sd[0], y_sd_m=sd[1], leg_angle_sd_rad=sd[2])


@dataclass(frozen=True)
class StanceTrajectories:
    """Every complete stance and their mean.

    Attributes
    ----------
    stances : tuple of Stance
    mean : MeanTrajectory
        Has ``x_m``, ``y_m``, ``leg_angle_rad`` (and ``phase``): the input of ``fit_foot``.
    info : TrajectoryInfo
    """

    stances: tuple[Stance, ...]
    mean: MeanTrajectory
    info: TrajectoryInfo = field(repr=False)

    def __post_init__(self) -> None:
        if not self.stances or self.info.stance_count != len(self.stances):
            raise ArtifactError("StanceTrajectories: stance_count must equal the stances (≥ 1)")
        if not self.info.px_per_m > 0:
            raise ArtifactError(f"StanceTrajectories: px_per_m must be > 0, got "
                                f"{self.info.px_per_m}")
        if self.mean.stance_count != len(self.stances):  # the mean averages these stances
            object.__setattr__(self, "mean", replace(self.mean, stance_count=len(self.stances)))

    def save(self, directory: Path) -> None:
        """Write ``stances.csv``, ``mean.csv`` and ``trajectory.json`` into ``directory``."""
        directory.mkdir(parents=True, exist_ok=True)
        rows = pd.concat([pd.DataFrame({"stance": s.index, "leg": s.leg, "t_s": s.t_s,
                                        "x_m": s.x_m, "y_m": s.y_m,
                                        "leg_angle_rad": s.leg_angle_rad})
                          for s in self.stances], ignore_index=True)
        rows.to_csv(directory / STANCES_CSV, index=False, float_format=FLOAT_FORMAT)
        mean = pd.DataFrame({c: getattr(self.mean, c) for c in _MEAN_COLUMNS})
        mean.to_csv(directory / MEAN_CSV, index=False, float_format=FLOAT_FORMAT)
        write_json(directory / JSON_NAME, asdict(self.info))

    @classmethod
    def load(cls, directory: Path) -> Self:
        """Read an artifact written by `save`."""
        meta: dict[str, Any] = read_json(directory / JSON_NAME)
        try:
            info = TrajectoryInfo(**meta)
        except TypeError as exc:
            raise ArtifactError(f"{directory / JSON_NAME}: bad metadata ({exc})") from None
        rows = read_csv(directory / STANCES_CSV, _STANCE_COLUMNS)
        stances = tuple(
            Stance(index=int(k),  # type: ignore[arg-type]
                   leg=str(g["leg"].iloc[0]), t_s=g["t_s"].to_numpy(float),
                   x_m=g["x_m"].to_numpy(float), y_m=g["y_m"].to_numpy(float),
                   leg_angle_rad=g["leg_angle_rad"].to_numpy(float))
            for k, g in rows.groupby("stance", sort=True))
        table = read_csv(directory / MEAN_CSV, _MEAN_COLUMNS)
        columns: dict[str, Any] = {c: table[c].to_numpy(float) for c in _MEAN_COLUMNS}
        mean = MeanTrajectory(**columns, stance_count=info.stance_count)
        return cls(stances=stances, mean=mean, info=info)

"""What the analysis of a synthetic sequence should recover (written as ``truth.json``)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from keypoints.synthetic.foot import foot_keypoints_cs2
from keypoints.synthetic.gait import Gait
from keypoints.synthetic.rolling import profile_points, roll


@dataclass(frozen=True)
class StanceTruth:
    """One complete forward stance.

    Attributes
    ----------
    leg : str
        ``"L"`` or ``"R"``.
    heel_strike_s, toe_off_s : float
        Clock times (frame / fps) when the foot's lowest point reaches the ground and when the
        toe leaves it.
    heel_strike_frame, toe_off_frame : int
        The frames nearest to them.
    direction : int
        +1 if the walker goes left → right in the image during the stance (it flips at a turn).
    """

    leg: str
    heel_strike_s: float
    toe_off_s: float
    heel_strike_frame: int
    toe_off_frame: int
    direction: int = 1


@dataclass(frozen=True)
class Truth:
    """What the analysis should recover.

    Attributes
    ----------
    px_per_m : float
        Nominal image scale on the sagittal mid-plane (no yaw, at the camera distance).
    stances : list of (leg, t_start_s, t_end_s)
        Complete forward stances inside the recording (heel strike → toe-off, clock times; both
        events at least 0.1 s inside it).
    theta_range_rad : (float, float)
        Leg angle at heel strike and toe-off.
    direction : int
        +1: forward walking goes left → right in the image.
    leg_length_m : float
        Thigh + shank.
    swapped_frames : int
        Frames written with swapped leg labels (whole legs or feet only).
    foot : footdesign.FootProfile or ndarray (n, 2)
    gait : Gait
    clock_s, phase_s : ndarray
        The time warp on a fine grid: gait time φ at clock time t (frame / fps).
    events : list of StanceTruth
        The stances of ``stances`` with their frames.
    px_per_m_frame : dict of str → ndarray (n,)
        Per leg and frame: image length of thigh + shank (noise-free, px) / their length (m).
    segments : list of (kind, first_frame, last_frame)
        Walking, standing, turning and backward-walking frame ranges (``walk`` alone for a
        plain walk).
    """

    px_per_m: float
    stances: list[tuple[str, float, float]]
    theta_range_rad: tuple[float, float]
    direction: int
    leg_length_m: float
    swapped_frames: int
    foot: Any = field(repr=False)
    gait: Gait | None = field(default=None, repr=False, compare=False)
    clock_s: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    phase_s: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    events: list[StanceTruth] = field(default_factory=list)
    px_per_m_frame: dict[str, np.ndarray] = field(default_factory=dict, repr=False)
    segments: list[tuple[str, int, int]] = field(default_factory=list)

    def phase(self, t_s: np.ndarray) -> np.ndarray:
        """Gait time φ (s) at clock times ``t_s``."""
        return np.interp(np.asarray(t_s, dtype=float), self.clock_s, self.phase_s)

    def _gait(self) -> Gait:
        if self.gait is None:
            raise ValueError("truth without a gait model")
        return self.gait

    def sagittal(self, leg: str, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Return the true ankle and hip (m, 2) in the ground frame at clock times ``t_s``.

        x is forward along the walk (absolute), y up.
        """
        phase = self.phase(t_s)
        ankle = self._gait().leg(0 if leg == "R" else 1, phase).ankle_m
        return ankle, self._gait().hip(phase)

    def foot_angle(self, leg: str, t_s: np.ndarray) -> np.ndarray:
        """Return the true foot angle γ (rad) at clock times (= the leg angle in stance)."""
        return self._gait().leg(0 if leg == "R" else 1, self.phase(t_s)).gamma_rad

    def leg_angle(self, leg: str, t_s: np.ndarray) -> np.ndarray:
        """Return the true hip–ankle angle (DESIGN §2 sign) at clock times."""
        ankle, hip = self.sagittal(leg, t_s)
        return np.arctan2(hip[:, 0] - ankle[:, 0], hip[:, 1] - ankle[:, 1])

    def ankle_curve(self, n: int = 2001) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return the stance ankle path and leg angle over a stance, x from heel strike.

        Returns
        -------
        x_m, y_m, leg_angle_rad : ndarray, shape (n,)
        """
        theta = np.linspace(*self.theta_range_rad, n)
        r = roll(self.foot, theta)
        return r.ankle_x_m - r.ankle_x_m[0], r.ankle_y_m, theta

    def stance_path(self, event: StanceTruth, fps: float) -> dict[str, Any]:
        """Return the stance's frames, ankle (x from heel strike, y up; m), leg angle and scale.

        ``px_per_m`` and ``px_per_m_sd`` are the mean and SD of the leg's `px_per_m_frame`
        over the stance frames.
        """
        frames = np.arange(int(np.ceil(event.heel_strike_s * fps - 1e-9)),
                           int(np.floor(event.toe_off_s * fps + 1e-9)) + 1)
        ankle, _ = self.sagittal(event.leg, frames / fps)
        start, _ = self.sagittal(event.leg, np.array([event.heel_strike_s]))
        scale = self.px_per_m_frame[event.leg][frames] if self.px_per_m_frame else \
            np.full(len(frames), self.px_per_m)
        return {"frame": frames.tolist(), "x_m": (ankle[:, 0] - start[0, 0]).tolist(),
                "y_m": ankle[:, 1].tolist(),
                "leg_angle_rad": self.leg_angle(event.leg, frames / fps).tolist(),
                "px_per_m": float(np.mean(scale)), "px_per_m_sd": float(np.std(scale))}

    def to_json(self, fps: float) -> dict[str, Any]:
        """Return the ``truth.json`` content (besides the frame rate and layout)."""
        return {
            "px_per_m": self.px_per_m, "direction": self.direction,
            "leg_length_m": self.leg_length_m, "theta_range_rad": list(self.theta_range_rad),
            "stances": [{"leg": e.leg, "t_start_s": e.heel_strike_s, "t_end_s": e.toe_off_s,
                         "heel_strike_frame": e.heel_strike_frame,
                         "toe_off_frame": e.toe_off_frame, "direction": e.direction,
                         **self.stance_path(e, fps)}
                        for e in self.events],
            "swapped_frames": self.swapped_frames,
            "px_per_m_frame": {leg: v.tolist() for leg, v in self.px_per_m_frame.items()},
            "segments": [{"kind": k, "first_frame": a, "last_frame": b}
                         for k, a, b in self.segments],
            "foot_xy_m": profile_points(self.foot).tolist(),
            "foot": {**foot_summary(self.foot), "keypoints_cs2_m": dict(zip(
                ("Heel", "BigToe", "SmallToe"),
                foot_keypoints_cs2(self.foot, self.theta_range_rad, None if self.gait is None else
                                   self.gait.spec.keypoint_offsets_m).tolist(), strict=True))},
        }


def foot_summary(foot: Any) -> dict[str, Any]:
    """Length, ankle height, heel and toe ends and roll range of a foot (DESIGN §7 names)."""
    xy = profile_points(foot)
    heel, toe = xy[int(np.argmin(xy[:, 0]))], xy[int(np.argmax(xy[:, 0]))]
    out: dict[str, Any] = {"foot_length_m": float(toe[0] - heel[0]),
                           "ankle_height_m": float(-xy[:, 1].min()),
                           "heel_xy_m": heel.tolist(), "toe_xy_m": toe.tolist()}
    if hasattr(foot, "roll_range_rad"):
        out["gamma_roll_start_rad"], out["gamma_roll_end_rad"] = foot.roll_range_rad
    return out

"""A catalogue of named, seeded synthetic sequences: each hostile condition alone and together.

``case(name, seed)`` returns a `SequenceSpec`. The base (``human_foot``) is a human-like foot
(`FOOT_VARIANTS["human"]`, paper Fig. 5) on straight legs (`Motion.straight`), seen square-on
by a pinhole camera 6 m away at 250 px/m, legs on the walking line, 1 px Gaussian noise, no
swaps, dropouts or bystander, keypoints outside the picture missing, 30 fps, 4.2 s (7 complete
stances, all in the picture). Every other case changes one thing (its name says what), except
``treadmill`` (the walker stays in place while the ground slides back: deliberately wrong) and
``everything``: a person (knee flexion, double support), camera yaw 6° and roll 2°, legs
±0.1 m off the walking line, 2 px heavy-tailed jitter (1.5× on the feet), whole-leg and
feet-only swaps where the legs cross, dropouts, a bystander, walking right → left.
"""

from __future__ import annotations

from dataclasses import replace
from functools import lru_cache
from typing import Any

import numpy as np

from keypoints.errors import ParameterError
from keypoints.synthetic.camera import CameraSpec
from keypoints.synthetic.foot import (
    DETECTOR_OFFSETS_M,
    FOOT_VARIANTS,
    SHOE_OFFSETS_M,
    human_foot,
)
from keypoints.synthetic.motion import Motion
from keypoints.synthetic.rolling import circle_profile
from keypoints.synthetic.sequence import SequenceSpec
from keypoints.synthetic.warp import Warp


@lru_cache(maxsize=8)
def variant_foot(name: str) -> Any:
    """Return the `footdesign.FootProfile` of a named foot variant (built once)."""
    return human_foot(FOOT_VARIANTS[name])


def _mediapipe(sd_px: float) -> dict[str, Any]:
    """MediaPipe-like jitter: Student t (ν = 3) tails, 1.5× on the foot points."""
    return {"noise_px": sd_px, "noise_tail_dof": 3.0, "foot_noise_factor": 1.5}


_PX_PER_M = 250.0  # 6 m away, f = 1500 px (a 65° lens on 1920 × 1080): 6.6 m of walk in view
_CORRUPTION = {"swap_rate": 0.3, "lower_swaps": 0.5, "swaps_at_crossing": True,
               "dropout": 0.02, "frame_dropout": 0.01, "bystander": True}

#: Case name → what changes from the base (SequenceSpec fields; "foot" names a variant).
_CHANGES: dict[str, dict[str, Any]] = {
    "human_foot": {},
    "circle": {"foot": "circle"},
    "human_long": {"foot": "human_long"},
    "human_short": {"foot": "human_short"},
    "short_heel": {"foot": "short_heel"},
    "yaw": {"camera": CameraSpec(px_per_m=_PX_PER_M, yaw_rad=np.radians(6.0))},
    "roll": {"camera": CameraSpec(px_per_m=_PX_PER_M, roll_rad=np.radians(2.0))},
    "depth": {"leg_depth_m": 0.1},
    "approaching": {"camera": CameraSpec(yaw_rad=np.radians(8.0), distance_m=4.0,
                                         px_per_m=360.0, image_size_px=(2560, 1440))},
    "noise_1.5": _mediapipe(1.5),
    "noise_2": _mediapipe(2.0),
    "noise_3": _mediapipe(3.0),
    "fps_30": {"fps": 30.0},
    "fps_50": {"fps": 50.0},
    "fps_60": {"fps": 60.0},
    "right_to_left": {"direction": -1},
    "swaps": {"swap_rate": 0.3, "lower_swaps": 0.5, "swaps_at_crossing": True},
    "sticky_feet": {"motion": Motion.human(), "stick_m": 0.2, **_mediapipe(1.5)},
    "dropouts": {"dropout": 0.03, "frame_dropout": 0.02},
    "bystander": {"bystander": True},
    "knee_flexion": {"motion": Motion.human()},
    "variable_speed": {"motion": Motion.human(), "warp": Warp(speed_variation=0.15)},
    "standing_walking": {"motion": Motion.human(), "warp": Warp(segments=(
        ("stand", 1.0), ("walk", 3.5), ("stand", 0.8), ("back", 1.6)))},
    "turning": {"motion": Motion.human(), "warp": Warp(segments=(
        ("walk", 2.8), ("turn", 1.6), ("walk", 2.8)))},
    # There and back with the legs at their own depths, a yawed camera and jitter: after the
    # turn the near leg is the far one and the walker walks the other way across the yaw.
    "turning_depth": {"motion": Motion.human(), "leg_depth_m": 0.1,
                      "camera": CameraSpec(px_per_m=_PX_PER_M, yaw_rad=np.radians(6.0)),
                      "warp": Warp(segments=(("walk", 2.8), ("turn", 1.6), ("walk", 2.8))),
                      **_mediapipe(1.5)},
    "treadmill": {"motion": Motion.human(), "treadmill_m_s": 1.15},
    # Issue 9's stress conditions (tests/benchmarks/bench_stress.py runs them end to end).
    "fps_24": {"fps": 24.0},
    "fps_25": {"fps": 25.0},
    "far": {"camera": CameraSpec(distance_m=12.0, px_per_m=180.0), **_mediapipe(1.5)},
    "close": {"camera": CameraSpec(distance_m=3.0, px_per_m=500.0, height_m=1.0),
              **_mediapipe(1.5)},
    "entering_leaving": {"duration_s": 8.0},
    "shake": {"shake_px": 2.0, "drift_px": 8.0},
    "slow": {"motion": Motion.human(), "step_s": 0.74, "theta_start_rad": -0.26,
             "duration_s": 6.0},
    "fast": {"motion": Motion.human(double_support_s=0.03), "step_s": 0.46,
             "theta_start_rad": -0.36,
             "duration_s": 3.6},
    "short_walker": {"motion": Motion.human(), "foot": "small", "leg_length_m": 0.65,
                     "step_s": 0.45, "camera": CameraSpec(px_per_m=_PX_PER_M, height_m=0.6)},
    "blurred_feet": {"foot_confidence": (0.1, 0.4), "noise_px": 1.5, "foot_noise_factor": 2.0},
    "frame_step_2": {"fps": 60.0, "frame_step": 2},
    "long": {"duration_s": 13.0, "camera": CameraSpec(distance_m=10.0, px_per_m=220.0,
                                                      image_size_px=(3840, 2160))},
    # Issue 9's third round: what the pose estimator, the video and the scene may be.
    "mediapipe_no_small_toe": {"absent_points": ("SmallToe",), **_mediapipe(1.5)},
    "no_heel": {"absent_points": ("Heel",)},
    "ankles_only": {"absent_points": ("Heel", "BigToe", "SmallToe")},
    "low_res": {"camera": CameraSpec(px_per_m=70.0, image_size_px=(854, 480)),
                "noise_px": 0.7, "quantise_px": 1.0},
    "uhd_4k": {"camera": CameraSpec(px_per_m=880.0, image_size_px=(3840, 2160)),
               "noise_px": 3.5},
    "barrel": {"camera": CameraSpec(distance_m=3.5, px_per_m=1000.0 / 3.5, k1=-0.2)},
    "second_walker": {"motion": Motion.human(), "second_walker": True},
    "crossing": {"motion": Motion.human(), "crosser": True, "duration_s": 5.4},
    "long_stride": {"motion": Motion.human(), "theta_start_rad": -0.38, "step_s": 0.6},
    # small steps, little knee flexion: the foot turns through 21° (-7° → 14°) at 0.7 m/s
    "shuffle": {"motion": replace(Motion.human(), knee_strike_deg=3.0, knee_mid_deg=8.0,
                                  knee_end_deg=15.0), "theta_start_rad": -0.12, "step_s": 0.5},
    # the right stance 0.77 s, the left 0.64 s: 20 % longer (the double supports slow too)
    "limp": {"motion": Motion.human(), "warp": Warp(limp=0.26), "duration_s": 5.0},
    "frames_missing": {"gap_frames": (60, 8)},
    "unpadded_names": {"name_digits": 0},
    # Issue 9's fourth round: OpenPose's other outputs, detectors' feet, cameras, frame timing.
    "coco_18": {"layout": "COCO_18"},
    "normalised_01": {"keypoint_scale": 3},
    "normalised_pm1": {"keypoint_scale": 4},
    "detector_feet": {"foot_keypoint_offsets_m": DETECTOR_OFFSETS_M},
    "oblique_25": {"camera": CameraSpec(px_per_m=_PX_PER_M, yaw_rad=np.radians(25.0))},
    # a camera 2.7 m up looking down 17° at the hip: the legs ±0.1 m off the line
    "high_camera": {"leg_depth_m": 0.1, "camera": CameraSpec(
        px_per_m=_PX_PER_M, pitch_rad=np.radians(17.0),
        height_m=0.9 + 6.0 * np.tan(np.radians(17.0)))},
    "fps_15": {"fps": 15.0},
    "fps_15_doubled": {"repeat_frames": 2},
    "stutter": {"duplicate_rate": 0.08},
    "ghost_leg": {"motion": Motion.human(), "leg_depth_m": 0.1, "ghost_frames": (3, 8)},
    "panning": {"pan_follow": 1.0},
    "panning_lag": {"pan_follow": 0.4},  # an operator following 40 % of the way
    "ramp": {"ramp_rad": np.radians(4.0)},
    # Issue 9's fifth round: correlated detector errors, other feet, bodies, detector habits.
    "correlated_30": {**_mediapipe(2.0), "noise_corr_s": 0.1},
    "correlated_60": {**_mediapipe(2.0), "noise_corr_s": 0.1, "fps": 60.0},
    "correlated_slow": {"noise_px": 3.0, "noise_corr_s": 0.15, "fps": 60.0},
    "prosthetic": {"foot": "prosthetic", "motion": Motion.human()},
    "running_shoe": {"foot": "running_shoe", "motion": Motion.human(),
                     "foot_keypoint_offsets_m": SHOE_OFFSETS_M},
    "flat_foot": {"foot": "flat", "theta_start_rad": -0.2},
    # a child: leg 0.5 m, 150 steps/min, its cadence ±15 % over the clip, filmed from 4 m
    "child": {"foot": "child", "leg_length_m": 0.5, "step_s": 0.4, "motion": Motion.human(),
              "warp": Warp(speed_variation=0.15),
              "camera": CameraSpec(distance_m=4.0, px_per_m=375.0, height_m=0.45)},
    "heavy_heel_strike": {"motion": Motion.human(impact_m_s=0.8, knee_rise=0.08,
                                                 knee_mid_deg=20.0)},
    "toe_walking": {"foot": "toe_walking", "motion": Motion.human(), "theta_start_rad": -0.25},
    "far_leg_doubt": {"far_leg_confidence": (0.1, 0.3)},
    "held_points": {"hold_rate": 0.02, **_mediapipe(1.5)},
    "renamed": {"renamed": True},
    "everything": {"motion": Motion.human(), "leg_depth_m": 0.1, "direction": -1,
                   "camera": CameraSpec(px_per_m=_PX_PER_M, yaw_rad=np.radians(6.0),
                                        roll_rad=np.radians(2.0)),
                   **_mediapipe(2.0), **_CORRUPTION},
    "everything_60fps": {"motion": Motion.human(), "leg_depth_m": 0.1, "fps": 60.0,
                         "camera": CameraSpec(px_per_m=_PX_PER_M, yaw_rad=np.radians(-5.0),
                                              roll_rad=np.radians(-1.5)),
                         **_mediapipe(3.0), **_CORRUPTION},
}

#: Every case name, the base first.
CASES: tuple[str, ...] = tuple(_CHANGES)


def base_spec(seed: int = 0) -> SequenceSpec:
    """Return the base case: a human-like foot on straight legs, easy camera, 1 px noise."""
    return SequenceSpec(duration_s=4.2, fps=30.0, foot=variant_foot("human"), step_s=0.55,
                        theta_start_rad=-0.3, motion=Motion.straight(),
                        camera=CameraSpec(px_per_m=_PX_PER_M),
                        leg_depth_m=0.0, noise_px=1.0, dropout=0.0, frame_dropout=0.0,
                        swap_rate=0.0, bystander=False, clip_to_image=True, seed=seed)


def case(name: str, seed: int = 0) -> SequenceSpec:
    """Return the named case's specification (`CASES` lists the names).

    Raises
    ------
    ParameterError
        An unknown name.
    """
    if name not in _CHANGES:
        raise ParameterError(f"unknown synthetic case {name!r} (known: {', '.join(CASES)})")
    changes = dict(_CHANGES[name])
    if "foot" in changes:
        foot = changes.pop("foot")
        changes["foot"] = circle_profile(0.1) if foot == "circle" else variant_foot(foot)
    return replace(base_spec(seed), **changes)

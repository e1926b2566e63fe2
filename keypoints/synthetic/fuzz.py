"""Random mixtures of the generator's conditions, as a judge would draw them (issue 9).

``fuzz_spec(seed)`` draws one `SequenceSpec` from the generator's ranges (camera yaw 0–10°,
roll 0–3°, distance, height, focal length, lens k1, picture size and orientation, pixel
aspect; the nominal frame rates of real cameras 23.976–60 fps; 0.5–3 px jitter with
MediaPipe tails, foot factor and correlation; the foot variant and where the detector puts
its points; walker and motion: leg length, step time, step length, knee flexion, double
support, speed variation; leg depth; direction; swaps, dropouts, a bystander, held points,
far-leg doubt, sticky and ghost feet, blurred feet, camera shake, a MediaPipe layout without
the small toe) and a phone's own conditions (`keypoints.synthetic.phone`: variable frame
timing, a rolling shutter, zoom). The same seed gives the same spec and, through
`generate`, the same sequence. Walks are forward and complete; the conditions refused on
purpose (a treadmill, a panning camera, renamed files) are not drawn.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from keypoints.errors import ParameterError
from keypoints.synthetic.body import walker_points
from keypoints.synthetic.camera import CameraSpec
from keypoints.synthetic.foot import DETECTOR_OFFSETS_M, SHOE_OFFSETS_M, human_foot
from keypoints.synthetic.foot import FOOT_VARIANTS as _FEET
from keypoints.synthetic.gait import Gait
from keypoints.synthetic.motion import Motion
from keypoints.synthetic.rolling import circle_profile
from keypoints.synthetic.sequence_spec import SequenceSpec
from keypoints.synthetic.warp import Warp

#: Foot variants drawn (adult feet: the leg is drawn 0.85–1.05 m) and their weights.
FUZZ_FEET: dict[str, float] = {"human": 0.3, "human_long": 0.1, "human_short": 0.1,
                               "short_heel": 0.1, "prosthetic": 0.1, "running_shoe": 0.1,
                               "flat": 0.1, "circle": 0.1}
#: Nominal frame rates of cameras and phones (Hz).
FUZZ_FPS = (23.976, 24.0, 25.0, 29.97, 30.0, 48.0, 50.0, 59.94, 60.0)
#: Picture sizes (landscape; a portrait clip swaps them) and their weights.
_SIZES = {(1920, 1080): 0.6, (1280, 720): 0.2, (3840, 2160): 0.2}


@dataclass(frozen=True, kw_only=True)
class FuzzDraw:
    """One drawn sequence: its spec and the conditions drawn, for the record.

    Attributes
    ----------
    spec : SequenceSpec
    conditions : dict of str → float, int, str or bool
        The drawn values in readable units (degrees, mm, px, s), only those not at the
        generator's quiet default.
    """

    spec: SequenceSpec
    conditions: dict[str, Any]


def _maybe(rng: np.random.Generator, p: float, low: float, high: float) -> float:
    """Return, with probability ``p``, a uniform draw in [low, high], else 0."""
    value = rng.uniform(low, high)
    return float(value) if rng.random() < p else 0.0


def _choice(rng: np.random.Generator, weights: dict[Any, float]) -> Any:
    """Return a key of ``weights`` drawn with those weights."""
    keys = list(weights)
    p = np.array([weights[k] for k in keys])
    return keys[int(rng.choice(len(keys), p=p / p.sum()))]


def _framed_px_per_m(size_px: tuple[int, int], height_m: float) -> float:
    """Return the largest px/m that keeps 0–1.85 m of body and 3 m of walk in view."""
    half_m = max(height_m + 0.15, 1.85 - height_m)
    return min(0.5 * size_px[1] / half_m, size_px[0] / 3.0)


def _camera(rng: np.random.Generator, c: dict[str, Any]) -> CameraSpec:
    """Draw the camera: distance, focal length, height, yaw, roll, lens, picture, pixels."""
    width, height = _choice(rng, _SIZES)
    portrait = bool(rng.random() < 0.15)
    size = (height, width) if portrait else (width, height)
    distance, cam_height = float(rng.uniform(4.0, 10.0)), float(rng.uniform(0.6, 1.3))
    focal = float(rng.uniform(0.55, 1.15)) * max(size)  # a 60°–100° lens across the long side
    # framed as a user would: head and feet in the picture, at least 3 m of walk across it
    focal = min(focal, distance * _framed_px_per_m(size, cam_height))
    c.update(distance_m=round(distance, 2), focal_px=round(focal), size=f"{size[0]}x{size[1]}")
    cam = CameraSpec(distance_m=distance, px_per_m=focal / distance, image_size_px=size,
                     height_m=cam_height,
                     yaw_rad=np.radians(rng.uniform(-10.0, 10.0)),
                     roll_rad=np.radians(rng.uniform(-3.0, 3.0)),
                     k1=-_maybe(rng, 0.3, 0.02, 0.15),
                     pixel_aspect=4.0 / 3.0 if rng.random() < 0.12 else 1.0)
    c.update(px_per_m=round(cam.px_per_m), cam_height_m=round(cam.height_m, 2),
             yaw_deg=round(float(np.degrees(cam.yaw_rad)), 1),
             roll_deg=round(float(np.degrees(cam.roll_rad)), 1))
    if cam.k1:
        c["k1"] = round(cam.k1, 3)
    if cam.pixel_aspect != 1.0:
        c["pixel_aspect"] = "4:3->16:9"
    return cam


def _foot(rng: np.random.Generator, c: dict[str, Any]) -> dict[str, Any]:
    """Draw the foot variant and where the detector puts the foot points."""
    name = _choice(rng, FUZZ_FEET)
    c["foot"] = name
    out: dict[str, Any] = {"foot": circle_profile(0.1) if name == "circle" else
                           human_foot(_FEET[name])}
    if name == "running_shoe":
        out["foot_keypoint_offsets_m"] = SHOE_OFFSETS_M
    elif name != "circle" and rng.random() < 0.3:
        out["foot_keypoint_offsets_m"] = DETECTOR_OFFSETS_M
        c["detector_feet"] = True
    return out


def _motion(rng: np.random.Generator, c: dict[str, Any]) -> dict[str, Any]:
    """Draw the walker: leg, step time and length, knees, double support, speed changes."""
    leg = float(rng.uniform(0.85, 1.05))
    step = float(rng.uniform(0.47, 0.66) * np.sqrt(leg / 0.98))
    theta = -float(rng.uniform(0.22, 0.36))
    human = bool(rng.random() < 0.8)
    motion = Motion.human(knee_strike_deg=rng.uniform(2.0, 8.0),
                          knee_mid_deg=rng.uniform(8.0, 22.0),
                          knee_end_deg=rng.uniform(20.0, 35.0),
                          double_support_s=rng.uniform(0.03, 0.1)) if human else \
        Motion.straight()
    speed = _maybe(rng, 0.3, 0.05, 0.15)
    c.update(leg_m=round(leg, 3), step_s=round(float(step), 3),
             theta0_deg=round(float(np.degrees(theta)), 1),
             motion=f"human knee {motion.knee_mid_deg:.0f}/{motion.knee_end_deg:.0f}"
             if human else "straight")
    if speed:
        c["speed_var"] = round(speed, 3)
    return {"leg_length_m": leg, "step_s": step, "theta_start_rad": theta, "motion": motion,
            "warp": Warp(speed_variation=speed)}


def _noise(rng: np.random.Generator, c: dict[str, Any]) -> dict[str, Any]:
    """Draw the detector's jitter: SD, tails, foot factor, correlation, the layout's points."""
    out: dict[str, Any] = {
        "noise_px": float(rng.uniform(0.5, 3.0)), "foot_noise_factor": float(rng.uniform(1, 2)),
        "noise_tail_dof": 3.0 if rng.random() < 0.6 else None,
        "noise_corr_s": _maybe(rng, 0.35, 0.03, 0.15),
        "absent_points": ("SmallToe",) if rng.random() < 0.2 else ()}
    c.update(noise_px=round(out["noise_px"], 2), foot_factor=round(out["foot_noise_factor"], 2),
             tails="t3" if out["noise_tail_dof"] else "gauss")
    if out["noise_corr_s"]:
        c["corr_s"] = round(out["noise_corr_s"], 3)
    if out["absent_points"]:
        c["no_small_toe"] = True
    return out


def _corruption(rng: np.random.Generator, c: dict[str, Any]) -> dict[str, Any]:
    """Draw the detector's and the scene's errors: swaps, dropouts, bystander, held, doubt."""
    out: dict[str, Any] = {
        "swap_rate": _maybe(rng, 0.6, 0.05, 0.3), "lower_swaps": float(rng.uniform()),
        "swaps_at_crossing": True, "dropout": _maybe(rng, 0.6, 0.005, 0.03),
        "frame_dropout": _maybe(rng, 0.5, 0.005, 0.02), "bystander": bool(rng.random() < 0.4),
        "hold_rate": _maybe(rng, 0.25, 0.005, 0.02),
        "far_leg_confidence": (0.1, 0.3) if rng.random() < 0.2 else None,
        "stick_m": 0.2 if rng.random() < 0.15 else 0.0,
        "ghost_frames": (3, 8) if rng.random() < 0.1 else (0, 0),
        "foot_confidence": (0.1, 0.4) if rng.random() < 0.15 else None,
        "shake_px": _maybe(rng, 0.25, 0.3, 1.5), "drift_px": _maybe(rng, 0.15, 1.0, 5.0)}
    for key in ("swap_rate", "dropout", "frame_dropout", "hold_rate", "shake_px", "drift_px",
                "stick_m"):
        if out[key]:
            c[key] = round(out[key], 3)
    for key in ("bystander", "far_leg_confidence", "ghost_frames", "foot_confidence"):
        if out[key] and out[key] != (0, 0):
            c[key] = True
    return out


def _phone(rng: np.random.Generator, c: dict[str, Any]) -> dict[str, Any]:
    """Draw a phone's own conditions: variable frame timing, rolling shutter, zoom."""
    out = {"frame_time_jitter": _maybe(rng, 0.4, 0.03, 0.1),
           "rolling_shutter_s": _maybe(rng, 0.4, 0.015, 0.033),
           "zoom": _maybe(rng, 0.12, -0.1, 0.1)}
    names = {"frame_time_jitter": "vfr", "rolling_shutter_s": "shutter_s", "zoom": "zoom"}
    c.update({names[k]: round(v, 3) for k, v in out.items() if v})
    return out


def _walkable(spec: SequenceSpec) -> bool:
    """Whether the drawn gait can be walked: the legs reach the ankle over a stride."""
    try:
        walker_points(Gait(spec.gait_spec()), np.linspace(-spec.step_s, 3 * spec.step_s, 400),
                      1, 0.0)
    except ParameterError:
        return False
    return True


def fuzz_spec(seed: int, *, attempts: int = 50) -> FuzzDraw:
    """Draw one sequence's conditions (a seed reproduces it).

    A drawn gait the legs cannot walk (the ankle out of the thigh + shank's reach for that
    step length, step time and knee flexion) is drawn again, up to ``attempts`` times.

    Parameters
    ----------
    seed : int
        Seeds both the draw and the generator (`SequenceSpec.seed`).

    Raises
    ------
    ParameterError
        No walkable gait in ``attempts`` draws.
    """
    for attempt in range(attempts):
        draw = _draw(np.random.default_rng([seed, 9, attempt]), seed)
        if _walkable(draw.spec):
            return draw
    raise ParameterError(f"fuzz_spec: no walkable gait in {attempts} draws for seed {seed}")


def _draw(rng: np.random.Generator, seed: int) -> FuzzDraw:
    """One draw of every condition (`fuzz_spec`)."""
    c: dict[str, Any] = {"fps": float(rng.choice(FUZZ_FPS))}
    c["direction"] = int(rng.choice([-1, 1]))
    camera = _camera(rng, c)
    changes = {**_foot(rng, c), **_motion(rng, c), **_noise(rng, c), **_corruption(rng, c),
               **_phone(rng, c)}
    depth = float(rng.uniform(0.0, 0.12))
    duration = float(rng.uniform(3.5, 6.0))
    c.update(leg_depth_m=round(depth, 3), duration_s=round(duration, 2))
    spec = SequenceSpec(duration_s=duration, fps=c["fps"], direction=c["direction"],
                        camera=camera, leg_depth_m=depth, clip_to_image=True, seed=seed,
                        **changes)
    return FuzzDraw(spec=spec, conditions=c)

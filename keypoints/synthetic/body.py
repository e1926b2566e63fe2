"""A full body in 3-D built around the sagittal gait (walker) or standing (bystander).

World frame: X along the walk (×direction), Y up, Z lateral toward the camera. Every keypoint of
every supported layout is produced by name, so any layout can be written.
"""

from __future__ import annotations

import numpy as np

from keypoints.errors import ParameterError
from keypoints.synthetic.foot import foot_keypoints_cs2
from keypoints.synthetic.gait import Gait
from keypoints.synthetic.rolling import to_world

_HIP_HALF_WIDTH_M = 0.09
_SMALL_TOE_OUT_M = 0.04  # the small toe lies this far lateral of the heel–big-toe line
_SHOULDER_HALF_WIDTH_M = 0.18
_TRUNK_M = 0.52
_UPPER_ARM_M = 0.30
_FOREARM_M = 0.27


def _knee(hip: np.ndarray, ankle: np.ndarray, thigh: float, shank: float) -> np.ndarray:
    """Knee (m, 2) by two-link inverse kinematics, bending forward; straight when out of reach."""
    d_vec = ankle - hip
    d = np.linalg.norm(d_vec, axis=1, keepdims=True)
    unit = d_vec / d
    along = np.clip((thigh**2 - shank**2 + d**2) / (2 * d), 0, thigh)
    across = np.sqrt(np.maximum(thigh**2 - along**2, 0.0))
    normal = np.column_stack([-unit[:, 1], unit[:, 0]])  # left of hip→ankle
    sign = np.where(normal[:, :1] > 0, 1.0, -1.0)  # toward +x (forward)
    return hip + along * unit + sign * across * normal


def _sagittal_to_3d(xy: np.ndarray, z: float, direction: int, x0: float) -> np.ndarray:
    """(m, 2) sagittal points → (m, 3) world points at lateral offset z."""
    return np.column_stack([x0 + direction * xy[:, 0], xy[:, 1], np.full(len(xy), z)])


def leg_points(gait: Gait, leg: int, t_s: np.ndarray, hip: np.ndarray
               ) -> dict[str, np.ndarray]:
    """Sagittal hip, knee, ankle, heel and toes of one leg (m, 2 each).

    The knee comes from the hip–ankle distance with the thigh and shank lengths (two-link
    inverse kinematics, bending forward); the foot keypoints are fixed in the foot
    (`foot_keypoints_cs2`) and rotate with the foot angle.
    """
    motion = gait.leg(leg, t_s)
    spec = gait.spec
    reach = np.linalg.norm(motion.ankle_m - hip, axis=1)
    if not spec.motion.uses_ground_swing and np.any(reach > spec.leg_length_m + 1e-9):
        raise ParameterError(f"GaitSpec: leg {leg} would have to be {reach.max():.4f} m long, "
                             f"more than thigh + shank (change theta_start_rad or the knees)")
    feet = motion.ankle_m[:, None, :] + to_world(
        foot_keypoints_cs2(spec.foot, (gait.theta0, gait.theta1), spec.keypoint_offsets_m),
        motion.gamma_rad)
    return {"Hip": hip, "Knee": _knee(hip, motion.ankle_m, spec.thigh_m, spec.shank_m),
            "Ankle": motion.ankle_m, "Heel": feet[:, 0], "BigToe": feet[:, 1],
            "SmallToe": feet[:, 2]}


def _arm(shoulder: np.ndarray, swing_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Elbow and wrist (m, 2) of an arm swinging by ``swing_rad`` from hanging down."""
    elbow = shoulder + _UPPER_ARM_M * np.column_stack([np.sin(swing_rad), -np.cos(swing_rad)])
    fore = swing_rad + 0.3
    wrist = elbow + _FOREARM_M * np.column_stack([np.sin(fore), -np.cos(fore)])
    return elbow, wrist


def _upper_body(hip: np.ndarray) -> dict[str, np.ndarray]:
    """Sagittal head and trunk points (m, 2) above the hip centre."""
    neck = hip + np.array([0.0, _TRUNK_M])
    return {"Neck": neck, "UpperNeck": neck + [0.02, 0.08], "Nose": neck + [0.10, 0.18],
            "Eye": neck + [0.08, 0.22], "Ear": neck + [0.0, 0.2], "HeadTop": neck + [0.0, 0.32],
            "Head": neck + [0.03, 0.27], "MidHip": hip}


def walker_points(gait: Gait, t_s: np.ndarray, direction: int, x0_m: float, *,
                  z0_m: float = 0.0, leg_depth_m: float = _HIP_HALF_WIDTH_M
                  ) -> dict[str, np.ndarray]:
    """All named keypoints of the walker (m, 3 each), world frame.

    Leg 0 is the right leg. The subject's right side is at +Z when walking toward +X; each leg
    (hip, knee, ankle, heel, big toe) lies ``leg_depth_m`` off the walking line, the small toe
    a further 4 cm out.
    """
    hip = gait.hip(t_s)
    upper = _upper_body(hip)
    out: dict[str, np.ndarray] = {}
    for name, xy in upper.items():
        out[name] = _sagittal_to_3d(xy, z0_m, direction, x0_m)
    for leg, side in ((0, "R"), (1, "L")):
        lateral = direction * (1.0 if side == "R" else -1.0)
        points = leg_points(gait, leg, t_s, hip)
        for name, xy in points.items():
            out_m = _SMALL_TOE_OUT_M if name == "SmallToe" else 0.0
            out[side + name] = _sagittal_to_3d(xy, z0_m + lateral * (leg_depth_m + out_m),
                                               direction, x0_m)
        swing = -0.6 * np.arctan2(points["Ankle"][:, 0] - hip[:, 0],
                                  hip[:, 1] - points["Ankle"][:, 1])
        shoulder = upper["Neck"]
        elbow, wrist = _arm(shoulder, swing)
        z_arm = z0_m + lateral * _SHOULDER_HALF_WIDTH_M
        out[side + "Shoulder"] = _sagittal_to_3d(shoulder, z_arm, direction, x0_m)
        out[side + "Elbow"] = _sagittal_to_3d(elbow, z_arm, direction, x0_m)
        out[side + "Wrist"] = _sagittal_to_3d(wrist, z_arm, direction, x0_m)
        for part in ("Eye", "Ear"):
            out[side + part] = out[part] + [0, 0, lateral * (0.03 if part == "Eye" else 0.07)]
    out["Hip"] = out["MidHip"]
    return out


def bystander_points(t_s: np.ndarray, x_m: float, z_m: float, height_m: float = 1.7
                     ) -> dict[str, np.ndarray]:
    """All named keypoints of a person standing (slightly swaying) at (x_m, z_m)."""
    sway = 0.01 * np.sin(2 * np.pi * 0.3 * t_s)
    scale = height_m / 1.7
    hip = np.column_stack([x_m + sway, np.full(len(t_s), 0.95 * scale)])
    out = {name: _sagittal_to_3d(xy, z_m, 1, 0.0) for name, xy in _upper_body(hip).items()}
    for side, lateral in (("R", 1.0), ("L", -1.0)):
        z = z_m + lateral * _HIP_HALF_WIDTH_M
        ankle = hip * [1, 0] + [0.0, 0.08 * scale]
        leg = {"Hip": hip, "Knee": 0.5 * (hip + ankle), "Ankle": ankle,
               "Heel": ankle + [-0.05, -0.08 * scale], "BigToe": ankle + [0.17, -0.08 * scale],
               "SmallToe": ankle + [0.15, -0.08 * scale]}
        for name, xy in leg.items():
            out[side + name] = _sagittal_to_3d(xy, z, 1, 0.0)
        shoulder = out["Neck"][:, :2]
        elbow, wrist = _arm(shoulder, np.zeros(len(t_s)))
        for name, xy in (("Shoulder", shoulder), ("Elbow", elbow), ("Wrist", wrist)):
            out[side + name] = _sagittal_to_3d(xy, z_m + lateral * _SHOULDER_HALF_WIDTH_M, 1, 0.0)
        for part in ("Eye", "Ear"):
            out[side + part] = out[part] + [0, 0, lateral * (0.03 if part == "Eye" else 0.07)]
    out["Hip"] = out["MidHip"]
    return out


#: Keypoints above the hip (trunk, head, arms): they stay upright on a ramp.
_UPPER = ("Neck", "UpperNeck", "Nose", "HeadTop", "Head", "REye", "LEye", "REar", "LEar", "Eye",
          "Ear", "RShoulder", "LShoulder", "RElbow", "LElbow", "RWrist", "LWrist")


def on_ramp(world: dict[str, np.ndarray], slope_rad: float, centre_x_m: float
            ) -> dict[str, np.ndarray]:
    """Put a walker on a ramp rising ``slope_rad`` toward +X, the trunk kept upright.

    The whole walk (m, 3 each, Y up) turns by the slope about the Z axis through
    (``centre_x_m``, 0): the legs and feet roll on the ramp as on a level floor (the truth, in
    the ramp's frame, is unchanged); the trunk, head and arms then turn back about the hip
    centre, so the walker stands upright in the world.
    """
    c, s = np.cos(slope_rad), np.sin(slope_rad)

    def turn(p: np.ndarray, centre: np.ndarray, cos: float, sin: float) -> np.ndarray:
        d = p[:, :2] - centre
        return np.column_stack([centre[:, 0] + cos * d[:, 0] - sin * d[:, 1],
                                centre[:, 1] + sin * d[:, 0] + cos * d[:, 1], p[:, 2]])

    origin = np.array([[centre_x_m, 0.0]])
    out = {name: turn(p, origin, c, s) for name, p in world.items()}
    hip = out["MidHip"][:, :2]
    for name in _UPPER:
        if name in out:
            out[name] = turn(out[name], hip, c, -s)
    return out

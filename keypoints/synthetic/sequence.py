"""A synthetic OpenPose sequence: walker (+ bystander) in 3-D, projected, with known truth."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from keypoints.reading.layouts import get_layout
from keypoints.synthetic.body import bystander_points, on_ramp, walker_points
from keypoints.synthetic.corruption import Jitter, apply_swaps, corrupt, swap_mask
from keypoints.synthetic.frames import shown_frames
from keypoints.synthetic.gait import Gait
from keypoints.synthetic.habits import doubt_leg, hold_lost, lexicographic_names
from keypoints.synthetic.panning import Projector, pan_yaw_rad
from keypoints.synthetic.passers import crosser_m, hidden_by, second_walker_m
from keypoints.synthetic.phone import frame_instants_s, rolling_shutter, zoomed
from keypoints.synthetic.recording import (
    blur_foot_confidence,
    events_seen,
    finish_points,
    in_picture,
    shake_offsets_px,
)
from keypoints.synthetic.sequence_spec import SequenceSpec
from keypoints.synthetic.sticking import ghost_far_leg, stick_to_swing
from keypoints.synthetic.true_stances import complete_forward_stances, margin_frames
from keypoints.synthetic.truth import StanceTruth, Truth
from keypoints.synthetic.warp import turn_angle_rad

_CROSSING_M = 0.12  # legs "cross" in a side view when the ankles are this close along x


@dataclass(frozen=True)
class Sequence:
    """A generated sequence: people per frame in pixels, and the truth.

    Attributes
    ----------
    frame : ndarray of int, shape (n,)
        The frames written (every ``frame_step``-th of the video's).
    people : list of ndarray, each (n_people, K, 3)
        x_px, y_px, confidence per written frame, 0 where missing, in written order.
    layout : str
    fps : float
    truth : Truth
    walker_px : ndarray, shape (N, K, 2)
        The walker's noise-free keypoints with their true labels (as the shaken camera sees
        them), at every video frame (N = n unless ``frame_step`` > 1), like the truth's
        per-frame arrays.
    walker_m : dict of str → ndarray (N, 3)
        The walker's 3-D keypoints (world frame, m) by name.
    name_digits : int
        Zero-padding of the frame index in the file names (0: none).
    keypoint_scale : int
        How the writer scales the coordinates (OpenPose ``--keypoint_scale``: 0 px, 3, 4).
    image_size_px : (int, int)
        The picture's width and height (px), for the normalised scales.
    file_index : ndarray of int, shape (n,) or None
        The index in each written frame's file name when it is not ``frame`` (renamed files,
        `SequenceSpec.renamed`).
    """

    frame: np.ndarray
    people: list[np.ndarray]
    layout: str
    fps: float
    truth: Truth
    walker_px: np.ndarray = field(repr=False)
    walker_m: dict[str, np.ndarray] = field(repr=False, default_factory=dict)
    name_digits: int = 12
    keypoint_scale: int = 0
    image_size_px: tuple[int, int] = (1920, 1080)
    file_index: np.ndarray | None = None


def _segments(spec: SequenceSpec, t: np.ndarray) -> list[tuple[str, int, int]]:
    """Frame ranges of walking, standing, turning and walking backward."""
    placed = spec.placed_segments()
    rate = spec.warp.rate(placed, spec.length_s(), t)
    kind = np.where(rate > 0.05, "walk", np.where(rate < -0.05, "back", "stand"))
    for a, b in spec.warp.turns(placed):
        kind[(t >= a) & (t <= b)] = "turn"
    cuts = np.flatnonzero(kind[1:] != kind[:-1]) + 1
    return [(str(kind[a]), int(a), int(b - 1)) for a, b in
            zip(np.concatenate([[0], cuts]), np.concatenate([cuts, [len(t)]]), strict=True)]


def _turned(spec: SequenceSpec, world: dict[str, np.ndarray], t: np.ndarray
            ) -> dict[str, np.ndarray]:
    """Rotate the walker about the vertical through its hip at each turn (`Warp.heading_rad`)."""
    placed = spec.placed_segments()
    out = {name: p.copy() for name, p in world.items()}
    for a, b in spec.warp.turns(placed):
        mid = int(np.clip(np.searchsorted(t, 0.5 * (a + b)), 0, len(t) - 1))
        pivot_x = float(out["MidHip"][mid, 0])
        angle = turn_angle_rad(t, a, b)
        c, s = np.cos(angle), np.sin(angle)
        for p in out.values():
            x, z = p[:, 0] - pivot_x, p[:, 2].copy()
            p[:, 0], p[:, 2] = pivot_x + c * x + s * z, -s * x + c * z
    return out


def _scale_per_frame(cam: Projector, points: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Per leg: image length (px) of hip → knee → ankle over its 3-D length (m)."""
    out = {}
    for side in ("L", "R"):
        world = [points[side + p] for p in ("Hip", "Knee", "Ankle")]
        hip, knee, ankle = (cam.project(p) for p in world)
        metres = np.linalg.norm(world[1] - world[0], axis=1) + np.linalg.norm(
            world[2] - world[1], axis=1)
        out[side] = (np.linalg.norm(knee - hip, axis=1)
                     + np.linalg.norm(ankle - knee, axis=1)) / metres
    return out


def generate(spec: SequenceSpec) -> Sequence:
    """Generate a sequence.

    The recording starts a little before a heel strike so that partial stances occur at both
    ends; the walker is centred where the camera looks at mid-recording (with warp segments:
    the middle of the hip's range of travel).
    """
    rng = np.random.default_rng(spec.seed)
    gait = Gait(spec.gait_spec())
    length = spec.length_s()
    t = np.arange(int(round(length * spec.fps))) / spec.fps
    clock = np.arange(0.0, length + 1.0, 1e-3)
    phase_clock = spec.warp.phase(clock, length, spec._phase0(), spec.step_s,
                                  spec.motion.double_support_s)
    shot = frame_instants_s(len(t), spec.fps, spec.frame_time_jitter, spec.seed)
    times = [shot, shot + spec.rolling_shutter_s] if spec.rolling_shutter_s else [shot]
    worlds = _world(spec, gait, times, [np.interp(s, clock, phase_clock) for s in times],
                    np.interp(t, clock, phase_clock))
    world = worlds[0]
    proj = Projector(spec.camera, pan_yaw_rad(world["MidHip"][:, 0], spec.camera, spec.fps,
                                              spec.pan_follow, rng) if spec.pan_follow else None)
    forward = complete_forward_stances(spec, gait, clock, phase_clock, t)
    people, clean, swapped, hidden = _people(spec, worlds, shot, rng, proj,
                                             far_windows=_far_windows(spec, forward))
    events = _complete(spec, forward, clean, hidden)
    cam = spec.camera
    truth = Truth(px_per_m=cam.px_per_m,
                  stances=[(e.leg, e.heel_strike_s, e.toe_off_s) for e in events],
                  theta_range_rad=(gait.theta0, gait.theta1), direction=spec.direction,
                  leg_length_m=spec.leg_length_m, swapped_frames=int(swapped.sum()),
                  foot=spec.foot_used(), gait=gait, clock_s=clock, phase_s=phase_clock,
                  events=events, px_per_m_frame=_scale_per_frame(proj, world),
                  segments=_segments(spec, t))
    written = _written_frames(spec, len(t))
    return Sequence(frame=written, people=[people[i] for i in written], layout=spec.layout,
                    fps=spec.fps, truth=truth, walker_px=clean, walker_m=world,
                    name_digits=spec.name_digits, keypoint_scale=spec.keypoint_scale,
                    image_size_px=cam.image_size_px,
                    file_index=lexicographic_names(written) if spec.renamed else None)


def _far_side(spec: SequenceSpec) -> str:
    """Return the leg farther from the camera (at −Z: L walking toward +X)."""
    return "L" if spec.direction > 0 else "R"


def _far_windows(spec: SequenceSpec, events: list[StanceTruth]) -> list[tuple[int, int]]:
    """Frame windows (first, last) of the far leg's stances."""
    return [(e.heel_strike_frame, e.toe_off_frame) for e in events if e.leg == _far_side(spec)]


def _written_frames(spec: SequenceSpec, n: int) -> np.ndarray:
    """Return the frames written: every ``frame_step``-th, less the run ``gap_frames``."""
    frames = np.arange(n)[::spec.frame_step]
    first, count = spec.gap_frames
    return frames[(frames < first) | (frames >= first + count)]


def _complete(spec: SequenceSpec, events: list[StanceTruth], clean: np.ndarray,
              hidden: np.ndarray) -> list[StanceTruth]:
    """Return the complete stances: in the picture (``clip_to_image``), events seen."""
    names = get_layout(spec.layout).names
    margin = margin_frames(spec)
    if spec.clip_to_image:  # a stance cut by the border is not complete
        events = in_picture(events, spec.camera.inside(clean), names, margin)
    seen = ~hidden
    first, count = spec.gap_frames  # absent files (not the frames ``frame_step`` skips)
    seen[first:first + count] = False
    return events_seen(events, seen, names, margin, spec.absent_points)


def _world(spec: SequenceSpec, gait: Gait, times: list[np.ndarray],
           phases: list[np.ndarray], grid_phase: np.ndarray) -> list[dict[str, np.ndarray]]:
    """Return the walker's 3-D keypoints at each time array: turned, centred, on the belt.

    ``grid_phase`` (the gait time on the nominal frame grid) sets the walk's centre and the
    first time array (the frames' instants) the camera's; the others (a rolling shutter's
    last row) are placed with the same offsets.
    """
    x0 = -spec.direction * gait.step_m / spec.step_s * float(np.mean(grid_phase))
    worlds = [_turned(spec, walker_points(gait, phase, spec.direction, x0,
                                          leg_depth_m=spec.leg_depth_m), t)
              for t, phase in zip(times, phases, strict=True)]
    shift = spec.camera.aim_x_m()
    if spec.warp.segments:  # centre the hip's range of travel where the camera looks
        shift -= 0.5 * (worlds[0]["MidHip"][:, 0].min() + worlds[0]["MidHip"][:, 0].max())
    out = []
    for t, world in zip(times, worlds, strict=True):
        belt = shift - spec.direction * spec.treadmill_m_s * (t - times[0].mean())
        offset = np.column_stack([belt, np.zeros((len(t), 2))])
        placed = {name: p + offset for name, p in world.items()}
        out.append(on_ramp(placed, spec.ramp_rad, shift) if spec.ramp_rad else placed)
    return out


def _people(spec: SequenceSpec, worlds: list[dict[str, np.ndarray]], t: np.ndarray,
            rng: np.random.Generator, proj: Projector, *, far_windows: list[tuple[int, int]]
            ) -> tuple[list[np.ndarray], np.ndarray, np.ndarray, np.ndarray]:
    """Return the people per frame as a pose estimator gives them, the clean walker, swaps.

    And the walker's points (n, K) a passer hides. ``worlds``: the walker at the frames'
    instants ``t`` (and at the rolling shutter's last row); ``far_windows``: the far leg's
    stances (frames), where ``far_leg_confidence`` applies.
    """
    cam, names, world = spec.camera, get_layout(spec.layout).names, worlds[0]
    clean = _recorded(spec, proj, worlds, t, names)
    shake = shake_offsets_px(len(t), spec.fps, spec.shake_px, spec.drift_px, rng) if \
        spec.shake_px or spec.drift_px else np.zeros((len(t), 2))
    clean = clean + shake[:, None]
    stuck, _ = stick_to_swing(clean, names, world, spec.stick_m)
    stuck, _ = ghost_far_leg(stuck, names, world, spec.ghost_frames, rng)
    walker, swapped = _swapped(spec, world, stuck, names, rng)
    jitter = Jitter(sd_px=spec.noise_px, foot_factor=spec.foot_noise_factor,
                    tail_dof=spec.noise_tail_dof, corr_frames=spec.noise_corr_s * spec.fps)
    walker = hold_lost(corrupt(walker, names, jitter, spec.dropout, rng), spec.hold_rate,
                       spec.hold_frames, rng)
    if spec.foot_confidence is not None:
        blur_foot_confidence(walker, names, spec.foot_confidence, rng)
    if spec.far_leg_confidence is not None:
        doubt_leg(walker, names, _far_side(spec), far_windows,
                  confidence=spec.far_leg_confidence, rng=rng)
    others = [zoomed(proj.project(np.stack([bystander_points(t, 0.8, -1.5)[name]
                                            for name in names], axis=1)),
                     t, spec.zoom, cam.image_size_px) + shake[:, None]] if spec.bystander else []
    others = [corrupt(p, names, Jitter(sd_px=spec.noise_px), 0.0, rng) for p in others]
    passers, hidden = _passers(spec, world, t, clean, rng, proj=proj)
    walker[hidden] = 0.0
    others += passers
    for p in [walker, *others] if spec.clip_to_image else []:
        p[~cam.inside(p[..., :2])] = 0.0  # outside the picture: not detected
    for p in [walker, *others]:
        finish_points(p, names, spec.absent_points, spec.quantise_px)
    keep = rng.random(len(t)) >= spec.frame_dropout
    people = [_frame_people([walker[i]] * bool(keep[i]) + [p[i] for p in others], rng)
              for i in range(len(t))]
    if spec.repeat_frames > 1 or spec.duplicate_rate > 0:  # the same picture, the same points
        people = [people[j] for j in shown_frames(len(t), spec.repeat_frames,
                                                  spec.duplicate_rate, rng)]
    return people, clean, swapped, hidden


def _recorded(spec: SequenceSpec, proj: Projector, worlds: list[dict[str, np.ndarray]],
              t: np.ndarray, names: tuple[str, ...]) -> np.ndarray:
    """Return the walker's keypoints (n, K, 2) as the sensor records them (`phone`).

    Projected at the frames' instants, skewed by the rolling shutter, zoomed.
    """
    early, *late = (proj.project(np.stack([w[name] for name in names], axis=1))
                    for w in worlds)
    points = rolling_shutter(early, late[0], spec.camera.image_size_px[1]) if late else early
    return zoomed(points, t, spec.zoom, spec.camera.image_size_px)


def _passers(spec: SequenceSpec, world: dict[str, np.ndarray], t: np.ndarray,
             walker_px: np.ndarray, rng: np.random.Generator, *, proj: Projector
             ) -> tuple[list[np.ndarray], np.ndarray]:
    """Return the second walker and the passer as detected, and the walker's points hidden.

    The second walker is hidden where the walker or the passer is in front of it.
    """
    cam, names = spec.camera, get_layout(spec.layout).names
    hidden = np.zeros(walker_px.shape[:2], dtype=bool)
    people, fronts = [], [walker_px]
    if spec.crosser:
        near = crosser_m(spec.gait_spec(), t, spec.direction, cam, world["MidHip"])
        near_px = proj.project(np.stack([near[name] for name in names], axis=1))
        hidden = hidden_by(near_px, walker_px, names)
        fronts.append(near_px)
        people.append(corrupt(near_px, names, Jitter(sd_px=spec.noise_px), 0.0, rng))
    if spec.second_walker:
        far = second_walker_m(spec.gait_spec(), t, spec.direction, cam)
        far_px = proj.project(np.stack([far[name] for name in names], axis=1))
        person = corrupt(far_px, names, Jitter(sd_px=spec.noise_px), spec.dropout, rng)
        for front in fronts:
            person[hidden_by(front, far_px, names)] = 0.0
        people.append(person)
    return people, hidden


def _swapped(spec: SequenceSpec, world: dict[str, np.ndarray], clean: np.ndarray,
             names: tuple[str, ...], rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Apply whole-leg and feet-only swaps; return the points and the swapped frames.

    With ``swaps_at_crossing`` runs start only where the ankles are within 12 cm along the walk.
    """
    n = len(clean)
    allowed = None
    if spec.swaps_at_crossing:
        allowed = np.abs(world["RAnkle"][:, 0] - world["LAnkle"][:, 0]) < _CROSSING_M
    swapped = swap_mask(n, spec.swap_rate, rng, allowed)
    feet = swapped & (rng.random(n) < spec.lower_swaps) if spec.lower_swaps > 0 else \
        np.zeros(n, dtype=bool)
    return apply_swaps(clean, names, swapped & ~feet, feet), swapped


def _frame_people(people: list[np.ndarray], rng: np.random.Generator) -> np.ndarray:
    """Stack one frame's people in a random order, shape (n_people, K, 3)."""
    if not people:
        return np.zeros((0, 0, 3))
    order = rng.permutation(len(people))
    return np.stack([people[i] for i in order])

"""Stage ``trajectory``: from the walker's track to stance-phase ankle paths in metres.

Ground line (`keypoints.trajectory.ground`, fitted in the image-up frame), scale
(`keypoints.trajectory.scale`), footfalls whatever the labels (`keypoints.trajectory.footfalls`),
forward walking only (`keypoints.trajectory.heading`), events cross-checked
(`keypoints.trajectory.events`), and within each stance the rigid-foot fusion (`fuse_stance`).
The ground and the scale need the footfalls and the footfalls need them: a provisional ground
(still contact points) and scale (thigh + shank over all frames) find the footfalls, then the
ground is refitted through their weight-bearing contacts and each stance gets its own scale,
and the footfalls are found again. Each stance is mirrored by its own walking direction, so a
clip may walk both ways.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from keypoints.errors import NoStanceError
from keypoints.nanstats import nanmedian
from keypoints.params import TrajectoryParams
from keypoints.reading.layouts import get_layout
from keypoints.tracking.tracks import KeypointTracks
from keypoints.trajectory.bearing import assigned, bearing_points, point_speed, still_points
from keypoints.trajectory.camera_motion import check_fixed_camera, planted_drift_m_s
from keypoints.trajectory.footfall_pass import clip_footfalls
from keypoints.trajectory.footfalls import SIDES, Footfall
from keypoints.trajectory.ground import GroundLine, depth_side, fit_ground, with_vertical
from keypoints.trajectory.heading import (
    FORWARD,
    classify,
    frame_direction,
    walking_direction,
)
from keypoints.trajectory.hip_labels import (
    depth_vanishing_px,
    hips_swapped,
    swap_hips,
)
from keypoints.trajectory.legs import LegPoints, leg_points, mid_hip
from keypoints.trajectory.relabel import alternate_legs, swap_lower, swap_mask
from keypoints.trajectory.scale import Scale, choose_scale, segment_length_px, target_length
from keypoints.trajectory.stance_build import build_stances, excluded_rows
from keypoints.trajectory.statements import warn_stance_durations, warn_without_toes
from keypoints.trajectory.trajectories import StanceTrajectories, TrajectoryInfo, mean_trajectory
from keypoints.trajectory.walk_motion import FootfallMotion, footfall_motion, walking_speed_px_s


def _stance_lengths(legs: dict[str, LegPoints], falls: list[Footfall]) -> list[float]:
    """Return each footfall's median thigh + shank length (px)."""
    return [float(nanmedian(segment_length_px(assigned(legs, f, "hip"), assigned(legs, f, "knee"),
                                              assigned(legs, f, "ankle")))) for f in falls]


def _relabelled(legs: dict[str, LegPoints], pelvis: np.ndarray, hip_speed: float,
                rate_hz: float, params: TrajectoryParams, *, walk_px_s: float
                ) -> dict[str, LegPoints]:
    """First pass: labels repaired from footfalls found with one shared ground offset.

    The feet alternate along each run of footfalls walked one way (`alternate_legs`, with
    each footfall's `walking_direction`): not across a stop or a turn; a foot found planted
    twice in a row (the hip walked on, the ankle did not) counts once.
    """
    reverse = np.zeros(len(pelvis), dtype=bool)  # one offset: the sides do not matter
    ground = fit_ground(still_points(legs, hip_speed, rate_hz, params.still_speed_ratio,
                                      reverse), per_leg=False, bend=params.ground_bend)
    loose = replace(params, contact_height_m=params.bridge_height_m, scale_per_leg=False)
    scale = choose_scale(legs, None, loose)
    falls = _whole(clip_footfalls(legs, ground, scale, rate_hz, loose, walk_px_s=walk_px_s,
                                  reverse=reverse))
    travel = [walking_direction(m, leg_length_m=target_length(params)[0],
                                min_walk_speed_legs=params.min_walk_speed_legs)
              for m in footfall_motion(legs, falls, pelvis, ground=ground, scale=scale,
                                       rate_hz=rate_hz)]
    n = len(legs["L"].ankle)
    hip_x_m = ground.to_ground(pelvis, None)[:, 0] / scale.px_per_m
    return swap_lower(legs, swap_mask(falls, alternate_legs(falls, rate_hz, travel, hip_x_m), n))


def _facing_px(legs: dict[str, LegPoints]) -> np.ndarray | None:
    """Return per frame the feet's mean toe − heel x (image px), None without foot points."""
    names = legs["L"].contact_names
    if "Heel" not in names or "BigToe" not in names:
        return None
    ahead = np.stack([legs[leg].contacts[:, names.index("BigToe"), 0]
                      - legs[leg].contacts[:, names.index("Heel"), 0] for leg in SIDES])
    seen = np.isfinite(ahead)
    count = seen.sum(axis=0)
    return np.where(count > 0, np.where(seen, ahead, 0.0).sum(axis=0) / np.maximum(count, 1),
                    np.nan)


def _whole(falls: list[Footfall]) -> list[Footfall]:
    """Return the footfalls neither cut by the data's edge nor short (`Footfall`)."""
    return [f for f in falls if not (f.border or f.short)]


def _geometry(legs: dict[str, LegPoints], hip_speed: float, rate_hz: float,
              params: TrajectoryParams, *, walk_px_s: float, reverse: np.ndarray
              ) -> tuple[GroundLine, Scale, list[Footfall]]:
    """Ground, scale and footfalls, refined once (see the module docstring).

    The ground's offsets are per depth side (``reverse``: the frames walked right → left,
    `depth_side`). The footfalls returned include the short ones cut by the data's edge
    (``border``); the ground and the scale come from the others.
    """
    ground = fit_ground(still_points(legs, hip_speed, rate_hz, params.still_speed_ratio,
                                      reverse), params.scale_per_leg, bend=params.ground_bend)
    scale = choose_scale(legs, None, params)
    falls = clip_footfalls(legs, ground, scale, rate_hz, params, walk_px_s=walk_px_s,
                           reverse=reverse)
    if _whole(falls):
        whole = _whole(falls)
        ground = fit_ground(bearing_points(legs, whole, reverse), params.scale_per_leg,
                            bend=params.ground_bend)
        lengths = _stance_lengths(legs, whole)
        scale = choose_scale(legs, {leg: [v for f, v in zip(whole, lengths, strict=True)
                                          if f.leg == leg] for leg in SIDES}, params)
        falls = clip_footfalls(legs, ground, scale, rate_hz, params, walk_px_s=walk_px_s,
                               reverse=reverse)
    return ground, scale, falls


def extract_trajectories(tracks: KeypointTracks, params: TrajectoryParams | None = None
                         ) -> StanceTrajectories:
    """Ground frame, scale, forward-walking stances and their mean (stage ``trajectory``).

    Parameters
    ----------
    tracks : KeypointTracks
        The ``keypoints`` stage's track (not low-passed: stances are smoothed within).
    params : TrajectoryParams, optional
        Defaults: scale to the robot's 0.98 m leg, per leg.

    Returns
    -------
    StanceTrajectories

    Raises
    ------
    NoWalkerError
        The hip is never seen or the ground cannot be found.
    NoStanceError
        No complete forward-walking stance.
    """
    params = params or TrajectoryParams()
    layout = get_layout(tracks.info.layout)
    rate = tracks.rate_hz
    legs = {leg: leg_points(tracks, layout, leg) for leg in SIDES}
    warn_without_toes(legs["L"].contact_names, layout.name)
    pelvis = mid_hip(tracks, layout) * np.array([1.0, -1.0])
    hip_speed = float(nanmedian(point_speed(pelvis, rate)))
    walk = walking_speed_px_s(pelvis, rate)
    legs = _relabelled(legs, pelvis, hip_speed, rate, params, walk_px_s=walk)
    reverse = frame_direction(pelvis[:, 0], rate, walk, _facing_px(legs)) < 0
    ground, scale, every = _geometry(legs, hip_speed, rate, params, walk_px_s=walk,
                                     reverse=reverse)
    # a camera's perspective (2-D keypoints) sets the hips apart; 3-D markers projected on the
    # sagittal plane have no vanishing point, and their hip labels are the markers'
    camera = tracks.info.source_kind == "openpose"
    if camera:
        legs = swap_hips(legs, hips_swapped(legs, reverse))
    falls = _whole(every)
    motion = footfall_motion(legs, falls, pelvis, ground=ground, scale=scale, rate_hz=rate)
    kinds, used = _forward(falls, motion, params, tracks)
    check_fixed_camera(planted_drift_m_s(legs, used, ground, scale.px_per_m, rate),
                       walk / scale.px_per_m)
    walking = _walking_frames(used, len(pelvis))
    ground = with_vertical(ground, pelvis[walking],
                           depth_vanishing_px(legs, walking) if camera else None)
    stances, events, unseen = build_stances(legs, used, pelvis=pelvis, ground=ground,
                                            tracks=tracks, params=params)
    if not stances:
        raise NoStanceError("no complete stance with the ankle and hip seen throughout")
    kinds = _unseen_kinds(falls, kinds, unseen)
    cut = [f for f in every if f.border]
    short = [f for f in every if f.short]
    info = _info(tracks, ground=ground, scale=scale, stances=stances, events=events,
                 excluded=excluded_rows(falls + cut + short, kinds + [("border", 0)] * len(cut)
                                        + [("short", 0)] * len(short), tracks))
    warn_stance_durations([float(s.t_s[-1] - s.t_s[0]) for s in stances], tracks.info.fps)
    return StanceTrajectories(stances=stances, mean=mean_trajectory(stances, params.n_phase),
                              info=info)


def _forward(falls: list[Footfall], motion: list[FootfallMotion], params: TrajectoryParams,
             tracks: KeypointTracks) -> tuple[list[tuple[str, int]], list[tuple[Footfall, int]]]:
    """Return each footfall's kind (`classify`) and the forward ones with their direction.

    Raises
    ------
    NoStanceError
        No footfall walks forward.
    """
    kinds = classify(falls, motion,
                     leg_length_m=target_length(params)[0],
                     min_walk_speed_legs=params.min_walk_speed_legs,
                     min_stride_legs=params.min_stride_legs)
    used = [(f, d) for f, (kind, d) in zip(falls, kinds, strict=True) if kind == FORWARD]
    if not used:
        raise NoStanceError(f"no complete stance in {len(tracks.frame)} frames "
                            f"({tracks.t_s[-1] - tracks.t_s[0]:.2f} s) walking forward; "
                            f"footfalls: {_kinds_text(kinds)}")
    return kinds, used


def _walking_frames(used: list[tuple[Footfall, int]], frames: int) -> np.ndarray:
    """Return which frames (bool, (frames,)) lie in a forward-walking footfall used."""
    walking = np.zeros(frames, dtype=bool)
    for f, _ in used:
        walking[f.start:f.stop] = True
    return walking


def _unseen_kinds(falls: list[Footfall], kinds: list[tuple[str, int]],
                  unseen: list[Footfall]) -> list[tuple[str, int]]:
    """Return ``kinds`` with the forward footfalls too little seen to fuse marked ``unseen``."""
    lost = {(u.leg, u.start, u.stop) for u in unseen}
    return [("unseen", 0) if (f.leg, f.start, f.stop) in lost else k
            for f, k in zip(falls, kinds, strict=True)]


def _kinds_text(kinds: list[tuple[str, int]]) -> str:
    """Say how many footfalls of each kind were found, e.g. ``2 backward, 1 standing``."""
    names = [k for k, _ in kinds]
    return ", ".join(f"{names.count(k)} {k}" for k in sorted(set(names))) or "no footfall"


def _info(tracks: KeypointTracks, *, ground: GroundLine, scale: Scale, stances: tuple[Any, ...],
          events: list[dict[str, Any]], excluded: list[dict[str, Any]]) -> TrajectoryInfo:
    """Assemble ``trajectory.json``'s metadata."""
    directions = [e["direction"] for e in events]
    counts = {d: directions.count(d) for d in ("left_to_right", "right_to_left")}
    main = max(dict.fromkeys(directions), key=directions.count)  # a tie: the first stance's
    sign = 1.0 if main == "left_to_right" else -1.0
    per_stance = [e["px_per_m"] for e in events]
    return TrajectoryInfo(
        px_per_m=scale.px_per_m, px_per_m_by_leg=scale.px_per_m_by_leg,
        scale_method=scale.method, leg_length_px_by_leg=scale.leg_length_px_by_leg,
        direction=main, ground_slope_rad=sign * ground.slope_rad,
        ground_offset_px={leg: ground.offset_px[depth_side(leg, int(sign))] for leg in SIDES},
        ground_points=ground.n_points,
        stance_count=len(stances), fps=tracks.info.fps,
        filter=f"none; within each stance: {events[0]['smoothing']}",
        stance_events=events, excluded_stances=excluded, vertical_tilt_rad=sign * ground.tilt_rad,
        scale_spread=float((max(per_stance) - min(per_stance)) / np.median(per_stance)),
        stances_by_direction=counts)

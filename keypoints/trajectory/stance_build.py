"""Forward-walking footfalls → `Stance` records and their event rows (``trajectory.json``).

Each stance is converted with its own scale (thigh + shank measured in it), mirrored by its own
walking direction, and smoothed *within* the stance only (`fuse_stances`, a leg's stances
together: one rigid foot). Its heel strike and
toe-off are the footfall's (the lowest foot point reaching and the last one leaving the ground);
Zeni's events are the cross-check.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from keypoints.params import TrajectoryParams
from keypoints.tracking.tracks import NO_FILTER, KeypointTracks
from keypoints.trajectory.contact_ends import ContactEndParams, cut_stance, off_contact_ends
from keypoints.trajectory.contact_time import ContactTimeParams, merged_cut, swing_side, time_cut
from keypoints.trajectory.events import running_median, zeni_check
from keypoints.trajectory.foot_state import median_half_width
from keypoints.trajectory.footfalls import SIDES, Footfall
from keypoints.trajectory.ground import GroundLine, depth_side
from keypoints.trajectory.leg_floors import leg_floors_m, rolling_line_m
from keypoints.trajectory.legs import PART_KEYS, LegPoints
from keypoints.trajectory.local_ground import footfall_ground_m, lowered
from keypoints.trajectory.planted import drop_unplanted
from keypoints.trajectory.reidentify import reidentify
from keypoints.trajectory.rigid_consistency import drop_nonrigid
from keypoints.trajectory.rigid_foot import FusedStance, FusionParams, StanceInput
from keypoints.trajectory.scale import segment_length_px, stance_px_per_m
from keypoints.trajectory.stance_fusion import fuse_confirmed
from keypoints.trajectory.toe_rocker import toe_off
from keypoints.trajectory.trajectories import Stance

_MIN_SEEN = 4
_EDGE_S = 0.1  # the ankle and hip must be seen this close to the heel strike and toe-off
_ROLLING = "rigid_rolling"


def _rows(fall: Footfall) -> np.ndarray:
    return np.arange(fall.start, fall.stop)


def _pick(stack: np.ndarray, fall: Footfall) -> np.ndarray:
    """Return a footfall's samples of a (2, n, ...) per-label stack, side per sample."""
    return np.asarray(stack[fall.side, _rows(fall)])


def _stance_points(legs: dict[str, LegPoints], fall: Footfall
                   ) -> tuple[dict[str, np.ndarray], Footfall]:
    """Image-up px (m, 2) of the stance foot's hip, knee, ankle and contacts, by part key.

    The stance foot re-identified per sample (`reidentify`; the footfall returned with those
    sides); a dropped sample's knee, ankle and foot points are NaN.
    """
    rows = _rows(fall)
    ankles = np.stack([legs[s].ankle[rows] for s in SIDES])
    first = {key: _pick(np.stack([getattr(legs[s], key) for s in SIDES]), fall)
             for key in ("hip", "knee", "ankle")}
    leg_px = float(np.nanmedian(segment_length_px(first["hip"], first["knee"], first["ankle"])))
    side, dropped = reidentify(fall.side, ankles, leg_px)
    fall = replace(fall, side=side)
    out = {key: _pick(np.stack([getattr(legs[s], key) for s in SIDES]), fall)
           for key in ("hip", "knee", "ankle")}
    contacts = _pick(np.stack([legs[s].contacts for s in SIDES]), fall)
    if legs["L"].has_feet:
        for j, name in enumerate(legs["L"].contact_names):
            out[PART_KEYS[name]] = contacts[:, j]
    lower = {key: np.where(dropped[:, None], np.nan, xy) for key, xy in out.items() if key != "hip"}
    return {**out, **lower}, fall


def _confidence(legs: dict[str, LegPoints], fall: Footfall) -> dict[str, np.ndarray]:
    """Per part key, the stance foot's confidences (m,)."""
    keys = set(legs["L"].confidence) & set(legs["R"].confidence)
    return {k: _pick(np.stack([legs[s].confidence[k] for s in SIDES]), fall) for k in keys}


def _to_metres(points_px: dict[str, np.ndarray], ground: GroundLine, leg: str, px_per_m: float,
               direction: int) -> dict[str, np.ndarray]:
    """Image-up px → the forward ground frame in metres (x along the walk, y up)."""
    flip = np.array([float(direction), 1.0])
    return {k: ground.to_ground(v, leg) / px_per_m * flip for k, v in points_px.items()}


def _lowest_part(points_m: dict[str, np.ndarray], row: int) -> str:
    """Name the contact part lowest at one sample (``ankle`` without foot points)."""
    parts: list[str] = [k for k in ("heel", "big_toe", "small_toe") if k in points_m]
    parts = parts or ["ankle"]
    heights = [points_m[k][row, 1] for k in parts]
    return parts[int(np.nanargmin(heights))] if np.isfinite(heights).any() else parts[0]


def _zeni(legs: dict[str, LegPoints], fall: Footfall, pelvis: np.ndarray, ground: GroundLine,
          *, px_per_m: float, direction: int, rate_hz: float) -> dict[str, int | None]:
    """Zeni's offsets (frames) for one footfall, on its majority label's heel and toe.

    Lightly smoothed by a running median over ±1/30 s (`median_half_width`), as the toe
    rocker's Zeni check: a 3-sample median spans ±67 ms at 15 fps, ±17 ms at 60.
    """
    half = median_half_width(rate_hz)
    names = legs[fall.leg].contact_names
    if "Heel" not in names or "BigToe" not in names:
        return {"zeni_heel_strike_offset_frames": None, "zeni_toe_off_offset_frames": None}

    def fx(xy: np.ndarray, leg: str | None) -> np.ndarray:
        return np.asarray(running_median(ground.to_ground(xy, leg)[:, 0] * direction / px_per_m,
                                          half))

    contacts = legs[fall.leg].contacts
    side = depth_side(fall.leg, direction)
    check = zeni_check(fall, fx(contacts[:, names.index("Heel")], side),
                       fx(contacts[:, names.index("BigToe")], side), fx(pelvis, None))
    return {"zeni_heel_strike_offset_frames": check.heel_strike_frames,
            "zeni_toe_off_offset_frames": check.toe_off_frames}


@dataclass(frozen=True)
class _Prepared:
    """One forward footfall in metres, ready to fuse."""

    fall: Footfall
    direction: int
    px_per_m: float
    points: dict[str, np.ndarray]
    stance: StanceInput
    floor_m: float = 0.0
    nonrigid_dropped: int = 0
    unplanted_dropped: int = 0
    off_contact_cut: tuple[int, int] = (0, 0)
    source: Footfall | None = None  # the footfall as found (before the events moved)
    toe_off_method: str | None = None  # without a toe point (`toe_rocker`)
    zeni: dict[str, int | None] | None = None  # without a toe point: on the ankle

    @property
    def side(self) -> str:
        """The footfall's depth side (`depth_side`): its ground frame and fusion group."""
        return depth_side(self.fall.leg, self.direction)


def _prepare(legs: dict[str, LegPoints], fall: Footfall, direction: int, *, ground: GroundLine,
             tracks: KeypointTracks, params: TrajectoryParams, pelvis: np.ndarray) -> _Prepared:
    """Convert one footfall with its own scale and direction.

    Its foot samples off the planted foot or breaking its rigidity are dropped, and an end
    sample taken with the foot in the air is cut (`contact_ends` by its height, `contact_time`
    by the contact instant the swing samples next to it place: the events move inward).
    Without a toe point the toe-off is placed past the footfall's end first (`toe_rocker`).
    """
    source, toe = fall, None
    if not {"BigToe", "SmallToe"} & set(legs["L"].contact_names):
        toe = toe_off(legs, fall, direction, ground=ground, pelvis=pelvis, rate_hz=tracks.rate_hz)
        fall = toe.fall
    px, fall = _stance_points(legs, fall)
    scale = stance_px_per_m(segment_length_px(px["hip"], px["knee"], px["ankle"]), params)
    points = _to_metres(px, ground, depth_side(fall.leg, direction), scale, direction)
    floor = footfall_ground_m(points, params.footfall_ground_sigmas)
    points, unplanted = drop_unplanted(lowered(points, floor), params.unplanted_sigmas,
                                       params.unplanted_floor_m)
    points, dropped = drop_nonrigid(points, params.nonrigid_sigmas, params.nonrigid_floor_m)
    t_s = tracks.t_s[fall.start:fall.stop]
    before, after = (swing_side(legs, fall, end, ground=ground, t_s=tracks.t_s, px_per_m=scale,
                                direction=direction, floor_m=floor) for end in (0, -1))
    cut = merged_cut(len(t_s), off_contact_ends(points, ContactEndParams()),
                     time_cut(t_s, points, before, after, ContactTimeParams()))
    points, confidence, fall = cut_stance(points, _confidence(legs, fall), fall, cut)
    t_s = tracks.t_s[fall.start:fall.stop].copy()
    return _Prepared(fall, direction, scale, points,
                     StanceInput(t_s=t_s, points_m=points, confidence=confidence),
                     floor_m=floor, nonrigid_dropped=dropped, unplanted_dropped=unplanted,
                     off_contact_cut=cut, source=source,
                     toe_off_method=None if toe is None else toe.method,
                     zeni=None if toe is None else {
                         "zeni_heel_strike_offset_frames": toe.zeni.heel_strike_frames,
                         "zeni_toe_off_offset_frames": toe.zeni.toe_off_frames})


def _seen(p: _Prepared) -> bool:
    """Whether the ankle and hip are seen in enough samples to fuse, and near both events.

    Near: within ``_EDGE_S`` of the heel strike and of the toe-off; otherwise the fusion
    would extrapolate them (a hip out of the picture for the last 5 of 16 samples, as the
    walker leaves: leg angle 3.6° and heights 9 mm off at toe-off).
    """
    t = p.stance.t_s
    first, last = t <= t[0] + _EDGE_S, t >= t[-1] - _EDGE_S
    for k in ("ankle", "hip"):
        seen = np.isfinite(p.points[k]).all(axis=1)
        if int(seen.sum()) < _MIN_SEEN or not (seen & first).any() or not (seen & last).any():
            return False
    return True


def _event_row(p: _Prepared, fused: FusedStance, index: int, zeni: dict[str, int | None],
               tracks: KeypointTracks) -> dict[str, Any]:
    """One stance's row of ``trajectory.json`` ``stance_events``."""
    fall = p.fall
    return {
        "stance": index, "leg": fall.leg,
        "direction": "left_to_right" if p.direction > 0 else "right_to_left",
        "heel_strike_frame": int(tracks.frame[fall.start]),
        "toe_off_frame": int(tracks.frame[fall.stop - 1]),
        "heel_strike_method": f"foot contact: {_lowest_part(p.points, 0)} reaches the ground",
        "toe_off_method": p.toe_off_method
        or f"foot contact: {_lowest_part(p.points, -1)} leaves the ground",
        **zeni, "px_per_m": p.px_per_m, "noise_sd_m": fused.noise_sd_m,
        "smoothing": fused.method, "footfall_floor_m": p.floor_m,
        "nonrigid_samples_dropped": p.nonrigid_dropped,
        "unplanted_samples_dropped": p.unplanted_dropped,
        "off_contact_samples_cut": list(p.off_contact_cut)}


def build_stances(legs: dict[str, LegPoints], used: list[tuple[Footfall, int]], *,
                  pelvis: np.ndarray, ground: GroundLine, tracks: KeypointTracks,
                  params: TrajectoryParams
                  ) -> tuple[tuple[Stance, ...], list[dict[str, Any]], list[Footfall]]:
    """Return the stances (by heel strike), their event rows and the footfalls not usable.

    A forward footfall is not usable when its ankle or hip is seen in too few samples to fuse
    (after the samples off the planted foot or breaking its rigidity were dropped), or not
    within 0.1 s of its heel strike or toe-off (out of the picture: `_seen`): it is returned,
    and reported as ``unseen`` in ``excluded_stances``.

    Each leg's stances are fused together (`fuse_stances`: one foot shape, one rolling line;
    ``FusionParams.frame_noise`` False on a low-passed track, see there).
    Heights are above the sole: the keypoints sit above it by the same amount on both feet, so
    each leg's rolling line (`rolling_line_m`) is moved to the legs' mean (``sole_offset_m``,
    one value: the two legs' estimates scatter by ±4 mm on the generator's cases, where it
    brings the stance heights from 2.9 to 2.1 mm RMS on the base case, 4.5 to 2.4 on
    ``everything``), and a stance fused without rolling is lowered by it. A line above the
    keypoints' ground line is no sole (the keypoints cannot lie below it) and does not count.
    When both legs roll, each leg's floor is that mean ± half the step their fused ankles show
    at equal foot angles (`leg_floors_m`; ``leg_floor_m``): not exactly one floor.

    Parameters
    ----------
    legs : dict of str to LegPoints
    used : list of (Footfall, int)
        Forward-walking footfalls in order of heel strike and their direction (±1, image x).
    pelvis : ndarray, shape (n, 2)
        Mid-hip, image-up px.
    ground : GroundLine
    tracks : KeypointTracks
        For the times and frame numbers.
    params : TrajectoryParams
    """
    ready = [_prepare(legs, f, d, ground=ground, tracks=tracks, params=params, pelvis=pelvis)
             for f, d in used]
    prepared = [p for p in ready if _seen(p)]
    fused = fuse_confirmed(prepared, FusionParams(frame_noise=tracks.info.filter == NO_FILTER))
    stances: list[Stance] = []
    events: list[dict[str, Any]] = []
    by_leg = {leg: [f for i, f in fused.items() if prepared[i].side == leg] for leg in SIDES}
    lines = {leg: rolling_line_m(v) for leg, v in by_leg.items()}
    sole = float(np.mean([v for v in lines.values() if v < 0] or [0.0]))  # NaN: never rolled
    floors = leg_floors_m(sole, by_leg)
    unseen = [p.source or p.fall for p in ready if not _seen(p)]
    for i, p in enumerate(prepared):
        f = fused[i]
        if f is None:
            unseen.append(p.source or p.fall)
            continue
        floor = floors[p.side] if floors is not None else sole
        lift = params.ankle_height_m if not legs["L"].has_feet else \
            (lines[p.side] - floor if f.method == _ROLLING else -sole)
        stances.append(_stance(p, f, len(stances), lift))
        zeni = p.zeni or _zeni(legs, p.fall, pelvis, ground, px_per_m=p.px_per_m,
                               direction=p.direction, rate_hz=tracks.rate_hz)
        row = _event_row(p, f, len(stances) - 1, zeni, tracks)
        events.append({**row, "rolling_line_m": f.ground_m, "sole_offset_m": sole,
                       "leg_floor_m": floor if f.method == _ROLLING else sole})
    return tuple(stances), events, sorted(unseen, key=lambda fall: fall.start)


def _stance(p: _Prepared, fused: FusedStance, index: int, lift_m: float) -> Stance:
    """Return stance ``index`` of a prepared footfall ``p``: x from its first sample, y lifted."""
    ankle = fused.ankle_xy_m
    return Stance(index=index, leg=p.fall.leg, t_s=p.stance.t_s, x_m=ankle[:, 0] - ankle[0, 0],
                  y_m=ankle[:, 1] + lift_m, leg_angle_rad=fused.leg_angle_rad)


def excluded_rows(falls: list[Footfall], kinds: list[tuple[str, int]],
                  tracks: KeypointTracks) -> list[dict[str, Any]]:
    """Return the footfalls left out with their kind and frame range, in frame order.

    Kinds: those of `classify` other than forward walking, and ``"unseen"`` for a forward
    footfall whose ankle or hip is seen in too few samples to fuse.
    """
    rows = [{"leg": f.leg, "kind": kind, "first_frame": int(tracks.frame[f.start]),
             "last_frame": int(tracks.frame[f.stop - 1])}
            for f, (kind, _) in zip(falls, kinds, strict=True) if kind != "forward"]
    return sorted(rows, key=lambda r: r["first_frame"])

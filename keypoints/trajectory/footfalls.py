"""Footfalls: stances found where a foot rests on the floor, whatever its left/right label says.

Pose estimators swap the labels of the two legs, often for several frames around mid-swing
(MediaPipe on a real clip: runs of up to 7 frames, which a whole-track swap correction may get
wrong). A foot resting on the floor does not care: it stays low and slow at one place. Each
frame offers two feet (the L- and R-labelled keypoints). A foot is *planted* when its lowest
point (heel, toes; the ankle without foot keypoints) is below ``contact_height_m`` and that
point moves slower than ``contact_speed_m_s`` along the ground — the speed measured against the
same point of the nearer of the two feet ``k`` frames before and after, so a swapped label does
not look like a fast foot. Planted
samples start footfalls; a footfall goes on while a foot stays below ``bridge_height_m`` (a
rocker sole at mid-stance: heel and toes both a few cm up) within a few cm of its recent ankle
position — not required slow there, as real keypoints glide back after a swap — holes up to
0.06 s are closed, and it starts and ends planted. A footfall's leg is the majority label of its
samples (ghosts left out); each of its frames records which labelled keypoints hold that foot.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, replace

import numpy as np

from keypoints.nanstats import small_median
from keypoints.trajectory.foot_state import FootState
from keypoints.trajectory.footfall_merge import distinct, merge_border

_CLOSE_S = 0.06
_REAPPEAR_S = 0.25
_BLIND_S = 0.35  # shorter than any walking swing (0.43 s at 1.7 m/s): no step hides in it
_LINK_M = 0.2
_REFINE_S = 0.035
_SAME_M = 0.05
SAME_FOOT_M = _SAME_M  # two labels' points closer than this are one foot (`one_foot`)
_ANCHOR_M = 0.25
#: Unseen samples tolerated next to a stance's events (`_swing_seen`): a quarter of the
#: shortest walking stance (0.6 s at 1.7 m/s; min_stance_s is 0.2 s), so at most that much of
#: the stance's end is unknown, and under half of any walking swing (`_BLIND_S`), so no step
#: hides in it. Longer than `CleanParams.max_gap_s` (0.12 s, interpolated in the keypoints
#: stage) by the sample an outlier next to a hole adds.
_EVENT_GAP_S = 0.15
_BORDER_SAMPLES = 3  # a short footfall cut by the data's edge is reported from 3 samples
SIDES = ("L", "R")


@dataclass(frozen=True)
class Footfall:
    """One foot on the floor.

    Attributes
    ----------
    start, stop : int
        Samples [start, stop): heel strike (first) to toe-off (last).
    side : ndarray of int, shape (stop - start,)
        Per sample, which labelled leg (0 = ``L``, 1 = ``R``) holds this foot.
    leg : str
        Majority label, ``"L"`` or ``"R"``.
    x_m : float
        Median ankle x (ground frame, image direction) over the footfall.
    complete : bool
        Seen swing (the foot seen, not planted here) for ``min_swing_s`` before and after.
    border : bool
        Shorter than ``min_stance_s`` and cut by the edge of the seen data (a foot unseen
        within ``min_swing_s`` of it, or the recording's end): a footfall the picture's edge
        cut, reported and never used.
    short : bool
        Planted for under ``min_stance_s`` away from the data's edges, in 3 samples or more
        (``report_short`` of `find_footfalls`): at a low frame rate a stance's few samples,
        some too fast for the contact speed in the keypoints' noise, leave too short a
        planted run; reported, never used, so that a lost stance is not lost silently.
    """

    start: int
    stop: int
    side: np.ndarray
    leg: str
    x_m: float
    complete: bool
    border: bool = False
    short: bool = False


def _masks(state: FootState, contact_height_m: float, bridge_height_m: float,
           speed_m_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Return (planted, near) masks (n, 2).

    Planted: below the contact height and slow (a footfall's first and last samples); near:
    below the bridge height (extends a footfall).
    """
    height = state.height_m
    with np.errstate(invalid="ignore"):
        slow = state.lowest_speed_m_s() < speed_m_s
        return (height < contact_height_m) & slow, height < bridge_height_m


def _reference(members: list[tuple[int, int]], x_m: np.ndarray) -> float:
    """Return the median ankle x of a footfall's last five samples (robust to a glide)."""
    return small_median([x_m[m] for m in members[-5:]])


def _link(planted: np.ndarray, near: np.ndarray, state: FootState, gap: int,
          reappear: int) -> list[list[tuple[int, int]]]:
    """Return footfalls as lists of (sample, side) linked by ankle x.

    Each open footfall takes, per sample, the lowest foot near the ground within ``_LINK_M``
    of its recent ankle x and ``_ANCHOR_M`` of its first (a stance ankle rolls forward by
    less; a foot sliding farther is a shuffle); a planted foot that none took starts a new one.
    After a hole of more than ``gap`` samples (up to ``reappear``) only a planted foot within
    ``_SAME_M`` of the recent ankle x continues it: a planted foot does not move while a pose
    estimator puts both its labels on the passing swing foot (sports2d_demo4: ~5 frames), and
    no foot lifts off and lands again on the same spot that fast while walking. A hole where
    at most one foot is seen (absent frames, a passer hiding a leg, or both labels on one
    foot: `FootState.two_feet_seen`) says nothing against the rolling foot: up to
    ``_BLIND_S`` it is bridged by the ordinary rules.
    """
    x_m, height = state.ankle_x_m, state.height_m
    # two feet seen: the only sign of labels elsewhere; counted, so that any in a hole is O(1)
    seen = np.concatenate([[0], np.cumsum(state.two_feet_seen())]).tolist()
    blind = max(int(round(_BLIND_S * state.rate_hz)), reappear)
    done: list[list[tuple[int, int]]] = []
    open_: list[list[tuple[int, int]]] = []
    for t in range(len(x_m)):
        alive = [_alive(c, t, seen, reappear, blind) for c in open_]
        done += [c for c, a in zip(open_, alive, strict=True) if not a]
        open_ = [c for c, a in zip(open_, alive, strict=True) if a]
        taken: set[int] = set()
        for c in sorted(open_, key=len, reverse=True):
            ref, anchor = _reference(c, x_m), small_median([x_m[m] for m in c[:3]])
            bridged = t - c[-1][0] > gap + 1 and _any_seen(seen, c[-1][0] + 1, t)
            free = [s for s in (0, 1) if s not in taken and near[t, s]
                    and abs(x_m[t, s] - ref) < _LINK_M and abs(x_m[t, s] - anchor) < _ANCHOR_M
                    and (not bridged or (planted[t, s] and abs(x_m[t, s] - ref) < _SAME_M))]
            if free:
                best = min(free, key=lambda s: height[t, s])
                c.append((t, best))
                taken.add(best)
        open_ += [[(t, s)] for s in (0, 1) if s not in taken and planted[t, s]]
    return sorted(done + open_, key=lambda c: c[0][0])


def _alive(footfall: list[tuple[int, int]], t: int, seen: list[int], reappear: int,
           blind: int) -> bool:
    """Whether an open footfall may still continue at sample ``t``.

    Its hole (samples since its last member) at most ``reappear``, or at most ``blind`` with
    no sample in it that shows both feet (``seen``: their running count, `_any_seen`).
    """
    last = footfall[-1][0]
    hole = t - last - 1
    return hole <= reappear or (hole <= blind and not _any_seen(seen, last + 1, t))


def _any_seen(count: list[int], start: int, stop: int) -> bool:
    """Whether samples ``start``…``stop − 1`` hold one that shows both feet.

    ``count[i]``: how many of the samples before ``i`` show both feet.
    """
    return stop > start and count[stop] > count[start]


def _trim(members: list[tuple[int, int]], planted: np.ndarray) -> list[tuple[int, int]]:
    """Drop the samples not planted at both ends of a footfall (it starts and ends planted)."""
    idx = [i for i, (t, s) in enumerate(members) if planted[t, s]]
    return members[idx[0]:idx[-1] + 1] if idx else []


def _footfall(members: list[tuple[int, int]], state: FootState, swing: int,
              linked: list[tuple[int, int]]) -> Footfall:
    """Return the footfall of linked samples; frames without a member take the previous side.

    ``linked`` is the whole linked run (before trimming). Complete: the foot left the floor
    before the data ended on both sides (the run ends before the data does, or after the
    toe-off the linked foot ended the data more than ``_SAME_M`` from where it left: it
    swings low, not rests), and both feet are seen for ``swing`` samples before heel strike
    and after toe-off (`_swing_seen`: a short hole among them allowed), every contact part of
    the foot seen near each event (within as many samples: toes outside the picture, heel
    inside, would make the heel lifting look like the toe-off).
    """
    start, stop = members[0][0], members[-1][0] + 1
    side = np.zeros(stop - start, dtype=int)
    for t, s in members:
        side[t - start:] = s
    leg = _majority_leg(members, state.one_foot)
    x = state.ankle_x_m[np.arange(start, stop), side]
    n = len(state.height_m)
    seen = np.isfinite(state.height_m).all(axis=1) & np.isfinite(state.ankle_x_m).all(axis=1)
    first, last = linked[0][0], linked[-1][0]
    left = last < n - 1 or abs(state.ankle_x_m[linked[-1]] - state.ankle_x_m[members[-1]]) \
        > _SAME_M
    gap = int(np.floor(_EVENT_GAP_S * state.rate_hz + 1e-9))
    inside = _swing_seen(seen[:start][::-1], swing, gap) and _swing_seen(seen[stop:], swing, gap) \
        and _parts_seen(state, start, side[0], swing + gap) \
        and _parts_seen(state, stop - 1, side[-1], swing + gap)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # the ankle unseen throughout: NaN
        x_median = float(np.nanmedian(x))
    return Footfall(start=start, stop=stop, side=side, leg=leg, x_m=x_median,
                    complete=0 < first and left and inside, border=not inside)


def _majority_leg(members: list[tuple[int, int]], one_foot: np.ndarray | None) -> str:
    """Return the label most of a footfall's samples give its foot, ghosts left out.

    A sample with both labels on one foot (`FootState.one_foot`, the "ghost") has this foot
    under either label, picked at random: no vote (``ghost_leg``, a quarter of its files lost,
    seed 2: 10 ghosts of 18 put a stance on the wrong leg). None else: all vote; a tie, the
    first sample's label.
    """
    votes = [s for t, s in members if one_foot is None or not one_foot[t]] \
        or [s for _, s in members]
    right = float(np.mean(votes))
    return SIDES[votes[0]] if right == 0.5 else SIDES[int(right > 0.5)]


def _swing_seen(seen: np.ndarray, swing: int, gap: int) -> bool:
    """Whether ``swing`` of the first ``swing + gap`` samples away from an event are seen.

    ``seen`` (bool, from the event outward): both feet seen. Up to ``gap`` unseen samples
    (`_EVENT_GAP_S`: absent frames, a rejected keypoint) only make the event's time that
    uncertain; the data's edge (fewer samples left) or a longer hole leave the stance cut.
    """
    return int(seen[:swing + gap].sum()) >= swing


def _parts_seen(state: FootState, at: int, side: int, swing: int) -> bool:
    """Whether each contact part of foot ``side`` is seen within ``swing`` samples of ``at``."""
    y = state.contact_xy_m[max(at - swing, 0):at + swing + 1, side, :, 1]
    return bool(np.isfinite(y).any(axis=0).all())


def _refine(fall: Footfall, strict: np.ndarray, window: int) -> Footfall:
    """Move heel strike and toe-off to the first and last strictly planted samples nearby.

    Within ±``window`` samples of them; unchanged where there is none.
    """
    n = len(strict)
    first, last = int(fall.side[0]), int(fall.side[-1])
    starts = [t for t in range(fall.start - window, fall.start + window + 1)
              if 0 <= t < n and strict[t, first]]
    ends = [t for t in range(fall.stop - 1 - window, fall.stop + window)
            if 0 <= t < n and strict[t, last]]
    start = starts[0] if starts else fall.start
    stop = ends[-1] + 1 if ends else fall.stop
    if stop - start < 2:
        return fall
    side = np.concatenate([np.full(max(fall.start - start, 0), first), fall.side,
                           np.full(max(stop - fall.stop, 0), last)])
    offset = max(start - fall.start, 0)
    return replace(fall, start=start, stop=stop, side=side[offset:offset + stop - start])


def find_footfalls(state: FootState, *, contact_height_m: float, bridge_height_m: float,
                   contact_speed_m_s: float, min_stance_s: float, min_swing_s: float = 0.1,
                   strict_speed_m_s: float | None = None, report_short: bool = False
                   ) -> list[Footfall]:
    """Return every footfall at least ``min_stance_s`` long, in order of heel strike.

    And the shorter ones, of 3 samples or more, cut by the edge of the seen data (``border``:
    a foot at the picture's edge or the recording's), to be reported, not used.

    Parameters
    ----------
    state : FootState
        Heights and ankle x of both labelled feet, metres in the ground frame.
    contact_height_m, bridge_height_m, contact_speed_m_s, min_stance_s : float
        See `keypoints.TrajectoryParams`.
    min_swing_s : float
        Seen, unplanted samples needed before and after for a footfall to be complete.
    strict_speed_m_s : float, optional
        Events refined within ±0.1 s to the first and last samples planted at this (lower)
        speed: the footfalls are found with the speed that real jitter needs, the events
        placed with the one clean data allow.
    report_short : bool
        Also return the shorter ones of 3 samples or more inside the seen data
        (``short``), to be reported, not used.

    Returns
    -------
    list of Footfall
    """
    planted, near = _masks(state, contact_height_m, bridge_height_m, contact_speed_m_s)
    gap = max(int(round(_CLOSE_S * state.rate_hz)), 1)
    reappear = max(int(round(_REAPPEAR_S * state.rate_hz)), gap)
    swing = max(int(np.ceil(min_swing_s * state.rate_hz)), 1)
    strict = planted if strict_speed_m_s is None else \
        _masks(state, contact_height_m, bridge_height_m, strict_speed_m_s)[0]
    window = max(int(round(_REFINE_S * state.rate_hz)), 1)
    out = []
    for linked in _link(planted, near, state, gap, reappear):
        members = _trim(linked, planted)
        if members:
            fall = _refine(_footfall(members, state, swing, linked), strict, window)
            if (fall.stop - fall.start - 1) / state.rate_hz >= min_stance_s:
                out.append(replace(fall, border=False))
            elif fall.border and fall.stop - fall.start >= _BORDER_SAMPLES:
                out.append(replace(fall, complete=False))
            elif report_short and fall.stop - fall.start >= _BORDER_SAMPLES:
                out.append(replace(fall, complete=False, short=True))
    return merge_border(distinct(out, same_m=_SAME_M))

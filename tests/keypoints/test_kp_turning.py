"""A walk there and back (issue 9, item 8): walker selection, legs across a turn, cut footfalls.

Units for the three rules that made the generator's ``turning`` case work: the walker is the
track whose x spans the widest range (its net travel is ~0), the feet alternate only along a run
of footfalls walked one way, and a footfall whose hip stops in one of its thirds is not a
walking stance. And footfalls cut short by the data's edge are returned as ``border``.
"""

from __future__ import annotations

import numpy as np

from keypoints.tracking.tracking import select_walker, travel_range_px
from keypoints.trajectory.footfalls import Footfall, FootState, find_footfalls
from keypoints.trajectory.ground import depth_side
from keypoints.trajectory.heading import FootfallMotion, frame_direction, walking_direction
from keypoints.trajectory.relabel import alternate_legs

RATE = 30.0
RNG = np.random.default_rng(7)


def _there_and_back_px(n: int = 220, span_px: float = 800.0) -> np.ndarray:
    """Centre x of a walker crossing ``span_px`` and coming back to 50 px from the start."""
    half = n // 2
    x = np.r_[np.linspace(0.0, span_px, half), np.linspace(span_px, 50.0, n - half)]
    return x + RNG.normal(0.0, 2.0, n)


def test_the_range_of_a_walk_there_and_back_is_its_span() -> None:
    x = _there_and_back_px()
    x[40] += 300.0  # one stray detection
    assert abs(x[-1] - x[0]) < 70.0  # the net travel says nothing
    # span 800 px at 7.3 px per sample; the median over 15 samples (0.5 s) starts 7 samples in
    # (51 px) and rounds the far end by ~4 samples (27 px): 722 px expected
    assert 700.0 < travel_range_px(x, 7) < 810.0
    still = 400.0 + 2.5 * np.sin(np.arange(220) / 30.0) + RNG.normal(0.0, 2.0, 220)
    assert travel_range_px(still, 7) < 10.0  # ±2.5 px sway + 2 px jitter
    assert travel_range_px(np.array([np.nan, 3.0]), 7) == 0.0


def _people(x_px: np.ndarray, height_px: float = 440.0) -> np.ndarray:
    """One person per value of x: 25 keypoints spread over the height, confidence 1."""
    k = 25
    pts = np.ones((len(x_px), k, 3))
    pts[:, :, 0] = x_px[:, None] + np.linspace(-20.0, 20.0, k)
    pts[:, :, 1] = np.linspace(300.0, 300.0 + height_px, k)
    return pts


def test_the_walker_who_comes_back_is_chosen_over_a_bystander() -> None:
    n = 220
    walker, bystander = _there_and_back_px(n), 1500.0 + RNG.normal(0.0, 2.0, n)
    points = np.concatenate([_people(walker), _people(bystander)])
    track_of = np.r_[np.zeros(n, int), np.ones(n, int)]
    person_file = np.r_[np.arange(n), np.arange(n)]
    order = np.argsort(person_file, kind="stable")
    sel = select_walker(points[order], track_of[order], person_file[order], RATE, 0.25)
    assert sel.track == 0 and sel.n_tracks == 2
    assert "runner-up track 1" in sel.reason


def _fall(leg: str, start: int, stop: int, side: np.ndarray | None = None) -> Footfall:
    s = np.full(stop - start, 0 if leg == "L" else 1) if side is None else side
    return Footfall(start=start, stop=stop, side=s, leg=leg, x_m=0.0, complete=True)


def test_the_feet_alternate_along_each_way_not_across_the_turn() -> None:
    """Four steps there, one foot down twice in the turn (it slid round: two footfalls), three
    steps back, every label right. One chain through the turn forces the alternation on and
    puts the three stances after it on the wrong leg; a chain per way keeps them."""
    falls = [_fall("R", 0, 18), _fall("L", 12, 30), _fall("R", 24, 42), _fall("L", 36, 54),
             _fall("R", 48, 80), _fall("R", 75, 100),  # the turn
             _fall("L", 100, 118), _fall("R", 112, 130), _fall("L", 124, 142)]
    truth = [f.leg for f in falls]
    travel = [1, 1, 1, 1, 0, 0, -1, -1, -1]
    assert alternate_legs(falls, RATE, travel) == truth
    assert alternate_legs(falls, RATE)[6:] == ["R", "L", "R"]  # one chain: all three wrong


def test_a_swapped_label_is_still_corrected_within_a_way() -> None:
    side = np.ones(18, int)  # the L foot's labels say R throughout this footfall
    falls = [_fall("R", 0, 18), _fall("R", 12, 30, side), _fall("R", 24, 42), _fall("L", 36, 54)]
    assert alternate_legs(falls, RATE, [1, 1, 1, 1]) == ["R", "L", "R", "L"]


def test_a_footfall_whose_hip_stops_is_not_walking() -> None:
    kw = {"leg_length_m": 0.98, "min_walk_speed_legs": 0.25}  # 0.245 m/s
    steady = FootfallMotion(facing=1, hip_dx_m=0.6, duration_s=0.6,
                            hip_dx_thirds_m=(0.2, 0.2, 0.2))
    stopping = FootfallMotion(facing=1, hip_dx_m=0.45, duration_s=0.9,  # 0.5 m/s on average
                              hip_dx_thirds_m=(0.3, 0.15, 0.0))
    back = FootfallMotion(facing=1, hip_dx_m=-0.6, duration_s=0.6,
                          hip_dx_thirds_m=(-0.2, -0.2, np.nan))  # the hip unseen at the end
    assert walking_direction(steady, **kw) == 1
    assert walking_direction(stopping, **kw) == 0
    assert walking_direction(back, **kw) == -1
    unmeasured = FootfallMotion(facing=1, hip_dx_m=0.45, duration_s=0.9)
    assert walking_direction(unmeasured, **kw) == 1


def _state(heights: np.ndarray) -> FootState:
    """Both feet planted at fixed x (0 and 0.7 m), at the given heights (n, 2), NaN unseen."""
    x = np.where(np.isfinite(heights), np.array([0.0, 0.7]), np.nan)
    contacts = np.stack([x, heights], axis=-1)[:, :, None, :]
    return FootState(contact_xy_m=contacts, ankle_x_m=x, rate_hz=RATE)


def test_a_footfall_cut_by_the_data_edge_is_border() -> None:
    """The R foot is planted for the recording's first 4 samples (its heel strike before it);
    the L foot is planted for 4 samples in the middle, both feet seen around it: only the
    first is cut by the data's edge. Neither is a stance (< 0.2 s)."""
    h = np.full((40, 2), 0.15)
    h[:4, 1] = 0.0
    h[20:24, 0] = 0.0
    falls = find_footfalls(_state(h), contact_height_m=0.02, bridge_height_m=0.08,
                           contact_speed_m_s=0.3, min_stance_s=0.2)
    # the first sample has no speed (it needs ±0.05 s): planted from sample 1
    assert [(f.leg, f.start, f.stop, f.border, f.complete) for f in falls] == [
        ("R", 1, 4, True, False)]
    h[24:30, 1] = np.nan  # the other foot is out of the picture just after the L footfall
    falls = find_footfalls(_state(h), contact_height_m=0.02, bridge_height_m=0.08,
                           contact_speed_m_s=0.3, min_stance_s=0.2)
    assert [(f.leg, f.start, f.border) for f in falls] == [("R", 1, True), ("L", 20, True)]


def test_after_the_turn_each_leg_is_on_the_other_depth_side() -> None:
    assert [depth_side(leg, 1) for leg in "LR"] == ["L", "R"]
    assert [depth_side(leg, -1) for leg in "LR"] == ["R", "L"]


def test_the_frames_of_a_stop_and_turn_take_the_nearest_walking_way() -> None:
    """1 m/s there (250 px/s at 30 fps), 1 s still (±2 px jitter), 1 m/s back."""
    walk = np.linspace(0.0, 250.0, 30)
    x = np.r_[walk, 250.0 + RNG.normal(0.0, 2.0, 30), 250.0 - walk] + RNG.normal(0.0, 1.0, 90)
    way = frame_direction(x, RATE, walk_px_s=250.0)
    assert set(way[:30]) == {1} and set(way[60:]) == {-1}
    assert set(way[30:45]) == {1} and set(way[46:60]) == {-1}  # the still second: split
    assert set(frame_direction(np.full(20, 3.0), RATE, walk_px_s=float("nan"))) == {1}


def test_walking_backward_keeps_the_way_the_walker_faces() -> None:
    """The hip comes back, the toes still point to +x (40 px ahead of the heel, ±15 px): the
    legs keep their depth sides. Turned round (toes to −x), they swap."""
    walk = np.linspace(0.0, 250.0, 30)
    x = np.r_[walk, 250.0 - walk]
    facing = 40.0 + RNG.normal(0.0, 15.0, 60)
    facing[[5, 40]] = -40.0  # two frames with the foot labels crossed
    assert set(frame_direction(x, RATE, 250.0, facing)) == {1}
    facing[30:] *= -1
    way = frame_direction(x, RATE, 250.0, facing)
    assert set(way[:28]) == {1} and set(way[32:]) == {-1}

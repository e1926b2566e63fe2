"""Tracking through people passing, holes and absent foot points (issue 9, third round).

Unit cases for what the stress cases `crossing`, `second_walker`, `frames_missing`,
`ankles_only` and `mediapipe_no_small_toe` found: a gated assignment forced to match as many
pairs as it can hands a hidden walker's track to the passer; a constant-velocity prediction
across a long hole flips every leg label before it; a footfall cut by a hole where no foot is
seen; foot parts the layout names but the data never hold.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

import keypoints as kp
from keypoints.synthetic import case, generate, write_openpose
from keypoints.tracking.tracking import assign_tracks
from keypoints.trajectory.footfalls import FootState, find_footfalls
from keypoints.trajectory.legs import present_foot_parts


def _person(x: float, y: float, height: float, k: int = 25) -> np.ndarray:
    """K keypoints spread over ``height`` px around (x, y), confidence 1."""
    ys = y + np.linspace(-height / 2, height / 2, k)
    return np.column_stack([np.full(k, x), ys, np.ones(k)])


def test_a_hidden_walker_track_is_not_handed_to_the_passer() -> None:
    """Walker A (400 px tall) goes right at 5 px/frame, passer B (600 px) left at 20 px/frame.

    At frame 20 only A's feet (30 px tall, 230 px below A's centre: outside A's gate of
    200 px) and B (100 px ahead of A's prediction: inside it) are seen. Matching as many
    pairs as possible gives B to A's track and A's feet to B's (cost 100 + 250 px); leaving
    A's track unmatched costs half its gate (100 px), its feet a new track (7.5 px): cheaper.
    """
    points, owner = [], []
    for f in range(21):
        a_x, b_x = 500.0 + 5 * f, 500.0 + 5 * 20 + 100 + 20 * (20 - f)
        people = [_person(b_x, 500.0, 600.0)]
        people.append(_person(a_x, 500.0, 400.0) if f < 20 else _person(a_x, 730.0, 30.0))
        points += people
        owner += [f] * len(people)
    track = assign_tracks(np.array(points), np.array(owner), np.arange(21), 0.5, 15)
    a_track, b_track = track[1], track[0]
    assert a_track != b_track
    assert track[-2] == b_track  # the passer keeps its own track
    assert track[-1] not in (a_track, b_track)  # the feet start a new one


def _planted_state(hole: slice, rate_hz: float = 30.0) -> FootState:
    """One foot planted from sample 10 to 30 (its ankle rolling forward 0.2 m), swinging
    before and after (0.1 m up); the other foot always swinging high; nothing seen in
    ``hole``."""
    n = 45
    x = np.zeros((n, 2))
    x[:, 0] = np.interp(np.arange(n), [0, 10, 30, 44], [-0.6, 0.0, 0.2, 0.9])
    x[:, 1] = np.linspace(-0.5, 1.0, n)
    y = np.full((n, 2), 0.1)
    y[10:31, 0] = 0.0
    contact = np.stack([x, y], axis=-1)[:, :, None, :]
    contact[hole], x[hole] = np.nan, np.nan
    return FootState(contact_xy_m=contact, ankle_x_m=x, rate_hz=rate_hz)


def test_a_footfall_is_bridged_across_frames_where_no_foot_is_seen() -> None:
    """8 samples unseen mid-stance (0.27 s at 30 fps; the ankle rolls 8 cm meanwhile, more
    than the 5 cm a hole where the labels sit elsewhere allows): one footfall, complete."""
    kwargs = {"contact_height_m": 0.02, "bridge_height_m": 0.05, "contact_speed_m_s": 0.5,
              "min_stance_s": 0.3}
    falls = find_footfalls(_planted_state(slice(16, 24)), **kwargs)
    planted = [f for f in falls if f.leg == "L"]
    assert len(planted) == 1  # (the speed over ±1 sample moves each event by up to 2)
    assert planted[0].start <= 12 and planted[0].stop >= 29 and planted[0].complete
    too_long = find_footfalls(_planted_state(slice(14, 26)), **kwargs)  # 0.4 s: > _BLIND_S
    assert not any(f.start <= 12 and f.stop >= 29 for f in too_long)


def test_foot_parts_the_data_never_hold_are_not_contacts(tmp_path: Path) -> None:
    for name, parts in (("mediapipe_no_small_toe", ("Heel", "BigToe")),
                        ("no_heel", ("BigToe", "SmallToe")), ("ankles_only", ("Ankle",)),
                        ("human_foot", ("Heel", "BigToe", "SmallToe"))):
        spec = replace(case(name), duration_s=1.5)
        write_openpose(generate(spec), tmp_path / name)
        tracks = kp.track_walker(kp.read_openpose(tmp_path / name, fps=spec.fps))
        layout = kp.get_layout(tracks.info.layout)
        assert present_foot_parts(tracks, layout) == parts, name

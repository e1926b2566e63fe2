"""A footfall's leg is the majority label of its samples, the "ghost" samples left out (issue 9).

Where the estimator puts both labels on one foot (`FootState.one_foot`), the footfall's
linking picks either label for this foot at random; ``ghost_leg`` with a quarter of its files
lost (drop seed 2) had 10 such samples of a stance's 18, and their majority put the stance on
the wrong leg (an extra L stance, heights 30.9 mm off). The end-to-end case:
`test_kp_ghost_labels`.
"""

from __future__ import annotations

import numpy as np

from keypoints.trajectory.foot_state import FootState
from keypoints.trajectory.footfalls import _footfall

N = 30  # samples; the footfall covers 5 … 22


def _state(one_foot: np.ndarray | None) -> FootState:
    """Two feet on the floor 0.5 m apart, every part seen (heights 0, contacts at the ankle)."""
    ankle = np.tile([0.0, 0.5], (N, 1))
    contacts = np.zeros((N, 2, 1, 2))
    contacts[..., 0] = ankle[:, :, None]
    return FootState(contact_xy_m=contacts, ankle_x_m=ankle, rate_hz=30.0, one_foot=one_foot)


def test_ghost_samples_do_not_vote_for_the_leg() -> None:
    """18 samples: 8 on label R with the other foot elsewhere, 10 ghosts linked to label L.
    Counted, the ghosts make the stance L; left out, it is R. Without a ghost mask (None)
    every sample votes, as before."""
    members = [(t, 0 if 9 <= t < 19 else 1) for t in range(5, 23)]
    ghost = np.zeros(N, dtype=bool)
    ghost[9:19] = True
    assert _footfall(members, _state(ghost), 3, members).leg == "R"
    assert _footfall(members, _state(None), 3, members).leg == "L"


def test_a_footfall_of_ghosts_only_keeps_their_majority() -> None:
    """Every sample a ghost: nothing else to go by, all vote (2 L against 1 R: L)."""
    members = [(5, 0), (6, 0), (7, 1)]
    assert _footfall(members, _state(np.ones(N, dtype=bool)), 3, members).leg == "L"

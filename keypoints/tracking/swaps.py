"""Left/right leg-label swap correction optimised over the whole sequence.

Each frame t gets a state s_t: which chains of leg keypoints (upper leg, lower leg) have their
left and right labels swapped; 0 is "as read", all bits set a whole-leg swap. The cost
of a labelling is the sum over frames of the squared distance between each leg keypoint and its
constant-velocity prediction from the two previous frames (2·X_{t-1} − X_{t-2}; X_{t-1} when
X_{t-2} is missing; frames without any leg point are left out, and the prediction uses the
real time steps), plus a small prior per swapped frame that breaks the global left/right
symmetry toward the labels as read (a larger one for a partial swap, so that the lower leg,
with its four points, cannot drag the nearly coincident hips along). The minimum is found
exactly by dynamic programming (Viterbi) over the pair states (s_{t-1}, s_t).

Units: the costs are divided by the sequence's own residual scale σ² (`residual_scale_px2`:
the median squared prediction residual of one leg keypoint under its locally best labelling,
over ln 2, which makes it the mean square of a 2-D Gaussian residual), so that a cost is a
negative log-likelihood in nats and a prior the negative log of a swapped frame's prior
probability. The decision is then the same at any picture size (the costs and σ² both scale
with the size²) and follows the detector's noise (fixed-px noise on a large walker: a smaller
σ² than the size alone predicts). With px² priors (1 and 100 px²) the shared real clip at ×2
swapped 9 more frames and lost a stance.
"""

from __future__ import annotations

import itertools

import numpy as np


def _labelled(xy: np.ndarray, pairs: list[tuple[int, int]]) -> np.ndarray:
    """Return the leg points under both labellings, shape (2, n, 2 legs, P, 2)."""
    left = xy[:, [p[0] for p in pairs]]
    right = xy[:, [p[1] for p in pairs]]
    asread = np.stack([left, right], axis=1)
    return np.stack([asread, asread[:, ::-1]], axis=0)


def _grid_steps(n: int, step: np.ndarray | None, max_hole: float
                ) -> tuple[np.ndarray, np.ndarray]:
    """Return each frame t ≥ 2's step ratio (Δ_t / Δ_{t-1}) and whether it spans a long hole.

    Returns
    -------
    ratio : ndarray, shape (n - 2,)
    hole : ndarray of bool, shape (n - 2,)
        Either step longer than `max_hole` grid steps.
    """
    pos = np.arange(n, dtype=float) if step is None else step.astype(float)
    ratio = (pos[2:] - pos[1:-1]) / (pos[1:-1] - pos[:-2])
    hole = np.maximum(pos[2:] - pos[1:-1], pos[1:-1] - pos[:-2]) > max_hole
    return ratio, hole


def _squared_residuals(prev2: np.ndarray, prev1: np.ndarray, cur: np.ndarray,
                       ratio: np.ndarray) -> np.ndarray:
    """Return each coordinate's squared distance to its constant-velocity prediction (px²).

    ``X_{t-1} + ratio · (X_{t-1} − X_{t-2})``, or ``X_{t-1}`` where ``X_{t-2}`` is missing;
    all arrays broadcast together, NaN where ``X_t`` or ``X_{t-1}`` is missing.
    """
    pred = prev1 + ratio * (prev1 - prev2)
    pred = np.where(np.isnan(pred), prev1, pred)
    return np.asarray((cur - pred) ** 2)


def transition_costs(xy: np.ndarray, pairs: list[tuple[int, int]],
                     step: np.ndarray | None = None, max_hole: float = np.inf) -> np.ndarray:
    """Prediction cost of every state triple (s_{t-2}, s_{t-1}, s_t).

    Parameters
    ----------
    xy : ndarray, shape (n, K, 2)
        Keypoints in px, NaN where missing; frames on a regular grid.
    pairs : list of (int, int)
        (left, right) keypoint indices swapped together.
    step : ndarray, shape (n,), optional
        Grid position of each frame (default 0, 1, 2, …) for the constant-velocity prediction.
    max_hole : float
        A prediction across a jump of more grid steps than this costs nothing: a swinging foot
        extrapolated over a long hole (absent frames, a passer in front) is no evidence for
        either labelling, and would flip everything before the hole.

    Returns
    -------
    ndarray, shape (n, 2, 2, 2)
        ``cost[t, a, b, c]``, px²; zero for t < 2 and where points are missing.
    """
    lab = _labelled(xy, pairs)  # (2, n, 2, P, 2)
    n = xy.shape[0]
    cost = np.zeros((n, 2, 2, 2))
    if n < 3:
        return cost
    ratio, hole = _grid_steps(n, step, max_hole)
    for a in range(2):
        for b in range(2):
            for c in range(2):
                sq = _squared_residuals(lab[a, :-2], lab[b, 1:-1], lab[c, 2:],
                                        ratio[:, None, None, None])
                cost[2:, a, b, c] = np.nansum(sq, axis=(1, 2, 3))
    cost[2:][hole] = 0.0
    return cost


def residual_scale_px2(xy: np.ndarray, pairs: list[tuple[int, int]],
                       step: np.ndarray | None = None, max_hole: float = np.inf) -> float:
    """Return the scale σ² (px²) of one leg keypoint's prediction residual.

    Each (left, right) pair of keypoints in each frame takes the labelling (s_{t-2}, s_{t-1},
    s_t) of least summed residual, so that a swap is no outlier whatever the swap rate (with
    the labels as read, isolated swaps in 20 % of the frames multiplied σ² by 90); σ² is the
    median over frames and keypoints of the chosen squared distances to the constant-velocity
    prediction (`transition_costs`) over ln 2: for a 2-D Gaussian residual of mean square σ²,
    the squared distance is exponential and its median is σ² ln 2. The median ignores the
    swinging feet's fastest turns; exact zeros (a still point on a pixel grid) are left out, as
    predictions across a long hole are.

    Parameters
    ----------
    xy : ndarray, shape (n, K, 2)
        Keypoints in px, NaN where missing.
    pairs : list of (int, int)
        Every chain's (left, right) keypoint indices.
    step, max_hole
        As in `transition_costs`.

    Returns
    -------
    float
        px²; 1.0 (the costs left in px²) when no residual is measurable.
    """
    n = xy.shape[0]
    if n < 3 or not pairs:
        return 1.0
    lab = _labelled(xy, pairs)  # (2, n, 2, P, 2)
    ratio, hole = _grid_steps(n, step, max_hole)
    sq = np.stack([_squared_residuals(lab[a, :-2], lab[b, 1:-1], lab[c, 2:],
                                      ratio[:, None, None, None]).sum(axis=-1)
                   for a, b, c in itertools.product(range(2), repeat=3)])  # (8, n-2, 2, P)
    pair = np.nan_to_num(sq.sum(axis=2), nan=np.inf)  # (8, n-2, P)
    best = np.argmin(pair, axis=0)
    chosen = np.take_along_axis(sq, best[None, :, None, :], axis=0)[0][~hole]
    chosen = chosen[np.isfinite(chosen) & (chosen > 0)]
    return float(np.median(chosen)) / np.log(2.0) if chosen.size else 1.0


def joint_costs(chain_costs: list[np.ndarray]) -> np.ndarray:
    """Combine per-chain costs into the joint state space.

    Parameters
    ----------
    chain_costs : list of ndarray, each (n, 2, 2, 2)
        `transition_costs` of each chain of keypoints (e.g. upper and lower leg).

    Returns
    -------
    ndarray, shape (n, S, S, S), S = 2**len(chain_costs)
        Bit j of a state says whether chain j is swapped.
    """
    m = len(chain_costs)
    bits = (np.arange(2**m)[:, None] >> np.arange(m)[None, :]) & 1
    total = np.zeros((chain_costs[0].shape[0], 2**m, 2**m, 2**m))
    for j, cost in enumerate(chain_costs):
        b = bits[:, j]
        total += cost[:, b[:, None, None], b[None, :, None], b[None, None, :]]
    return total


def viterbi_swaps(cost: np.ndarray, unary: np.ndarray) -> np.ndarray:
    """Return the state sequence of minimum total cost (second-order Viterbi).

    Parameters
    ----------
    cost : ndarray, shape (n, S, S, S)
        ``cost[t, a, b, c]`` of states (s_{t-2}, s_{t-1}, s_t) = (a, b, c).
    unary : ndarray, shape (S,)
        Cost of being in each state, per frame (the units of ``cost``).

    Returns
    -------
    ndarray of int, shape (n,)
    """
    n, size = cost.shape[0], cost.shape[1]
    if n == 1:
        return np.array([int(np.argmin(unary))])
    best = unary[:, None] + unary[None, :]  # state (s0, s1)
    back = np.zeros((n, size, size), dtype=np.int8)
    for t in range(2, n):
        total = best[:, :, None] + cost[t]  # (a, b, c)
        back[t] = np.argmin(total, axis=0)
        best = np.min(total, axis=0) + unary[None, :]
    states = np.zeros(n, dtype=np.int64)
    states[n - 2], states[n - 1] = np.unravel_index(int(np.argmin(best)), best.shape)
    for t in range(n - 1, 1, -1):
        states[t - 2] = back[t, states[t - 1], states[t]]
    return states


def correct_swaps(points: np.ndarray, chains: list[list[tuple[int, int]]], prior: float,
                  partial_prior: float | None = None, max_hole: float = np.inf
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Swap legs (or parts of legs) back where the optimal labelling says so.

    Parameters
    ----------
    points : ndarray, shape (n, K, C)
        The walker's keypoints on a regular frame grid (x, y first).
    chains : list of list of (int, int)
        Groups of (left, right) keypoint indices that swap together, e.g. upper and lower leg.
    prior : float
        Cost of a frame with every chain swapped (a whole-leg swap), nats: in units of the
        sequence's residual scale σ² (`residual_scale_px2`), the same at any picture size.
    partial_prior : float, optional
        Cost of a frame with only some chains swapped, nats (default: ``prior``).
    max_hole : float
        Grid steps without any leg point beyond which the labels on the two sides are not
        linked (`transition_costs`).

    Returns
    -------
    corrected : ndarray, shape (n, K, C)
    swapped : ndarray of bool, shape (n,)
        Frames where any chain was swapped.
    """
    chains = [c for c in chains if c]
    out = points.copy()
    swapped = np.zeros(len(points), dtype=bool)
    if not chains:
        return out, swapped
    legs = np.array([i for chain in chains for pair in chain for i in pair])
    seen = np.flatnonzero(np.isfinite(points[:, legs, 0]).any(axis=1))
    if not seen.size:
        return out, swapped
    xy = points[seen, :, :2]
    cost = joint_costs([transition_costs(xy, c, seen, max_hole) for c in chains]) \
        / residual_scale_px2(xy, [p for chain in chains for p in chain], seen, max_hole)
    size = cost.shape[1]
    unary = np.full(size, prior if partial_prior is None else partial_prior)
    unary[0], unary[-1] = 0.0, prior
    states = np.zeros(len(points), dtype=np.int64)
    states[seen] = viterbi_swaps(cost, unary)
    for j, chain in enumerate(chains):
        swap = (states >> j) & 1 == 1
        left, right = np.array([p[0] for p in chain]), np.array([p[1] for p in chain])
        out[np.ix_(swap, left)] = points[np.ix_(swap, right)]
        out[np.ix_(swap, right)] = points[np.ix_(swap, left)]
        swapped |= swap
    return out, swapped

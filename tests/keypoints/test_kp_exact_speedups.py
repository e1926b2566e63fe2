"""The keypoints and trajectory stages' speed-ups give the slow code's numbers bit for bit.

Each fast path is compared with the straightforward computation it replaces, with ``==`` (no
tolerance: the stages' files are compared byte for byte before and after, see
docs/ARCHITECTURE.md, "Exact speed-ups").
"""

from __future__ import annotations

import numpy as np
import pytest

from keypoints import aspect
from keypoints.nanstats import small_median
from keypoints.trajectory.rigid_rollmodel import Layout


def _loop_grid_start(s: aspect._Samples, design: np.ndarray) -> tuple[float, float]:
    """The grid search as it was: every grid θ through `np.linalg.lstsq`."""
    spreads = [aspect._robust_sd(aspect._linear_residuals(s, design, th))
               for th in aspect._GRID_LOG]
    best = int(np.argmin(spreads))
    return float(aspect._GRID_LOG[best]), spreads[best]


def _samples(n: int, seed: int, tau_span: float = 1.0, noise: float = 0.02) -> aspect._Samples:
    """Four segments of random lengths and angles, log-normal length noise."""
    rng = np.random.default_rng(seed)
    j = np.repeat(np.arange(4), n)
    angle = rng.uniform(-0.8, 0.8, 4 * n)
    length = rng.uniform(80.0, 140.0, 4)[j] * np.exp(rng.normal(0.0, noise, 4 * n))
    tau = np.tile(np.linspace(-1.0, -1.0 + 2.0 * tau_span, n), 4)
    block = np.tile(np.minimum(np.arange(n) * 10 // n, 9), 4)
    return aspect._Samples(1.2 * length * np.sin(angle), length * np.cos(angle), j, tau, block)


@pytest.mark.parametrize(("n", "seed", "tau_span", "noise"),
                         [(60, 0, 1.0, 0.02), (300, 1, 1.0, 0.05), (1500, 2, 1.0, 0.01),
                          (200, 3, 1.0, 0.0), (100, 4, 1e-3, 0.02)])
def test_grid_start_is_the_loop_bit_for_bit(n: int, seed: int, tau_span: float,
                                            noise: float) -> None:
    """The screened grid search returns the loop's θ and spread exactly (noise-free: spreads
    near 0; τ over a sliver: the design ill-conditioned, no screening)."""
    s = _samples(n, seed, tau_span, noise)
    for subset in [s, *(aspect._subset(s, s.j == j) for j in range(4))]:
        design = aspect._design(subset)
        assert aspect._grid_start(subset, design) == _loop_grid_start(subset, design)
    screened = aspect._screen_spreads(s, aspect._design(s))
    assert (screened is None) == (tau_span < 0.01)


def test_screened_spreads_within_their_tolerance() -> None:
    """The screening's spreads are within `_SCREEN_TOL` of the exact ones (1e-14 measured)."""
    s = _samples(500, 5)
    design = aspect._design(s)
    screened = aspect._screen_spreads(s, design)
    assert screened is not None
    exact = [aspect._robust_sd(aspect._linear_residuals(s, design, th))
             for th in aspect._GRID_LOG]
    assert np.max(np.abs(screened - exact)) < 1e-3 * aspect._SCREEN_TOL


@pytest.mark.parametrize("size", [1, 2, 3, 4, 5, 6])
def test_small_median_is_numpys(size: int) -> None:
    """`small_median` equals `np.median` exactly, ties and signed zeros included; NaN wins."""
    rng = np.random.default_rng(size)
    for _ in range(200):
        values = list(rng.choice([-0.0, 0.0, 1.0, 0.1, -3.3, 1e300], size)
                      + rng.normal(0.0, 1.0, size) * rng.integers(0, 2, size))
        assert small_median(values) == float(np.median(values))
    assert np.isnan(small_median([1.0, float("nan"), 2.0][:max(size, 2)]))


def test_layout_slices_are_the_summed_ones() -> None:
    """The cached block starts give the slices the running sums gave."""
    lay = Layout(nc=10, k=4, m=(5, 7, 6, 9))
    for s in range(4):
        start = lay.n_shared + sum(m + 2 for m in lay.m[:s])
        assert lay.stance_slice(s) == slice(start, start + lay.m[s] + 2)
    assert lay.size == lay.n_shared + sum(m + 2 for m in lay.m)

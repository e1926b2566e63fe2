"""The keypoints and trajectory stages' speed-ups give the slow code's numbers bit for bit.

Each fast path is compared with the straightforward computation it replaces, with ``==`` (no
tolerance: the stages' files are compared byte for byte before and after, see
docs/ARCHITECTURE.md, "Exact speed-ups").
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy import sparse

from keypoints import aspect
from keypoints.artifact_io import FLOAT_FORMAT, write_csv
from keypoints.nanstats import small_median
from keypoints.trajectory.rigid_rollmodel import Layout, _local, jacobian, sparse_jacobian
from tests.keypoints.test_kp_rolling_sparse import _captured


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


def test_write_csv_is_pandas_bytes(tmp_path: Path) -> None:
    """`write_csv` writes the bytes pandas' ``float_format`` writes: NaN, ±inf, −0.0, huge and
    tiny floats, ints, bools, strings and a repeated scalar."""
    rng = np.random.default_rng(0)
    x = rng.normal(0.0, 1e3, 500)
    x[::7], x[1::11], x[2::13], x[3] = np.nan, np.inf, -0.0, 1e300
    x[4], x[5], x[6] = -np.inf, 5e-7, -4.9999999e-7
    columns = {"frame": np.arange(500), "track": 3,
               "name": np.tile(np.array(["LHip", "RToe"]), 250), "x": x,
               "y": rng.uniform(-1.0, 1.0, 500), "filled": x > 0}
    write_csv(tmp_path / "fast.csv", columns)
    pd.DataFrame(columns).to_csv(tmp_path / "pandas.csv", index=False, float_format=FLOAT_FORMAT)
    assert (tmp_path / "fast.csv").read_bytes() == (tmp_path / "pandas.csv").read_bytes()


def _stacked_jacobian(v: np.ndarray, probs: tuple, basis: object, lay: Layout,
                      priors: object) -> sparse.csr_matrix:
    """`sparse_jacobian` as it was: one CSR matrix per stance, stacked."""
    blocks = []
    for s, prob in enumerate(probs):
        v_loc, lay_loc, cols = _local(v, lay, s)
        dense = jacobian(v_loc, (prob,), basis, lay_loc, priors)[:-(lay.nc - 1)]
        coo = sparse.coo_matrix(dense)
        blocks.append(sparse.csr_matrix((coo.data, (coo.row, cols[coo.col])),
                                        shape=(dense.shape[0], lay.size)))
    last = np.zeros((1 + lay.nc - 2, lay.size))
    last[0, lay.ground] = 1.0 / priors.ground_sd_m  # type: ignore[attr-defined]
    last[1:, 2:lay.nc] = np.eye(lay.nc - 2) / priors.rho_sd_m  # type: ignore[attr-defined]
    return sparse.vstack([*blocks, sparse.csr_matrix(last)], format="csr")


def test_sparse_jacobian_arrays_are_the_stacked_ones(monkeypatch: pytest.MonkeyPatch) -> None:
    """The one-go CSR matrix has the stacked one's indptr, indices and data, so LSMR's
    products (and the solution) are the same bit for bit."""
    seen = _captured(monkeypatch)
    assert seen
    for x0, args in seen:
        fast, slow = sparse_jacobian(x0, *args), _stacked_jacobian(x0, *args)
        assert fast.shape == slow.shape
        for name in ("indptr", "indices", "data"):
            a, b = getattr(fast, name), getattr(slow, name)
            assert a.dtype == b.dtype and np.array_equal(a, b)

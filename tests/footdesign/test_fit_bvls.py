"""`footdesign.fit.bvls`: BVLS with a guessed partition returns BVLS's own solution."""

import numpy as np
import pytest
from scipy.optimize import lsq_linear

from footdesign.fit.bvls import bounded_lstsq, partition

UPPER = 1.5


def _problem(seed: int, n: int = 30) -> tuple[np.ndarray, np.ndarray]:
    """An upper-triangular, well-conditioned A (a Cholesky factor, as in `lsq._bounded`) and a b
    whose unconstrained solution leaves the box [0, UPPER] on both sides."""
    rng = np.random.default_rng(seed)
    a = np.triu(rng.normal(size=(n, n))) + 3.0 * np.eye(n)
    x_true = rng.uniform(-0.5, 2.0, n)
    return a, a @ x_true + 0.01 * rng.normal(size=n)


@pytest.mark.parametrize("seed", range(8))
def test_right_guess_is_bvls_to_rounding(seed):
    # BVLS leaves a variable it stopped by interpolation within rounding of its bound, so the
    # guessed partition's solution equals BVLS's to ~1e-15 relative, not always bit for bit
    a, b = _problem(seed)
    ref = lsq_linear(a, b, bounds=(0.0, UPPER), method="bvls").x
    guess = partition(ref, UPPER)
    assert np.any(guess == -1) and np.any(guess == 1) and np.any(guess == 0)
    x = bounded_lstsq(a, b, UPPER, guess)
    np.testing.assert_allclose(x, ref, rtol=0.0, atol=1e-12)
    assert np.all((x >= 0.0) & (x <= UPPER))


@pytest.mark.parametrize("seed", range(4))
def test_a_missing_guess_is_bvls_and_a_wrong_one_is_repaired(seed):
    a, b = _problem(seed)
    ref = lsq_linear(a, b, bounds=(0.0, UPPER), method="bvls").x
    wrong = -partition(ref, UPPER)  # every bound swapped: fails the optimality test
    for guess in (None, np.zeros(ref.size, dtype=np.int8), wrong[:-1]):  # BVLS itself
        np.testing.assert_array_equal(bounded_lstsq(a, b, UPPER, guess), ref)
    # repaired to the optimal partition (or BVLS on a cycle): BVLS's solution to rounding
    np.testing.assert_allclose(bounded_lstsq(a, b, UPPER, wrong), ref, rtol=0.0, atol=1e-12)


def test_partition_counts_a_rounding_error_from_a_bound_as_on_it():
    x = np.array([-1e-19, 1e-12, 0.3, UPPER - 1e-12, UPPER])
    np.testing.assert_array_equal(partition(x, UPPER), [-1, -1, 0, 1, 1])

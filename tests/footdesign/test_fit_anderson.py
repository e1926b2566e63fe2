"""Anderson acceleration and its stopping rule on linear maps with a known fixed point."""

import numpy as np

from footdesign.fit import anderson


def linear_map(rho, n=40, seed=0):
    """F(x) = A x + b and its fixed point (I - A)⁻¹ b.

    A is symmetric, one eigenvalue ``rho`` (the slow mode: a pivot arc's slide), the others
    in [-0.3, 0.7].
    """
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    a = q @ np.diag(np.append(np.linspace(-0.3, 0.7, n - 1), rho)) @ q.T
    b = rng.standard_normal(n)
    return (lambda x: a @ x + b), np.linalg.solve(np.eye(n) - a, b)


def accelerate(f, x, iterations, depth=5):
    history = anderson.History(depth=depth)
    for _ in range(iterations):
        anderson.record(history, x, f(x))
        x = anderson.next_iterate(history)
    return history, x


def test_plain_iteration_with_one_entry():
    f, _ = linear_map(0.9)
    history = anderson.History()
    x = np.zeros(40)
    anderson.record(history, x, f(x))
    np.testing.assert_array_equal(anderson.next_iterate(history), f(x))
    assert not anderson.full(history)


def test_converges_where_the_plain_iteration_crawls():
    # ρ = 0.993: 60 plain steps leave 0.993^60 = 66 % of the slow mode's error; Anderson
    # (depth 5) captures the slow mode from its secants (measured: 1e-5 to 1e-8 of ‖x*‖ after
    # 60 on seeds 0-3).
    for seed in range(4):
        f, star = linear_map(0.993, seed=seed)
        _, x = accelerate(f, np.zeros(40), 60)
        assert np.max(np.abs(x - star)) < 1e-4 * np.max(np.abs(star))


def test_contraction_from_the_secants():
    # Secants of a symmetric A in the 2-norm are at most its spectral radius, and Anderson's
    # steps along the slow mode bring them to it (measured 0.992-0.993 once the history is full).
    f, _ = linear_map(0.99, seed=3)
    history = anderson.History()
    x = np.zeros(40)
    for k in range(30):
        anderson.record(history, x, f(x))
        if anderson.full(history):
            assert anderson.contraction(history) <= 0.99 + 1e-12
            if k >= 10:
                assert anderson.contraction(history) > 0.97
        x = anderson.next_iterate(history)


def test_remaining_is_the_slow_modes_distance():
    # Along the slow eigenvector alone, F(x) - x* = ρ (x - x*) and F(x) - x = (ρ - 1)(x - x*):
    # the estimate ‖F(x) - x‖ ρ / (1 - ρ) is exact.
    history = anderson.History(depth=2)
    v = np.array([0.6, 0.8])
    for c in (1.0, 0.5, 0.25):
        x = c * v
        anderson.record(history, x, 0.99 * x)
    np.testing.assert_allclose(anderson.remaining(history), 0.99 * 0.25 * 0.8, rtol=1e-12)


def test_restart_on_growth():
    history = anderson.History()
    anderson.record(history, np.zeros(3), np.ones(3))
    anderson.record(history, np.zeros(3), np.full(3, 0.1))
    anderson.record(history, np.zeros(3), np.full(3, 0.5))  # 0.5 > 2 × 0.1: cleared
    assert len(history.xs) == 1
    assert anderson.remaining(history) == np.inf or anderson.contraction(history) == (
        anderson.MAX_CONTRACTION)

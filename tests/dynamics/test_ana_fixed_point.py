"""Newton, FD Jacobians, Floquet splitting and continuation on maps with known answers."""

import numpy as np
import pytest

from dynamics.analysis.continuation import StepControl, continue_branch
from dynamics.analysis.finite_differences import default_fd_step, fd_jacobian
from dynamics.analysis.floquet import floquet_multipliers
from dynamics.analysis.map_noise import noise_floor
from dynamics.analysis.newton import solve_fixed_point
from dynamics.analysis.newton_settings import NewtonSettings

# A linear map with eigenvalues 0.5 ± 0.3i, -0.9 and a structural 0, fixed point z_star.
_T = np.array([[1.0, 0.2, 0.0, 0.1], [0.0, 1.0, 0.3, 0.0],
               [0.1, 0.0, 1.0, 0.2], [0.0, 0.0, 0.1, 1.0]])
_D = np.array([[0.5, 0.3, 0, 0], [-0.3, 0.5, 0, 0], [0, 0, -0.9, 0], [0, 0, 0, 0.0]])
_A = _T @ _D @ np.linalg.inv(_T)
_Z = np.array([0.2, -0.1, 1.5, 0.3])


def linear(z):
    return _Z + _A @ (z - _Z)


def logistic(r):
    return lambda x: r * x * (1.0 - x)


def test_fd_jacobian_of_linear_map_is_exact():
    jac, calls = fd_jacobian(linear, _Z + 0.1, step=1e-5)
    assert calls == 5  # base + one per column
    np.testing.assert_allclose(jac, _A, atol=1e-9)
    jac_c, calls_c = fd_jacobian(linear, _Z, step=1e-4, central=True)
    assert calls_c == 8
    np.testing.assert_allclose(jac_c, _A, atol=1e-10)


def test_fd_jacobian_falls_back_to_backward_difference():
    def one_sided(z):
        return None if z[0] > 1.0 else np.array([z[0] ** 2, z[1]])

    jac, _ = fd_jacobian(one_sided, np.array([1.0, 2.0]), step=1e-6)
    np.testing.assert_allclose(jac, [[2.0, 0.0], [0.0, 1.0]], atol=1e-5)


def test_default_fd_step_is_sqrt_or_cbrt_of_accuracy():
    assert default_fd_step(1e-8) == pytest.approx(1e-4)
    assert default_fd_step(1e-9, central=True) == pytest.approx(1e-3)


def test_newton_solves_linear_map_in_one_iteration():
    res = solve_fixed_point(linear, _Z + np.array([0.3, -0.2, 0.1, 0.5]))
    assert res.converged and res.iterations <= 2
    np.testing.assert_allclose(res.x, _Z, atol=1e-9)


def test_multipliers_of_linear_map_with_structural_zero():
    res = solve_fixed_point(linear, _Z + 0.2)
    jac, _ = fd_jacobian(linear, res.x, step=1e-5, central=True)
    fm = floquet_multipliers(jac, n_structural=1)
    np.testing.assert_allclose(np.sort(np.abs(fm.nontrivial)), [np.hypot(0.5, 0.3)] * 2 + [0.9],
                               atol=1e-8)
    assert abs(fm.structural[0]) < 1e-8
    assert fm.stable and fm.max_abs == pytest.approx(0.9, abs=1e-8)
    assert sorted(p[1] for p in fm.as_pairs())[0] == pytest.approx(-0.3, abs=1e-8)


@pytest.mark.parametrize("r", [2.5, 3.2, 3.8])
def test_logistic_fixed_point_and_multiplier_independent_of_fd_step(r):
    res = solve_fixed_point(logistic(r), np.array([0.55]), settings=NewtonSettings(tol=1e-12))
    assert res.converged
    assert res.x[0] == pytest.approx(1.0 - 1.0 / r, abs=1e-10)
    for step in (1e-3, 1e-5, 1e-7):
        jac, _ = fd_jacobian(lambda x: logistic(r)(x), res.x, step=step, central=True)
        # exact multiplier 2 - r; central-difference error ~ step^2 (P''' = 0 here) + 1e-16/step
        assert floquet_multipliers(jac).nontrivial[0].real == pytest.approx(2.0 - r, abs=1e-7)
    assert floquet_multipliers(jac).stable == (r < 3.0)


def test_newton_backtracks_out_of_a_failure_region():
    # F(x) = -atan(x - 1): plain Newton from x = 3 overshoots to x = -2.5, where the map fails.
    def guarded(x):
        return None if x[0] < -0.5 else x - np.arctan(x - 1.0)

    opts = NewtonSettings(max_step=10.0, tol=1e-12)
    res = solve_fixed_point(guarded, np.array([3.0]), settings=opts)
    assert res.converged and res.x[0] == pytest.approx(1.0, abs=1e-9)


def test_newton_reports_failure_instead_of_raising():
    def never(_x):
        return None

    res = solve_fixed_point(never, np.array([1.0, 2.0]))
    assert not res.converged and "guess" in res.reason
    # no fixed point at all: x -> x + 1 + x^2 / 10 (F > 0 everywhere)
    res = solve_fixed_point(lambda x: x + 1.0 + 0.1 * x**2, np.array([0.0]))
    assert not res.converged and res.reason != "converged"


def test_broyden_and_full_jacobians_agree_on_henon_map():
    def henon(z):
        return np.array([1.0 - 1.4 * z[0] ** 2 + z[1], 0.3 * z[0]])

    x_star = (-0.7 + np.sqrt(0.49 + 5.6)) / 2.8
    for broyden in (True, False):
        res = solve_fixed_point(henon, np.array([0.5, 0.2]),
                                settings=NewtonSettings(broyden=broyden, tol=1e-12))
        assert res.converged
        np.testing.assert_allclose(res.x, [x_star, 0.3 * x_star], atol=1e-10)


def _logistic_solver(p, guess):
    return solve_fixed_point(logistic(p), guess, settings=NewtonSettings(tol=1e-12))


def test_continuation_follows_logistic_branch_through_period_doubling():
    control = StepControl(initial_step=0.1, min_step=1e-3, max_step=0.3)
    out = continue_branch(_logistic_solver, np.array([0.5]), 2.0, 3.5, control=control)
    assert out.completed and out.last is not None and out.last.parameter == pytest.approx(3.5)
    rs = np.array([p.parameter for p in out.points])
    xs = np.array([p.solution[0] for p in out.points])
    np.testing.assert_allclose(xs, 1.0 - 1.0 / rs, atol=1e-10)  # never jumps to x = 0
    assert len(out.points) >= 5
    # the multiplier 2 - r crosses -1 at r = 3 (flip): stable before, unstable after
    assert all((2.0 - r > -1.0) == (r < 3.0) for r in rs if abs(r - 3.0) > 1e-9)


def test_continuation_stops_at_a_fold_with_a_reason():
    # P(x; p) = x + p - x^2 has fixed points ±sqrt(p): the branch ends at the fold p = 0.
    def solver(p, guess):
        return solve_fixed_point(lambda x: x + p - x**2, guess,
                                 settings=NewtonSettings(tol=1e-12, max_iterations=30))

    control = StepControl(initial_step=0.2, min_step=1e-4, max_step=0.2)
    out = continue_branch(solver, np.array([1.0]), 1.0, -0.5, control=control)
    assert not out.completed and out.last is not None
    assert 0.0 <= out.last.parameter < 0.01
    assert "stopped" in out.reason


def test_continuation_reports_failed_start():
    def solver(_p, guess):
        return solve_fixed_point(lambda _x: None, guess)

    control = StepControl(initial_step=0.1, min_step=0.01, max_step=0.1)
    out = continue_branch(solver, np.array([0.0]), 0.0, 1.0, control=control)
    assert not out.completed and out.points == () and "start" in out.reason


def _noisy_linear(amplitude):
    """The linear map plus a deterministic 'integrator noise' of the given amplitude.

    sin(1e9·(w·z) + k) changes completely when z moves by ~1e-9, like the error of an adaptive
    integration whose step sequence changes with the initial state.
    """
    w = np.array([1.0, 0.7, -0.4, 0.3])

    def fn(z):
        return linear(z) + amplitude * np.sin(1e9 * float(w @ z) + np.arange(4.0))

    return fn


def test_noise_floor_measures_the_noise_not_the_curvature():
    # smooth maps: the second differences at δ = 1e-6 leave only rounding (and δ²|P''| ~ 1e-12)
    eta, calls = noise_floor(linear, _Z, scale=np.ones(4))
    assert eta < 1e-12 and calls == 7
    eta, _ = noise_floor(lambda x: np.array([x[0] ** 2]), np.array([0.5]), scale=np.ones(1))
    assert eta == pytest.approx(1e-12, rel=1e-3)  # exactly δ²·P''/2 for a parabola
    # noise of amplitude a: |e+ + e- - 2 e0| / 2 <= 2a, and larger than a/4 at 3 directions
    eta, _ = noise_floor(_noisy_linear(1e-6), _Z, scale=np.ones(4))
    assert 2.5e-7 < eta <= 2e-6
    assert np.isnan(noise_floor(lambda _x: None, _Z, scale=np.ones(4))[0])


def test_newton_on_a_noisy_map_converges_to_its_noise_floor():
    noisy = _noisy_linear(1e-6)
    x0 = _Z + np.array([0.3, -0.2, 0.1, 0.5])
    blind = solve_fixed_point(noisy, x0, settings=NewtonSettings(tol=1e-9, noise_factor=0.0))
    assert not blind.converged and np.isnan(blind.noise)  # it cannot get below 1e-6
    res = solve_fixed_point(noisy, x0, settings=NewtonSettings(tol=1e-9))
    assert res.converged and "noise floor" in res.reason
    assert 2.5e-7 < res.noise <= 2e-6 and res.residual <= 4.0 * res.noise
    # |(I - A)^-1| is ~2 here: the fixed point is as accurate as the noise allows
    assert np.max(np.abs(res.x - _Z)) < 20.0 * res.noise


def test_newton_gives_up_when_it_leaves_the_guess_neighbourhood():
    """The linear map's fixed point is 1.5 (scaled, unit scales) from a guess at the origin:
    Newton reaches it in three trust-capped steps of 0.5. With max_distance 0.9 it stops after
    the second (1.0 out), one map call sooner; a bound it never crosses changes nothing."""
    x0 = np.zeros(4)
    free = solve_fixed_point(linear, x0, scale=np.ones(4), settings=NewtonSettings(tol=1e-10))
    assert free.converged and np.allclose(free.x, _Z, atol=1e-9) and free.iterations == 3
    out = solve_fixed_point(linear, x0, scale=np.ones(4),
                            settings=NewtonSettings(tol=1e-10, max_distance=0.9))
    assert not out.converged and out.reason.startswith("left the guess's neighbourhood")
    assert np.max(np.abs(out.x - x0)) == pytest.approx(1.0) and out.iterations == 2
    assert out.map_calls < free.map_calls
    near = solve_fixed_point(linear, x0, scale=np.ones(4),
                             settings=NewtonSettings(tol=1e-10, max_distance=1.6))
    np.testing.assert_array_equal(near.x, free.x)


def test_newton_gives_up_when_the_residual_creeps():
    """A root 20 (scaled) away, trust radius 0.5: the residual falls by 2.5 % an iteration.
    With stall_iterations 4 Newton stops after 4 (10 → 9 is not half), without it it runs to
    max_iterations; a Newton that converges fast (the linear map) is untouched."""
    def far(z):
        return z + 0.5 * (20.0 - z)

    x0 = np.zeros(1)
    slow = solve_fixed_point(far, x0, scale=np.ones(1), settings=NewtonSettings(max_iterations=12))
    assert not slow.converged and slow.iterations == 12
    stalled = solve_fixed_point(far, x0, scale=np.ones(1),
                                settings=NewtonSettings(max_iterations=12, stall_iterations=4))
    assert stalled.reason.startswith("stalled") and stalled.iterations == 4
    np.testing.assert_allclose(stalled.history, [10.0, 9.75, 9.5, 9.25, 9.0])
    quick = solve_fixed_point(linear, np.zeros(4), scale=np.ones(4),
                              settings=NewtonSettings(tol=1e-10, stall_iterations=2))
    free = solve_fixed_point(linear, np.zeros(4), scale=np.ones(4),
                             settings=NewtonSettings(tol=1e-10))
    np.testing.assert_array_equal(quick.x, free.x)

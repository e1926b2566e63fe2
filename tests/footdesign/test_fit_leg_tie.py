"""The leg-angle tie of the joint fit (footdesign.fit.leg_tie): its SD and its angles.

Analytic cases: on a circle centred at the ankle (h = r, h′ = 0) the ankle path is linear in γ,
so Gauss–Newton is exact and the tied angle is the precision-weighted mean of the path's angle
and the leg angle less the stance's constant. The SD estimator is checked on residuals drawn
with known parts (white path error of known SD plus white or AR(1) leg-angle error).
"""

import math

import numpy as np
import pytest

from footdesign import FootProfile
from footdesign.fit import leg_tie, project


def residuals(n, sd_eta, s_rad, phi, seed):
    """θ − γ̂ for stances of 50 samples: AR(1) η (SD sd_eta, lag-1 φ) plus white N(0, s²)."""
    rng = np.random.default_rng(seed)
    stance = np.repeat(np.arange(n // 50), 50)
    eta = np.empty(n)
    for s in range(n // 50):
        e = np.empty(50)
        e[0] = rng.standard_normal()
        for k in range(1, 50):
            e[k] = phi * e[k - 1] + math.sqrt(1 - phi**2) * rng.standard_normal()
        eta[stance == s] = sd_eta * e + 0.02 * rng.standard_normal()  # a constant per stance
    xi = s_rad * rng.standard_normal(n)
    return eta + xi, np.full(n, s_rad), stance


def test_sd_is_the_leg_angles_part_of_the_residuals():
    # η 1°, path error 0.8° (the round trips' sizes), 4000 samples: the mean square's SE
    # √(2/n) ≈ 2 % of the 1.64 deg² total is 4 % of σ_η² after the subtraction, 2 % of σ_η;
    # the 3-SD trim removes 1.5 % of a Gaussian's variance. Bound 6 %.
    r, s, stance = residuals(4000, math.radians(1.0), math.radians(0.8), 0.0, seed=0)
    sd = leg_tie.tie_sd_rad(r, s, stance, np.ones_like(r))
    assert sd == pytest.approx(math.radians(1.0), rel=0.06)


def test_correlated_leg_angles_weigh_less():
    # AR(1) with φ = 0.8: a slow pattern is informed as by (1 − φ)/(1 + φ) as many samples, so
    # σ_θ = σ_η √(1.8 / 0.2) = 3 σ_η for long stances. Within stances of 50 samples the
    # stance's own constant takes the variance of their mean, (1 + φ)/(1 − φ)/50 = 18 % of it,
    # from both σ_η² and the lag-1 covariance: σ_η ≈ 0.9, φ ≈ 0.76, σ_θ ≈ 2.4 σ_η (measured
    # 2.21-2.47 over seeds 0-5). Asserted: well above the white 1 σ_η, within that range ±10 %.
    r, s, stance = residuals(4000, math.radians(1.0), math.radians(0.5), 0.8, seed=1)
    sd = leg_tie.tie_sd_rad(r, s, stance, np.ones_like(r))
    assert 2.0 * math.radians(1.0) < sd < 2.7 * math.radians(1.0)


def test_exact_leg_angles_give_the_floor():
    r = np.zeros(200)
    stance = np.repeat(np.arange(4), 50)
    assert leg_tie.tie_sd_rad(r, np.full(200, 1e-3), stance, np.ones(200)) == leg_tie.MIN_SD_RAD


@pytest.fixture(scope="module")
def circle_table():
    return FootProfile.circle(0.08).table


def test_tied_angles_on_a_circle_are_the_weighted_mean(circle_table):
    # h = r, A′ = (r, 0): a = w r² / σ², b = 1 / σ_θ²; the tied angle less θ and the stance's
    # constant is the path angle's residual shrunk by a / (a + b), and the constant c_s is the
    # stance's mean of γ̂ − θ (equal weights).
    rng = np.random.default_rng(2)
    r_m, sigma, sd = 0.08, 1.5e-3, math.radians(1.0)
    stance = np.repeat(np.arange(3), 20)
    gamma = np.tile(np.linspace(-0.3, 0.3, 20), 3)
    x, y, _, _ = project.model_path(circle_table, 0.0, gamma)
    hat = project.project(circle_table, 0.0, (x, y), gamma)  # the path's own angles
    theta = gamma + np.array([0.02, -0.01, 0.03])[stance] + sd * rng.standard_normal(60)
    tied = leg_tie.tied_angles(circle_table, (x, y), hat, theta, stance,
                               weights=np.ones(60), scale_m=sigma, sd_rad=sd)
    a, b = r_m**2 / sigma**2, 1.0 / sd**2
    c = np.array([np.mean((hat - theta)[stance == s]) for s in range(3)])[stance]
    expected = theta + c + (hat - theta - c) * a / (a + b)
    assert np.max(np.abs(tied - expected)) < 1e-9


def test_a_zero_weight_sample_follows_its_leg_angle(circle_table):
    # an outlier's position carries nothing (w = 0): its angle is θ + c_s alone
    stance = np.zeros(10, dtype=np.intp)
    gamma = np.linspace(-0.2, 0.2, 10)
    x, y, _, _ = project.model_path(circle_table, 0.0, gamma)
    theta = gamma + 0.05
    weights = np.ones(10)
    weights[4] = 0.0
    x = x.copy()
    x[4] += 0.03  # 3 cm off along the path
    hat = project.project(circle_table, 0.0, (x, y), gamma)
    tied = leg_tie.tied_angles(circle_table, (x, y), hat, theta, stance, weights=weights,
                               scale_m=1e-3, sd_rad=math.radians(1.0))
    assert tied[4] == pytest.approx(gamma[4], abs=1e-6)

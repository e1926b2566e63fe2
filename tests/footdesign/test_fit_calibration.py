"""The stated foot SDs' shared-leg term (issue 9, fuzz calibration): `shared_side_sd_m`.

A stance bootstrap cannot see an error that all of a leg's stances share; the left and right
feet refitted apart measure it, E|h_L − h_R|² = 2τ² + sd_L² + sd_R², and the joint foot of
S_L + S_R stances carries τ²((S_L/S)² + (S_R/S)²); one leg, the prior's.
"""


import numpy as np
import pytest

from footdesign.fit import joint
from footdesign.fit.bootstrap import shared_side_sd_m
from footdesign.fit.core import single_threaded_blas
from footdesign.fit.params import FitParams, MeasuredPath
from footdesign.fit.synthetic import rocker_foot, stance_set

PRIOR_M = 0.0015
#: Stances alternate L, R: 3 left, 3 right of 6, so Σ (S_leg / S)² = 1/2.
STANCES = 6


def fitted(paths, legs):
    params = FitParams(bootstrap_replicates=0)
    stances = [type("S", (), {"x_m": p.x_m, "y_m": p.y_m, "leg_angle_rad": p.leg_angle_rad,
                              "leg": leg})() for p, leg in zip(paths, legs, strict=True)]
    data, _ = joint.read_stances(stances, params)
    with single_threaded_blas():
        state = joint.run_joint(data, params)
    grid = np.linspace(float(state.gamma_rad.min()), float(state.gamma_rad.max()), 91)
    return data, state, params, grid


def shared(paths, legs=("L", "R") * (STANCES // 2), h_sd_m=1e-4):
    data, state, params, grid = fitted(paths, legs)
    with single_threaded_blas():
        return shared_side_sd_m(data, state, params, h_sd_m=np.full(grid.size, h_sd_m),
                                grid_rad=grid, prior_sd_m=PRIOR_M)


def offset_left_m(paths, offset_m):
    """The left (even) stances' heights all raised by ``offset_m``: a leg's floor line off."""
    return [MeasuredPath(p.x_m, p.y_m + (offset_m if k % 2 == 0 else 0.0), p.leg_angle_rad)
            for k, p in enumerate(paths)]


def scale_left(paths, factor):
    """The left (even) stances scaled by ``factor``: a leg's own perspective (its depth)."""
    return [MeasuredPath(p.x_m * f, p.y_m * f, p.leg_angle_rad)
            for k, p in enumerate(paths) for f in [factor if k % 2 == 0 else 1.0]]


@pytest.fixture(scope="module")
def paths():
    return stance_set(rocker_foot(), stances=STANCES, noise_m=0.0005, seed=3)


def test_one_leg_carries_the_prior_whole(paths):
    # One leg: nothing to compare; its shared error is the prior's, all of it in the foot
    # (Σ (S_leg / S)² = 1): exact. Legs unknown: nothing known to share, none.
    assert shared(paths, legs=["L"] * STANCES) == pytest.approx(PRIOR_M, rel=1e-12)
    assert shared(paths, legs=["?"] * STANCES) == 0.0


def test_agreeing_legs_share_little(paths):
    # Legs that agree (0.5 mm noise per sample, 3 stances per leg) share nothing but their
    # fits' own noise, not subtracted here (sd given as 0.1 mm): RMS(h_L − h_R) / 2, under
    # twice the noise (measured 0.67 mm; the 6 mm floor offset below gives 3 mm); no prior.
    got = shared(paths)
    assert got < 1e-3, f"{got * 1e3:.2f} mm"


@pytest.mark.parametrize("offset_m", [0.006, 0.012])
def test_a_legs_floor_offset_is_measured(paths, offset_m):
    # The left stances 6 or 12 mm high: h_L − h_R ≈ δ, so τ² ≈ δ²/2 and the joint foot's
    # shared SD ≈ (δ/√2)·√(1/2) = δ/2. Each stance's own height offset, shrunk by the fit's
    # ridge, absorbs part of δ, and the legs' noise adds: within 25 % (measured: the message).
    got = shared(offset_left_m(paths, offset_m))
    assert got == pytest.approx(0.5 * offset_m, rel=0.25), f"{got * 1e3:.2f} mm"


def test_a_refit_would_not_see_it(paths):
    # Why the legs are fitted afresh: refitted from the joint fit (its foot angles kept), legs
    # scaled 10 % apart come out 0.1 mm apart, fitted afresh 8 mm (the 10 % of h ≈ 80 mm).
    data, state, params, _ = fitted(scale_left(paths, 1.10), ("L", "R") * (STANCES // 2))
    g = np.linspace(-0.2, 0.4, 7)
    with single_threaded_blas():
        re = [joint.refit(data, state, [k, k + 2, k + 4], params) for k in (0, 1)]
        new = [joint.run_joint(data.subset([k, k + 2, k + 4])[0], params) for k in (0, 1)]
    gap_re, gap_new = (float(np.max(np.abs(a.table.support(g)[0] - b.table.support(g)[0])))
                       for a, b in (re, new))
    assert gap_re < 0.001 < 0.006 < gap_new


@pytest.mark.parametrize("factor", [1.05, 1.10])
def test_a_legs_own_scale_is_measured(paths, factor):
    # The left stances 5 or 10 % large: h_L − h_R ≈ (f − 1) h, so τ² ≈ (f − 1)² mean(h²)/2 and
    # the joint foot's shared SD ≈ (f − 1) RMS(h) / 2, RMS(h) over the joint fit's angles:
    # they reach the toe's larger h beyond the legs' common range, where the shared SD is
    # measured, and part of the scale goes into each stance's offsets: within 25 % (measured
    # 21 % and 13 % low: the message).
    data, state, _, grid = fitted(paths, ("L", "R") * (STANCES // 2))
    rms_h = float(np.sqrt(np.mean(state.table.support(grid)[0] ** 2)))
    got = shared(scale_left(paths, factor))
    assert got == pytest.approx(0.5 * (factor - 1.0) * rms_h, rel=0.25), \
        f"{got * 1e3:.2f} mm for {0.5e3 * (factor - 1.0) * rms_h:.2f} mm"

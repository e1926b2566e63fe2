"""fit_foot_stances (issue 9, items 5–6): known human-like foot → stances → the same foot.

The truth is footdesign.fit.synthetic.rocker_foot: heel pivot, a 3 cm heel arc (−25°..−8°), a
0.6 m sole to 12°, a 5 cm toe rocker to 40°, ankle 80 mm above the flat-foot contact. Each
stance rolls −20°..30° (±1° per stance: events a frame off), 30 samples, x from its first noisy
sample, leg angle with 1° noise and a 1° offset per stance (footdesign.fit.synthetic.stance_set).

What the data determine, and so the tolerances: the ankle height h(γ) is seen directly (to the
noise over √(samples per degree)), so the profile — the support function over the touched
angles — comes within 2 mm RMS for 1–2 mm noise (measured 0.4–1.1 mm over seeds 0–3) plus the
rotation error of the leg-angle orientation (≈ 1°/√5 ≈ 0.45°, times |h′| ≤ 0.06 m: ≈ 0.5 mm).
The heel and toe points are h′ at the ends of the data, a boundary derivative: measured 2–17 mm
(heel) and 1.5–7 mm (toe) at 1–2 mm noise; asserted within 25 mm here (against 60–210 mm before
the pivot search and the one-standard-error rule), and always within 3 bootstrap SDs + 5 mm.
"""

import math

import numpy as np
import pytest

from footdesign import FitWarning, FootFit, TrajectoryError, fit_foot_stances
from footdesign.fit.synthetic import rocker_foot, stance_set

TRUTH = rocker_foot()
RANGE_DEG = (-20.0, 30.0)


def touched_errors(fit):
    """RMS support-function error over the touched angles, heel and toe point errors (m)."""
    lo = max(math.radians(RANGE_DEG[0]), float(fit.gamma_rad.min()))
    hi = min(math.radians(RANGE_DEG[1]), float(fit.gamma_rad.max()))
    g = np.linspace(lo, hi, 300)
    dh = TRUTH.support(g)[0] - fit.profile.support(g)[0]
    ends = np.array(TRUTH.contact_point(np.radians(RANGE_DEG)))
    heel = float(np.hypot(*(fit.profile.xy_m[0] - ends[:, 0])))
    toe = float(np.hypot(*(fit.profile.xy_m[-1] - ends[:, 1])))
    return float(np.sqrt(np.mean(dh**2))), heel, toe


@pytest.fixture(scope="module")
def fits(rocker_fit):
    """Seeds 0–2 of the 1.5 mm round trip (the shared `rocker_fit`, `conftest.py`)."""
    return {seed: rocker_fit(seed) for seed in range(3)}


@pytest.mark.parametrize("seed", range(3))
def test_profile_and_ends_at_1_5_mm_noise(fits, seed):
    fit = fits[seed]
    rms, heel, toe = touched_errors(fit)
    assert rms < 2e-3  # issue 9 target; measured 0.5-1.1 mm
    assert heel < 25e-3 and toe < 25e-3  # see the module notes: measured ≤ 17 mm, ≤ 7 mm
    unc = fit.uncertainty
    assert heel < 3.0 * unc.heel_sd_m + 5e-3
    assert toe < 3.0 * unc.toe_sd_m + 5e-3
    # the noise is what is left: Huber's σ̂ within 25 % of the 1.5 mm per coordinate
    assert fit.report.noise_sd_m == pytest.approx(1.5e-3, rel=0.25)
    assert fit.report.stance_count == 5 and fit.report.converged


def test_smoothing_cannot_collapse_on_noisy_data(fits):
    # The 4e-17 of issue 9 meant 41.5 degrees of freedom for 101 samples; here 150 samples of
    # 5 stances: the foot's degrees of freedom (the offsets profiled out: heel point and the
    # sole's curvature) stay far below the samples (measured 4-6).
    for fit in fits.values():
        assert 2.0 < fit.report.effective_dof < 15.0


def test_uncertainty_keys_and_band(fits):
    fit = fits[0]
    unc = fit.fit_json()["uncertainty"]
    assert unc["method"] == "stance bootstrap" and unc["replicates"] == 30
    assert 0 < unc["profile_sd_max_m"] < 3e-3  # ~1.5 mm / √(5 stances) scale: measured ≈ 1 mm
    assert unc["heel_sd_m"] > 0 and unc["toe_sd_m"] > 0
    band = fit.uncertainty
    assert band.gamma_rad.shape == band.h_sd_m.shape == (91,)
    assert np.all(band.h_sd_m >= 0)


def test_bootstrap_sd_shrinks_with_less_noise():
    # The band is of both measurements: with the default 1° leg-angle errors the rotation's
    # share (1°/√5 stances × |h′| ≤ 0.06 m ≈ 0.5-1 mm) is the same at either noise (measured
    # 1.1 / 0.8 mm at 0.5 / 3 mm, seed 1); with 0.2° the positions' noise dominates (0.13 /
    # 0.78 mm, seeds 1-3: 0.13-0.32 / 0.78-0.92 mm).
    legs = {"leg_noise_deg": 0.2, "leg_offset_deg": 0.2}
    quiet = fit_foot_stances(stance_set(TRUTH, noise_m=0.0005, seed=1, **legs))
    loud = fit_foot_stances(stance_set(TRUTH, noise_m=0.003, seed=1, **legs))
    assert quiet.uncertainty.profile_sd_max_m < loud.uncertainty.profile_sd_max_m


def test_outliers_are_down_weighted():
    # 2 samples per stance moved 2-5 cm (a keypoint on the wrong foot), 1.5 mm noise
    paths = stance_set(TRUTH, noise_m=0.0015, outliers=2, seed=4)
    robust = fit_foot_stances(paths, bootstrap_replicates=0)
    plain = fit_foot_stances(paths, bootstrap_replicates=0, loss="linear")
    rms_robust, heel_robust, _ = touched_errors(robust)
    rms_plain, heel_plain, _ = touched_errors(plain)
    # measured: robust 1.8 mm RMS, heel 37 mm; least squares 2.9 mm, heel 173 mm
    assert rms_robust < 2.5e-3
    assert rms_robust < rms_plain
    assert heel_robust < 0.5 * heel_plain
    assert robust.report.downweighted_samples >= 10
    assert np.min(robust.weights) < 0.2


def test_heavy_tails_keep_the_profile():
    # Student-t (3 degrees of freedom) noise of SD 1.5 mm, seed 7. Measured at the fixed point
    # with the leg-angle tie: 0.79 mm (seeds 4-7: 0.58 / 1.33 / 2.45 / 0.79 mm); untied 3.16 /
    # 1.28 / 3.67 / 2.28 mm, main's early stop 1.67 / 0.93 / 2.78 / 0.98 mm.
    fit = fit_foot_stances(stance_set(TRUTH, noise_m=0.0015, tail_df=3.0, seed=7),
                           bootstrap_replicates=0)
    assert touched_errors(fit)[0] < 2e-3


@pytest.fixture(scope="module")
def offset_errors():
    """Support-function error (m) over the touched angles, stances 3 mm (SD) up or down."""
    paths = stance_set(TRUTH, noise_m=0.001, height_offset_m=0.003, seed=5)
    fit = fit_foot_stances(paths, bootstrap_replicates=0)
    g = np.linspace(max(math.radians(-20.0), fit.gamma_rad.min()),
                    min(math.radians(30.0), fit.gamma_rad.max()), 300)
    return TRUTH.support(g)[0] - fit.profile.support(g)[0]


def test_per_stance_height_offsets_are_absorbed(offset_errors):
    # Each stance 3 mm (SD) up or down: their mean, SD 3/√5 = 1.3 mm, is a foot height no data
    # can tell from the foot's own; the rest must not become foot shape.
    dh = offset_errors
    assert np.sqrt(np.mean((dh - dh.mean()) ** 2)) < 2e-3  # shape: measured 0.9 mm


def test_per_stance_height_offsets_common_height(offset_errors):
    dh = offset_errors
    # the common height, 3 SDs of the offsets' mean: measured 0.78 mm (untied 4.5 mm: the
    # stances slid along the pivots' arcs with their offsets; main's early stop 2.8 mm)
    assert abs(dh.mean()) < 3.0 * 0.003 / math.sqrt(5)


def test_round_trip_through_files(fits, tmp_path):
    fit = fits[1]
    fit.save(tmp_path)
    back = FootFit.load(tmp_path)
    assert back.fit_json() == fit.fit_json()
    assert np.array_equal(back.stance, fit.stance)
    assert np.allclose(back.uncertainty.h_sd_m, fit.uncertainty.h_sd_m)


def test_one_stance_has_no_bootstrap():
    fit = fit_foot_stances(stance_set(TRUTH, noise_m=0.001, stances=1))
    assert fit.uncertainty.replicates == 0
    assert fit.fit_json()["uncertainty"]["heel_sd_m"] is None
    assert fit.report.smoothing == "gcv"


def test_a_backward_stance_is_left_out_and_named():
    paths = stance_set(TRUTH, noise_m=0.001, seed=6)
    bad = paths[2]
    paths[2] = type(bad)(bad.x_m[::-1] - bad.x_m[-1], bad.y_m[::-1], bad.leg_angle_rad)
    with pytest.warns(FitWarning, match="stance 2 left out"):
        fit = fit_foot_stances(paths, bootstrap_replicates=0)
    assert fit.report.stance_count == 4
    assert "stance 2" in fit.report.stances_left_out[0]


def test_no_usable_stance_is_an_error():
    with pytest.raises(TrajectoryError, match="no usable stance"):
        fit_foot_stances([])

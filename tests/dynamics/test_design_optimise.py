"""The foot design on a human-like fitted foot at −3° (issue 10).

The base foot is tests/dynamics/data/foot_hl8.csv (a fitted human-like foot: heel pivot, rounded
sole, toe rocker; its Table I gait at −3° is flip-unstable, λ ≈ −6.45). The "measured" path is
its own rolling ankle path (`ReferencePath.of_foot`) over the foot angles of its stance, from
just behind its rolling range (heel strike beyond the heel edge) to past the toe edge (it vaults
over the toe), 60 samples.

Tolerances. The anchor rocker (r 0.30 m, centre 2 cm behind the ankle) is itself 8.8 mm RMS
from that path, so a design on its segment cannot be farther: the stated ceiling is 10 mm (the
issue's measurement: stability costs several millimetres). The design's multiplier meets the
0.8 margin by construction and is re-solved here. Its multipliers computed three ways (Richardson
central differences at h and at 4h, the exact variational DG) agree to the issue's 1e-3: with
issue 11's kink fix the map's noise is ~1e-9, so the differences are truncation and DG-tolerance
errors, measured ≤ 6.2e-6 here and on the example's design. A start perturbed by 1 % of the
coordinate scales (inside the basin: 5 % of the stance rate alone ends in flight, see
dynamics.design.checked) contracts by ≈ λ^100 ≈ 1e-10 over 100 steps; it must end within 1e-4
of the scales (the map's noise floor sets the limit).
"""

from pathlib import Path

import numpy as np
import pytest

from dynamics import CompliantBiped, find_limit_cycle, simulate
from dynamics.analysis.search_settings import SearchSettings
from dynamics.analysis.section import Section
from dynamics.design import (
    DesignSettings,
    FootFamily,
    ReferencePath,
    design_foot,
    multiplier_check,
    path_error,
)
from footdesign import FootProfile

DATA = Path(__file__).parent / "data"
BIPED = CompliantBiped()
SETTINGS = DesignSettings(anchor_radii_m=(0.3,), anchor_centres_x_m=(-0.02, 0.0))


@pytest.fixture(scope="module")
def base(cold_cycle):
    foot = FootProfile.from_csv(DATA / "foot_hl8.csv")
    lo, hi = foot.roll_range_rad
    ref = ReferencePath.of_foot(foot, np.linspace(lo - 0.15, hi + 0.35, 60))
    cycle = cold_cycle("foot_hl8")  # find_limit_cycle(BIPED, foot), shared (conftest)
    assert cycle.found and not cycle.stable
    return foot, ref, cycle


@pytest.fixture(scope="module")
def trace(base):
    foot, ref, cycle = base
    return design_foot(BIPED, FootFamily(foot), ref, cycle, settings=SETTINGS)


def test_the_fitted_foot_scores_zero_path_error(base):
    foot, ref, _ = base
    err = path_error(foot.table, ref)
    assert err.rmse_m < 1e-9 and err.max_m < 1e-9


def test_design_meets_the_margin_close_to_the_path(trace):
    assert trace.found, trace.reason
    d = trace.design
    assert d.max_abs_multiplier <= 0.8
    assert d.max_friction_ratio < 0.5
    assert 1e-3 < d.path.rmse_m <= 10e-3  # several millimetres: the measured trade-off


def test_the_tradeoff_runs_from_the_fitted_foot_to_stability(trace, base):
    _, _, cycle = base
    pts = trace.points
    assert len(pts) >= 8
    assert pts[0].fraction == 0.0 and pts[0].path.rmse_m < 1e-9
    # the fitted foot's gait re-solved from its fixed point: the flip multiplier to ±0.1, the
    # Floquet Jacobian's noise on fitted feet (test_ana_fitted_feet)
    assert pts[0].max_abs_multiplier == pytest.approx(cycle.max_abs_multiplier, abs=0.1)
    assert min(p.max_abs_multiplier for p in pts) < 0.8
    # the design is the feasible point of least path error over every segment
    feasible = [p for c in trace.curves for p in c if p.feasible(0.8, 0.5)]
    assert trace.design.path.rmse_m == min(p.path.rmse_m for p in feasible)


def test_the_design_is_stable_when_re_solved_and_walks_back_from_a_perturbed_start(trace, base):
    foot = FootFamily(base[0]).foot(trace.design.theta)
    lc = find_limit_cycle(BIPED, foot, trace.design.state)
    assert lc.found and lc.max_abs_multiplier <= 0.8
    section = Section(BIPED, foot, 1e-9)
    z = section.restrict(lc.state)
    rng = np.random.default_rng(1)
    start = section.lift(z + 0.01 * section.scale * rng.uniform(-1.0, 1.0, z.size))
    sim = simulate(BIPED, foot, start, 100)
    assert sim.ok, sim.reason
    end = section.restrict(sim.states[-1])
    assert np.max(np.abs(end - z) / section.scale) < 1e-4
    check = multiplier_check(section, lc, SearchSettings())
    assert check["max_abs_difference"] < 1e-3 and check["exact_max_abs_difference"] < 1e-3


def test_bounds_that_exclude_stability_report_no_stable_foot(base):
    foot, ref, cycle = base
    tight = DesignSettings(anchor_radii_m=(0.3,), anchor_centres_x_m=(-0.02,),
                           segment_points=8, foot_length_m=0.20)
    out = design_foot(BIPED, FootFamily(foot), ref, cycle, settings=tight)
    assert not out.found
    assert out.reason.startswith("no stable foot within the bounds")
    best = out.design
    assert best.within_bounds and best.max_abs_multiplier > 0.8
    heel, toe = FootFamily(foot).extent_m(best.theta)
    assert toe - heel <= 0.20


def test_multipliers_agree_two_ways_on_the_example_design(cold_cycle):
    """The bundled example's fitted foot (foot_example.csv) and its design.

    The multipliers from the limit cycle's Jacobian, from a second one at 4× the step and from
    the exact DG agree to the issue's 1e-3 on the segment's end, the anchor rocker (measured
    8.9e-7 and 1.8e-6), and on the design itself — a blend that keeps the fitted foot's
    piecewise-linear ρ, whose kinks the integrator now steps onto (issue 11): measured 6.2e-6
    and 3.0e-6 (1.3e-3 before that fix).
    """
    foot = FootProfile.from_csv(DATA / "foot_example.csv")
    lo, hi = foot.roll_range_rad
    ref = ReferencePath.of_foot(foot, np.linspace(lo - 0.15, hi + 0.35, 60))
    cycle = cold_cycle("foot_example")  # find_limit_cycle(BIPED, foot), shared (conftest)
    assert cycle.found
    settings = DesignSettings(anchor_radii_m=(0.3,), anchor_centres_x_m=(-0.02,))
    out = design_foot(BIPED, FootFamily(foot), ref, cycle, settings=settings)
    assert out.found, out.reason
    for point in (out.points[-1], out.design):
        designed = FootFamily(foot).foot(point.theta)
        lc = find_limit_cycle(BIPED, designed, point.state)
        assert lc.found and lc.max_abs_multiplier <= 0.8
        check = multiplier_check(Section(BIPED, designed, 1e-9), lc, SearchSettings())
        assert check["max_abs_difference"] < 1e-3, (point.fraction, check)
        assert check["exact_max_abs_difference"] < 1e-3, (point.fraction, check)

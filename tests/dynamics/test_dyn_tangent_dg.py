"""The tangent-direction DG (issue 11) against the full DG on the bundled example's fitted foot.

The search and the study keep the full DG (``SearchSettings.floquet_directions = "all"``, the
default); only the slope map's continued rows use the tangent one. Tolerances: the search's
fixed point does not depend on how the multipliers' DG is taken (the same Newton iterates), so
it agrees to Newton's own reproducibility (1e-8 scaled, the gait stage's contract); the
multipliers of the tangent DG are within 1e-6 of max |λ| of the full DG's (the exact DG's
agreement with Richardson differences, test_dyn_monodromy; measured 3–5e-7 on this foot).
"""

from pathlib import Path

import numpy as np
import pytest

from dynamics import CompliantBiped, SearchSettings, Section, find_limit_cycle, floquet_multipliers
from dynamics.analysis.period_two import period_two_multipliers
from footdesign import FootProfile

FOOT = FootProfile.from_csv(Path(__file__).parent / "data" / "foot_example_human.csv")
BIPED = CompliantBiped()


@pytest.fixture(scope="module")
def searches(cycle):
    full = cycle  # find_limit_cycle(BIPED, FOOT), shared (conftest)
    tangent = find_limit_cycle(BIPED, FOOT, settings=SearchSettings(floquet_directions="tangent"))
    assert full.found and tangent.found, (full.reason, tangent.reason)
    return full, tangent


def test_the_search_multipliers_are_the_full_dg(searches):
    """The default search's multipliers are the eigenvalues of the one-step full DG."""
    full, _ = searches
    section = Section(BIPED, FOOT, SearchSettings().rtol)
    out = section.with_jacobian(section.restrict(full.state))
    assert out is not None
    ref = floquet_multipliers(out[1], n_structural=section.n_structural).nontrivial
    # the same step at the same point: only the eigen-solver's rounding
    np.testing.assert_allclose(full.multipliers.nontrivial, ref, rtol=0,
                               atol=1e-12 * np.max(np.abs(ref)))


def test_tangent_dg_keeps_the_fixed_point_and_the_multipliers(searches):
    _, tangent = searches
    # the same Newton path: the full route without the polish (which moves its point to the
    # map's noise floor; the tangent route keeps Newton's, within its 1e-7 tolerance)
    full = find_limit_cycle(BIPED, FOOT, settings=SearchSettings(polish_steps=0))
    section = Section(BIPED, FOOT)
    gap = np.abs(section.restrict(tangent.state) - section.restrict(full.state)) / section.scale
    assert np.max(gap) <= 1e-8
    lam, ref = tangent.multipliers.nontrivial, full.multipliers.nontrivial
    assert lam.shape == ref.shape
    assert np.max(np.abs(lam - ref)) <= 1e-6 * np.max(np.abs(ref))
    # DG maps into the tangent space: the structural multipliers vanish to rounding
    assert np.max(np.abs(tangent.multipliers.structural)) < 1e-9 * np.max(np.abs(lam))


def test_period_two_multipliers_from_tangent_steps(searches):
    """D(G∘G) on the period-1 orbit taken twice: the squares of the period-1 multipliers.

    z₁ = z₂ = z* is a (degenerate) period-2 orbit, so the tangent route's D(G∘G) —
    DG(z₂) on T only, DG(z₁) completed by forward differences — must give λ² of the full DG
    within twice the period-1 tolerance (|λ²| error ≈ 2 |λ| δλ).
    """
    full, _ = searches
    section = Section(BIPED, FOOT, SearchSettings().rtol)
    z = section.restrict(full.state)
    out = period_two_multipliers(section, z, z, 1e-3, exact=True,
                                 tangent_step=SearchSettings().newton().fd_step)
    assert out is not None
    ref = full.multipliers.nontrivial ** 2
    ref = ref[np.argsort(-np.abs(ref), kind="stable")]
    assert np.max(np.abs(out.nontrivial - ref)) <= 2e-6 * np.max(np.abs(ref))


def test_slope_map_rows_from_the_tangent_dg_match_the_full_dg(searches):
    """Rows, events and stable ranges of the slope map do not depend on the rows' DG route.

    Multipliers: each route's error against an rtol-1e-11 DG is ≤ 8.4e-7 of max |λ| on this
    foot (measured at its rows), so the two agree within 2e-6 of each row's max |λ|; fixed
    points within 1e-6 scaled (Newton stops at 1e-7, the two routes give it different
    Jacobians; measured 4.6e-9).
    """
    from dynamics.design import SlopeMapSettings, serial_map, slope_map

    full, _ = searches
    maps = {d: slope_map(BIPED, FOOT, full, map_fn=serial_map,
                         settings=SlopeMapSettings(slope_range_deg=(-4.0, -1.5), points=11,
                                                   floquet_directions=d))
            for d in ("all", "tangent")}
    ref, out = maps["all"], maps["tangent"]
    assert ref.events == out.events
    assert ref.stable_ranges_deg() == out.stable_ranges_deg()
    assert [(p.slope_deg, p.branch, p.found, p.stable) for p in ref.points] == \
        [(p.slope_deg, p.branch, p.found, p.stable) for p in out.points]
    assert sum(p.found and p.branch == "period-2" for p in ref.points) >= 2
    section = Section(BIPED, FOOT)
    for a, b in zip(ref.points, out.points, strict=True):
        if not a.found:
            continue
        for name in ("max_abs_multiplier", "min_real_multiplier"):
            assert abs(getattr(a, name) - getattr(b, name)) <= 2e-6 * a.max_abs_multiplier
        gap = np.abs(section.restrict(a.state) - section.restrict(b.state)) / section.scale
        assert np.max(gap) <= 1e-6
    assert out.jacobian_calls == ref.jacobian_calls

"""The exact Jacobian of one gait-map step (variational equations + saltation) and the kinks.

References: Richardson-extrapolated central differences of the map (steps 1e-3 and 5e-4 of
the coordinate scales) at rtol 1e-11, where their own error is ~1e-8 of the scaled Jacobian
(truncation h⁴ after extrapolation, noise ≈ rtol/h). The issue asks for agreement to 1e-6
relative on smooth cases; measured (scaled max-norm, relative to the largest entry): compass
gait 6e-9, compliant biped on a circle 3e-8, on the bundled example's fitted foot 4e-8, the
exact DG at rtol 1e-9 (its step control bounds the sensitivities' error as well as the state's).
"""

from pathlib import Path

import numpy as np
import pytest

from dynamics import (
    CompliantBiped,
    RigidWalker,
    SearchSettings,
    Section,
    find_limit_cycle,
    floquet_multipliers,
    gait_map,
)
from dynamics.analysis.finite_differences import richardson_jacobian
from dynamics.analysis.floquet import subspace_multipliers
from dynamics.analysis.tangent import image_constraints, tangent_basis, tangent_jacobian
from dynamics.model.constraints import foot_arrays
from dynamics.simulation.kinks import first_kink
from footdesign import FootProfile, SupportTable

DATA = Path(__file__).parent / "data"
COMPASS = RigidWalker(hip_mass_kg=10.0, leg_mass_kg=5.0, leg_length_m=1.0,
                      leg_com_from_hip_m=0.5, leg_inertia_kg_m2=0.0, slope_rad=-np.radians(3.0))
BIPED = CompliantBiped()
CASES = {
    "compass": (COMPASS, FootProfile.point()),
    "circle": (BIPED, FootProfile.circle(radius_m=0.1)),
    "fitted": (BIPED, FootProfile.from_csv(DATA / "foot_example.csv")),
}


@pytest.fixture(scope="module", params=sorted(CASES))
def cycle(request, cold_cycle):
    walker, foot = CASES[request.param]
    if request.param == "fitted":  # the default search on foot_example.csv, shared (conftest)
        return request.param, walker, foot, cold_cycle("foot_example")
    # the full search: on the 0.1 m circle the default (the first seeds' walks) lands on a
    # more unstable gait (|λ| 9.5), whose strongly curved map the FD reference resolves worse
    settings = SearchSettings(search_further=request.param == "circle")
    return request.param, walker, foot, find_limit_cycle(walker, foot, settings=settings)


def _scaled(jac, scale):
    return jac * scale[None, :] / scale[:, None]


def test_exact_jacobian_matches_finite_differences(cycle):
    name, walker, foot, lc = cycle
    assert lc.found, lc.reason
    section = Section(walker, foot, 1e-11)
    z = section.restrict(lc.state)
    out = Section(walker, foot, 1e-9).with_jacobian(z)  # the default tolerance
    assert out is not None
    value, exact = out
    # the step with DG takes its own (smaller) steps: G agrees to the integrator's global
    # error at rtol 1e-9 (~1e-9 of the O(0.1–1) coordinates)
    np.testing.assert_allclose(value, section(z), rtol=0.0, atol=1e-8)
    ref, _, _ = richardson_jacobian(section, z, step=1e-3, scale=section.scale)
    assert ref is not None
    a, b = _scaled(exact, section.scale), _scaled(ref, section.scale)
    # the issue's bar, 1e-6, on all three: the step control bounds the sensitivities' error
    # too (measured 2e-8 .. 1e-7; a control on the state alone left 3.5e-6 on the fitted foot)
    assert np.max(np.abs(a - b)) <= 1e-6 * np.max(np.abs(b))


def test_exact_and_fd_searches_agree(cycle):
    name, walker, foot, lc = cycle
    fd = find_limit_cycle(walker, foot, lc.state, settings=SearchSettings(jacobian="exact"))
    assert fd.found and fd.jacobian == "exact" and lc.jacobian == "fd"
    section = Section(walker, foot)
    diff = (section.restrict(fd.state) - section.restrict(lc.state)) / section.scale
    assert np.max(np.abs(diff)) < 1e-6  # both Newton solves stop at 100·rtol = 1e-7
    # the multipliers: FD's Richardson error (~1e-5 at rtol 1e-9) bounds the difference
    np.testing.assert_allclose(fd.multipliers.nontrivial[:2], lc.multipliers.nontrivial[:2],
                               rtol=1e-4, atol=1e-5, err_msg=name)


def test_limit_cycle_from_a_nearby_guess_takes_five_map_calls(cycle):
    _, walker, foot, lc = cycle
    guess = lc.state.copy()
    section = Section(walker, foot)
    free = list(section.free)
    guess[free] += 1e-3 * section.scale * np.cos(np.arange(len(free)))  # a neighbour's gait
    near = find_limit_cycle(walker, foot, guess, settings=SearchSettings(jacobian="exact"))
    assert near.found and near.map_calls <= 5  # Newton with DG from each step + the check
    diff = (section.restrict(near.state) - section.restrict(lc.state)) / section.scale
    assert np.max(np.abs(diff)) < 1e-6
    # DG from two nearby points: the sensitivities' integration error at rtol 1e-9 (~1e-6 of
    # the scaled DG, whose norm is ~5) bounds the difference, ~5e-6 absolute
    np.testing.assert_allclose(near.multipliers.nontrivial, lc.multipliers.nontrivial,
                               rtol=1e-5, atol=1e-5)


def test_plain_step_agrees_with_the_jacobian_step():
    walker, foot = CASES["fitted"]
    lc_state = find_limit_cycle(walker, foot).state
    plain = gait_map(walker, foot, lc_state)
    with_jac = gait_map(walker, foot, lc_state, jacobian=True)
    # the step with DG also controls the sensitivities' error, so it takes other (smaller)
    # steps: both are within the integrator's tolerance (rtol 1e-8) of the exact map
    np.testing.assert_allclose(plain.next_state, with_jac.next_state, rtol=0.0, atol=1e-8)
    assert with_jac.n_rhs > plain.n_rhs
    assert with_jac.jacobian is not None and with_jac.jacobian.shape == (12, 8)
    assert plain.jacobian is None


def test_kinks_are_the_nodes_where_the_curvature_slope_jumps():
    gamma = np.linspace(-np.pi / 2, np.pi / 2, 181)  # 1° nodes
    rho = np.where(gamma < 0.0, 0.1, 0.1 + 0.05 * gamma)  # one kink, at γ = 0
    table = SupportTable.from_curvature(gamma, rho, (-0.1, 0.0))
    fh, fc = foot_arrays(FootProfile.from_table(table))
    flagged = gamma[fc[5] != 0.0]
    # γ = 0; and the two ends, where ρ is continued with slope 0 (the 0.05 slope ends there)
    np.testing.assert_allclose(flagged, [0.0, np.pi / 2], atol=1e-12)
    assert first_kink(fh, fc, -0.3, 0.2) == pytest.approx(0.0, abs=1e-12)
    assert first_kink(fh, fc, 0.2, -0.3) == pytest.approx(0.0, abs=1e-12)
    assert np.isnan(first_kink(fh, fc, -0.3, -0.1))
    circle = foot_arrays(FootProfile.circle(radius_m=0.1))[1]
    assert not np.any(circle[5])  # a circle's ρ is constant: nothing to land on


def test_images_of_the_map_lie_on_the_section_manifold(cycle):
    """c(G(z)) = 0 (the toe-off or heel-strike conditions) at points where c(z) is not."""
    name, walker, foot, lc = cycle
    assert lc.found, lc.reason
    section = Section(walker, foot)
    z = section.restrict(lc.state)
    rng = np.random.default_rng(3)
    for _ in range(3):
        moved = z + 0.02 * rng.standard_normal(z.size) * section.scale
        image = section(moved)
        assert image is not None
        before, after = image_constraints(section, moved), image_constraints(section, image)
        # c at the event is the integrator's event residual: rounding after the polish
        assert np.max(np.abs(after)) < 1e-8, name
        assert np.max(np.abs(before)) > 1e3 * np.max(np.abs(after)), name


def test_tangent_directions_give_the_multipliers(cycle):
    """k = n − n_structural propagated directions: DG V and the nontrivial multipliers.

    V spans the tangent space of the section's manifold at the fixed point (analytic
    constraints). DG V and the full DG are integrated at rtol 1e-9 with their own step
    sequences; the tolerances are those of the exact DG against finite differences above
    (1e-6 of max |DG|) and, for the eigenvalues of this non-normal DG (|λ| from 7 to 1e-3 on the
    fitted foot, where the full DG's own multipliers move by 2e-7 of max |λ| from rtol 1e-9 to
    1e-11), 1e-6 of max |λ|.
    """
    name, walker, foot, lc = cycle
    section = Section(walker, foot)
    z = section.restrict(lc.state)
    full = section.with_jacobian(z)
    basis = tangent_basis(section, z)
    part = section.with_jacobian(z, directions=basis)
    assert full is not None and part is not None
    assert basis.shape == (z.size, z.size - section.n_structural)
    # scaled: diag(scale)⁻¹ DG V, V orthonormal in the scaled coordinates
    diff = (part[1] - full[1] @ basis) / section.scale[:, None]
    assert np.max(np.abs(diff)) <= 1e-6 * np.max(np.abs(_scaled(full[1], section.scale))), name
    ref = floquet_multipliers(full[1], n_structural=section.n_structural).nontrivial
    lam = subspace_multipliers(part[1], basis)
    assert np.max(np.abs(lam - ref)) <= 1e-6 * np.max(np.abs(ref)), name
    est = tangent_jacobian(section, z, 1e-4)
    assert est is not None
    mult = floquet_multipliers(est[1], n_structural=section.n_structural)
    # the projection on T at z drops DG V's part off it (z is a fixed point to Newton's 1e-7)
    assert np.max(np.abs(mult.nontrivial - ref)) <= 1e-6 * np.max(np.abs(ref)), name
    assert np.max(np.abs(mult.structural)) < 1e-9 * np.max(np.abs(lam))  # DG maps into T
    with pytest.raises(ValueError, match="directions"):
        gait_map(walker, foot, section.lift(z), jacobian=True, directions=basis[:-1])

"""Support function and rollover against closed forms (Eqs. 5–12, DESIGN §3, §5)."""

import numpy as np
import pytest
from scipy.integrate import quad

from footdesign import FootProfile, rollover, uniform_grid

GAMMA = np.linspace(-np.pi / 2, np.pi / 2, 1801)
U = np.stack([np.sin(GAMMA), -np.cos(GAMMA)])


def ellipse_support(a, b, c, g):
    ux, uy = np.sin(g), -np.cos(g)
    return c[0] * ux + c[1] * uy + np.sqrt(a**2 * ux**2 + b**2 * uy**2)


def test_circle_at_ankle_rolls_as_eqs_5_6():
    r = 0.11
    res = rollover(FootProfile.circle(r), GAMMA)
    # Eq. 5: Δx = r Δγ; Eq. 6: y = r. The table is exact for constant ρ (round-off only).
    np.testing.assert_allclose(res.ankle_x_m, r * (GAMMA - GAMMA[0]), atol=1e-9)
    np.testing.assert_allclose(res.ankle_y_m, r, atol=1e-12)
    np.testing.assert_allclose(res.arc_length_m, r * (GAMMA - GAMMA[0]), atol=1e-12)
    assert set(res.mode) == {"roll"}


def test_offset_circle_matches_closed_form_support():
    c = (0.04, -0.03)
    foot = FootProfile.circle(0.12, c)
    h, dh, d2h = foot.support(GAMMA)
    exact = np.array(c) @ U + 0.12
    np.testing.assert_allclose(h, exact, atol=1e-12)
    np.testing.assert_allclose(dh, c[0] * np.cos(GAMMA) + c[1] * np.sin(GAMMA), atol=1e-12)
    np.testing.assert_allclose(h + d2h, 0.12, atol=1e-12)  # ρ = r


@pytest.mark.parametrize("a,b,c", [(0.12, 0.06, (0.03, 0.0)), (0.08, 0.1, (-0.01, -0.02))])
def test_ellipse_support_and_arc_length(a, b, c):
    foot = FootProfile.ellipse(a, b, c)
    h, dh, _ = foot.support(GAMMA)
    # ρ is linear between nodes 0.05° apart: the error is ≤ Δ²/8·max|ρ″| ≈ 1e-7 m here.
    np.testing.assert_allclose(h, ellipse_support(a, b, c, GAMMA), atol=2e-7)
    fd = np.gradient(ellipse_support(a, b, c, GAMMA), GAMMA)
    np.testing.assert_allclose(dh[1:-1], fd[1:-1], atol=2e-5)  # FD error O(Δγ²·h‴)
    # Arc length between two contacts, integrated independently on the ellipse's own angle.
    g0, g1 = -0.6, 0.9
    t0, t1 = (np.arctan2(-b * np.cos(g), a * np.sin(g)) for g in (g0, g1))
    exact, _ = quad(lambda t: np.hypot(a * np.sin(t), b * np.cos(t)), t0, t1, epsabs=1e-13)
    res = rollover(foot, np.linspace(g0, g1, 501))
    assert res.arc_length_m[-1] == pytest.approx(exact, abs=1e-7)


def test_scalar_and_array_support_agree_and_are_consistent():
    foot = FootProfile.ellipse(0.1, 0.05, (0.02, -0.01))
    g = np.linspace(-1.7, 1.7, 97)  # also past the table's ends
    h, dh, d2h = foot.support(g)
    for gi, hi, dhi, d2hi in zip(g, h, dh, d2h, strict=True):
        assert foot.support_scalar(float(gi)) == pytest.approx((hi, dhi, d2hi), abs=1e-15)
    e = 1e-6
    hp, dhp, _ = foot.support(g + e)
    hm, dhm, _ = foot.support(g - e)
    np.testing.assert_allclose((hp - hm) / (2 * e), dh, atol=1e-8)
    np.testing.assert_allclose((dhp - dhm) / (2 * e), d2h, atol=1e-6)


def test_support_and_arc_is_support_and_arc_length_bit_for_bit():
    # one cell look-up for both: the same operations on the same numbers, so equal exactly,
    # past the table's ends too (held curvature before −π/2, the last cell's after π/2)
    table = FootProfile.ellipse(0.1, 0.05, (0.02, -0.01)).table
    g = np.linspace(-1.7, 1.7, 97)
    h, dh, arc = table.support_and_arc(g)
    h_ref, dh_ref, _ = table.support(g)
    np.testing.assert_array_equal(h, h_ref)
    np.testing.assert_array_equal(dh, dh_ref)
    np.testing.assert_array_equal(arc, table.arc_length(g))


def test_point_foot_has_zero_support():
    h, dh, d2h = FootProfile.point().support(GAMMA)
    assert np.all(h == 0) and np.all(dh == 0) and np.all(d2h == 0)


def test_clipped_circle_centre_above_ankle_pivots_on_its_ends():
    foot = FootProfile.circle(0.3, (0.04, 0.22))
    lo, hi = foot.roll_range_rad
    # The arc is usable where the contact is below the ankle: cos γ ≥ 0.22 / 0.3.
    g_edge = np.arccos(0.22 / 0.3)
    step = np.pi / 3600
    assert lo == pytest.approx(-g_edge, abs=2 * step)
    assert hi == pytest.approx(g_edge, abs=2 * step)
    assert np.all(foot.xy_m[:, 1] <= 1e-9)
    # The rolling part is the closed form exactly (ρ = r is exact at and between nodes) and the
    # clipped foot stays symmetric: only its two end points sit within half a cell of the cut.
    g = np.linspace(-g_edge + 2 * step, g_edge - 2 * step, 801)
    h = foot.support(g)[0]
    exact = 0.04 * np.sin(g) - 0.22 * np.cos(g) + 0.3
    np.testing.assert_allclose(h, exact, atol=1e-12)
    sym = FootProfile.circle(0.2, (0.0, 0.1))
    g = np.linspace(-1.5, 1.5, 601)
    np.testing.assert_allclose(sym.support(g)[0], sym.support(-g)[0], atol=1e-12)


def test_contact_is_lowest_point_and_ankle_height_is_support():
    foot = FootProfile.ellipse(0.12, 0.06, (0.03, 0.0))
    pts = foot.curve_xy_m()
    res = rollover(foot, GAMMA)
    heights = pts @ U  # depth of every curve point below the ankle for each angle
    np.testing.assert_allclose(res.ankle_y_m, heights.max(axis=0), atol=1e-7)
    assert np.all(np.abs(res.r_c_m - np.hypot(res.contact_x_m, res.contact_y_m)) < 1e-15)
    np.testing.assert_allclose(np.arctan2(res.contact_y_m, res.contact_x_m), res.phi_c_rad)


def test_grid_is_uniform_and_symmetric():
    g = uniform_grid(3600)
    assert g[0] == -np.pi / 2 and g[-1] == np.pi / 2 and g[1800] == pytest.approx(0, abs=1e-15)

"""The variational equations by forward differences (issue 11, `floquet_differences`).

On the bundled example's fitted foot at its fixed point, the tangent directions' DG with the
forward rule (`dynamics.simulation.variational.FORWARD_STEP`, error controlled at the section's
rtol) against a full DG at rtol 1e-11. Tolerances: the multipliers within 1e-5 of max |λ| — the
rule's truncation ε|f″| ~ 1e-6 relative plus the integration's error at rtol 1e-9 (measured
1.0e-6 here, 4.3e-6 on the slope map's −0.5° row; central differences 0.2–0.7e-6); the rule must
cost fewer right-hand sides than the central one (a count, measured 31 930 against 53 384).
"""

from pathlib import Path

import numpy as np
import pytest

from dynamics import CompliantBiped, DynamicsError, SearchSettings, Section
from dynamics.analysis.floquet import floquet_multipliers, subspace_multipliers
from dynamics.analysis.tangent import tangent_basis, tangent_rtol
from dynamics.design import SlopeMapSettings
from dynamics.simulation.variational import FORWARD_STEP
from footdesign import FootProfile

FOOT = FootProfile.from_csv(Path(__file__).parent / "data" / "foot_example_human.csv")
BIPED = CompliantBiped()


@pytest.fixture(scope="module")
def fixed_point(cycle):
    lc = cycle  # find_limit_cycle(BIPED, FOOT), shared (conftest)
    assert lc.found, lc.reason
    section = Section(BIPED, FOOT)
    z = section.restrict(lc.state)
    ref = Section(BIPED, FOOT, 1e-11).with_jacobian(z)
    assert ref is not None
    return section, z, floquet_multipliers(ref[1], n_structural=section.n_structural).nontrivial


def _tangent_step(section, z, forward_step):
    basis = tangent_basis(section, z)
    res = section.steps_in_threads([section.lift(z)], jacobian=True, directions=basis,
                                   sensitivity_rtol=tangent_rtol(section, forward_step),
                                   forward_step=forward_step)[0]
    out = section.free_jacobian(res)
    assert out is not None
    return res, subspace_multipliers(out[1], basis)


def _matched_error(lam, ref):
    """Largest |λ − λ_ref| over the nearest pairs (both sorted by modulus, then angle)."""
    key = lambda v: (round(float(abs(v)), 4), float(np.angle(v)))  # noqa: E731
    a, b = sorted(lam, key=key), sorted(ref, key=key)
    return max(abs(x - y) for x, y in zip(a, b, strict=True))


def test_forward_rule_multipliers_against_an_rtol_1e_11_reference(fixed_point):
    section, z, ref = fixed_point
    _res, lam = _tangent_step(section, z, FORWARD_STEP)
    assert lam.shape == ref.shape
    assert _matched_error(lam, ref) <= 1e-5 * np.max(np.abs(ref))


def test_forward_rule_takes_fewer_right_hand_sides(fixed_point):
    section, z, _ref = fixed_point
    central, _ = _tangent_step(section, z, None)
    forward, _ = _tangent_step(section, z, FORWARD_STEP)
    assert forward.ok and central.ok
    assert forward.n_rhs < 0.75 * central.n_rhs
    # the state itself is the plain integration's to the step control's tolerance
    gap = np.abs(section.restrict(forward.next_state) - section.restrict(central.next_state))
    assert np.max(gap / section.scale) < 1e-6


def test_the_rule_is_checked():
    assert SearchSettings(floquet_differences="forward").forward_step == FORWARD_STEP
    assert SearchSettings().forward_step is None
    with pytest.raises(DynamicsError, match="floquet_differences"):
        SearchSettings(floquet_differences="backward")
    with pytest.raises(ValueError, match="floquet_differences"):
        SlopeMapSettings(floquet_differences="backward")

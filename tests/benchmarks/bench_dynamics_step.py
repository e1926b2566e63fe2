"""Benchmarks of the dynamics mechanics (issue 5): `pytest tests/benchmarks/bench_dynamics_step.py`.

Targets on the 2-core reference machine: one gait_map step of the Table I biped on a circular
foot at rtol 1e-8 ≤ 10 ms (stretch 1 ms; a solve_ivp(LSODA) + numpy KKT baseline takes about
55 ms); 100 steps of a stable walker with memory flat in the number of steps. Not part of the
default test run (the first call compiles the numba kernels, cached afterwards).
"""

import math

import numpy as np
import pytest
from scipy.optimize import root

from dynamics import CompliantBiped, RigidWalker, consistent_state, free_indices, gait_map, simulate
from footdesign import FootProfile

pytest.importorskip("pytest_benchmark")

BIPED = CompliantBiped()
CIRCLE = FootProfile.circle(radius_m=0.1)
START = consistent_state(BIPED, CIRCLE, theta_rad=-0.2, psi_rad=-0.3, theta_dot_rad_s=0.8,
                         psi_dot_rad_s=1.0, L1_m=0.95)


def test_bench_gait_map_table1_circle(benchmark):
    gait_map(BIPED, CIRCLE, START)  # compile / load the cache outside the timing
    res = benchmark(gait_map, BIPED, CIRCLE, START, rtol=1e-8)
    assert res.ok
    assert res.n_rhs < 3000


def test_bench_gait_map_recorded(benchmark):
    res = benchmark(gait_map, BIPED, CIRCLE, START, rtol=1e-8, record=True)
    assert res.ok and res.history is not None


def test_bench_compass_gait_100_steps(benchmark):
    walker = RigidWalker(hip_mass_kg=10.0, leg_mass_kg=5.0, leg_length_m=1.0,
                         leg_com_from_hip_m=0.5, leg_inertia_kg_m2=0.0,
                         slope_rad=-math.radians(3.0), gravity_m_s2=9.81)
    point = FootProfile.point()

    def state(z):
        return consistent_state(walker, point, theta_rad=z[0], psi_rad=z[1],
                                theta_dot_rad_s=z[2], psi_dot_rad_s=z[3])

    idx = free_indices(walker)
    z = root(lambda v: gait_map(walker, point, state(v)).next_state[idx] - v,
             np.array([-0.27, -0.27, 1.09, -0.38])).x
    perturbed = state(z + np.array([0.01, 0.01, 0.02, 0.0]))
    sim = benchmark(simulate, walker, point, perturbed, 100)
    assert sim.completed == 100
    np.testing.assert_allclose(sim.states[-1][idx], z, atol=1e-8)  # stable: it converges


@pytest.fixture(scope="module")
def fitted_cycle():
    from pathlib import Path

    from dynamics import Section, find_limit_cycle
    foot = FootProfile.from_csv(Path(__file__).parents[1] / "dynamics" / "data"
                                / "foot_example_human.csv")
    lc = find_limit_cycle(BIPED, foot)
    assert lc.found
    section = Section(BIPED, foot)
    return section, section.restrict(lc.state)


@pytest.mark.parametrize("route", ["all directions", "tangent directions", "tangent + normals",
                                   "tangent directions, forward", "tangent + normals, forward"])
def test_bench_dg_step(benchmark, fitted_cycle, route):
    """One DG step at the bundled example's fixed point (issue 11): 8 directions, 4, 4 + 4 FD.

    ", forward": the variational equations by forward differences (the rows' opt-in
    ``floquet_differences = "forward"``); ``n_rhs`` of the step goes to ``extra_info``.
    """
    from dynamics.analysis.tangent import tangent_basis, tangent_jacobian, tangent_rtol
    from dynamics.simulation.variational import FORWARD_STEP
    section, z = fitted_cycle
    basis = tangent_basis(section, z)
    fwd = FORWARD_STEP if route.endswith("forward") else None
    rtol = tangent_rtol(section, fwd)
    calls = {"all directions": lambda: section.with_jacobian(z),
             "tangent directions": lambda: section.with_jacobian(
                 z, directions=basis, sensitivity_rtol=rtol, forward_step=fwd),
             "tangent + normals": lambda: tangent_jacobian(section, z, 3e-5, fwd)}
    out = benchmark(calls[route.removesuffix(", forward")])
    assert out is not None
    step = section.steps_in_threads([section.lift(z)], jacobian=True,
                                    directions=None if route == "all directions" else basis,
                                    sensitivity_rtol=rtol, forward_step=fwd)[0]
    benchmark.extra_info["n_rhs"] = step.n_rhs
    print(f"\n{route}: {step.n_rhs} right-hand sides (the DG step's own)")

"""Benchmarks of the gait analysis at the speed of the step (issue 11).

`pytest tests/benchmarks/bench_dynamics_search.py` (not part of the default run). Each records
``map_calls`` (gait-map steps, Jacobian steps included) and ``jacobian_calls`` (steps that also
integrated the variational equations) in ``benchmark.extra_info`` beside the seconds, on the
Table I biped and the bundled example's fitted foot (tests/dynamics/data/foot_example.csv):

* the search from scratch (default finite-difference DG; the exact DG with full Newton,
  ``"exact"``; the exact DG only where Newton refreshes its Jacobian, ``"exact-broyden"``),
  and the default cold search on the human-like fitted feet (the bundled example's,
  ``foot_example_human.csv``; the generator's ``human_foot`` case, its curvature table);
* the limit cycle from a nearby guess, multipliers included (``"exact"``: ≤ 5 map calls);
* the 100-step convergence study from 4 perturbed starts (`study_gait` without the search) on
  Goswami's stable compass gait (the biped's flip-unstable gaits leave their walks in a step);
* 20 slopes from −3° to −1°: ``continue_limit_cycle`` from one slope to the next, and
  ``find_limit_cycle`` warm-started from the previous slope's gait (each DG route).
"""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from dynamics import (
    CompliantBiped,
    RigidWalker,
    SearchSettings,
    continue_limit_cycle,
    find_limit_cycle,
    study_gait,
)
from footdesign import FootProfile

pytest.importorskip("pytest_benchmark")

DATA = Path(__file__).parents[1] / "dynamics" / "data"
BIPED = CompliantBiped()
FOOT = FootProfile.from_csv(DATA / "foot_example.csv")


@pytest.fixture(scope="module")
def cycle():
    return find_limit_cycle(BIPED, FOOT)  # also loads the compiled kernels


def _record(benchmark, lc):
    benchmark.extra_info["map_calls"] = lc.map_calls
    benchmark.extra_info["jacobian_calls"] = lc.jacobian_calls


@pytest.mark.parametrize("jacobian", ["fd", "exact", "exact-broyden"])
def test_bench_search_from_scratch(benchmark, cycle, jacobian):
    lc = benchmark.pedantic(find_limit_cycle, args=(BIPED, FOOT), rounds=2, iterations=1,
                            kwargs={"settings": SearchSettings(jacobian=jacobian)})
    _record(benchmark, lc)
    assert lc.found


def _human_case():
    import json

    from footdesign.support_table import SupportTable

    table = np.loadtxt(DATA / "foot_human_case_curvature.csv", delimiter=",", skiprows=1)
    heel = json.loads((DATA / "foot_human_case.json").read_text())["heel_xy_m"]
    return FootProfile.from_table(SupportTable.from_curvature(table[:, 0], table[:, 1], heel))


@pytest.mark.parametrize("name", ["foot_example_human.csv", "human_case"])
def test_bench_cold_search_human_like(benchmark, cycle, name):
    foot = _human_case() if name == "human_case" else FootProfile.from_csv(DATA / name)
    lc = benchmark.pedantic(find_limit_cycle, args=(BIPED, foot), rounds=2, iterations=1)
    _record(benchmark, lc)
    assert lc.found and lc.map_calls <= 60  # issue 11: a gait from the default seeds


@pytest.mark.parametrize("jacobian", ["fd", "exact", "exact-broyden"])
def test_bench_limit_cycle_from_a_guess(benchmark, cycle, jacobian):
    near = dataclasses.replace(BIPED, slope_rad=BIPED.slope_rad - math.radians(0.1))
    lc = benchmark.pedantic(find_limit_cycle, args=(near, FOOT, cycle.state), rounds=3,
                            iterations=1, kwargs={"settings": SearchSettings(jacobian=jacobian)})
    _record(benchmark, lc)
    assert lc.found and (jacobian != "exact" or lc.map_calls <= 5)  # full Newton with DG


def test_bench_convergence_study_100_steps(benchmark):
    goswami = RigidWalker(hip_mass_kg=10.0, leg_mass_kg=5.0, leg_length_m=1.0,
                          leg_com_from_hip_m=0.5, leg_inertia_kg_m2=0.0,
                          slope_rad=math.radians(-3.0))
    point = FootProfile.point()
    lc = find_limit_cycle(goswami, point)
    study = benchmark.pedantic(study_gait, args=(goswami, point), rounds=2, iterations=1,
                               kwargs={"cycle": lc, "period_two": False})
    benchmark.extra_info["steps_walked"] = int(len(study.steps))
    assert study.found  # (the record: steps_walked; a start may leave the basin)


SLOPES = np.radians(np.linspace(-3.0, -1.0, 21))


def _sweep(benchmark, start, next_cycle):
    """Step the gait over SLOPES with next_cycle(current, previous slope, slope); record calls."""

    def sweep():
        current, calls, jac = start, 0, 0
        for a, b in zip(SLOPES[:-1], SLOPES[1:], strict=True):
            current = next_cycle(current, a, b)
            if not current.found:
                break
            calls, jac = calls + current.map_calls, jac + current.jacobian_calls
        return current, calls, jac

    last, calls, jac = benchmark.pedantic(sweep, rounds=1, iterations=1)
    benchmark.extra_info["map_calls"] = calls
    benchmark.extra_info["jacobian_calls"] = jac
    assert last.found


def _on_slope(s):
    return dataclasses.replace(BIPED, slope_rad=s), FOOT


def test_bench_continue_over_20_slopes(benchmark, cycle):
    _sweep(benchmark, cycle, lambda lc, a, b: continue_limit_cycle(lc, _on_slope, a, b))


@pytest.mark.parametrize("jacobian", ["fd", "exact", "exact-broyden"])
def test_bench_warm_start_over_20_slopes(benchmark, cycle, jacobian):
    settings = SearchSettings(jacobian=jacobian)
    _sweep(benchmark, cycle, lambda lc, _a, b: find_limit_cycle(*_on_slope(b), lc.state,
                                                                 settings=settings))

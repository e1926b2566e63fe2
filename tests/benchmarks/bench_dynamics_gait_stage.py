"""Benchmarks of the gait stage's parts, in map calls and seconds (issue 11, "Done when").

`pytest tests/benchmarks/bench_dynamics_gait_stage.py -s` (not part of the default run). On the
Table I biped and the feet of tests/dynamics/data (``foot_example_human.csv``: the bundled
example's fitted foot; ``foot_example.csv``: the earlier example's), each test records
``map_calls`` (Jacobian steps included), ``jacobian_calls`` and the CPU seconds in
``benchmark.extra_info`` and prints them:

* the search from scratch, default (multipliers from one exact DG, Newton starts giving up after
  8 failed trial steps, the first plausible gait kept) against the Richardson multipliers and
  no give-up budget (the route before);
* the limit cycle at the next slope of the slope map: from the neighbour's fixed point alone, and
  with its DG as Newton's starting Jacobian (what the slope map does);
* the slope map (24 slopes, both branches, in this process): in two threads (the default,
  `dynamics.design.thread_map`) and serially, the rows' variational equations by central
  (default) or forward differences (``SlopeMapSettings.floquet_differences``), the rows at the
  search's rtol (default) or at 1e-8 (``SlopeMapSettings.rtol``), given the study's period-2
  record and D(G∘G) as the gait stage gives them (a `PeriodTwoSource`); also the right-hand
  sides of its plain and DG steps;
* each period-1 chain attempt's map calls, Newton's among them (iterations, residuals);
* the study and the slope map as the gait stage runs them (the study in its own thread, the
  map's period-2 rows waiting for its record), CPU, calls and right-hand sides of both;
* the study's period-2 search from the flip eigenvector and from the previous run's orbit (the
  gait stage's warm start);
* the slope map from its own rows (the gait stage's warm start of each row) against cold;
* the whole gait analysis of the gait stage (`pipeline.stages.analyse_gait`: search, 100-step
  study from 4 starts, friction, period-2, slope map), with the ``map_fn`` the stage passes;
* ``run-pipeline --force gait`` on the bundled example, wall time of the whole command (import,
  stages, report and figures), after one full run into a temporary folder;
* the same in this process with each part timed where it is called (search, the study and its
  walks, forces and period-2 search in their own thread, the slope map's chains and rows,
  writes, report): start, end, wall and the CPU of the thread that ran it (docs/ARCHITECTURE.md,
  "The gait stage outside the integrator").

No assertion on time: only that the gait is found.
"""

import dataclasses
import math
import subprocess
import sys
import time
from pathlib import Path

import pytest

from dynamics import CompliantBiped, SearchSettings, find_limit_cycle, study_gait
from dynamics.design import SlopeMapSettings, serial_map, slope_map, thread_map
from footdesign import FootProfile

pytest.importorskip("pytest_benchmark")

DATA = Path(__file__).parents[1] / "dynamics" / "data"
BIPED = CompliantBiped()
FEET = ("foot_example_human.csv", "foot_example.csv")
BEFORE = SearchSettings(floquet="richardson", start_failures=None)


def _foot(name):
    return FootProfile.from_csv(DATA / name)


@pytest.fixture(scope="module")
def cycles():
    return {name: find_limit_cycle(BIPED, _foot(name)) for name in FEET}  # loads the kernels


def _cpu(fn, *args, **kwargs):
    t0 = time.process_time()
    out = fn(*args, **kwargs)
    return out, time.process_time() - t0


def _record(benchmark, label, calls, jac, cpu_s):
    benchmark.extra_info.update(map_calls=calls, jacobian_calls=jac, cpu_s=round(cpu_s, 3))
    print(f"\n{label}: {calls} map calls ({jac} with DG), {cpu_s:.2f} CPU s")


@pytest.mark.parametrize("name", FEET)
@pytest.mark.parametrize("route", ["default", "before"])
def test_bench_search_from_scratch(benchmark, cycles, name, route):
    settings = SearchSettings() if route == "default" else BEFORE
    lc, cpu = benchmark.pedantic(_cpu, args=(find_limit_cycle, BIPED, _foot(name)),
                                 kwargs={"settings": settings}, rounds=1, iterations=1)
    _record(benchmark, f"search {route} on {name}", lc.map_calls, lc.jacobian_calls, cpu)
    assert lc.found


@pytest.mark.parametrize("warm", [False, True])
def test_bench_next_slope_from_the_neighbour(benchmark, cycles, warm):
    name = FEET[0]
    near = dataclasses.replace(BIPED, slope_rad=BIPED.slope_rad - math.radians(0.25))
    cycle = cycles[name]
    jac = cycle.multipliers.matrix if warm else None
    lc, cpu = benchmark.pedantic(_cpu, args=(find_limit_cycle, near, _foot(name), cycle.state),
                                 kwargs={"jacobian": jac}, rounds=1, iterations=1)
    _record(benchmark, f"next slope, neighbour's DG {warm}", lc.map_calls, lc.jacobian_calls,
            cpu)
    assert lc.found


def _count_rhs(monkeypatch):
    """Count the right-hand sides of every gait-map step of the slope map (plain, with DG)."""
    import threading

    import dynamics.analysis.section
    import dynamics.design.walk_point
    import dynamics.simulation.simulate

    lock, counts = threading.Lock(), {"plain": 0, "dg": 0}
    for module in (dynamics.analysis.section, dynamics.design.walk_point,
                   dynamics.simulation.simulate):
        def counted(*args, _step=module.gait_map, **kwargs):
            res = _step(*args, **kwargs)
            with lock:
                counts["dg" if kwargs.get("jacobian") else "plain"] += int(res.n_rhs)
            return res
        monkeypatch.setattr(module, "gait_map", counted)
    return counts


@pytest.mark.parametrize("rows_rtol", [None, 1e-8], ids=["search-rtol", "rows-1e-8"])
@pytest.mark.parametrize("rule", ["central", "forward"])
@pytest.mark.parametrize("runner", [thread_map, serial_map], ids=["threads", "serial"])
def test_bench_slope_map(benchmark, cycles, runner, rule, rows_rtol, monkeypatch):
    name = FEET[0]
    foot = _foot(name)
    study = study_gait(BIPED, foot, cycle=cycles[name])
    rhs = _count_rhs(monkeypatch)
    t0 = time.perf_counter()
    settings = SlopeMapSettings(floquet_differences=rule, rtol=rows_rtol)
    smap, cpu = benchmark.pedantic(_cpu, args=(slope_map, BIPED, foot, cycles[name]),
                                   kwargs={"settings": settings, "map_fn": runner,
                                           "period_two": lambda: (study.period_two,
                                                                  study.period_two_matrix)},
                                   rounds=1, iterations=1)
    wall = time.perf_counter() - t0
    benchmark.extra_info.update(wall_s=round(wall, 2), plain_rhs=rhs["plain"], dg_rhs=rhs["dg"])
    _record(benchmark, f"slope map on {name} ({runner.__name__}, {rule}, rows' rtol "
            f"{rows_rtol or 'of the search'}, {wall:.2f} s wall; right-hand sides: plain "
            f"{rhs['plain']}, DG {rhs['dg']})", smap.map_calls, smap.jacobian_calls, cpu)
    assert smap.jacobian_calls >= sum(p.found for p in smap.points)  # one DG a found row
    assert any(p.found for p in smap.points)


@pytest.mark.parametrize("name", FEET)
def test_bench_slope_map_and_study(benchmark, cycles, name, monkeypatch):
    """The gait stage's study and slope map as `pipeline.stages.analyse_gait` runs them.

    The study in a thread of its own, the map's period-2 rows waiting for its record (a
    `PeriodTwoSource`), threads: process CPU, wall, the map's calls (with DG) and the
    right-hand sides of every gait-map step of both (plain, with DG), the search excluded.
    Runs against any tree of the project (public names only): before/after comparisons.
    """
    from concurrent.futures import ThreadPoolExecutor

    foot = _foot(name)
    rhs = _count_rhs(monkeypatch)

    def both():
        with ThreadPoolExecutor(max_workers=1) as pool:
            running = pool.submit(study_gait, BIPED, foot, cycle=cycles[name])
            smap = slope_map(BIPED, foot, cycles[name], map_fn=thread_map,
                             period_two=lambda: (running.result().period_two,
                                                 running.result().period_two_matrix))
            return smap, running.result()

    t0 = time.perf_counter()
    (smap, study), cpu = benchmark.pedantic(_cpu, args=(both,), rounds=1, iterations=1)
    wall = time.perf_counter() - t0
    benchmark.extra_info.update(wall_s=round(wall, 2), plain_rhs=rhs["plain"], dg_rhs=rhs["dg"])
    _record(benchmark, f"study + slope map on {name} ({wall:.2f} s wall; right-hand sides: "
            f"plain {rhs['plain']}, DG {rhs['dg']})", smap.map_calls, smap.jacobian_calls, cpu)
    assert study.found and any(p.found for p in smap.points)


@pytest.mark.parametrize("name", FEET)
def test_bench_period_one_rows(benchmark, cycles, name, monkeypatch):
    """Each period-1 chain attempt's map calls: Newton's (iterations, residuals), the rest.

    A smooth row is 9 calls: Newton 3 (the guess and 2 corrections), the recorded tangent DG
    step, its n_structural (4) normals and the slope tangent's step (none at a direction's last
    slope); a jump costs Newton's calls only. Serial map, the study's period-2 record given.
    """
    import dynamics.analysis.limit_cycle as limit_cycle
    import dynamics.design.branch_follow as branch_follow

    foot = _foot(name)
    study = study_gait(BIPED, foot, cycle=cycles[name])
    rows, newton = [], {}
    polish, corrected = limit_cycle.polish, branch_follow._corrected

    def counted_polish(*args, **kwargs):
        res = polish(*args, **kwargs)
        newton.update(calls=res.map_calls, it=res.iterations, history=res.history)
        return res

    def counted_row(job, trail, slope, tally):
        before = (tally["map calls"], tally["jacobian calls"])
        out = corrected(job, trail, slope, tally)
        rows.append((slope, tally["map calls"] - before[0], tally["jacobian calls"] - before[1],
                     dict(newton), "" if not isinstance(out, str) else out[:60]))
        return out

    monkeypatch.setattr(limit_cycle, "polish", counted_polish)
    monkeypatch.setattr(branch_follow, "_corrected", counted_row)
    smap, cpu = benchmark.pedantic(_cpu, args=(slope_map, BIPED, foot, cycles[name]),
                                   kwargs={"map_fn": serial_map, "period_two": lambda: (
                                       study.period_two, study.period_two_matrix)},
                                   rounds=1, iterations=1)
    for slope, calls, dg, nw, why in rows:
        residuals = " ".join(f"{r:.1e}" for r in nw.get("history", ()))
        print(f"{slope:9.5g} deg: {calls:3d} calls ({dg} DG), Newton {nw.get('calls', 0)} calls "
              f"{nw.get('it', 0)} iterations [{residuals}] {why}")
    _record(benchmark, f"period-1 chain rows on {name}", smap.map_calls, smap.jacobian_calls,
            cpu)
    assert any(p.found for p in smap.points)


def test_bench_convergence_study(benchmark, cycles):
    name = FEET[0]
    study, cpu = benchmark.pedantic(_cpu, args=(study_gait, BIPED, _foot(name)),
                                    kwargs={"cycle": cycles[name]}, rounds=1, iterations=1)
    _record(benchmark, f"study (100 steps x 4 starts, friction, period-2) on {name}", 0, 0, cpu)
    assert study.found


@pytest.mark.parametrize("warm", [False, True], ids=["flip-starts", "warm-start"])
def test_bench_period_two_search(benchmark, cycles, warm):
    """The study's period-2 search (what the slope map's period-2 rows wait for): from the flip
    eigenvector, or from the orbit a previous run found (`find_period_two(..., warm_start=)`,
    `pipeline.warm_start.previous_gait`): map calls (with DG) and CPU."""
    from dynamics.analysis.period_two import find_period_two
    from dynamics.analysis.section import Section

    name = FEET[0]
    cycle, opts = cycles[name], SearchSettings()
    cold = find_period_two(Section(BIPED, _foot(name), opts.rtol), cycle.state, settings=opts,
                           jacobian=cycle.multipliers.matrix)
    section = Section(BIPED, _foot(name), opts.rtol)
    hint = cold.states[0] if warm else None
    p2, cpu = benchmark.pedantic(_cpu, args=(find_period_two, section, cycle.state),
                                 kwargs={"settings": opts, "jacobian": cycle.multipliers.matrix,
                                         "warm_start": hint}, rounds=1, iterations=1)
    _record(benchmark, f"period-2 search on {name} ({'warm start' if warm else 'flip starts'})",
            section.tally["map calls"], section.tally["jacobian calls"], cpu)
    assert p2.found and p2.warm_start == warm


def test_bench_slope_map_from_its_rows(benchmark, cycles):
    """The slope map from an earlier map's rows (`slope_map(..., warm_rows=)`, what a recomputed
    gait stage does with the previous run's ``slope_map_states.csv``): map calls (with DG) and
    CPU against the cold map's, the same rows (threads, the study's period-2 record given)."""
    name = FEET[0]
    foot = _foot(name)
    study = study_gait(BIPED, foot, cycle=cycles[name])
    source = lambda: (study.period_two, study.period_two_matrix)  # noqa: E731
    cold, cold_cpu = _cpu(slope_map, BIPED, foot, cycles[name], period_two=source)
    warm, cpu = benchmark.pedantic(_cpu, args=(slope_map, BIPED, foot, cycles[name]),
                                   kwargs={"period_two": source,
                                           "warm_rows": cold.warm_rows(),
                                           "warm_foot": cold.foot_sha256},
                                   rounds=1, iterations=1)
    _record(benchmark, f"slope map on {name} from its own rows (cold: {cold.map_calls} calls, "
            f"{cold_cpu:.2f} CPU s)", warm.map_calls, warm.jacobian_calls, cpu)
    assert [repr(p.row()) for p in warm.points] == [repr(p.row()) for p in cold.points]


def test_bench_gait_analysis(benchmark, cycles):
    from pipeline.params import GaitParams
    from pipeline.stages import analyse_gait

    foot = _foot(FEET[0])
    result, cpu = benchmark.pedantic(_cpu, args=(analyse_gait, foot, GaitParams(), None,
                                                 lambda *_: None), rounds=1, iterations=1)
    smap = result.slope_map
    _record(benchmark, "gait analysis (the gait stage's compute; slope map's calls shown)",
            smap.map_calls, smap.jacobian_calls, cpu)
    assert result.found


def test_bench_run_pipeline_force_gait(benchmark, tmp_path):
    command = [sys.executable, "-c", "from pipeline.cli import app; app()",
               "--data-dir", str(tmp_path)]
    subprocess.run(command, check=True, capture_output=True)  # the earlier stages, once

    def force_gait():
        t0 = time.perf_counter()
        subprocess.run([*command, "--force", "gait"], check=True, capture_output=True)
        return time.perf_counter() - t0

    wall = benchmark.pedantic(force_gait, rounds=1, iterations=1)
    benchmark.extra_info["wall_s"] = round(wall, 2)
    print(f"\nrun-pipeline --force gait: {wall:.2f} s wall")


TIMELINE = (  # (module, attribute, label): the gait stage's parts, timed where they are called
    ("pipeline.stages", "find_limit_cycle", "search"),
    ("pipeline.stages", "study_gait", "study (its own thread)"),
    ("dynamics.analysis.study_runner", "_perturbed_walks", "  walks, 100 steps x 4 starts"),
    ("dynamics.analysis.study_runner", "_friction", "  forces, 5 steps"),
    ("dynamics.analysis.study_runner", "_period_two", "  period-2 search"),
    ("pipeline.stages", "slope_map", "slope map"),
    ("dynamics.design.branch_follow", "_period_one_chain", "  period-1 chain"),
    ("dynamics.design.branch_follow", "_rows_along", "  rows (friction, period-2)"),
    ("dynamics.design.period_two_rows", "continued_orbit", "    period-2 Newton (rows' thread)"),
    ("dynamics.design.period_two_rows", "continued_row",
     "    period-2 checks (their worker; CPU: without the DG steps' threads)"),
    ("pipeline.runner", "commit_directory", "writes (save, hashes, manifest)"),
    ("pipeline.study", "write_report", "report and figures"),
)


def test_bench_force_gait_timeline(benchmark, tmp_path, monkeypatch):
    """``run-pipeline --force gait`` in this process: each part's wall span and thread CPU.

    The imports are not in it (this process has them): ``test_bench_run_pipeline_force_gait``
    times the whole command. Printed as start, end, wall, CPU of the thread that ran it.
    """
    import importlib
    import threading

    from pipeline.cli import app

    spans = []
    origin = [time.perf_counter()]

    def timed(fn, label):
        def run(*args, **kwargs):
            start, cpu = time.perf_counter(), time.thread_time()
            try:
                return fn(*args, **kwargs)
            finally:
                t0 = origin[0]
                spans.append((start - t0, time.perf_counter() - t0, time.thread_time() - cpu,
                              label, threading.current_thread().name))
        return run

    subprocess.run([sys.executable, "-c", "from pipeline.cli import app; app()",
                    "--data-dir", str(tmp_path)], check=True, capture_output=True)
    for module, name, label in TIMELINE:
        owner = importlib.import_module(module)
        monkeypatch.setattr(owner, name, timed(getattr(owner, name), label))

    def force_gait():
        origin[0] = time.perf_counter()
        with pytest.raises(SystemExit) as done:
            app(["--data-dir", str(tmp_path), "--force", "gait", "--quiet"])
        assert done.value.code in (0, None)
        return time.perf_counter() - origin[0]

    wall = benchmark.pedantic(force_gait, rounds=1, iterations=1)
    benchmark.extra_info["wall_s"] = round(wall, 2)
    print(f"\n--force gait in process: {wall:.2f} s wall")
    for start, end, cpu, label, thread in sorted(spans):
        print(f"{start:6.2f} {end:6.2f} {end - start:6.2f} s wall {cpu:6.2f} s CPU  {label}"
              f"  [{thread}]")

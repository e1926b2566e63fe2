"""The slope map's rows on a warm ``--force gait``: map calls and CPU by kind (issue 11).

Run as a script on a pipeline data directory whose stages are all cached (the gait stage's
warm start reads its ``gait/``)::

    python tests/benchmarks/bench_slope_map_rows.py DATA_DIR/NAME [--cold] [--runs 5]

Each run calls `pipeline.stages.analyse_gait` on the cached foot as the gait stage does (warm:
from the previous run's orbits and slope-map rows; ``--cold``: without) and reports its wall
time, the process CPU, ``slope_map.map_calls`` / ``jacobian_calls``, and every gait-map step's
CPU (``time.thread_time`` of the thread that ran it) summed by kind — plain or with DG — and by
slope. Under pytest (``pytest tests/benchmarks/bench_slope_map_rows.py -s``, not part of the
default run) the same on the bundled example's fitted foot of tests/dynamics/data, the slope map
warm from its own rows against cold. No assertion on time.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import threading
import time
from collections import defaultdict
from pathlib import Path
from typing import Any

import dynamics.analysis.section as section_module


class StepCosts:
    """A wrapper of the sections' ``gait_map`` that sums each step's thread CPU by kind."""

    def __init__(self) -> None:
        self.by_slope: dict[float, list[float]] = defaultdict(lambda: [0, 0, 0.0, 0.0])
        self._lock = threading.Lock()
        self._orig = section_module.gait_map

    def __enter__(self) -> StepCosts:
        def timed(walker: Any, foot: Any, state: Any, **kw: Any) -> Any:
            t0 = time.thread_time()
            out = self._orig(walker, foot, state, **kw)
            spent = time.thread_time() - t0
            dg = int(bool(kw.get("jacobian")))
            with self._lock:
                row = self.by_slope[round(math.degrees(walker.slope_rad), 4)]
                row[dg] += 1
                row[2 + dg] += spent
            return out

        section_module.gait_map = timed  # type: ignore[assignment]
        return self

    def __exit__(self, *exc: object) -> None:
        section_module.gait_map = self._orig

    def totals(self) -> list[float]:
        """[plain steps, DG steps, plain CPU s, DG CPU s] over all slopes."""
        return [sum(r[i] for r in self.by_slope.values()) for i in range(4)]


def gait_stage_run(data: Path, *, cold: bool = False) -> dict[str, Any]:
    """One `analyse_gait` on the cached foot of ``data``: wall, CPU, map calls, step costs."""
    from footdesign import FootFit
    from pipeline.params import GaitParams
    from pipeline.stages import analyse_gait
    from pipeline.warm_start import previous_gait

    foot = FootFit.load(data / "foot")
    manifest = json.loads((data / "gait" / "manifest.json").read_text(encoding="utf-8"))
    warm = None if cold else previous_gait(data / "gait", manifest["params"])
    with StepCosts() as costs:
        t0, c0 = time.perf_counter(), time.process_time()
        gait = analyse_gait(foot.profile, GaitParams(), None, lambda a, b: None,
                            warm_start=warm)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    smap = gait.slope_map
    return {"wall_s": wall, "cpu_s": cpu, "map_calls": smap.map_calls,
            "jacobian_calls": smap.jacobian_calls, "steps": costs.totals(),
            "by_slope": dict(costs.by_slope), "events": smap.events}


def test_slope_map_rows_warm_against_cold(benchmark: Any) -> None:
    """The bundled example's fitted foot: the slope map cold, then warm from its own rows."""
    import pytest

    pytest.importorskip("pytest_benchmark")
    from dynamics import CompliantBiped, find_limit_cycle
    from dynamics.design import serial_map, slope_map
    from footdesign import FootProfile

    foot = FootProfile.from_csv(Path(__file__).parents[1] / "dynamics" / "data"
                                / "foot_example_human.csv")
    walker = CompliantBiped()
    cycle = find_limit_cycle(walker, foot)
    assert cycle.found, cycle.reason
    with StepCosts() as cold_costs:
        cold = slope_map(walker, foot, cycle, map_fn=serial_map)
    rows = cold.warm_rows()

    def warm_map() -> Any:
        return slope_map(walker, foot, cycle, map_fn=serial_map, warm_rows=rows,
                         warm_foot=cold.foot_sha256)

    with StepCosts() as warm_costs:
        warm = benchmark.pedantic(warm_map, rounds=1, iterations=1)
    assert [p.row() for p in warm.points] == [p.row() for p in cold.points]
    benchmark.extra_info.update({"cold_map_calls": cold.map_calls,
                                 "warm_map_calls": warm.map_calls,
                                 "cold_steps": cold_costs.totals(),
                                 "warm_steps": warm_costs.totals()})
    print(f"\ncold: {cold.map_calls} map calls, steps {cold_costs.totals()}"
          f"\nwarm: {warm.map_calls} map calls, steps {warm_costs.totals()}")


def main() -> None:
    """Run :func:`gait_stage_run` ``--runs`` times and print each run and the medians."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("data", type=Path)
    parser.add_argument("--cold", action="store_true")
    parser.add_argument("--runs", type=int, default=1)
    parser.add_argument("--slopes", action="store_true", help="print the costs by slope")
    args = parser.parse_args()
    runs = [gait_stage_run(args.data, cold=args.cold) for _ in range(args.runs)]
    for r in runs:
        plain, dg, plain_s, dg_s = r["steps"]
        print(f"wall {r['wall_s']:.2f} s  cpu {r['cpu_s']:.2f} s  map_calls {r['map_calls']} "
              f"(DG {r['jacobian_calls']})  steps: plain {plain:.0f} {plain_s:.3f} s, "
              f"DG {dg:.0f} {dg_s:.3f} s, total {plain_s + dg_s:.3f} s")
    if args.runs > 1:
        med = {k: statistics.median(r[k] for r in runs) for k in ("wall_s", "cpu_s")}
        steps = statistics.median(r["steps"][2] + r["steps"][3] for r in runs)
        print(f"median wall {med['wall_s']:.2f} s, cpu {med['cpu_s']:.2f} s, "
              f"steps' CPU {steps:.3f} s")
    if args.slopes:
        for slope, (p, d, ps, ds) in sorted(runs[-1]["by_slope"].items()):
            print(f"{slope:9.4f}  plain {p:4.0f} {ps:6.3f} s  DG {d:3.0f} {ds:6.3f} s")
    print("events:", *runs[-1]["events"], sep="\n  ")


if __name__ == "__main__":
    main()

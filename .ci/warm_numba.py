"""Fill numba's on-disk cache of the dynamics kernels before the tests run.

`.ci/run` starts this beside ruff and mypy. Without it, each of the two pytest workers compiles
every kernel itself on its first gait (numba's cache is written by whichever finishes first):
about 80 s of each core on a slow 2-core host. Run from the repository root with the root on
``PYTHONPATH``, so that it imports the same source files as ``python -m pytest`` does (numba's
cache sits beside them and is keyed on them). One gait search on the bundled example's fitted
foot calls every kernel the gait stage compiles.
"""

from pathlib import Path

from dynamics import CompliantBiped, find_limit_cycle
from footdesign import FootProfile

FOOT_CSV = Path(__file__).parents[1] / "tests" / "dynamics" / "data" / "foot_example_human.csv"

if __name__ == "__main__":
    import dynamics

    cycle = find_limit_cycle(CompliantBiped(), FootProfile.from_csv(FOOT_CSV))
    print(f"numba cache warm ({dynamics.__file__}): gait found={cycle.found}")

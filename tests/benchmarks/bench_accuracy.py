"""Issue 3's accuracy walks, the whole grid: ``python tests/benchmarks/bench_accuracy.py``.

`tests/keypoints/test_kp_accuracy.py` asserts the targets on half of the 2 × 2 × 2 grid
(30 / 60 fps, both directions, seeds 0 / 1: each rate and direction on seed 1, the harder in
every cell, measured here); this prints every cell's numbers against the same targets
(stances 11 found and matched, mean path < 2 mm RMS, leg angle < 1°, scale within 1 %, the
roll seen as a slope within 0.005 rad). One row a cell.
"""

from __future__ import annotations

import importlib.util
import tempfile
from pathlib import Path

import numpy as np

from keypoints.synthetic.compare import compare

_SPEC = importlib.util.spec_from_file_location(
    "accuracy_cases", Path(__file__).parents[1] / "keypoints" / "test_kp_accuracy.py")
assert _SPEC is not None and _SPEC.loader is not None
CASES = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(CASES)


def main() -> None:
    """Print one row per (fps, direction, seed) of the accuracy walk."""
    for fps, direction, seed in CASES.ALL_CASES:
        with tempfile.TemporaryDirectory() as folder:
            seq, _, traj = CASES._run(Path(folder), CASES.accuracy_spec(fps, direction, seed))
        c = compare(traj, seq.truth, tolerance_s=0.1)
        slope = traj.info.ground_slope_rad + 0.03 * direction
        print(f"{fps:.0f} fps dir {direction:+d} seed {seed}: {c.n_found}/{c.n_matched}/"
              f"{c.n_true} found/matched/true, path {c.path_rms_m * 1e3:.2f} mm, angle "
              f"{np.degrees(c.angle_rms_rad):.2f}° (mean max "
              f"{np.degrees(c.mean_angle_max_rad):.2f}°), scale {c.scale_error:+.4f}, "
              f"slope error {slope:+.4f} rad")


if __name__ == "__main__":
    main()

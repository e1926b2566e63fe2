"""The pixel-aspect estimate's calibration at each aspect: `python bench_aspect.py` (benchmarks).

`tests/keypoints/test_kp_aspect.py` checks the jackknife SE against the spread of 20 draws at
4:3 only, and at 1 and 0.75 that two draws scale with the aspect; this prints the 20-draw
figures at all three (2 px noise on the test's swinging legs, seeds 0–19): the median SE over
the draws' SD (measured 1.315 at each) and the largest error in SEs (1.91). One row per aspect.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np

from keypoints.aspect import estimate_pixel_aspect

_SPEC = importlib.util.spec_from_file_location(
    "aspect_cases", Path(__file__).parents[1] / "keypoints" / "test_kp_aspect.py")
assert _SPEC is not None and _SPEC.loader is not None
CASES = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(CASES)


def main(draws: int = 20) -> None:
    """Print one row per aspect: median SE / SD of the draws, the largest |error| / SE."""
    for aspect in (1.0, 4 / 3, 0.75):
        found = [estimate_pixel_aspect(CASES._swinging_legs(aspect, noise_px=2.0, seed=s),
                                       CASES.NAMES) for s in range(draws)]
        values = np.array([f.aspect for f in found])
        ses = np.array([f.se for f in found])
        print(f"aspect {aspect:.4f}: median SE / SD {np.median(ses) / values.std(ddof=1):.3f}, "
              f"max |error| / SE {np.max(np.abs(values - aspect) / ses):.2f}")


if __name__ == "__main__":
    main()

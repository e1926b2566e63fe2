"""The keypoint noise an ankle path shows about one free smooth path (the plausibility's yardstick).

The fit RMS of a rolling foot is judged against it (`footdesign.plausibility`): what a rigid
rolling foot leaves beyond this is what no rolling foot explains, not keypoint noise.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def free_path_noise_m(gamma_rad: FloatArray, x_m: FloatArray, y_m: FloatArray,
                      degree: int = 7) -> float:
    """Noise SD per coordinate about one free smooth path through every stance (m; NaN: few).

    The samples with their stances' offsets removed, x and y each a polynomial of ``degree`` in
    the foot angle, shared by all stances but free of the rolling constraint dx/dγ = y (DESIGN
    §3): σ² = SSE / (2n − 2(degree + 1)). What the rigid foot leaves beyond this is what no
    rolling foot explains (foot-flat, feet slid or mixed), not keypoint noise.
    """
    n = gamma_rad.size
    k = min(degree, n // 2 - 1)
    if k < 1 or np.ptp(gamma_rad) <= 0.0:
        return math.nan
    u = (gamma_rad - gamma_rad.mean()) / float(np.ptp(gamma_rad))
    sse = 0.0
    for v in (x_m, y_m):
        coef = np.polynomial.polynomial.polyfit(u, v, k)
        sse += float(np.sum((v - np.polynomial.polynomial.polyval(u, coef)) ** 2))
    return math.sqrt(sse / (2 * (n - k - 1)))

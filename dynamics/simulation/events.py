"""Event functions of the phases: heel strike, toe-off and the failures (Sec. II.F, DESIGN §4).

Each phase watches three functions g that end it when they cross from > 0 to ≤ 0:

single stance  0 heel strike: swing-foot clearance y_A2 − h(−ψ) (its lowest point above the
                 ground), accepted only once the swing leg has advanced (ψ > 0) — the first,
                 mid-swing crossing is a false one (no knees);
               1 flight: stance normal force F_N1;
               2 fall: min(hip height − fall height, π/2 − |θ|, π/2 − |ψ|).
double stance  0 toe-off: trailing normal force F_N1;
               1 leading foot unloading first, F_N2 (a "wrong foot" failure);
               2 fall, as above.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from dynamics.model.constraints import support4
from dynamics.model.jit import njit
from dynamics.model.phases import SSP, Env, phase_map

FloatArray = NDArray[np.float64]

N_EVENTS = 3
HEEL_STRIKE = TOE_OFF = 0
FLIGHT = LEAD_UNLOAD = 1
FALL = 2


@njit(cache=True, error_model="numpy")
def event_values(phase: int, env: Env, y: FloatArray, lam: FloatArray, g: FloatArray) -> float:
    """Fill g (3,) for the phase; return the heel-strike side condition ψ (rad, SSP only).

    ``lam`` must be the forces at ``y`` (from :func:`dynamics.model.phases.rhs`).
    """
    _, fh, fc, ctl = env
    q, _, _, _ = phase_map(phase, env, y)
    th, l1, ps, l2 = q[2], q[3], q[4], q[5]
    hip_y = q[1] + l1 * math.cos(th)
    g[2] = min(hip_y - ctl[2], 0.5 * math.pi - abs(th), 0.5 * math.pi - abs(ps))
    if phase == SSP:
        h2, _, _, _ = support4(fh, fc, -ps)
        g[0] = hip_y - l2 * math.cos(ps) - h2
        g[1] = lam[1]
        return ps
    g[0] = lam[1]
    g[1] = lam[3]
    return ps


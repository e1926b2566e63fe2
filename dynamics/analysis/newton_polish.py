"""The fixed point itself, not the path to it: exact-DG Newton steps after convergence.

Newton (:func:`dynamics.analysis.newton.solve_fixed_point`) stops once the scaled residual is
below its tolerance (100·rtol, ~1e-7), wherever its path brought it: the fixed point is then
known only to that residual over the smallest singular value of DG − I, and two search paths
(a cold search, a warm start) end 1e-8…1e-7 apart. :func:`polish_fixed_point` takes ``steps``
full Newton steps with the exact DG of the variational equations
(:meth:`dynamics.analysis.section.Section.with_jacobian`) from Newton's point: each step
squares the error (its starting error of ~1e-7 becomes ~1e-14 of the map's curvature), so the
polished point is the fixed point of the computed map to its noise floor, whatever the path,
and the multipliers come from the DG *at* it (the last evaluation), for no extra call: the
multipliers need a DG at the fixed point anyway.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from dynamics.analysis.finite_differences import FloatArray, JacobianFunction
from dynamics.analysis.newton import FixedPointResult, scaled_norm


def polish_fixed_point(jacobian_fn: JacobianFunction, res: FixedPointResult, *,
                       scale: FloatArray, steps: int = 1,
                       start: tuple[FloatArray, FloatArray] | None = None,
                       floor: float = 0.0) -> FixedPointResult:
    """Return Newton's converged ``res`` moved by ``steps`` exact-DG Newton steps.

    Parameters
    ----------
    jacobian_fn : callable
        z (n,) -> (P(z) (n,), DP(z) (n, n)), or None where the map fails (one map call each).
    res : FixedPointResult
        A converged Newton result (returned unchanged when not converged or ``steps`` < 1).
    scale : ndarray, shape (n,)
        The coordinate scales of the scaled residual (max |P(x) − x| / scale).
    steps : int
        Newton steps x ← x − (DP − I)⁻¹ (P(x) − x), each evaluated with its DP.
    start : tuple of ndarray, optional
        (P, DP) at ``res.x`` when already known (full Newton with the exact DP): saves a call.
    floor : float
        No step from a point whose scaled residual is at most this (a point already polished:
        a step from it would only move it by the map's noise, and a rerun warm-started from a
        polished point would not return it bit for bit).

    Returns
    -------
    FixedPointResult
        At the last evaluated point: ``residual`` there, ``jacobian`` its exact DP
        (``jacobian_exact``), ``image`` P there, ``map_calls`` and ``history`` extended by
        the polish. A step whose map fails, or whose residual exceeds both Newton's and ten
        times the start's (a near-singular DP − I: the least-squares step), ends the polish at
        the point before it; when even the first evaluation fails, ``res`` comes back unchanged
        (its calls counted).
    """
    if not res.converged or steps < 1:
        return res
    here = start if start is not None else jacobian_fn(res.x)
    calls = 0 if start is not None else 1
    if here is None:
        return dataclasses.replace(res, map_calls=res.map_calls + calls)
    x, history = res.x, list(res.history)
    bound = max(res.residual, 10.0 * scaled_norm(here[0] - x, scale))
    for _ in range(steps):
        g, dg = here
        if scaled_norm(g - x, scale) <= floor:
            break
        x_new = x - np.linalg.lstsq(dg - np.eye(x.size), g - x, rcond=None)[0]
        nxt = jacobian_fn(x_new)
        calls += 1
        if nxt is None or not scaled_norm(nxt[0] - x_new, scale) <= bound:
            break
        x, here = x_new, nxt
        history.append(scaled_norm(here[0] - x, scale))
    return dataclasses.replace(res, x=x, residual=scaled_norm(here[0] - x, scale),
                               map_calls=res.map_calls + calls, jacobian=here[1].copy(),
                               jacobian_exact=True, history=tuple(history),
                               image=here[0].copy())

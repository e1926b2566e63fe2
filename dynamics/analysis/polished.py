"""Newton's fixed point, polished: the search's and the warm start's Newton (issue 11).

:func:`polish` runs Newton on a section's map and, at full accuracy, the exact-DG polish of
:mod:`dynamics.analysis.newton_polish` after it, each of whose evaluations is one recorded step
with DG (:func:`recorded_jacobian`): the last one is the polished point's plausibility check and
multipliers (:func:`recorded_at`). :func:`polished_start` recognises a start that is already
polished (a previous run's fixed point) by the polish's own test, on the polish's own step.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from dynamics.analysis.finite_differences import FloatArray
from dynamics.analysis.newton import FixedPointResult, scaled_norm, solve_fixed_point
from dynamics.analysis.newton_polish import polish_fixed_point
from dynamics.analysis.search_settings import SearchSettings
from dynamics.analysis.section import Section
from dynamics.simulation.step import StepResult

POLISHED = 0.1
"""A point whose DG step's scaled residual is within this many rtol is polished (measured after
one polish step on seven fitted feet: 4e-13 … 9e-11 at rtol 1e-9); the polish steps no further.
"""

def polish(section: Section, z: FloatArray, settings: SearchSettings, *,
           tol: float | None = None, jacobian: FloatArray | None = None,
           max_failed: int | None = None, max_distance: float | None = None,
           far: bool = False) -> FixedPointResult:
    """Newton on the section's map from ``z`` (optionally a looser ``tol``, a starting DG).

    The section's failure counts are cleared first, so that afterwards they tell how Newton's
    trial points failed. ``max_failed``: give up after that many failed trial steps;
    ``max_distance``: once an iterate is that far from ``z`` (scaled); ``far``: ``z`` is a
    seed's walk, far from the gait (:attr:`SearchSettings.start_trust_growth`,
    :attr:`SearchSettings.start_stale_trials`). At full accuracy (no ``tol``) a converged
    Newton is polished by ``settings.polish_steps`` exact-DG Newton steps
    (:mod:`dynamics.analysis.newton_polish`; :attr:`SearchSettings.polishes`).
    """
    opts = dataclasses.replace(settings.newton(), max_failed_calls=max_failed,
                               max_distance=max_distance)
    if far:
        opts = dataclasses.replace(opts, trust_growth=settings.start_trust_growth,
                                   stale_trials=settings.start_stale_trials)
    if tol is not None:
        opts = dataclasses.replace(opts, tol=tol)
    section.failures.clear()
    exact = section.with_jacobian if settings.exact else None
    full = settings.every_step_dg
    res = solve_fixed_point(section, z, scale=section.scale, settings=opts, jacobian=jacobian,
                            jacobian_fn=exact if full else None,
                            refresh_fn=None if full else exact)
    if tol is not None or not settings.polishes:
        return res
    known = None
    if res.jacobian_exact and res.image is not None and res.jacobian is not None:
        known = (res.image, res.jacobian)
    return polish_fixed_point(lambda x: recorded_jacobian(section, x), res,
                              scale=section.scale, steps=settings.polish_steps, start=known,
                              floor=POLISHED * settings.rtol)


def polished_start(section: Section, z: FloatArray, settings: SearchSettings
                   ) -> tuple[FixedPointResult | None, FloatArray | None]:
    """Return a start already polished (a previous run's fixed point) as converged Newton.

    The polish's own test, on the polish's own step: the recorded DG step at ``z`` (one map
    call, the one :func:`polish` would begin with). Within ``POLISHED`` rtol, ``z`` is returned
    as converged in 0 iterations, its DG and record kept for the multipliers and the check (a
    rerun gives the previous run's gait bit for bit). Otherwise (None, DG at ``z`` or None):
    Newton's plain map differs from the DG step's by the integrator's tolerance, so it is
    Newton that decides then, starting from that DG.
    """
    if not settings.polishes:
        return None, None
    here = recorded_jacobian(section, z)
    if here is None:
        return None, None
    residual = scaled_norm(here[0] - z, section.scale)
    if residual > POLISHED * settings.rtol:
        return None, here[1]
    return FixedPointResult(np.asarray(z, dtype=float).copy(), True, residual, 0, 1,
                            "converged", jacobian=here[1].copy(), history=(residual,),
                            jacobian_exact=True, image=here[0].copy()), None


def recorded_jacobian(section: Section, z: FloatArray) -> tuple[FloatArray, FloatArray] | None:
    """G and DG at ``z`` from one recorded step (kept: the polished point's plausibility check)."""
    step = section.step(section.lift(z), record=True, jacobian=True)
    section.memo["recorded dg"] = (np.asarray(z, dtype=float).tobytes(), step)
    return section.free_jacobian(step)


def recorded_at(section: Section, z: FloatArray) -> StepResult | None:
    """Return the recorded DG step of :func:`recorded_jacobian` if it started at ``z``."""
    last = section.memo.get("recorded dg")
    return last[1] if last is not None and last[0] == np.asarray(z, float).tobytes() else None

"""The checks of a period-2 orbit found by Newton on G∘G: plausible steps and multipliers.

:func:`checked_period_two` takes Newton's orbit z₁ → z₂ → z₁
(:mod:`dynamics.design.period_two_branch`) and returns it as a `PeriodTwo` when both steps are
plausible gaits, with its Floquet multipliers from the two steps' own DGs
(:func:`exact_multipliers`) or the cold search's Richardson DGs.
"""

from __future__ import annotations

import numpy as np

from dynamics.analysis.candidates import plausibility, step_verdict
from dynamics.analysis.floquet import FloquetMultipliers, floquet_multipliers
from dynamics.analysis.newton import FloatArray
from dynamics.analysis.period_two import PeriodTwo, period_two_multipliers
from dynamics.analysis.search_settings import SearchSettings
from dynamics.analysis.section import Section
from dynamics.analysis.tangent import (
    DeferredJacobian,
    deferred_orbit_jacobian,
    orbit_bases,
    orbit_jacobian,
    orbit_multipliers,
    tangent_rtol,
)
from dynamics.simulation.step import StepResult


def checked_period_two(section: Section, search: SearchSettings, z1: FloatArray, z2: FloatArray,
                       *, defer: bool = False) -> PeriodTwo | None:
    """Return the orbit z₁ → z₂ → z₁ with its multipliers if both steps are plausible gaits.

    With exact multipliers (the default) each step is taken once, recorded and with its DG,
    the two side by side (`Section.steps_in_threads`: the row's critical path, the slope map's
    down direction waits on these rows): the plausibility check, the friction ratio
    (`PeriodTwo.steps`) and D(G∘G) = DG(z₂) DG(z₁) come from those two steps (the DG the same
    bits as `Section.with_jacobian`'s; the recorded lengths and periods within 1e-11 of a
    plain step's: two steps a row saved).
    Otherwise the multipliers are the cold search's Richardson DGs
    (`period_two_multipliers`). Cheaper differences were tried and rejected: on the
    example's orbits a forward difference of G∘G at √rtol and a central one at the Floquet
    step agree with Richardson to 0.2 % where |λ| is large, but give 1.313 and 0.954 against
    1.275 at −1° — where a row's stability is decided — the map there is not smooth at the
    scale of those steps.

    ``defer`` (tangent directions): the multipliers from the two steps' tangent DGs alone
    (:func:`dynamics.analysis.tangent.orbit_multipliers`) and D(G∘G) — its n_structural
    difference steps — left to ``PeriodTwo.completion`` (only the next row's prediction reads
    it).
    """
    if not search.exact_floquet:
        checks = [plausibility(section, z, search) for z in (z1, z2)]
        if any(verdict for verdict, _ in checks):
            return None
        multipliers = period_two_multipliers(section, z1, z2, search.floquet_step())
        steps = [step for _, step in checks]
    else:
        tangent = search.tangent_floquet
        bases = orbit_bases(section, [z1, z2]) if tangent else None
        steps = section.steps_in_threads(
            [section.lift(z) for z in (z1, z2)], record=True, jacobian=True,
            directions=None if bases is None else [b[0] for b in bases],
            sensitivity_rtol=tangent_rtol(section, search.forward_step) if tangent else None,
            forward_step=search.forward_step if tangent else None)
        if any(step_verdict(section, step, search) for step in steps):
            return None
        multipliers, completion = _orbit_multipliers(section, z1, steps, bases,
                                                     (search.newton().fd_step, defer))
    if multipliers is None:
        return None
    return PeriodTwo(True, "", np.stack([section.lift(z1), section.lift(z2)]),
                     multipliers,
                     (steps[0].step_length_m, steps[1].step_length_m),
                     (steps[0].step_period_s, steps[1].step_period_s), attempts=1,
                     steps=tuple(steps), completion=completion)


def _orbit_multipliers(section: Section, z1: FloatArray, steps: list[StepResult],
                       bases: list[tuple[FloatArray, FloatArray]] | None,
                       step_defer: tuple[float, bool]
                       ) -> tuple[FloquetMultipliers | None, DeferredJacobian | None]:
    """Return the orbit's multipliers, and D(G∘G) deferred when asked for (tangent bases).

    ``step_defer``: the normals' difference step and whether to defer D(G∘G).
    """
    fd_step, defer = step_defer
    if not defer or bases is None:
        return exact_multipliers(section, z1, steps, bases, fd_step), None
    pair = [section.free_jacobian(s) for s in steps]
    if pair[0] is None or pair[1] is None:
        return None, None
    known = [pair[0], pair[1]]
    return (orbit_multipliers(section, known, bases),
            deferred_orbit_jacobian(section, z1, known, bases, fd_step))


def exact_multipliers(section: Section, z1: FloatArray, steps: list[StepResult],
                       bases: list[tuple[FloatArray, FloatArray]] | None, fd_step: float
                       ) -> FloquetMultipliers | None:
    """Eigenvalues of DG(z₂) DG(z₁) from the two steps' own DGs (None when one is not finite).

    ``bases``: the steps propagated these tangent directions only; D(G∘G) from them and
    forward differences at ``fd_step`` off the manifold at z₁
    (:func:`dynamics.analysis.tangent.orbit_jacobian`).
    """
    pair = [section.free_jacobian(s) for s in steps]
    if pair[0] is None or pair[1] is None:
        return None
    matrix = (pair[1][1] @ pair[0][1] if bases is None
              else orbit_jacobian(section, z1, pair, bases, fd_step))
    return None if matrix is None else floquet_multipliers(
        matrix, n_structural=section.n_structural)

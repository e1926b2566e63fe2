"""pose2foot ``dynamics``: the passive biped on an arbitrary convex foot (paper Sec. II, IV).

Mechanics (models, equations of motion, constraints, phases, impact, gait map)
------------------------------------------------------------------------------
CompliantBiped, RigidWalker
    Walker parameters (Table I defaults; rigid legs for the classic validation walkers).
GaitState, STATE_NAMES
    The 12-vector state of DESIGN §7 and its named form.
consistent_state
    A start-of-single-stance state satisfying the rolling constraints.
gait_map, StepResult, Event, EnergyAudit, History, free_indices
    One step of the gait map G (Eq. 23) with events, energy audit and histories.
simulate, Simulation
    Many steps, stopping at the first failure.
equations_of_motion, mechanical_energy, constraint_jacobian, constraint_bias,
    constraint_residual, relabel
    The closed-form pieces (Eqs. 2, 4, 13–14, 19) for inspection and tests.
DynamicsError
    Raised for a caller's mistake (never for a failing gait).

Analysis (fixed points, continuation, stability, forces, the gait study)
------------------------------------------------------------------------
find_limit_cycle, LimitCycle, SearchSettings, continue_limit_cycle
    The period-1 gait, its Floquet multipliers and how it was found (with or without a guess);
    following it while a parameter (slope, stiffness, foot shape) changes.
study_gait, GaitStudy
    Limit cycle, convergence from perturbed starts, forces and slip; the ``gait/`` artifact.
find_period_two, PeriodTwo, PeriodTwoSettings
    A period-2 gait next to a flip-unstable period-1 gait (Newton on G∘G).
solve_fixed_point, NewtonSettings, FixedPointResult, continue_branch, StepControl,
ContinuationResult, floquet_multipliers, FloquetMultipliers, friction_report, FrictionReport,
morph_foot, Section
    The reusable pieces: globalised Newton, secant continuation, multipliers, friction ratio,
    foot morphing, the gait map on its section's free coordinates.
"""

from typing import TYPE_CHECKING

from footdesign.lazy import lazy_exports

if TYPE_CHECKING:
    from dynamics.analysis.continuation import ContinuationResult, StepControl, continue_branch
    from dynamics.analysis.floquet import FloquetMultipliers, floquet_multipliers
    from dynamics.analysis.friction import FrictionReport, friction_report
    from dynamics.analysis.limit_cycle import LimitCycle, continue_limit_cycle, find_limit_cycle
    from dynamics.analysis.morph import morph_foot
    from dynamics.analysis.newton import FixedPointResult, solve_fixed_point
    from dynamics.analysis.newton_settings import NewtonSettings
    from dynamics.analysis.period_two import PeriodTwo, PeriodTwoSettings, find_period_two
    from dynamics.analysis.search import SearchSettings
    from dynamics.analysis.section import Section
    from dynamics.analysis.study_artifact import GaitStudy
    from dynamics.analysis.study_runner import study_gait
    from dynamics.errors import DynamicsError
    from dynamics.model.consistent import consistent_state
    from dynamics.model.constraints import (
        constraint_bias,
        constraint_jacobian,
        constraint_residual,
    )
    from dynamics.model.equations import equations_of_motion, mechanical_energy
    from dynamics.model.models import CompliantBiped, RigidWalker, Walker
    from dynamics.model.state import STATE_NAMES, GaitState
    from dynamics.simulation.impact import relabel
    from dynamics.simulation.results import REASONS, EnergyAudit, Event, History, StepResult
    from dynamics.simulation.simulate import Simulation, simulate
    from dynamics.simulation.step import free_indices, gait_map

_EXPORTS = {
    "dynamics.analysis.continuation": ("ContinuationResult", "StepControl", "continue_branch"),
    "dynamics.analysis.floquet": ("FloquetMultipliers", "floquet_multipliers"),
    "dynamics.analysis.friction": ("FrictionReport", "friction_report"),
    "dynamics.analysis.limit_cycle": ("LimitCycle", "continue_limit_cycle", "find_limit_cycle"),
    "dynamics.analysis.morph": ("morph_foot",),
    "dynamics.analysis.newton": ("FixedPointResult", "solve_fixed_point"),
    "dynamics.analysis.newton_settings": ("NewtonSettings",),
    "dynamics.analysis.period_two": ("PeriodTwo", "PeriodTwoSettings", "find_period_two"),
    "dynamics.analysis.search": ("SearchSettings",),
    "dynamics.analysis.section": ("Section",),
    "dynamics.analysis.study_artifact": ("GaitStudy",),
    "dynamics.analysis.study_runner": ("study_gait",),
    "dynamics.errors": ("DynamicsError",),
    "dynamics.model.consistent": ("consistent_state",),
    "dynamics.model.constraints": (
        "constraint_bias", "constraint_jacobian", "constraint_residual"
    ),
    "dynamics.model.equations": ("equations_of_motion", "mechanical_energy"),
    "dynamics.model.models": ("CompliantBiped", "RigidWalker", "Walker"),
    "dynamics.model.state": ("STATE_NAMES", "GaitState"),
    "dynamics.simulation.impact": ("relabel",),
    "dynamics.simulation.results": ("REASONS", "EnergyAudit", "Event", "History", "StepResult"),
    "dynamics.simulation.simulate": ("Simulation", "simulate"),
    "dynamics.simulation.step": ("free_indices", "gait_map"),
}
"""Where each public name lives: imported on first use (PEP 562), not with the package."""

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = [
    "REASONS",
    "STATE_NAMES",
    "CompliantBiped",
    "ContinuationResult",
    "DynamicsError",
    "EnergyAudit",
    "Event",
    "FixedPointResult",
    "FloquetMultipliers",
    "FrictionReport",
    "GaitState",
    "GaitStudy",
    "History",
    "LimitCycle",
    "NewtonSettings",
    "PeriodTwo",
    "PeriodTwoSettings",
    "RigidWalker",
    "SearchSettings",
    "Section",
    "Simulation",
    "StepControl",
    "StepResult",
    "Walker",
    "consistent_state",
    "continue_limit_cycle",
    "constraint_bias",
    "constraint_jacobian",
    "constraint_residual",
    "continue_branch",
    "equations_of_motion",
    "find_limit_cycle",
    "find_period_two",
    "floquet_multipliers",
    "free_indices",
    "friction_report",
    "gait_map",
    "mechanical_energy",
    "morph_foot",
    "relabel",
    "simulate",
    "solve_fixed_point",
    "study_gait",
]

"""The Poincaré section of the gait map and its free coordinates (DESIGN §4, §7).

The gait map G (Eq. 23) takes the 12-vector at the start of single stance — just after toe-off
and the leg relabelling — to the next one. Not all 12 numbers are free:

* x_A1 is a pure translation along the slope (a symmetry): it is fixed at 0;
* the stance foot rolls (Eq. 14, DESIGN §3): y_A1 = h(θ), ẋ_A1 = h(θ) θ̇, ẏ_A1 = h′(θ) θ̇;
* rigid legs (``RigidWalker``) have L1 = L2 = L and zero length rates.

The free coordinates are therefore (θ, L1, ψ, L2, θ̇, L̇1, ψ̇, L̇2) for the compliant biped and
(θ, ψ, θ̇, ψ̇) for rigid legs; :meth:`Section.lift` rebuilds the full state from them. Every
*image* of G satisfies further conditions, so DG on the free coordinates has structural zero
eigenvalues:

* compliant legs: the trailing foot is still on the ground at toe-off (1 position and
  2 rolling velocity conditions) and its normal force is zero (1): rank ≤ 4, four zeros;
* rigid legs: both feet are on the ground at heel strike (1 position condition): one zero.
"""

from __future__ import annotations

import math
from collections import Counter
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from dynamics.analysis.newton import FloatArray
from dynamics.model.consistent import consistent_state
from dynamics.model.models import Walker, is_rigid
from dynamics.model.state import L1, L2, PSI, THETA
from dynamics.simulation.step import StepResult, free_indices, gait_map
from footdesign import FootProfile


@dataclass(frozen=True)
class Section:
    """The gait map of one walker on one foot, restricted to the free coordinates.

    Attributes
    ----------
    walker : CompliantBiped or RigidWalker
        The body.
    foot : FootProfile
        Both feet's profile.
    rtol : float
        Integrator tolerance passed to :func:`dynamics.gait_map`.
    failures : Counter
        How often the map failed, by reason (filled as the map is evaluated).
    tally : Counter
        ``tally["map calls"]`` counts every gait-map step taken through this section; pass one
        Counter to several sections to count a whole search.
    memo : dict
        The last step of :meth:`__call__` and where it started (:meth:`last_step`).
    """

    walker: Walker
    foot: FootProfile
    rtol: float = 1e-9
    failures: Counter[str] = field(default_factory=Counter, compare=False)
    tally: Counter[str] = field(default_factory=Counter, compare=False)
    memo: dict[str, tuple[bytes, StepResult]] = field(default_factory=dict, compare=False,
                                                      repr=False)

    @property
    def free(self) -> tuple[int, ...]:
        """Indices of the free coordinates in the 12-vector."""
        return tuple(int(i) for i in free_indices(self.walker))

    @property
    def n_structural(self) -> int:
        """Structural zero eigenvalues of DG on the free coordinates (module docstring)."""
        return 1 if is_rigid(self.walker) else 4

    @property
    def scale(self) -> FloatArray:
        """Typical size of each free coordinate: 0.1 rad, 1 % of L, 0.5/T rad/s, 0.03 √(gL) m/s.

        T = √(L/g) is the pendulum time unit; Newton's residuals, trust radius and FD steps
        are measured relative to these.
        """
        g, length = self.walker.gravity_m_s2, self.walker.leg_length_m
        t_unit = math.sqrt(length / g)
        per_index = {THETA: 0.1, PSI: 0.1, L1: 0.01 * length, L2: 0.01 * length}
        per_index |= {6 + i: v for i, v in ((THETA, 0.5 / t_unit), (PSI, 0.5 / t_unit))}
        per_index |= {6 + L1: 0.03 * math.sqrt(g * length), 6 + L2: 0.03 * math.sqrt(g * length)}
        return np.array([per_index[i] for i in self.free])

    def lift(self, z: FloatArray) -> FloatArray:
        """Full 12-vector from the free coordinates (x_A1 = 0, stance foot rolling)."""
        v = dict(zip(self.free, (float(a) for a in z), strict=True))
        lengths = {} if is_rigid(self.walker) else {
            "L1_m": v[L1], "L2_m": v[L2], "L1_dot_m_s": v[6 + L1], "L2_dot_m_s": v[6 + L2]}
        return consistent_state(self.walker, self.foot, theta_rad=v[THETA], psi_rad=v[PSI],
                                theta_dot_rad_s=v[6 + THETA], psi_dot_rad_s=v[6 + PSI],
                                **lengths)

    def restrict(self, state: FloatArray) -> FloatArray:
        """Free coordinates of a 12-vector."""
        return np.asarray(state, dtype=float)[list(self.free)]

    def step(self, state: FloatArray, *, record: bool = False, stance_foot: int = 0,
             jacobian: bool = False) -> StepResult:
        """One gait-map step from a full state (``stance_foot``: physical foot of leg 1).

        ``jacobian`` also computes ∂next/∂state[free] (``StepResult.jacobian``); such steps
        are counted in ``tally["jacobian calls"]`` besides ``tally["map calls"]``.
        """
        self.tally["map calls"] += 1
        self.tally["jacobian calls"] += int(jacobian)
        return gait_map(self.walker, self.foot, state, rtol=self.rtol, record=record,
                        stance_foot=stance_foot, jacobian=jacobian)

    def steps_in_threads(self, states: list[FloatArray], *, record: bool = False,
                         jacobian: bool = False,
                         directions: list[FloatArray] | FloatArray | None = None,
                         sensitivity_rtol: float | None = None,
                         forward_step: float | None = None) -> list[StepResult]:
        """:meth:`step` from each of ``states`` (stance foot 0), one thread each.

        The integrator releases the GIL, so independent steps (the two DG steps of a period-2
        orbit) run side by side; they are counted in ``tally`` here, in the caller's thread,
        so the counts do not depend on the threads' timing. ``directions``,
        ``sensitivity_rtol`` and ``forward_step``: those of ``gait_map`` with ``jacobian``
        (directions (n, k) or a list of one per state).
        """
        self.tally["map calls"] += len(states)
        self.tally["jacobian calls"] += len(states) * int(jacobian)
        dirs = directions if isinstance(directions, list) else [directions] * len(states)

        def one(job: tuple[FloatArray, FloatArray | None]) -> StepResult:
            return gait_map(self.walker, self.foot, job[0], rtol=self.rtol, record=record,
                            jacobian=jacobian, directions=job[1],
                            sensitivity_rtol=sensitivity_rtol, forward_step=forward_step)

        jobs = list(zip(states, dirs, strict=True))
        if len(jobs) < 2:
            return [one(j) for j in jobs]
        with ThreadPoolExecutor(max_workers=len(jobs)) as pool:
            return list(pool.map(one, jobs))

    def with_jacobian(self, z: FloatArray, directions: FloatArray | None = None,
                      sensitivity_rtol: float | None = None, forward_step: float | None = None
                      ) -> tuple[FloatArray, FloatArray] | None:
        """G(z) and DG(z) (n, n) on the free coordinates from one step; None when it fails.

        ``directions`` V (n, k): DG(z) V (n, k) instead, k directions propagated, their error
        controlled at ``sensitivity_rtol`` (default the section's rtol;
        ``gait_map(..., directions=V)``; :mod:`dynamics.analysis.tangent`); ``forward_step``:
        forward differences of the right-hand side (``gait_map``), default central.

        DG comes from the variational equations and event corrections of the step
        (:mod:`dynamics.simulation.monodromy`): x[free] = z in :meth:`lift`, so DG is the
        free rows of ``StepResult.jacobian``. The step runs at the section's rtol: its step
        control bounds the sensitivities' error as well as the state's (on the bundled
        example's fitted foot DG is then within 1e-7 of Richardson differences at rtol 1e-9;
        a control on the state alone left 5e-3).
        """
        return self.with_jacobians([z], directions, sensitivity_rtol, forward_step)[0]

    def with_jacobians(self, zs: list[FloatArray],
                       directions: list[FloatArray] | FloatArray | None = None,
                       sensitivity_rtol: float | None = None, forward_step: float | None = None
                       ) -> list[tuple[FloatArray, FloatArray] | None]:
        """:meth:`with_jacobian` at each of ``zs``, the steps side by side (`steps_in_threads`).

        ``directions``: one (n, k) V for all, or a list of one per point.
        """
        steps = self.steps_in_threads([self.lift(z) for z in zs], jacobian=True,
                                      directions=directions, sensitivity_rtol=sensitivity_rtol,
                                      forward_step=forward_step)
        return [self.free_jacobian(res) for res in steps]

    def free_jacobian(self, res: StepResult) -> tuple[FloatArray, FloatArray] | None:
        """G and DG on the free coordinates of a step with DG; None (counted) when it failed."""
        if not res.ok or res.jacobian is None:
            self.failures[res.reason or "unknown"] += 1
            return None
        jac = res.jacobian[list(self.free)]
        if not np.all(np.isfinite(jac)):
            self.failures["grazing event"] += 1
            return None
        return self.restrict(res.next_state), np.asarray(jac, dtype=float)

    def images(self, zs: list[FloatArray]) -> list[FloatArray | None]:
        """G at each of ``zs`` (free coordinates), the plain steps side by side; None: failed."""
        steps = self.steps_in_threads([self.lift(z) for z in zs])
        for res in steps:
            if not res.ok:
                self.failures[res.reason or "unknown"] += 1
        return [self.restrict(res.next_state) if res.ok else None for res in steps]

    def __call__(self, z: FloatArray) -> FloatArray | None:
        """G on the free coordinates; ``None`` (and a count in ``failures``) when the step fails."""
        res = self.step(self.lift(z))
        self.memo["last"] = (np.asarray(z, dtype=float).tobytes(), res)
        if not res.ok:
            self.failures[res.reason or "unknown"] += 1
            return None
        return self.restrict(res.next_state)

    def last_step(self, z: FloatArray) -> StepResult | None:
        """Return the last :meth:`__call__`'s StepResult if it started at ``z`` exactly, else None.

        A Newton iteration that has converged evaluated G last at its fixed point: that step's
        numbers (period, length, heel strike) are those of a recorded step from it bit for bit
        (recording samples the same steps), without taking it again.
        """
        last = self.memo.get("last")
        if last is None or last[0] != np.asarray(z, dtype=float).tobytes():
            return None
        return last[1]

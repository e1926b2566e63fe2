"""`GaitStudy`: the frozen artifact of the gait stage (DESIGN §7 ``gait/``).

Files written by :meth:`GaitStudy.save` into one directory:

``gait.json``
    found, stable, fixed_point (named state at the start of single stance, x_A1 = 0),
    floquet_multipliers ([re, im] pairs, nontrivial only), max_abs_multiplier, step_length_m,
    step_period_s, speed_m_s, max_friction_ratio, friction_coefficient, slips (false when no
    gait was found: read ``found`` first), converged_from ({"converged": k, "starts": n}),
    reason (when not found), and extras: slip_onset_normal_n, slip_onset_t_s (null when no gait),
    structural_multipliers, heel_strike, friction_normal_threshold_n, max_impulse_ratio, search
    (how the gait was found), period_two (when the period-1 gait is flip-unstable: the period-2
    search's record, :meth:`dynamics.analysis.period_two.PeriodTwo.record`). Non-finite numbers are
    written as ``null``.
``forces.csv``
    t_s, foot, normal_N, tangential_N, ratio over five steps from the fixed point (Fig. 7);
    ``foot`` is the physical foot (0: the stance foot of the first step), ratio NaN when the
    foot is unloaded.
``steps.csv``
    start, step and the 12 named state columns: the state at the start of each step from each
    perturbed start (Fig. 6).
``portrait.csv``
    start, step, t_s, leg_angle_rad, leg_rate_rad_s: physical leg 0's angle from the slope
    normal (θ when it is the stance leg, −ψ when it swings: its foot angle, DESIGN §2) and
    rate, decimated within each step (the phase portraits of Fig. 6).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from dynamics.analysis.newton import FloatArray
from dynamics.model.state import STATE_NAMES
from footdesign.csv_table import float_matrix, read_table, write_table

FORCE_COLUMNS = ("t_s", "foot", "normal_N", "tangential_N", "ratio")
STEP_COLUMNS = ("start", "step", *STATE_NAMES)
PORTRAIT_COLUMNS = ("start", "step", "t_s", "leg_angle_rad", "leg_rate_rad_s")


@dataclass(frozen=True)
class GaitStudy:
    """Limit cycle, convergence from perturbed starts, forces and slip of one walker on one foot.

    Attributes
    ----------
    found, stable : bool
        Whether a period-1 gait was found, and whether all its nontrivial multipliers lie
        strictly inside the unit circle.
    reason : str
        Why no gait was found ("" when found).
    fixed_point : ndarray, shape (12,)
        State at the start of single stance (DESIGN §7 order); NaN when not found.
    multipliers, structural_multipliers : ndarray of complex
        Nontrivial Floquet multipliers (decreasing modulus) and the structural zeros.
    step_length_m, step_period_s, speed_m_s : float
        Gait numbers (NaN when not found).
    heel_strike : dict of str to float
        Leg angles and rates just after the impact (``stance_angle_rad`` ...).
    max_friction_ratio, friction_coefficient, friction_normal_threshold_n : float
        Largest |F_T/F_N| over five steps where F_N ≥ the threshold (the loaded stance), μ,
        and that threshold [N].
    slips : bool
        ``max_friction_ratio >= friction_coefficient`` over the loaded stance (False when no
        gait was found).
    slip_onset_normal_n, slip_onset_t_s : float
        The largest normal force [N] at which |F_T| ≥ μ F_N over the force steps, and when
        (0 and NaN when never): small against the peak load for a slip only as the foot
        unloads at toe-off (`dynamics.analysis.friction`).
    converged : int
        Perturbed starts that converged back to the fixed point.
    starts : int
        Perturbed starts simulated.
    steps : ndarray, shape (n, 14)
        ``start, step`` and the state at the start of each step.
    portrait : ndarray, shape (m, 5)
        ``start, step, t_s, leg_angle_rad, leg_rate_rad_s``.
    forces : ndarray, shape (k, 5)
        ``t_s, foot, normal_N, tangential_N, ratio``.
    search : dict
        How the gait was found (strategy, iterations, map calls, seconds ...), JSON-ready.
    max_impulse_ratio : float
        Largest |Λ_T/Λ_N| of the heel-strike impulse on the leading foot over the force steps
        (the impact's own slip demand, outside the force record; NaN when unknown).
    period_two : dict
        The period-2 search's JSON-ready record when the period-1 gait is flip-unstable
        (found, stable, multipliers, both steps' lengths and periods, or the reason); empty when
        it was not searched.
    period_two_matrix : ndarray, shape (n, n), or None
        D(G∘G) at the period-2 orbit's first state on the free coordinates, when the search
        found one (in memory only, not a file: the slope map's period-2 continuation starts its
        first Newton from it instead of forward differences).
    """

    found: bool
    stable: bool
    reason: str
    fixed_point: FloatArray
    multipliers: np.ndarray
    structural_multipliers: np.ndarray
    step_length_m: float
    step_period_s: float
    speed_m_s: float
    heel_strike: dict[str, float]
    max_friction_ratio: float
    friction_coefficient: float
    friction_normal_threshold_n: float
    slips: bool
    converged: int
    starts: int
    steps: FloatArray = field(default_factory=lambda: np.empty((0, len(STEP_COLUMNS))))
    portrait: FloatArray = field(default_factory=lambda: np.empty((0, len(PORTRAIT_COLUMNS))))
    forces: FloatArray = field(default_factory=lambda: np.empty((0, len(FORCE_COLUMNS))))
    search: dict[str, Any] = field(default_factory=dict)
    max_impulse_ratio: float = math.nan
    period_two: dict[str, Any] = field(default_factory=dict)
    slip_onset_normal_n: float = 0.0
    slip_onset_t_s: float = math.nan
    period_two_matrix: FloatArray | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        _check_shape("fixed_point", self.fixed_point, (len(STATE_NAMES),))
        _check_shape("steps", self.steps, (None, len(STEP_COLUMNS)))
        _check_shape("portrait", self.portrait, (None, len(PORTRAIT_COLUMNS)))
        _check_shape("forces", self.forces, (None, len(FORCE_COLUMNS)))
        if self.found == bool(self.reason):
            raise ValueError("GaitStudy: give a reason exactly when no gait was found")
        if self.stable and not self.found:
            raise ValueError("GaitStudy: a gait that was not found cannot be stable")
        if not 0 <= self.converged <= self.starts:
            raise ValueError("GaitStudy: converged must be between 0 and starts")
        if self.friction_coefficient <= 0:
            raise ValueError("GaitStudy: friction_coefficient must be positive")

    @property
    def max_abs_multiplier(self) -> float:
        """Largest modulus of the nontrivial multipliers (NaN when none)."""
        return float(np.max(np.abs(self.multipliers))) if self.multipliers.size else math.nan

    @property
    def named_fixed_point(self) -> dict[str, float]:
        """The fixed point keyed by DESIGN §7's state names."""
        return dict(zip(STATE_NAMES, (float(v) for v in self.fixed_point), strict=True))

    def summary(self) -> dict[str, Any]:
        """Return the content of ``gait.json`` (JSON-ready, non-finite numbers as None)."""
        out: dict[str, Any] = {
            "found": self.found, "stable": self.stable,
            "fixed_point": self.named_fixed_point,
            "floquet_multipliers": _pairs(self.multipliers),
            "max_abs_multiplier": self.max_abs_multiplier,
            "step_length_m": self.step_length_m, "step_period_s": self.step_period_s,
            "speed_m_s": self.speed_m_s, "max_friction_ratio": self.max_friction_ratio,
            "friction_coefficient": self.friction_coefficient,
            "slips": self.slips,
            "slip_onset_normal_n": self.slip_onset_normal_n if self.found else None,
            "slip_onset_t_s": self.slip_onset_t_s,
            "converged_from": {"converged": self.converged, "starts": self.starts},
            "structural_multipliers": _pairs(self.structural_multipliers),
            "heel_strike": self.heel_strike,
            "friction_normal_threshold_n": self.friction_normal_threshold_n,
            "max_impulse_ratio": self.max_impulse_ratio,
            "search": self.search,
            "period_two": self.period_two,
        }
        if not self.found:
            out["reason"] = self.reason
        return json_ready(out)

    def save(self, directory: Path) -> None:
        """Write gait.json, forces.csv, steps.csv and portrait.csv into ``directory``."""
        directory = Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        text = json.dumps(self.summary(), indent=2, allow_nan=False)
        (directory / "gait.json").write_text(text + "\n", encoding="utf-8")
        _write_csv(directory / "forces.csv", self.forces, FORCE_COLUMNS, ("foot",))
        _write_csv(directory / "steps.csv", self.steps, STEP_COLUMNS, ("start", "step"))
        _write_csv(directory / "portrait.csv", self.portrait, PORTRAIT_COLUMNS, ("start", "step"))

    @classmethod
    def load(cls, directory: Path) -> GaitStudy:
        """Read a study written by :meth:`save`."""
        directory = Path(directory)
        d = json.loads((directory / "gait.json").read_text(encoding="utf-8"))
        fixed = np.array([_num(d["fixed_point"][k]) for k in STATE_NAMES])
        return cls(
            found=bool(d["found"]), stable=bool(d["stable"]), reason=d.get("reason", ""),
            fixed_point=fixed, multipliers=_complex(d["floquet_multipliers"]),
            structural_multipliers=_complex(d["structural_multipliers"]),
            step_length_m=_num(d["step_length_m"]), step_period_s=_num(d["step_period_s"]),
            speed_m_s=_num(d["speed_m_s"]),
            heel_strike={k: _num(v) for k, v in d["heel_strike"].items()},
            max_friction_ratio=_num(d["max_friction_ratio"]),
            friction_coefficient=float(d["friction_coefficient"]),
            friction_normal_threshold_n=_num(d["friction_normal_threshold_n"]),
            slips=bool(d["slips"]), converged=int(d["converged_from"]["converged"]),
            slip_onset_normal_n=_num(d.get("slip_onset_normal_n", 0.0)),
            slip_onset_t_s=_num(d.get("slip_onset_t_s")),
            starts=int(d["converged_from"]["starts"]),
            steps=_read_csv(directory / "steps.csv", STEP_COLUMNS),
            portrait=_read_csv(directory / "portrait.csv", PORTRAIT_COLUMNS),
            forces=_read_csv(directory / "forces.csv", FORCE_COLUMNS), search=d["search"],
            max_impulse_ratio=_num(d.get("max_impulse_ratio")),
            period_two=d.get("period_two", {}),
        )


def _check_shape(name: str, arr: np.ndarray, shape: tuple[int | None, ...]) -> None:
    """Raise ValueError unless ``arr`` has ``shape`` (None: any length)."""
    ok = arr.ndim == len(shape) and all(s is None or s == a for s, a in zip(shape, arr.shape,
                                                                          strict=True))
    if not ok:
        raise ValueError(f"GaitStudy.{name} must have shape {shape}, got {arr.shape}")


def _pairs(z: np.ndarray) -> list[list[float]]:
    """Complex numbers as [re, im] pairs."""
    return [[float(v.real), float(v.imag)] for v in np.asarray(z, dtype=complex)]


def _complex(pairs: list[list[float | None]]) -> np.ndarray:
    """[re, im] pairs back to a complex array."""
    return np.array([complex(_num(re), _num(im)) for re, im in pairs], dtype=complex)


def _num(v: float | None) -> float:
    """JSON null back to NaN."""
    return math.nan if v is None else float(v)


def json_ready(obj: Any) -> Any:
    """Replace non-finite floats by None and numpy scalars by Python ones, recursively."""
    if isinstance(obj, dict):
        return {k: json_ready(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [json_ready(v) for v in obj]
    if isinstance(obj, bool | np.bool_):
        return bool(obj)
    if isinstance(obj, int | np.integer):
        return int(obj)
    if isinstance(obj, float | np.floating):
        return float(obj) if math.isfinite(obj) else None
    return obj


def _write_csv(
    path: Path, data: FloatArray, columns: tuple[str, ...], ints: tuple[str, ...]
) -> None:
    """Write a table with integer-valued index columns (``%.10g`` floats)."""
    table = np.asarray(data, dtype=float).reshape(-1, len(columns))
    write_table(path, {c: table[:, i].astype(int) if c in ints else table[:, i]
                       for i, c in enumerate(columns)}, float_format="%.10g")


def _read_csv(path: Path, columns: tuple[str, ...]) -> FloatArray:
    """Read a table back as floats in the given column order, shape (n, len(columns))."""
    return float_matrix(read_table(path, columns), columns)

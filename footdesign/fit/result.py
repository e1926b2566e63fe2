"""`FootFit`: the ``foot`` stage's artifact — a fitted (or given) foot and its report.

``save(directory)`` writes DESIGN §7's ``foot/`` files — ``foot.csv`` (``x_m, y_m``, heel → toe),
``rollover.csv`` (Eqs. 7–12 over −90°..90°, contact at ground x = 0 at −90°), ``fit.json`` and
``foot.svg`` (outline in mm) — plus ``curvature.csv`` (``gamma_rad, rho_m``: the exact support
table, so ``load`` gives back the very same foot) and, for a fit, ``samples.csv`` (the measured
path, each sample's foot angle and the reproduced ankle). A foot given by the user
(:meth:`FootFit.from_profile`) has no fit: its report fields are ``null`` in ``fit.json``.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, fields, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from footdesign.csv_table import float_column, read_table, write_table
from footdesign.fit.params import MeasuredPath
from footdesign.fit.project import model_path
from footdesign.fit.svg import outline_svg
from footdesign.fit.uncertainty import FitUncertainty
from footdesign.plausibility import Plausibility
from footdesign.profile import FootProfile
from footdesign.rollover import RolloverResult, rollover
from footdesign.support_table import SupportTable

FloatArray = NDArray[np.float64]

#: fit.json keys of the plausibility check (DESIGN §7; null for a foot without one).
PLAUSIBILITY_KEYS = ("foot_length_m", "ankle_height_m", "heel_xy_m", "toe_xy_m",
                     "rollover_radius_m", "plausible", "warnings", "foot_length_sd_m",
                     "ankle_height_sd_m", "rollover_radius_sd_m")
UNCERTAINTY_CSV = "uncertainty.csv"

#: Angles of the full rotation (Fig. 5b) and of the stance ("partial rotation") curves.
FULL_POINTS = 361
PARTIAL_POINTS = 181


@dataclass(frozen=True, kw_only=True)
class FitReport:
    """What the fit found (the fields of ``fit.json`` besides the roll range).

    Attributes
    ----------
    rmse_m, max_error_m : float
        RMS and largest distance between measured and reproduced ankle positions (m).
    rotation_rad : float
        Foot angle of the first sample (rad): the rotation the path leaves free, as fixed by
        ``orientation`` (DESIGN §3).
    orientation, smoothing : str
        The rules used (:class:`~footdesign.fit.params.FitParams`).
    smoothing_weight : float
        The roughness weight λ chosen; ``effective_dof`` its degrees of freedom, df(λ).
    noise_sd_m : float
        Noise SD per coordinate estimated from the data (m).
    iterations : int
        Outer iterations run; ``converged`` whether the foot angles settled.
    knot_spacing_rad : float
        Curvature knot spacing (rad).
    ground_offset_m : float
        Ankle ground x of the rolling foot at −90° in the measured frame (m): add it to
        ``rollover.csv``'s ``ankle_x_m`` to compare with the measured path.
    stance_count : int
        Stances fitted jointly (1 for :func:`~footdesign.fit_foot`'s one path).
    loss : str
        ``"huber"`` or ``"linear"`` (least squares).
    downweighted_samples : int
        Samples the robust loss down-weighted (weight < 1).
    free_noise_m : float or None
        Noise SD per coordinate about one free smooth path through every stance (m), the
        plausibility check's yardstick for ``rmse_m``.
    stances_left_out : tuple of str
        Stances no rigid foot can roll, with the reason (not fitted), and stances cut to the
        part one can roll (the samples left out and why).
    """

    rmse_m: float
    max_error_m: float
    rotation_rad: float
    orientation: str
    smoothing: str
    smoothing_weight: float
    effective_dof: float
    noise_sd_m: float
    iterations: int
    converged: bool
    knot_spacing_rad: float
    ground_offset_m: float
    stance_count: int = 1
    loss: str = "linear"
    downweighted_samples: int = 0
    free_noise_m: float | None = None
    stances_left_out: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        """Check that the numbers are finite and the errors non-negative."""
        object.__setattr__(self, "stances_left_out", tuple(self.stances_left_out))
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, float) and not math.isfinite(value):
                raise ValueError(f"FitReport.{f.name} must be finite")
        if self.rmse_m < 0.0 or self.max_error_m < self.rmse_m - 1e-15:
            raise ValueError("FitReport: need 0 ≤ rmse_m ≤ max_error_m")


@dataclass(frozen=True, eq=False, kw_only=True)
class FootFit:
    """A foot for the gait stage: fitted by :func:`~footdesign.fit_foot`, or given.

    Attributes
    ----------
    profile : FootProfile
        The convex profile in CS-2 (heel → toe).
    path : MeasuredPath or None
        The measured ankle path (n samples); None for a given foot.
    gamma_rad : (n,) array or None
        Foot angle assigned to each sample (rad).
    report : FitReport or None
        The fit's numbers; None for a given foot.
    source : str or None
        Where a given foot came from (its CSV), for ``fit.json``.
    stance : (n,) int array or None
        Stance of each sample of a joint fit (:func:`~footdesign.fit_foot_stances`), whose
        ``path`` holds the samples with each stance's offsets removed.
    weights : (n,) array or None
        Robust weight of each sample (1: full).
    uncertainty : FitUncertainty or None
        The stance bootstrap (joint fit).
    plausibility : Plausibility or None
        The measures and verdict of :func:`footdesign.plausibility.assess`.
    """

    profile: FootProfile
    path: MeasuredPath | None = None
    gamma_rad: FloatArray | None = None
    report: FitReport | None = None
    source: str | None = None
    stance: NDArray[np.intp] | None = None
    weights: FloatArray | None = None
    uncertainty: FitUncertainty | None = None
    plausibility: Plausibility | None = None

    def __post_init__(self) -> None:
        """Check that path, angles and report come together and agree in shape."""
        parts = (self.path, self.gamma_rad, self.report)
        if any(p is None for p in parts) and any(p is not None for p in parts):
            raise ValueError("FootFit: path, gamma_rad and report are given together or not at all")
        if self.path is not None and self.gamma_rad is not None:
            g = np.array(self.gamma_rad, dtype=float)
            if g.shape != self.path.x_m.shape or g.shape != self.path.y_m.shape:
                raise ValueError("FootFit.gamma_rad must have the path's shape (n,)")
            if not np.all(np.isfinite(g)) or np.any(np.abs(g) > 0.5 * math.pi + 1e-9):
                raise ValueError("FootFit.gamma_rad must be finite and within ±π/2")
            g.setflags(write=False)
            object.__setattr__(self, "gamma_rad", g)
        for name in ("stance", "weights"):
            value = getattr(self, name)
            if value is None:
                continue
            arr = np.array(value, dtype=np.intp if name == "stance" else float)
            if self.path is None or arr.shape != self.path.x_m.shape:
                raise ValueError(f"FootFit.{name} needs a path of the same shape (n,)")
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @classmethod
    def from_profile(cls, profile: FootProfile, *, source: str | None = None) -> FootFit:
        """Wrap a given foot (the pipeline's ``--foot FOOT.csv``): no fit, rotation 0."""
        return cls(profile=profile, source=source)

    # ------------------------------------------------------------------ derived
    @property
    def fitted(self) -> bool:
        """Whether this foot was fitted to a path."""
        return self.report is not None

    @property
    def rotation_rad(self) -> float:
        """How the foot was oriented (rad); 0 for a given foot."""
        return self.report.rotation_rad if self.report is not None else 0.0

    @property
    def roll_range_rad(self) -> tuple[float, float]:
        """Where rolling on the curve begins and ends (rad), as −33°/38° in Sec. III.C."""
        return self.profile.roll_range_rad

    @property
    def ground_offset_m(self) -> float:
        """Ground x of the rolling ankle at −90° in the measured frame (m); 0 for a given foot."""
        return self.report.ground_offset_m if self.report is not None else 0.0

    def reproduced_xy_m(self) -> FloatArray:
        """Return the model ankle at each sample's foot angle, measured frame (m), shape (n, 2)."""
        if self.gamma_rad is None:
            raise ValueError("FootFit.reproduced_xy_m: a given foot has no samples")
        x, y, _, _ = model_path(self.profile.table, self.ground_offset_m, self.gamma_rad)
        return np.column_stack([x, y])

    def full_rotation(self, points: int = FULL_POINTS) -> RolloverResult:
        """Roll over −90°..90° (Fig. 5b "full rotation"), ankle x in the measured frame."""
        res = rollover(self.profile, np.linspace(-0.5 * math.pi, 0.5 * math.pi, points))
        return replace(res, ankle_x_m=res.ankle_x_m + self.ground_offset_m)

    def partial_rotation(self, points: int = PARTIAL_POINTS) -> RolloverResult:
        """Roll over the stance's foot angles (Fig. 5b "partial rotation"), measured frame."""
        if self.gamma_rad is None:
            raise ValueError("FootFit.partial_rotation: a given foot has no stance")
        g = np.linspace(float(self.gamma_rad.min()), float(self.gamma_rad.max()), points)
        res = rollover(self.profile, g)
        shift = self.ground_offset_m + float(self.profile.table.arc_length(g[:1])[0])
        return replace(res, ankle_x_m=res.ankle_x_m + shift)

    def fit_json(self) -> dict[str, Any]:
        """Return the content of ``fit.json`` (DESIGN §7 keys first; nulls for a given foot)."""
        start, end = self.roll_range_rad
        heel = self.profile.table.contact_point(float(self.profile.table.gamma_rad[0]))
        out: dict[str, Any] = {"rmse_m": None, "max_error_m": None,
                               "gamma_roll_start_rad": start, "gamma_roll_end_rad": end,
                               "rotation_rad": self.rotation_rad}
        if self.report is not None:
            out |= asdict(self.report)
        else:
            out |= {f.name: None for f in fields(FitReport) if f.name not in out}
        out |= {"sample_count": None if self.path is None else int(self.path.x_m.size),
                "source": self.source, "heel_xy_m": [float(heel[0]), float(heel[1])]}
        if self.plausibility is not None:
            out |= self.plausibility.to_json()
        else:
            out |= {k: None for k in PLAUSIBILITY_KEYS} | {"heel_xy_m": out["heel_xy_m"]}
        out["uncertainty"] = None if self.uncertainty is None else self.uncertainty.to_json()
        return out

    # ------------------------------------------------------------------ files
    def save(self, directory: Path) -> None:
        """Write the ``foot/`` files (see the module notes) into an existing ``directory``."""
        directory = Path(directory)
        self.profile.to_csv(directory / "foot.csv")
        full = rollover(self.profile, np.linspace(-0.5 * math.pi, 0.5 * math.pi, FULL_POINTS))
        write_table(directory / "rollover.csv", full.columns(), float_format="%.9g")
        text = json.dumps(self.fit_json(), indent=2, allow_nan=False, ensure_ascii=False)
        (directory / "fit.json").write_text(text + "\n", encoding="utf-8")
        (directory / "foot.svg").write_text(outline_svg(self.profile.xy_m), encoding="utf-8")
        if self.profile.xy_m.shape[0] >= 3:  # a point foot has no outline to fabricate
            from footdesign.export import write_fabrication_files  # ezdxf, trimesh: when saving

            write_fabrication_files(self.profile, directory)
        table = self.profile.table
        write_table(directory / "curvature.csv", {"gamma_rad": table.gamma_rad,
                                                  "rho_m": table.rho_m}, float_format="%.17g")
        if self.path is not None and self.gamma_rad is not None:
            write_table(directory / "samples.csv", self._samples_columns(), float_format="%.17g")
        if self.uncertainty is not None and self.uncertainty.h_sd_m.size:
            write_table(directory / UNCERTAINTY_CSV, {"gamma_rad": self.uncertainty.gamma_rad,
                                                      "h_sd_m": self.uncertainty.h_sd_m},
                        float_format="%.17g")

    def _samples_columns(self) -> dict[str, Any]:
        """Columns of ``samples.csv``: measured path, foot angles, reproduced ankle."""
        assert self.path is not None and self.gamma_rad is not None
        rep = self.reproduced_xy_m()
        columns = {"x_m": self.path.x_m, "y_m": self.path.y_m,
                   "leg_angle_rad": self.path.leg_angle_rad, "gamma_rad": self.gamma_rad,
                   "model_x_m": rep[:, 0], "model_y_m": rep[:, 1]}
        if self.stance is not None and self.weights is not None:
            columns |= {"stance": np.asarray(self.stance), "weight": np.asarray(self.weights)}
        return columns

    @classmethod
    def load(cls, directory: Path) -> FootFit:
        """Read what :meth:`save` wrote (the exact table from ``curvature.csv`` when present)."""
        directory = Path(directory)
        info = json.loads((directory / "fit.json").read_text(encoding="utf-8"))
        profile = _load_profile(directory, info)
        if info.get("rmse_m") is None:
            return cls.from_profile(profile, source=info.get("source"))
        report = FitReport(**{f.name: info[f.name] for f in fields(FitReport) if f.name in info})
        s = read_table(directory / "samples.csv", ("x_m", "y_m", "leg_angle_rad", "gamma_rad"))
        path = MeasuredPath(float_column(s, "x_m"), float_column(s, "y_m"),
                            float_column(s, "leg_angle_rad"))
        joint = "stance" in s and "weight" in s
        return cls(profile=profile, path=path, gamma_rad=float_column(s, "gamma_rad"),
                   report=report, source=info.get("source"),
                   stance=np.array(s["stance"], dtype=np.intp) if joint else None,
                   weights=float_column(s, "weight") if joint else None,
                   uncertainty=_load_uncertainty(directory, info.get("uncertainty")),
                   plausibility=Plausibility.from_json(info))


def _load_uncertainty(directory: Path, info: dict[str, Any] | None) -> FitUncertainty | None:
    """Read ``fit.json``'s ``uncertainty`` and the band of ``uncertainty.csv`` (if any)."""
    if info is None:
        return None
    band = directory / UNCERTAINTY_CSV
    names = ("gamma_rad", "h_sd_m")
    table = read_table(band, names) if band.is_file() else {name: [] for name in names}
    return FitUncertainty(**info, gamma_rad=float_column(table, "gamma_rad"),
                          h_sd_m=float_column(table, "h_sd_m"))


def _load_profile(directory: Path, info: dict[str, Any]) -> FootProfile:
    """Load the exact table from ``curvature.csv`` if there, else the points of ``foot.csv``."""
    curvature = directory / "curvature.csv"
    if not curvature.is_file() or info.get("heel_xy_m") is None:
        return FootProfile.from_csv(directory / "foot.csv")
    frame = read_table(curvature, ("gamma_rad", "rho_m"))
    table = SupportTable.from_curvature(float_column(frame, "gamma_rad"),
                                        float_column(frame, "rho_m"), info["heel_xy_m"])
    return FootProfile.from_table(table)

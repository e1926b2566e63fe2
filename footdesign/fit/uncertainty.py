"""`FitUncertainty`: the stance bootstrap's SDs of a fitted foot (issue 9, item 6; ``fit.json``).

Its own module, numpy only, so that loading a `FootFit` (the gait stage does) does not import
the fit's solvers (:mod:`footdesign.fit.bootstrap` computes it and re-exports the name).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False, kw_only=True)
class FitUncertainty:
    """SDs of the fitted foot across stance-bootstrap replicates.

    Attributes
    ----------
    method : str
        ``"stance bootstrap"``, or why there is none (``"none: one stance"``).
    replicates : int
        Replicates run (0 without a bootstrap).
    heel_sd_m, toe_sd_m : float or None
        √(sd_x² + sd_y²) of the heel and toe points (m), each a robust SD (`robust_sd`).
    profile_sd_max_m : float or None
        Largest SD of h(γ) over the measured foot angles (m).
    gamma_rad, h_sd_m : (k,) arrays
        The band: SD of h at those foot angles (rad, m); empty without a bootstrap.
    foot_length_sd_m, ankle_height_sd_m, rollover_radius_sd_m : float or None
        Robust SDs (`robust_sd`) of the plausibility check's measures over the replicates
        (m, :func:`footdesign.plausibility_measures.foot_measures_m`; None: no bootstrap).
        Not among ``uncertainty``'s keys (DESIGN §7 fixes them), so None once loaded: what
        ``fit.json`` keeps is the verdict's SDs (``foot_length_sd_m``, ... at its top level,
        :class:`footdesign.plausibility.Plausibility`), these raised to the noise floor.
    """

    method: str
    replicates: int
    heel_sd_m: float | None
    toe_sd_m: float | None
    profile_sd_max_m: float | None
    gamma_rad: FloatArray
    h_sd_m: FloatArray
    foot_length_sd_m: float | None = None
    ankle_height_sd_m: float | None = None
    rollover_radius_sd_m: float | None = None

    def __post_init__(self) -> None:
        """Check the band's shapes and freeze its arrays."""
        for name in ("gamma_rad", "h_sd_m"):
            arr = np.array(getattr(self, name), dtype=float).ravel()
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        if self.gamma_rad.shape != self.h_sd_m.shape or self.replicates < 0:
            raise ValueError("FitUncertainty: gamma_rad and h_sd_m of one shape, replicates ≥ 0")

    @classmethod
    def none(cls, reason: str) -> FitUncertainty:
        """No bootstrap (one stance, or none asked for)."""
        empty = np.zeros(0)
        return cls(method=f"none: {reason}", replicates=0, heel_sd_m=None, toe_sd_m=None,
                   profile_sd_max_m=None, gamma_rad=empty, h_sd_m=empty)

    def to_json(self) -> dict[str, Any]:
        """Return the ``uncertainty`` object of ``fit.json`` (DESIGN §7)."""
        return {"method": self.method, "replicates": self.replicates,
                "heel_sd_m": self.heel_sd_m, "toe_sd_m": self.toe_sd_m,
                "profile_sd_max_m": self.profile_sd_max_m}

    def sd_at(self, gamma_rad: FloatArray) -> FloatArray:
        """SD of h interpolated at foot angles (m); 0 without a band."""
        if self.h_sd_m.size == 0:
            return np.zeros_like(np.asarray(gamma_rad, dtype=float))
        return np.asarray(np.interp(gamma_rad, self.gamma_rad, self.h_sd_m))

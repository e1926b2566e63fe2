"""`FootProfile`: an immutable convex foot in CS-2 and its support function (Eqs. 7–12).

CS-2 has its origin at the ankle, x forward and y up; the sole lies below the ankle and is
stored heel → toe (DESIGN §2). Whatever the constructor, the foot carries a
:class:`~footdesign.support_table.SupportTable` built once, which is what the rollover and the
dynamics evaluate.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from footdesign import polyline, shapes, spline
from footdesign.errors import InvalidProfileError, ProfileFileError
from footdesign.support_table import DEFAULT_CELLS, SupportTable, uniform_grid

FloatArray = NDArray[np.float64]

@dataclass(frozen=True, eq=False)
class FootProfile:
    """A convex foot profile in CS-2 (metres, ankle at the origin, heel → toe).

    Build one with a constructor (:meth:`from_points`, :meth:`circle`, :meth:`ellipse`,
    :meth:`semi_ellipse`, :meth:`point`, :meth:`from_table`, :meth:`from_csv`).

    Attributes
    ----------
    xy_m : (n, 2) ndarray
        The profile's points heel → toe (m): the given points, or a sampling of the curve.
    table : SupportTable
        The support function h(γ) over [−π/2, π/2] (Eq. 12) that rolling and dynamics use.
    kind : str
        How the foot was made: ``"points"``, ``"circle"``, ``"ellipse"``, ``"point"``,
        ``"support"``.
    smoothing_rad : float
        Width of the interpolating kernel for point profiles (rad; 0 for closed forms).
    """

    xy_m: FloatArray
    table: SupportTable
    kind: str = "points"
    smoothing_rad: float = 0.0

    def __post_init__(self) -> None:
        """Check the points' shape and freeze them."""
        xy = np.array(self.xy_m, dtype=float)
        if xy.ndim != 2 or xy.shape[1] != 2 or not np.all(np.isfinite(xy)):
            raise InvalidProfileError("FootProfile.xy_m must be a finite (n, 2) array")
        xy.setflags(write=False)
        object.__setattr__(self, "xy_m", xy)

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_points(
        cls,
        xy_m: ArrayLike,
        *,
        smoothing_rad: float | None = None,
        interpolate: bool = True,
        cells: int = DEFAULT_CELLS,
        source: str = "profile",
    ) -> FootProfile:
        """Make the smooth convex foot through (near) the given points.

        Parameters
        ----------
        xy_m : (n, 2) array_like
            Convex profile points in CS-2 (m), heel → toe, y ≤ 0; duplicates are merged.
        smoothing_rad : float, optional
            Width σ of the Gaussian that spreads the curvature in foot angle (rad); default two
            table cells (0.1°). The points are first joined by the convex G¹ spline of
            :mod:`footdesign.spline` (it passes through every point); the spreading makes
            h, h′, h″ continuous (:mod:`footdesign.polyline` bounds its error).
        interpolate : bool
            Join the points by the convex spline (default). ``False`` keeps the polygon: its
            vertices become pivots, smoothed only by ``smoothing_rad``.
        cells : int
            Table cells over [−π/2, π/2].
        source : str
            Name used in error messages (the file the points came from, say).

        Returns
        -------
        FootProfile

        Raises
        ------
        InvalidProfileError, NonConvexProfileError
            Points that do not describe a usable convex sole.
        """
        xy = polyline.clean_points(xy_m, source=source)
        grid = uniform_grid(cells)
        if smoothing_rad is None:
            smoothing_rad = polyline.default_smoothing_rad(float(grid[1] - grid[0]))
        dense = spline.convex_spline(xy) if interpolate else xy
        rho = polyline.smoothed_curvature(dense, grid, smoothing_rad)
        table = SupportTable.from_curvature(grid, rho, xy[0])
        return cls(xy, table, "points", float(smoothing_rad))

    @classmethod
    def circle(
        cls, radius_m: float, center_m: tuple[float, float] = (0.0, 0.0), *,
        cells: int = DEFAULT_CELLS,
    ) -> FootProfile:
        """Make a circular foot of ``radius_m`` centred at ``center_m`` in CS-2 (Eqs. 5–6)."""
        shapes.check_positive("circle", radius_m=radius_m)
        return cls._closed_form("circle", radius_m, radius_m, center_m, cells)

    @classmethod
    def ellipse(
        cls, a_m: float, b_m: float, center_m: tuple[float, float] = (0.0, 0.0), *,
        cells: int = DEFAULT_CELLS,
    ) -> FootProfile:
        """Make an elliptical foot: semi-axes ``a_m`` along x, ``b_m`` along y, centre ``center_m``.

        Only the part at or below the ankle is a sole (the ground can only touch the lower half).
        """
        shapes.check_positive("ellipse", a_m=a_m, b_m=b_m)
        return cls._closed_form("ellipse", a_m, b_m, center_m, cells)

    @classmethod
    def semi_ellipse(
        cls, a_m: float, b_m: float, center_m: tuple[float, float] = (0.0, 0.0), *,
        cells: int = DEFAULT_CELLS,
    ) -> FootProfile:
        """Make the lower half of an ellipse (the semi-elliptical foot of the paper's ref. [17]).

        With the ankle at the centre of the flat side (the default) it rolls like the ellipse:
        the ground only ever touches the lower half.
        """
        return cls.ellipse(a_m, b_m, center_m, cells=cells)

    @classmethod
    def point(cls, *, cells: int = 2) -> FootProfile:
        """Make a point foot at the ankle: h ≡ 0 (the classic compass-gait walkers)."""
        grid = uniform_grid(cells)
        table = SupportTable.from_curvature(grid, np.zeros_like(grid), (0.0, 0.0))
        return cls(np.zeros((1, 2)), table, "point", 0.0)

    @classmethod
    def from_table(cls, table: SupportTable, *, kind: str = "support") -> FootProfile:
        """Wrap a support table (e.g. a fitted one); the points sample its curve heel → toe."""
        return cls(_sample_curve(table), table, kind, 0.0)

    @classmethod
    def _closed_form(
        cls, kind: str, a_m: float, b_m: float, center_m: tuple[float, float], cells: int
    ) -> FootProfile:
        """Exact-at-the-nodes table of an ellipse (a circle when a = b), clipped at the ankle."""
        grid = uniform_grid(cells)
        cx, cy = float(center_m[0]), float(center_m[1])
        x, y, rho = shapes.ellipse_contact(grid, a_m, b_m, (cx, cy))
        rho, start = shapes.clipped_curvature(grid, x, y, rho, kind)
        table = SupportTable.from_curvature(grid, rho, start)
        return cls.from_table(table, kind=kind)

    # ------------------------------------------------------------------ files
    @classmethod
    def from_csv(cls, path: str | Path, **kwargs: Any) -> FootProfile:
        """Read a profile from a CSV with columns ``x_m, y_m`` (heel → toe).

        Raises
        ------
        ProfileFileError
            Missing or unreadable file, missing columns, non-numeric values.
        InvalidProfileError, NonConvexProfileError
            The points are not a usable convex sole (the message names the file).
        """
        import pandas as pd  # file IO only: importing the foundation stays light

        path = Path(path)
        try:
            frame = pd.read_csv(path)
        except (OSError, UnicodeDecodeError, pd.errors.ParserError, pd.errors.EmptyDataError) as e:
            msg = f"{path}: cannot read a foot CSV ({type(e).__name__}: {e})"
            raise ProfileFileError(msg) from e
        missing = {"x_m", "y_m"} - set(frame.columns)
        if missing:
            raise ProfileFileError(f"{path}: missing column(s) {', '.join(sorted(missing))}")
        try:
            xy = frame[["x_m", "y_m"]].to_numpy(dtype=float)
        except ValueError as e:
            raise ProfileFileError(f"{path}: x_m and y_m must be numbers ({e})") from e
        return cls.from_points(xy, source=str(path), **kwargs)

    def to_csv(self, path: str | Path) -> None:
        """Write the profile's points to ``path`` with columns ``x_m, y_m`` (heel → toe)."""
        from footdesign.csv_table import write_table

        write_table(Path(path), {"x_m": self.xy_m[:, 0], "y_m": self.xy_m[:, 1]},
                    float_format="%.9g")

    # ------------------------------------------------------------------ evaluation
    def support(self, gamma_rad: ArrayLike) -> tuple[Any, Any, Any]:
        """h, h′, h″ (m, m/rad, m/rad²) at foot angle(s) γ (rad); floats for a float."""
        return self.table.support(gamma_rad)

    def support_scalar(self, gamma_rad: float) -> tuple[float, float, float]:
        """Float-only h, h′, h″ at one foot angle: a few µs, for the dynamics' hot loop."""
        return self.table.support_scalar(gamma_rad)

    def contact_point(self, gamma_rad: ArrayLike) -> tuple[Any, Any]:
        """Contact point C in CS-2 (m) at foot angle(s) γ (Eq. 7)."""
        return self.table.contact_point(gamma_rad)

    @property
    def gamma_range_rad(self) -> tuple[float, float]:
        """Range of foot angles the table covers (rad): (−π/2, π/2)."""
        return float(self.table.gamma_rad[0]), float(self.table.gamma_rad[-1])

    @cached_property
    def roll_range_rad(self) -> tuple[float, float]:
        """Foot angles where rolling on the curve begins and ends (rad), as −33°/38° in Sec. III.C.

        Before the first the foot pivots on its heel, after the second on its toe (ρ = 0
        outside: the table's curvature is exactly zero there). A foot that
        never pivots in [−π/2, π/2] (a full circle) returns the table's range; a point foot
        returns (0, 0).
        """
        rho, g = self.table.rho_m, self.table.gamma_rad
        moving = np.flatnonzero(rho > 0.0)
        if moving.size == 0:
            return 0.0, 0.0
        first, last = max(int(moving[0]) - 1, 0), min(int(moving[-1]) + 1, len(g) - 1)
        return float(g[first]), float(g[last])

    @cached_property
    def smoothing_error_m(self) -> float:
        """Hausdorff distance between the smooth curve and the given points' polyline (m)."""
        if self.kind != "points":
            return 0.0
        return polyline.hausdorff_to_polyline(self.xy_m, self.table.h_m, self.table.gamma_rad)

    def curve_xy_m(self) -> FloatArray:
        """Sample the smooth curve the dynamics roll on, heel → toe (m), shape (n, 2)."""
        return _sample_curve(self.table)


def _sample_curve(table: SupportTable) -> FloatArray:
    """Contact points at the table nodes, consecutive repeats (pivots) merged, heel → toe."""
    x, y = table.contact_point(table.gamma_rad)
    xy = np.column_stack([x, y])
    step = np.hypot(*np.diff(xy, axis=0).T)
    keep = np.concatenate([[True], step > 1e-7])
    return np.asarray(xy[keep])

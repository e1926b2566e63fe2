"""Time warp of a synthetic walk: walking, standing, turning, walking backward, varying speed.

The gait (`keypoints.synthetic.gait`) is evaluated at a gait time φ(t) instead of the clock
time t. Its rate φ′ is 1 while walking forward (times 1 + a sin 2πt/τ for a speed that varies by
±a over the clip), 0 while standing or turning and −1 while walking backward (the feet roll
toe → heel); the changes between segments are C¹ ramps of ``ramp_s``. A standing or turning
segment is moved, by lengthening the segment before it, so that the walker stops in the middle
of a double support (both feet on the ground). While turning the whole walker rotates by π
about the vertical through its hip (`heading_rad`), so it walks on in the other direction.
A limp (``limp`` = λ) slows the gait time by 1 + λ while the right foot is on the ground
(gait times [2kT, 2kT + T + D), T the step, D the double support): its stance lasts 1 + λ
times the left's, the walk is slower over it, the left swing with it (a prosthesis user's
longer stance on the sound leg, or a painful one's shorter: the same asymmetry).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from keypoints.errors import ParameterError

#: Segment kinds and their gait-time rates.
RATES = {"walk": 1.0, "stand": 0.0, "turn": 0.0, "back": -1.0}
_STOPS = ("stand", "turn")
_GRID_S = 1e-3


@dataclass(frozen=True, kw_only=True)
class Warp:
    """Segments of walking, standing and walking backward.

    Parameters
    ----------
    segments : tuple of (kind, duration_s)
        ``kind`` in ``walk``, ``stand``, ``turn``, ``back``; empty: walk for the whole clip.
    speed_variation : float
        Relative amplitude a of the walking speed's variation over the clip (0 ≤ a < 0.5).
    ramp_s : float
        Duration of a change of rate.
    limp : float
        The right stance's relative lengthening λ (0 ≤ λ < 1; 0.2: 20 % longer).
    """

    segments: tuple[tuple[str, float], ...] = ()
    speed_variation: float = 0.0
    ramp_s: float = 0.4
    limp: float = 0.0

    def __post_init__(self) -> None:
        """Check kinds, durations and the amplitude."""
        for kind, duration in self.segments:
            if kind not in RATES or not duration > 0:
                raise ParameterError(f"Warp: bad segment ({kind!r}, {duration}): kinds are "
                                     f"{', '.join(RATES)}, durations > 0")
        if any(kind == "turn" and d <= self.ramp_s for kind, d in self.segments):
            raise ParameterError("Warp: a turn must last longer than ramp_s")
        if not 0 <= self.speed_variation < 0.5 or not self.ramp_s > 0:
            raise ParameterError("Warp: need 0 <= speed_variation < 0.5 and ramp_s > 0")
        if not 0 <= self.limp < 1 or (self.limp and self.segments):
            raise ParameterError("Warp: need 0 <= limp < 1, and no segments with a limp")

    def placed(self, duration_s: float, phase0_s: float, step_s: float, double_support_s: float
               ) -> tuple[tuple[str, float], ...]:
        """Return the segments, each standing one starting mid double support (see module)."""
        segments = list(self.segments) or [("walk", duration_s)]
        for j, (kind, _) in enumerate(segments):
            if kind not in _STOPS or j == 0 or segments[j - 1][0] in _STOPS:
                continue
            t_mid = sum(d for _, d in segments[:j]) + 0.5 * self.ramp_s
            phase = float(self._phase(segments, duration_s, phase0_s, np.array([t_mid]))[0])
            target = (phase - 0.5 * double_support_s) % step_s  # past the last mid-DS
            rate = RATES[segments[j - 1][0]]
            shift = (step_s - target) % step_s if rate > 0 else target
            segments[j - 1] = (segments[j - 1][0], segments[j - 1][1] + shift)
        return tuple(segments)

    def phase(self, t_s: np.ndarray, duration_s: float, phase0_s: float, step_s: float,
              double_support_s: float) -> np.ndarray:
        """Gait time φ (s) at clock times ``t_s``; φ(0) = ``phase0_s`` for a forward walk.

        With backward segments φ(0) is raised so that φ never drops below ``phase0_s``.
        """
        segments = self.placed(duration_s, phase0_s, step_s, double_support_s)
        if self.limp:
            return self._limped(duration_s, phase0_s, np.asarray(t_s, dtype=float),
                                (step_s, double_support_s))
        return self._phase(segments, duration_s, phase0_s, np.asarray(t_s, dtype=float))

    def _limped(self, duration_s: float, phase0_s: float, t_s: np.ndarray,
                step: tuple[float, float]) -> np.ndarray:
        """Integrate φ′ = rate(t) / (1 + λ on the right stance) (Euler, 1 ms) and interpolate."""
        step_s, double_s = step
        grid = np.arange(0.0, max(float(np.max(t_s, initial=0.0)), duration_s) + 1.0, _GRID_S)
        rate = self.rate([("walk", duration_s)], duration_s, grid)
        phi = np.empty(len(grid))
        phi[0] = phase0_s
        for i in range(1, len(grid)):
            right = (phi[i - 1] % (2 * step_s)) < step_s + double_s
            phi[i] = phi[i - 1] + rate[i - 1] * _GRID_S / (1 + self.limp * right)
        return np.interp(t_s, grid, phi)

    def turns(self, segments: tuple[tuple[str, float], ...] | list[tuple[str, float]]
              ) -> list[tuple[float, float]]:
        """Clock-time windows (start, end) of the rotations, inside the turning segments."""
        bounds = np.cumsum([0.0] + [d for _, d in segments])
        return [(float(a) + 0.5 * self.ramp_s, float(b) - 0.5 * self.ramp_s)
                for (kind, _), a, b in zip(segments, bounds[:-1], bounds[1:], strict=True)
                if kind == "turn"]

    def heading_rad(self, segments: tuple[tuple[str, float], ...] | list[tuple[str, float]],
                    t_s: np.ndarray) -> np.ndarray:
        """Walker heading (rad) at clock times: π more after each turn, C¹ smoothstep."""
        t = np.asarray(t_s, dtype=float)
        return sum((turn_angle_rad(t, a, b) for a, b in self.turns(segments)), np.zeros(t.shape))

    def rate(self, segments: tuple[tuple[str, float], ...] | list[tuple[str, float]],
             duration_s: float, t_s: np.ndarray) -> np.ndarray:
        """Gait-time rate φ′ at clock times ``t_s``."""
        t = np.asarray(t_s, dtype=float)
        bounds = np.cumsum([0.0] + [d for _, d in segments])
        rates = [RATES[k] for k, _ in segments]
        out = np.full(t.shape, rates[0])
        for b, before, after in zip(bounds[1:-1], rates[:-1], rates[1:], strict=True):
            s = np.clip((t - b) / self.ramp_s + 0.5, 0.0, 1.0)
            out += (after - before) * s * s * (3 - 2 * s)
        speed = 1 + self.speed_variation * np.sin(2 * np.pi * t / duration_s)
        return np.where(out > 0, out * speed, out)

    def _phase(self, segments: tuple[tuple[str, float], ...] | list[tuple[str, float]],
               duration_s: float, phase0_s: float, t_s: np.ndarray) -> np.ndarray:
        """Integrate the rate from 0 (trapezoids on a 1 ms grid) and interpolate."""
        end = max(float(np.max(t_s, initial=0.0)), sum(d for _, d in segments)) + 1.0
        grid = np.arange(0.0, end + _GRID_S, _GRID_S)
        r = self.rate(segments, duration_s, grid)
        phi = np.concatenate([[0.0], np.cumsum(0.5 * (r[1:] + r[:-1]) * _GRID_S)])
        lowest = float(np.min(phi[grid <= end - 1.0]))
        return np.interp(t_s, grid, phi - min(lowest, 0.0) + phase0_s)


def turn_angle_rad(t_s: np.ndarray, start_s: float, end_s: float) -> np.ndarray:
    """Rotation (rad) of one turn at clock times: 0 → π over [start, end], C¹ smoothstep."""
    s = np.clip((np.asarray(t_s, dtype=float) - start_s) / (end_s - start_s), 0.0, 1.0)
    return np.asarray(np.pi * s * s * (3 - 2 * s))

"""The summary table of a run: one (quantity, value) row per result worth reading first.

Rows come from the stages' artifacts (`RunResult.artifact`), so the table is the same whether a
stage was computed or taken from the cache; `markdown_table` renders it for ``report.md``.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable, Mapping
from typing import Any

from footdesign.plausibility_measures import NEAR_LIMIT
from pipeline.runner import RunResult

Row = tuple[str, str]
NO_FEET_LAYOUTS = ("COCO_17", "COCO_18")
PIPE_ESCAPE = "\\|"


def _deg(value_rad: float) -> str:
    return f"{math.degrees(value_rad):.1f}°"


def _mm(value_m: float | None) -> str:
    if value_m is None or not math.isfinite(value_m):
        return "n/a"
    return f"{1000.0 * value_m:.1f} mm"


def _mm_sd(report: dict[str, Any], key: str) -> str:
    """``report[key]`` in mm, with ``report[key[:-2] + "_sd_m"]`` as ``± SD`` when it is known."""
    sd = report.get(key[:-2] + "_sd_m")
    if sd is None or not math.isfinite(sd) or not math.isfinite(report[key]):
        return _mm(report[key])
    return f"{1000.0 * report[key]:.1f} ± {1000.0 * sd:.1f} mm"


def keypoints_rows(tracks: Any) -> list[Row]:
    """Frames, frame rate, walker selection and swaps (`keypoints.KeypointTracks`)."""
    info = tracks.info
    skipped = f", {info.frames_skipped} skipped" if info.frames_skipped else ""
    return [
        (
            "frames read",
            f"{info.frames_read}{skipped} ({info.layout}, {info.fps:g} fps from {info.fps_source})",
        ),
        ("walker", f"{info.selection_reason} ({info.n_tracks} tracks)"),
        ("left/right swaps corrected", str(info.swaps_corrected)),
        *input_rows(info),
    ]


def input_rows(info: Any) -> list[Row]:
    """Say what the input was and what was suspect in it (`keypoints.TrackInfo`)."""
    rows: list[Row] = []
    if getattr(info, "source_kind", "openpose") != "openpose":
        rows.append(("source", f"3-D {info.source_kind} markers on the sagittal plane, "
                               f"{info.source_px_per_m:g} px/m known, no perspective"))
    suspect = {k: v for k, v in getattr(info, "suspect_values", {}).items() if v}
    if suspect:
        frames = suspect.pop("frames", 0)
        kinds = ", ".join(f"{v} {k.replace('_', ' ')}" for k, v in suspect.items())
        where = f"{frames} frame{'s' if frames != 1 else ''}"
        rows.append(("suspect keypoints", f"{kinds} in {where}: treated as missing"))
    shake_px = getattr(info, "camera_shake_px", 0.0)
    if shake_px:
        rows.append(("camera shake", f"{shake_px:.1f} px RMS per frame, shared by all "
                                     "keypoints: taken out (a slow drift cannot be)"))
    if info.layout in NO_FEET_LAYOUTS:
        rows.append(("foot keypoints", f"none in {info.layout}: heel strike and toe-off "
                                       "estimated from the ankle only"))
    return rows


def trajectory_rows(trajectories: Any) -> list[Row]:
    """Stances used, their duration, the scale and direction (`keypoints.StanceTrajectories`)."""
    stances, info = trajectories.stances, trajectories.info
    legs = [s.leg for s in stances]
    mean_s = sum(s.duration_s for s in stances) / len(stances)
    return [
        (
            "stances used",
            f"{len(stances)} ({legs.count('L')} left, {legs.count('R')} right), "
            f"mean {mean_s:.2f} s",
        ),
        ("scale", f"{info.px_per_m:.1f} px/m ({info.scale_method}), "
                  f"spread {100 * getattr(info, 'scale_spread', 0.0):.1f} % over the stances"),
        ("walking direction", _direction_text(info)),
        ("footfalls left out", _excluded_text(getattr(info, "excluded_stances", []))),
    ]


def _direction_text(info: Any) -> str:
    """Return the walking direction; for a walk there and back, each way with its stances."""
    ways = getattr(info, "stances_by_direction", {}) or {}
    if len(ways) < 2:
        return str(info.direction).replace("_", " ")
    return ", ".join(f"{way.replace('_', ' ')} ({n} stances)" for way, n in ways.items())


def _excluded_text(rows: list[dict[str, Any]]) -> str:
    """Count the footfalls left out by kind, with their frame ranges."""
    if not rows:
        return "none"
    kinds = sorted({r["kind"] for r in rows})
    parts = []
    for kind in kinds:
        ranges = [f"{r['first_frame']}–{r['last_frame']}" for r in rows if r["kind"] == kind]
        parts.append(f"{len(ranges)} {kind} ({', '.join(ranges)})")
    return "; ".join(parts)


def foot_rows(foot: Any) -> list[Row]:
    """Roll range, fit error, orientation, shape, uncertainty and verdict (`footdesign.FootFit`)."""
    report = foot.fit_json()
    start, end = report["gamma_roll_start_rad"], report["gamma_roll_end_rad"]
    rows = [("foot roll range", f"{_deg(start)} to {_deg(end)}")]
    if report.get("rmse_m") is None:
        rows.append(("foot", f"given: {report.get('source', '?')} (not fitted)"))
        return rows
    settled = "" if report.get("converged", True) else (
        f"; not converged in {report.get('iterations')} iterations (last iterate)")
    stances = report.get("stance_count")
    over = "" if stances is None else f" over {stances} stance{'s' if stances != 1 else ''}"
    rows.append(("foot fit error",
                 f"RMS {_mm(report['rmse_m'])}, max {_mm(report['max_error_m'])}{over}{settled}"))
    rows.append(("foot orientation", f"rotation {_deg(report['rotation_rad'])}"))
    return rows + _shape_rows(report)


def _shape_rows(report: dict[str, Any]) -> list[Row]:
    """Length, ankle height, roll-over radius, the bootstrap's SDs and the verdict."""
    if report.get("plausible") is None:
        return []
    rows = [("foot length / ankle height",
             f"{_mm_sd(report, 'foot_length_m')} / {_mm_sd(report, 'ankle_height_m')}"),
            ("roll-over radius", _mm_sd(report, "rollover_radius_m"))]
    unc = report.get("uncertainty") or {}
    if unc.get("replicates"):
        rows.append(("foot uncertainty",
                     f"heel ±{_mm(unc['heel_sd_m'])}, toe ±{_mm(unc['toe_sd_m'])}, profile "
                     f"±{_mm(unc['profile_sd_max_m'])} max (1 SD, {unc['method']}, "
                     f"{unc['replicates']} replicates)"))
    elif unc:
        rows.append(("foot uncertainty", str(unc.get("method"))))
    near = [w for w in report.get("warnings") or () if NEAR_LIMIT in w]
    verdict = ("yes" + "".join(f"; {w}" for w in near) if report["plausible"]
               else "no: " + "; ".join(report["warnings"]))
    rows.append(("foot plausible", verdict))
    level = report.get("confidence")
    if level is not None:
        reasons = [r for r in report.get("confidence_reasons") or ()
                   if not r.startswith("implausible: ")]  # said in the row above
        rows.append(("foot confidence", level + (": " + "; ".join(reasons) if reasons else "")))
    return rows


def _multipliers(study: Any) -> str:
    values = [
        f"{z.real:+.3f}{z.imag:+.3f}i" if abs(z.imag) > 5e-4 else f"{z.real:+.3f}"
        for z in study.multipliers
    ]
    return f"{', '.join(values) or 'none'} (max |λ| {study.max_abs_multiplier:.3f})"


def _stability(study: Any) -> str:
    """Yes, or no with the kind of instability the largest multiplier shows."""
    if study.stable:
        return "yes"
    worst = max(study.multipliers, key=abs, default=None)
    if worst is None:
        return "no"
    if abs(worst.imag) > 5e-4:
        return f"no: a complex pair of modulus {abs(worst):.3f} lies outside the unit circle"
    kind = "flip (period-doubling) instability" if worst.real < 0 else "a diverging mode"
    return f"no: {kind}, multiplier {worst.real:+.3f} outside the unit circle"


def _converged(study: Any) -> str:
    """How many perturbed starts converged, and how the others ended."""
    ends = Counter(f.split(": ", 1)[-1] for f in (study.search or {}).get("start_failures", [])
                   if f)
    failed = f" (failed: {', '.join(f'{r} {n}' for r, n in sorted(ends.items()))})"
    return f"{study.converged} of {study.starts} perturbed starts" + (failed if ends else "")


def slip_verdict(study: Any) -> str:
    """Say whether the loaded stance slips, and the largest load at which the foot slides.

    ``study`` is a found `dynamics.GaitStudy` (`dynamics.analysis.friction` explains the two views).
    """
    forces = study.forces
    peak = float(forces[:, 2].max()) if forces.size else math.nan
    onset, threshold = study.slip_onset_normal_n, study.friction_normal_threshold_n
    share = f"{100.0 * onset / peak:.1f} % of the peak" if peak > 0 else "of the peak"
    if study.slips:
        return (f"yes: |F_T| reaches μ F_N with F_N up to {onset:.1f} N ({share}), "
                f"first at t = {study.slip_onset_t_s:.2f} s")
    if onset > 0.0:
        return (f"no while F_N ≥ {threshold:.0f} N; the foot slides only where F_N ≤ "
                f"{onset:.1f} N ({share}: lifting off or landing)")
    return "no: |F_T| < μ F_N wherever the foot is loaded"


def gait_rows(study: Any) -> list[Row]:
    """Gait found and stable, multipliers, step, friction and slip (`dynamics.GaitStudy`)."""
    if not study.found:
        return [("gait found", f"no: {study.reason}"),
                *slope_rows(getattr(study, "slope_map", None))]
    ratio, mu = study.max_friction_ratio, study.friction_coefficient
    return [
        ("gait found", "yes"),
        ("stable", _stability(study)),
        ("Floquet multipliers", _multipliers(study)),
        ("step length / period", f"{study.step_length_m:.3f} m / {study.step_period_s:.3f} s"),
        ("speed", f"{study.speed_m_s:.3f} m/s"),
        ("converged from", _converged(study)),
        *_search_rows(study.search),
        ("max friction ratio",
         f"{ratio:.3f} vs μ = {mu:g} (where F_N ≥ {study.friction_normal_threshold_n:.0f} N)"),
        ("slip", slip_verdict(study)),
        *_period_two_rows(study.period_two),
        *slope_rows(getattr(study, "slope_map", None)),
    ]


def _search_rows(search: dict[str, Any]) -> list[Row]:
    """Return how the gait was found: strategy, map calls (those with DG) and time, if known."""
    if "map_calls" not in search:
        return []
    with_dg = search.get("jacobian_calls")
    calls = f"{search['map_calls']} map calls" + (f" ({with_dg} with DG)" if with_dg else "")
    return [("gait search", f"{search.get('strategy', '')}: {calls}, "
             f"{search.get('seconds', float('nan')):.2f} s")]


def slope_rows(smap: Any) -> list[Row]:
    """Return where the foot walks stably, from a `dynamics.design.SlopeMap` (none: [])."""
    if smap is None:
        return []
    ranges = smap.stable_ranges_deg()
    slopes = sorted({p.slope_deg for p in smap.points})
    if ranges:
        where = ", ".join(f"from {a:.2f}° to {b:.2f}°" if a != b else f"at {a:.2f}°"
                          for a, b in ranges)
        text = f"walks stably on slopes {where}"
    else:
        text = f"walks stably on no slope in {slopes[0]:.2f}° to {slopes[-1]:.2f}°"
    events = "; ".join(smap.events)
    return [("slope map", text + (f" ({events})" if events else ""))]


def _period_two_rows(record: dict[str, Any]) -> list[Row]:
    """Return the period-2 search's row, when there was one (flip-unstable period-1 gait)."""
    if not record:
        return []
    if not record["found"]:
        return [("period-2 gait", f"none: {record.get('reason', '')}")]
    lengths = " and ".join(f"{v:.3f} m" for v in record["step_lengths_m"])
    verdict = "stable" if record["stable"] else "unstable"
    return [("period-2 gait",
             f"{verdict}: steps {lengths}, max |λ| {record['max_abs_multiplier']:.3g}")]


def design_rows(design: Any) -> list[Row]:
    """Return the designed foot's rows (`dynamics.design.FootDesign`)."""
    s = design.summary
    cost = (f"{s['evaluations']} limit cycles, {s['map_calls']} map calls, "
            f"{s['seconds']:.1f} s")
    if not design.found:
        return [("designed foot", f"none: {design.reason}"), ("design cost", cost)]
    gait = design.gait
    anchor = s.get("anchor", {})
    return [
        ("designed foot",
         f"stable: max |λ| {gait.max_abs_multiplier:.3f} (target ≤ "
         f"{s['target_max_abs_multiplier']:g}), {gait.converged} of {gait.starts} perturbed "
         f"starts converged, friction ratio {gait.max_friction_ratio:.3f}"),
        ("designed foot path error",
         f"RMS {_mm(s['path_rmse_m'])}, max {_mm(s['max_path_error_m'])} from the measured "
         f"path (towards a {anchor.get('radius_m', float('nan')):g} m rocker)"),
        ("designed foot gait", f"step {gait.step_length_m:.3f} m / {gait.step_period_s:.3f} s"),
        ("design cost", cost),
    ]


ROWS: dict[str, Callable[[Any], list[Row]]] = {
    "keypoints": keypoints_rows,
    "trajectory": trajectory_rows,
    "foot": foot_rows,
    "gait": gait_rows,
    "design": design_rows,
}


def stage_rows(result: RunResult, known: Mapping[str, list[Row]] | None = None
               ) -> dict[str, list[Row]]:
    """Return each stage's summary rows, in table order.

    ``known``: rows already known for some stages (the last report's, for a stage whose
    output and code did not change: `pipeline.report`); those stages' artifacts are not loaded.
    """
    known = known or {}
    return {name: list(known[name]) if name in known else make(result.artifact(name))
            for name, make in ROWS.items() if result.has(name)}


def summary_rows(result: RunResult, known: Mapping[str, list[Row]] | None = None) -> list[Row]:
    """Return the summary rows of every stage of the run, then where the files are."""
    rows = [row for rows in stage_rows(result, known).values() for row in rows]
    return [*rows, ("files", str(result.run_dir))]


def markdown_table(rows: list[Row]) -> str:
    """Render rows as a two-column Markdown table (pipes in cells escaped)."""

    def cell(text: str) -> str:
        return text.replace("|", PIPE_ESCAPE)

    lines = ["| quantity | value |", "|---|---|"]
    lines += [f"| {cell(a)} | {cell(b)} |" for a, b in rows]
    return "\n".join(lines)

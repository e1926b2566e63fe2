"""Which figures a run gets, from which artifacts, and where they are written.

Each figure module offers one function that takes artifacts only; the adapters here pick the
artifacts out of a `RunResult` (loading cached ones on demand).
"""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pipeline.cache import (
    MANIFEST_NAME,
    canonical_json,
    combined_hash,
    file_fingerprint,
    read_manifest_file,
    sha256_text,
)
from pipeline.runner import RunResult, StageRecord
from pipeline.stages import smoothed_tracks, view_filter

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from pipeline.figures.fig4_stance import StanceWindow

# The figure modules (matplotlib, OpenCV for Fig. 4's frames) are imported where a figure is
# drawn: a run whose figures are all unchanged copies them without importing matplotlib.


@dataclass(frozen=True)
class FigureSpec:
    """One figure: file name, caption, stages needed, the adapter drawing it.

    ``optional``: stages it reads when present (part of its key).
    """

    filename: str
    caption: str
    needs: tuple[str, ...]
    draw: Callable[[RunResult, Path | None], Figure]
    optional: tuple[str, ...] = ()


def middle_stance(trajectories: Any) -> StanceWindow:
    """Return the stance drawn in Fig. 4: the middle one of the sequence."""
    from pipeline.figures.fig4_stance import StanceWindow

    stance = trajectories.stances[len(trajectories.stances) // 2]
    return StanceWindow(stance.leg, float(stance.t_s[0]), float(stance.t_s[-1]))


def stance_tracks(result: RunResult) -> Any:
    """Return the track the trajectory stage used: the keypoints artifact with its low-pass."""
    tracks = result.artifact("keypoints")
    filter_params = result.stages["trajectory"].params["filter"]
    # a cut-off the stage accepted, or the default it lowered for this rate (`view_filter`)
    return smoothed_tracks(tracks, view_filter(filter_params, tracks.rate_hz))


def draw_fig4(result: RunResult, video: Path | None) -> Figure:
    """Fig. 4 from the keypoints and trajectory artifacts (over the video when given)."""
    from pipeline.figures.fig4_stance import figure_stance, select_frames
    from pipeline.figures.video_frames import read_frames

    tracks = stance_tracks(result)
    window = middle_stance(result.artifact("trajectory"))
    backgrounds = None
    if video is not None:
        backgrounds = read_frames(video, tracks.frame[select_frames(tracks.t_s, window)])
    return figure_stance(tracks, window, backgrounds)


def draw_fig5(result: RunResult, _: Path | None) -> Figure:
    """Fig. 5 from the foot artifact, with the stances' spread when the trajectory ran."""
    from pipeline.figures.fig5_foot import figure_foot

    spread = result.artifact("trajectory").mean if result.has("trajectory") else None
    return figure_foot(result.artifact("foot"), spread)


def draw_fig6(result: RunResult, _: Path | None) -> Figure:
    """Fig. 6 from the gait artifact."""
    from pipeline.figures.fig6_convergence import figure_convergence

    return figure_convergence(result.artifact("gait"))


def draw_fig7(result: RunResult, _: Path | None) -> Figure:
    """Fig. 7 from the gait artifact."""
    from pipeline.figures.fig7_forces import figure_forces

    return figure_forces(result.artifact("gait"))


def draw_slope_map(result: RunResult, _: Path | None) -> Figure:
    """Draw the slope map from the gait artifact (a message figure without one)."""
    from pipeline.figures.fig_slope_map import figure_slope_map

    return figure_slope_map(getattr(result.artifact("gait"), "slope_map", None))


def draw_design(result: RunResult, _: Path | None) -> Figure:
    """Draw the design figure from the design and foot artifacts."""
    from pipeline.figures.fig_design import figure_design

    return figure_design(result.artifact("design"), result.artifact("foot").profile)


def figure_specs() -> list[FigureSpec]:
    """Return the figures in report order (Figs. 4–7)."""
    return [
        FigureSpec(
            "fig4_stance.png",
            "Fig. 4. Selected frames of one stance: stance leg cyan, "
            "swing leg blue, ankle path red.",
            ("keypoints", "trajectory"),
            draw_fig4,
        ),
        FigureSpec(
            "fig5_foot.png",
            "Fig. 5. (a) The foot's points. (b) The ankle path of the "
            "foot rolling over the stance and over the full rotation, against the "
            "measured one.",
            ("foot",),
            draw_fig5,
            ("trajectory",),
        ),
        FigureSpec(
            "fig6_convergence.png",
            "Fig. 6. Leg 0's angle against its rate over the steps from each perturbed start.",
            ("gait",),
            draw_fig6,
        ),
        FigureSpec(
            "fig7_forces.png",
            "Fig. 7. Ground reaction forces of one foot over five "
            "steps and the friction ratio against μ.",
            ("gait",),
            draw_fig7,
        ),
        FigureSpec(
            "slope_map.png",
            "Slope map. Largest Floquet multiplier and step length of the gait against the "
            "floor slope; stable slopes shaded, the study slope marked.",
            ("gait",),
            draw_slope_map,
        ),
        FigureSpec(
            "design.png",
            "Foot design. (a) The fitted and the designed foot. (b) Their ankle paths against the "
            "measured one. (c) The trade-off between path error and stability (max |λ|), the "
            "design starred.",
            ("foot", "design"),
            draw_design,
        ),
    ]


FIGURES_VERSION = "2"
"""Part of every figure's key: bump it when a figure's drawing changes (2: content hashes)."""

PROVENANCE_KEYS = frozenset({"seconds", "search", "map_calls", "attempts", "warm_start"})
"""JSON keys that say how a result was reached, not what it is: the timings (``search.seconds``,
``slope_map.seconds``), the limit-cycle search's record (``gait.json`` ``search``), map-call and
attempt counts and whether a previous run's orbit was the start. A recomputed gait started from
the previous run's orbits gives the same numbers by another route (the search's 46 map calls
become 1, the slope map's 513 become 286): these keys differ, and no figure draws them."""


def figure_key(result: RunResult, spec: FigureSpec, video: Path | None) -> str:
    """Return one figure's cache key: its stages' content hashes (and the video for Fig. 4)."""
    payload = {"version": FIGURES_VERSION, "figure": spec.filename,
               "stages": {name: content_hash(result.records[name])
                          for name in (*spec.needs, *spec.optional) if result.has(name)},
               "video": None if video is None or "keypoints" not in spec.needs
               else file_fingerprint(video)}
    return sha256_text(canonical_json(payload))


def content_hash(record: StageRecord) -> str:
    """Return a stage's output hash with the `PROVENANCE_KEYS` left out of its JSON files.

    A ``--force``d stage that computes the same numbers again differs from its previous
    output only in how long it took and by which route; its figures are then copied, not
    redrawn. Falls back to
    the recorded output hash when the folder's manifest is not that record's.
    """
    manifest = read_manifest_file(record.folder / MANIFEST_NAME)
    if manifest is None or manifest.get("output_hash") != record.output_hash:
        return record.output_hash
    files = dict(manifest["files"])
    for name in (n for n in files if n.endswith(".json")):
        text = (record.folder / name).read_text(encoding="utf-8")
        files[name] = sha256_text(canonical_json(_without_provenance(json.loads(text))))
    return combined_hash(files)


def _without_provenance(value: Any) -> Any:
    """Return a parsed JSON value without its `PROVENANCE_KEYS` (at any depth)."""
    if isinstance(value, dict):
        return {k: _without_provenance(v) for k, v in value.items() if k not in PROVENANCE_KEYS}
    if isinstance(value, list):
        return [_without_provenance(v) for v in value]
    return value


def render_figures(result: RunResult, folder: Path, *, video: Path | None,
                   previous: Mapping[str, str] | None = None
                   ) -> tuple[list[tuple[str, str]], dict[str, str]]:
    """Draw every figure whose stages ran into ``folder`` (reusing unchanged ones).

    ``previous``: the last report's intact figures, file name → key
    (`pipeline.report.previous_figures`); a figure whose key is unchanged is copied from
    ``result.run_dir`` instead of redrawn (``--force gait`` redraws only the gait's figures).

    Returns
    -------
    written : list of (str, str)
        (filename, caption) pairs in report order.
    keys : dict of str to str
        Each written figure's key (``report.json`` ``figure_keys``).
    """
    written: list[tuple[str, str]] = []
    keys: dict[str, str] = {}
    old = previous or {}
    for spec in figure_specs():
        if not all(result.has(name) for name in spec.needs):
            continue
        key = figure_key(result, spec, video)
        if old.get(spec.filename) == key:
            shutil.copyfile(result.run_dir / spec.filename, folder / spec.filename)
        else:
            from pipeline.figures.style import save_png

            save_png(spec.draw(result, video), folder / spec.filename)
        written.append((spec.filename, spec.caption))
        keys[spec.filename] = key
    return written, keys

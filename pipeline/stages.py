"""The four stages of a run (DESIGN §1, §7); their config tables bind in `pipeline.stage_tables`.

``keypoints`` (OpenPose folder → `keypoints.KeypointTracks`), ``trajectory`` (→
`keypoints.StanceTrajectories`), ``foot`` (→ `footdesign.FootFit`, or the user's foot with
``--foot``) and ``gait`` (→ `dynamics.GaitStudy`). Each stage's parameters are the packages' own
parameter dataclasses, bound from its config table (`pipeline.config.bind_table`).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from dynamics import CompliantBiped, SearchSettings, find_limit_cycle, study_gait
from dynamics.design import SlopeMapSettings, serial_map, slope_map
from dynamics.design.gait_analysis import GaitAnalysis
from footdesign import FootProfile
from keypoints import FilterParams, ParameterError
from pipeline.design_stage import (  # noqa: F401 (DESIGN_PHASES, reference_path: public here)
    DESIGN_PHASES,
    load_foot_design,
    reference_path,
    run_design,
)
from pipeline.errors import ConfigError
from pipeline.params import GaitParams
from pipeline.runner import PREVIOUS, ProgressFn, Stage
from pipeline.sources import StageInputs, file_sources, input_sources
from pipeline.stage_tables import bind_stage, table_types, table_where
from pipeline.warm_start import PreviousGait, previous_gait

if TYPE_CHECKING:  # the earlier stages' and the design's computations: imported where they run
    from dynamics.design import FootDesign
    from footdesign import FootFit
    from keypoints import KeypointTracks, StanceTrajectories  # pandas: where they are read

MapFn = Any
"""A ``map``-like callable (`pipeline.executor.JobRunner.map`)."""

Inputs = Mapping[str, Any]
"""The artifacts of the stages a stage needs, by stage name (typed where they are read)."""

GAIT_PHASES = 4
"""`dynamics.study_gait` reports three phases: limit cycle, perturbed starts, forces (and the
period-2 search, when it runs, with the bar already full); the slope map is the fourth."""
# Each stage's version is part of its cache key: bump it when its output changes
# (the history: docs/ARCHITECTURE.md, "Stage versions").
VERSIONS = {"keypoints": "12", "trajectory": "20", "foot": "13", "foot-given": "2",
            "gait": "20", "design": "4"}


def build_stages(
    inputs: StageInputs,
    tables: Mapping[str, Any],
    overrides: Mapping[str, Any],
    map_fn: MapFn | None = None,
    thread_map_fn: MapFn | None = None,
) -> list[Stage]:
    """Return the stages of a run: all four, or ``foot`` (given) and ``gait`` with ``--foot``.

    Then ``design`` when ``[design] enabled`` (or ``--design``); ``map_fn`` runs the design's
    independent jobs (`pipeline.executor.JobRunner.map`; default: in this process) and
    ``thread_map_fn`` the slope map's two directions (`JobRunner.thread_map`; default: ``map_fn``).
    """

    def bind(name: str, types: Mapping[str, type]) -> dict[str, Any]:
        return bind_stage(name, types, tables, overrides, inputs.config_path)

    types = table_types(foot_given=inputs.foot_csv is not None)
    gait_params = bind("gait", types["gait"])
    gait = gait_stage(gait_params, thread_map_fn or map_fn or serial_map)
    design_params = bind("design", types["design"])
    design = ([design_stage(design_params | gait_params, map_fn or serial_map)]
              if design_params["design"].enabled else [])
    if inputs.foot_csv is not None:
        for name in ("keypoints", "trajectory", "foot"):
            if tables.get(name):
                warnings.warn(f"--foot: the [{name}] config table is ignored", stacklevel=2)
        return [given_foot_stage(inputs.foot_csv), gait, *design]
    assert inputs.keypoint_dir is not None
    return [
        keypoints_stage(inputs.keypoint_dir, inputs.video, bind("keypoints", types["keypoints"])),
        trajectory_stage(
            bind("trajectory", types["trajectory"]), table_where("trajectory", inputs.config_path),
            cutoff_given="cutoff_hz" in tables.get("trajectory", {}),
        ),
        foot_stage(bind("foot", types["foot"])),
        gait,
        *design,
    ]


def keypoints_stage(folder: Path, video: Path | None, params: dict[str, Any]) -> Stage:
    """OpenPose folder or TRC / C3D file → the walker's cleaned track (`track_square_walker`)."""

    def compute(_: Inputs, p: dict[str, Any], progress: ProgressFn) -> KeypointTracks:
        from keypoints import read_input
        from keypoints.stage import track_square_walker

        raw = read_input(folder, p["read"], video=video, progress=progress)
        return track_square_walker(raw, p["clean"])

    return _stage(
        "keypoints", params, compute, load_tracks_artifact,
        sources=lambda: input_sources(folder, video),
    )  # fmt: skip


def load_tracks_artifact(directory: Path) -> KeypointTracks:
    """Read the ``keypoints/`` artifact (`keypoints.KeypointTracks.load`, imported on first use).

    Its module reads CSV with pandas: a ``--force gait`` run, whose report takes the keypoints
    rows from the last report (`pipeline.report`), does not import it.
    """
    from keypoints import KeypointTracks

    return KeypointTracks.load(directory)


def load_trajectories(directory: Path) -> StanceTrajectories:
    """Read the ``trajectory/`` artifact (`keypoints.StanceTrajectories.load`, on first use)."""
    from keypoints import StanceTrajectories

    return StanceTrajectories.load(directory)


def trajectory_stage(params: dict[str, Any], where: str = "[trajectory]", *,
                     cutoff_given: bool = True) -> Stage:
    """Walker track (not low-passed) → forward-walking stances and their mean in metres.

    Stances are smoothed within themselves only (`keypoints.trajectory.rigid_foot`), never
    across a heel strike or toe-off. The ``filter`` keys still shape Fig. 4's whole-track view;
    ``where`` prefixes a filter error (the cut-off not below the Nyquist frequency), checked
    here so that a bad table fails like the table's other errors. A default cut-off
    (``cutoff_given`` false) that a clip's frame rate cannot carry (6 Hz at ≤ 12 fps) is lowered
    for the view instead, with a warning (`view_filter`).
    """

    def compute(inputs: Inputs, p: dict[str, Any], progress: ProgressFn) -> StanceTrajectories:
        from keypoints import extract_trajectories

        tracks: KeypointTracks = inputs["keypoints"]
        view = p["filter"] if cutoff_given else view_filter(p["filter"], tracks.rate_hz)
        if view != p["filter"]:
            warnings.warn(f"{where}: Fig. 4's whole-track low-pass at {view.cutoff_hz:g} Hz, not "
                          f"the default {p['filter'].cutoff_hz:g} Hz: the {tracks.rate_hz:g} fps "
                          "clip cannot carry it (the stances are not filtered)", stacklevel=2)
        smoothed_tracks(tracks, view, where)  # reject a bad filter table
        return extract_trajectories(tracks, p["stances"])

    return _stage("trajectory", params, compute, load_trajectories, needs=("keypoints",))


def view_filter(filter_params: FilterParams, rate_hz: float) -> FilterParams:
    """Return the filter, its Butterworth cut-off lowered to 0.4 ``rate_hz`` if not below Nyquist.

    Unchanged when the cut-off is below the Nyquist frequency ``rate_hz / 2`` or the filter is
    not a Butterworth; else 0.8 of Nyquist (a cut-off the stage accepted is kept as it is).
    """
    if filter_params.filter != "butterworth" or filter_params.cutoff_hz < 0.5 * rate_hz:
        return filter_params
    return replace(filter_params, cutoff_hz=0.4 * rate_hz)


def smoothed_tracks(
    tracks: KeypointTracks, filter_params: FilterParams, where: str = "[trajectory]"
) -> KeypointTracks:
    """Low-pass the keypoints artifact (`keypoints.smooth_tracks`), as the trajectory stage does.

    Its `keypoints.ParameterError` (the cut-off not below the Nyquist frequency) becomes a
    `ConfigError` prefixed with ``where``. Fig. 4 draws the track this returns.
    """
    from keypoints import smooth_tracks

    try:
        return smooth_tracks(tracks, filter_params)
    except ParameterError as error:
        raise ConfigError(f"{where}: {error}") from None


def foot_stage(params: dict[str, Any]) -> Stage:
    """Every stance → the convex foot they roll, its uncertainty and plausibility.

    `footdesign.fit_foot_stances` (paper Sec. III.C; issue 9: joint, robust, smoothed by
    leave-one-stance-out cross-validation, a stance bootstrap, human references). The
    keypoints stage's non-square-pixel note (`GEOMETRY_NOTE_PREFIXES`) is passed on as a data
    note: it keeps ``confidence`` from ``"good"``.
    """

    def compute(inputs: Inputs, p: dict[str, Any], progress: ProgressFn) -> FootFit:
        from footdesign import fit_foot_stances
        from footdesign.plausibility_noise import stance_keypoint_noise_m

        trajectories: StanceTrajectories = inputs["trajectory"]
        notes = tuple(n for n in inputs["keypoints"].info.source_notes
                      if n.startswith(GEOMETRY_NOTE_PREFIXES))
        noise = stance_keypoint_noise_m([float(e.get("noise_sd_m", math.nan))
                                         for e in trajectories.info.stance_events])
        return fit_foot_stances(trajectories.stances, p["fit"], plausibility=p["plausibility"],
                                data_notes=notes, keypoint_noise_m=noise)

    return _stage("foot", params, compute, load_foot_fit, needs=("keypoints", "trajectory"))


#: ``tracks.json`` ``source_notes`` that say the keypoints' geometry is bent or was unbent only
#: as well as an estimate (`keypoints.stage`: pixels estimated non-square, left as read or x
#: divided by the estimate); the foot stage's data notes.
GEOMETRY_NOTE_PREFIXES = ("pixels look non-square", "pixels estimated non-square")


def load_foot_fit(directory: Path) -> FootFit:
    """Read the ``foot/`` artifact (`footdesign.FootFit.load`, imported on first use)."""
    from footdesign import FootFit

    return FootFit.load(directory)


def given_foot_stage(path: Path) -> Stage:
    """``--foot FOOT.csv`` → the same ``foot/`` files for a foot the user designed."""

    def compute(_: Inputs, __: object, progress: ProgressFn) -> FootFit:
        from footdesign import FootFit

        return FootFit.from_profile(FootProfile.from_csv(path), source=str(path))

    return _stage(
        "foot",
        {},
        compute,
        load_foot_fit,
        version_of="foot-given",
        sources=lambda: file_sources(path, "foot_csv"),
    )


def gait_stage(params: dict[str, Any], map_fn: MapFn = serial_map) -> Stage:
    """Foot → the biped's gait study (`dynamics.study_gait`, Sec. IV) and its slope map.

    ``map_fn`` runs the slope map's two directions (results do not depend on it).
    """

    def compute(inputs: Inputs, p: dict[str, Any], progress: ProgressFn) -> GaitAnalysis:
        study: GaitParams = p["study"]
        foot: FootFit = inputs["foot"]
        warm = inputs.get(PREVIOUS) if study.warm_start else None
        return analyse_gait(foot.profile, study, p.get("search"), progress, map_fn,
                            warm_start=warm)

    return _stage("gait", params, compute, GaitAnalysis.load, needs=("foot",),
                  warm_start=previous_gait)


def analyse_gait(foot: FootProfile, study: GaitParams, search: SearchSettings | None,
                 progress: ProgressFn, map_fn: MapFn = serial_map, *,
                 warm_start: PreviousGait | None = None) -> GaitAnalysis:
    """Study the gait of ``foot`` and map it over the slope (the ``gait/`` artifact).

    The study (`dynamics.study_gait`: the perturbed walks, the forces, the period-2 search)
    runs in a thread of its own beside the slope map, whose period-1 chains do not need it;
    the slope map's period-2 rows wait for its period-2 record (`dynamics.design.slope_map`,
    a `PeriodTwoSource`). The integrator releases the GIL, and each part is a pure function
    of its inputs: the artifact is the one the parts give one after the other. ``warm_start``
    (a previous run's orbits, `pipeline.warm_start`) is where the search's Newton starts first,
    the study's period-2 Newton (the slope map's period-2 rows wait for its orbit) and each
    period-1 row of the slope map found there (`slope_map(..., warm_rows=)`).
    """
    walker = CompliantBiped(**study.biped_kwargs())
    phases = iter(range(1, GAIT_PHASES + 1))
    progress(0, GAIT_PHASES)
    cycle = find_limit_cycle(walker, foot, settings=search,
                             warm_start=None if warm_start is None else warm_start.fixed_point)
    with ThreadPoolExecutor(max_workers=1) as pool:
        running = pool.submit(
            study_gait, walker, foot, cycle=cycle, settings=search,
            progress=lambda _message: progress(next(phases, GAIT_PHASES), GAIT_PHASES),
            period_two_start=None if warm_start is None else warm_start.period_two,
            **study.study_kwargs(),
        )  # fmt: skip

        def period_two() -> tuple[dict[str, Any], Any]:
            done = running.result()
            return done.period_two, done.period_two_matrix

        smap = slope_map(walker, foot, cycle, settings=slope_map_settings(study), search=search,
                         map_fn=map_fn, period_two=period_two if study.period_two else None,
                         warm_rows=() if warm_start is None else warm_start.slope_map_rows,
                         warm_foot="" if warm_start is None else warm_start.slope_map_foot)
        result = running.result()
    progress(GAIT_PHASES, GAIT_PHASES)
    return GaitAnalysis.of(result, smap)


def slope_map_settings(study: GaitParams) -> SlopeMapSettings:
    """Return the slope map's grid and friction check from the ``[gait]`` table."""
    return SlopeMapSettings(
        slope_range_deg=study.slope_map_deg, points=study.slope_map_points,
        period_two=study.period_two, friction_coefficient=study.friction_coefficient,
        friction_normal_fraction=study.friction_normal_fraction,
    )  # fmt: skip


def design_stage(params: dict[str, Any], map_fn: MapFn) -> Stage:
    """Foot and gait → the foot designed to walk stably (`dynamics.design.design_and_check`)."""

    def compute(inputs: Inputs, p: dict[str, Any], progress: ProgressFn) -> FootDesign:
        foot: FootFit = inputs["foot"]
        gait: GaitAnalysis = inputs["gait"]
        return run_design(foot, gait, p, map_fn, progress)

    return _stage("design", params, compute, load_foot_design, needs=("foot", "gait"))


def _stage(
    name: str,
    params: Any,
    compute: Any,
    load: Any,
    *,
    version_of: str | None = None,
    **extra: Any,
) -> Stage:
    """Return a `Stage` named ``name`` at its version in `VERSIONS`."""
    version = VERSIONS[version_of or name]
    return Stage(name=name, version=version, params=params, compute=compute, load=load, **extra)

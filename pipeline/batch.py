"""Many trials at once: ``run-pipeline A/ B/ C.trc`` or ``--batch trials.csv`` (issue 12 item 3).

Each trial is its own cached run under ``data/<name>/`` (`pipeline.study.run_study`, so a trial
done before costs nothing); the trials run where a `pipeline.executor.JobRunner` puts them (in
this process, ``--workers N`` spawned processes, or a Dask scheduler). A failing trial keeps its
one-line error and does not stop the others. ``data/batch.csv`` holds one row per trial in the
order given (DESIGN §7), read back from each run's files, so that it is the same whether a trial
was computed now, taken from the cache, or computed on another machine; ``data/batch.md``
shows the table and the figure overlaying the trials' feet and mean ankle paths.
"""

from __future__ import annotations

import json
import math
import warnings
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import pandas as pd

from pipeline.console import ConsoleReporter
from pipeline.errors import PipelineError, describe_error, user_error_types
from pipeline.executor import JobRunner
from pipeline.study import RunRequest, run_name, run_study

BATCH_CSV = "batch.csv"
BATCH_MD = "batch.md"
BATCH_PNG = "batch.png"
COLUMNS = ("name", "stances", "foot_length_m", "ankle_height_m", "rollover_radius_m",
           "fit_rmse_m", "plausible", "gait_found", "stable", "max_abs_multiplier",
           "step_length_m", "speed_m_s", "max_friction_ratio", "error", "confidence")
GAIT_KEYS = ("found", "stable", "max_abs_multiplier", "step_length_m", "speed_m_s",
             "max_friction_ratio")
SHEET_COLUMNS = ("path", "name", "fps", "leg_length_m")
FLOAT_FORMAT = "%.9g"


@dataclass(frozen=True)
class TrialOutcome:
    """One trial's row of ``batch.csv`` and the warnings it raised (printed by the parent)."""

    row: dict[str, Any]
    warnings: tuple[str, ...] = ()


def read_sheet(path: Path, template: RunRequest) -> list[RunRequest]:
    """Read ``--batch trials.csv``: columns ``path`` and optional ``name, fps, leg_length_m``.

    Relative paths are relative to the sheet's folder; an empty cell means "as on the command
    line". `PipelineError` names the sheet and the problem.
    """
    try:
        sheet = pd.read_csv(path, dtype={"path": str, "name": str}, skipinitialspace=True)
    except (OSError, ValueError) as error:
        raise PipelineError(f"--batch {path}: cannot read ({type(error).__name__})") from None
    unknown = sorted(set(sheet.columns) - set(SHEET_COLUMNS))
    if "path" not in sheet.columns or unknown:
        raise PipelineError(f"--batch {path}: columns must be path and optional name, fps, "
                            f"leg_length_m (found {', '.join(map(str, sheet.columns))})")
    records = [{str(k): v for k, v in row.items()} for row in sheet.to_dict("records")]
    return [_sheet_request(row, path, line + 2, template) for line, row in enumerate(records)]


def _sheet_request(row: dict[str, Any], sheet: Path, line: int, template: RunRequest
                   ) -> RunRequest:
    """One sheet row as a run request (``line`` numbers the CSV's lines for messages)."""
    given = {k: v for k, v in row.items() if not (isinstance(v, float) and math.isnan(v))}
    if not str(given.get("path", "")).strip():
        raise PipelineError(f"--batch {sheet}: line {line} has no path")
    target = Path(str(given["path"]).strip())
    numbers: dict[str, float] = {}
    for column, field in (("fps", "fps_hz"), ("leg_length_m", "leg_length_m")):
        if column in given:
            try:
                numbers[field] = float(given[column])
            except ValueError:
                raise PipelineError(f"--batch {sheet}: line {line}: {column} "
                                    f"{given[column]!r} is not a number") from None
    name = str(given["name"]).strip() if "name" in given else None
    return replace(template, keypoint_dir=target if target.is_absolute() else sheet.parent / target,
                   name=name, fps_hz=numbers.get("fps_hz", template.fps_hz),
                   leg_length_m=numbers.get("leg_length_m", template.leg_length_m))


def trial_requests(inputs: list[Path], template: RunRequest) -> list[RunRequest]:
    """One request per input path, otherwise as on the command line (``--name`` not allowed)."""
    if template.name is not None:
        raise PipelineError("--name names one run: give names in a --batch sheet instead")
    return [replace(template, keypoint_dir=path) for path in inputs]


def check_names(requests: list[RunRequest]) -> list[str]:
    """Return the trials' run names; `PipelineError` if two trials would share a folder."""
    names = [run_name(r) for r in requests]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise PipelineError(f"several trials are named {', '.join(twice)}: give each a name "
                            "(the name column of a --batch sheet)")
    return names


def absolute_paths(request: RunRequest) -> RunRequest:
    """Return the request with absolute paths: a Dask worker may run in another folder."""
    def absolute(path: Path | None) -> Path | None:
        return None if path is None else path.absolute()

    return replace(request, keypoint_dir=absolute(request.keypoint_dir),
                   data_dir=request.data_dir.absolute(), config=absolute(request.config),
                   foot_csv=absolute(request.foot_csv), video=absolute(request.video))


def run_trial(request: RunRequest) -> TrialOutcome:
    """Run one trial quietly and return its row (a job: top level, picklable, never raises).

    A user error becomes the row's one-line ``error``; so does an unexpected exception
    (prefixed ``internal error``), so that one bad trial cannot stop a batch.
    """
    name = run_name(request)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("default")
        try:
            run_study(request, ConsoleReporter(quiet=True))
            error = ""
        except user_error_types() as failure:
            error = describe_error(failure)
        except Exception as failure:  # noqa: BLE001 - a bug in one trial must not sink the batch
            error = f"internal error: {type(failure).__name__}: {describe_error(failure)}"
    messages = tuple(f"{name}: {w.message}" for w in caught if issubclass(w.category, UserWarning))
    return TrialOutcome(row=trial_row(request.data_dir / name, name, error), warnings=messages)


def _json(path: Path) -> dict[str, Any]:
    """Return a result file's JSON object, empty when the stage did not run (or failed)."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def _foot_geometry(foot_csv: Path) -> dict[str, float]:
    """Foot length (heel-to-toe x extent) and ankle height (−lowest y) from ``foot.csv``."""
    try:
        xy = pd.read_csv(foot_csv)
    except (OSError, ValueError):
        return {}
    return {"foot_length_m": float(xy["x_m"].max() - xy["x_m"].min()),
            "ankle_height_m": float(-xy["y_m"].min())}


def _stance_count(stances_csv: Path) -> int | None:
    try:
        return int(pd.read_csv(stances_csv, usecols=["stance"])["stance"].nunique())
    except (OSError, ValueError):
        return None


def trial_row(run_dir: Path, name: str, error: str = "") -> dict[str, Any]:
    """Read one trial's ``batch.csv`` row from its run folder (None where a stage did not run).

    The plausibility keys of ``foot/fit.json`` (DESIGN §7) are used when present; the foot
    length and ankle height are otherwise measured on ``foot/foot.csv`` with the same
    definitions.
    """
    row: dict[str, Any] = dict.fromkeys(COLUMNS)
    row.update(name=name, error=error, stances=_stance_count(run_dir / "trajectory" /
                                                             "stances.csv"))
    fit = _json(run_dir / "foot" / "fit.json")
    if fit:
        row.update(_foot_geometry(run_dir / "foot" / "foot.csv"))
        for key in ("foot_length_m", "ankle_height_m", "rollover_radius_m", "plausible",
                    "confidence"):
            if fit.get(key) is not None:
                row[key] = fit[key]
        row["fit_rmse_m"] = fit.get("rmse_m")
    gait = _json(run_dir / "gait" / "gait.json")
    for key in GAIT_KEYS:
        row["gait_found" if key == "found" else key] = gait.get(key)
    return row


def write_table(data_dir: Path, rows: list[dict[str, Any]]) -> Path:
    """Write ``data/batch.csv`` (columns `COLUMNS`, trials in the order given)."""
    data_dir.mkdir(parents=True, exist_ok=True)
    path = data_dir / BATCH_CSV
    pd.DataFrame(rows, columns=list(COLUMNS)).to_csv(path, index=False, float_format=FLOAT_FORMAT)
    return path


def run_batch(requests: list[RunRequest], *, workers: int = 1, scheduler: Any = None,
              reporter: ConsoleReporter | None = None) -> list[dict[str, Any]]:
    """Run the trials, write ``batch.csv`` and ``batch.md`` (with its figure) in the data folder.

    Returns
    -------
    list of dict
        The rows of ``batch.csv``.
    """
    reporter = reporter or ConsoleReporter(quiet=True)
    if not requests:
        raise PipelineError("no trial to run")
    check_names(requests)
    requests = [absolute_paths(r) for r in requests]
    data_dir = requests[0].data_dir
    with JobRunner(workers=workers, scheduler=scheduler) as jobs:
        reporter.info(f"{len(requests)} trials on {jobs.description}")
        outcomes = jobs.map(run_trial, requests)
    for outcome in outcomes:
        for message in outcome.warnings:
            reporter.warn(message)
        if outcome.row["error"]:
            reporter.warn(f"trial {outcome.row['name']} failed: {outcome.row['error']}")
    rows = [o.row for o in outcomes]
    write_table(data_dir, rows)
    write_batch_report(data_dir, rows)
    return rows


def write_batch_report(data_dir: Path, rows: list[dict[str, Any]]) -> Path:
    """Write ``batch.md``: the table and the overlay of the trials' feet and ankle paths."""
    from pipeline.figures.batch_overlay import figure_batch  # matplotlib: only when drawing
    from pipeline.figures.style import save_png

    done = [data_dir / r["name"] for r in rows if not r["error"]]
    save_png(figure_batch(done), data_dir / BATCH_PNG)
    table = pd.DataFrame(rows, columns=list(COLUMNS)).fillna("")
    lines = ["# pose2foot batch", "", f"{len(rows)} trials, {sum(bool(r['error']) for r in rows)} "
             "failed.", "", f"![feet and ankle paths]({BATCH_PNG})", "",
             "| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(_cell(v) for v in record) + " |"
              for record in table.itertuples(index=False)]
    path = data_dir / BATCH_MD
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _cell(value: Any) -> str:
    """Format a Markdown table cell: floats to 4 significant digits, pipes escaped."""
    text = f"{value:.4g}" if isinstance(value, float) else str(value)
    return text.replace("|", "\\|")

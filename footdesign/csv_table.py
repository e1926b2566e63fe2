"""The artifacts' own CSV tables, written and read without pandas (issue 11: ``--force gait``).

The stage artifacts' CSV files (``foot/``, ``gait/``, ``design/``) were written with
``pandas.DataFrame.to_csv(index=False, float_format=...)`` and read with ``pandas.read_csv``;
importing pandas costs 0.15–0.25 s of a ``run-pipeline --force gait`` that needs neither its
parser nor its frames. `write_table` writes the same bytes (tests/pipeline/test_pl_artifact_csv.py
compares them with pandas'): a header line, one line per row, newline line ends; floats with
``float_format`` (NaN as an empty field), integers with ``str``, booleans as ``True`` /
``False``, text as it is (quoted by the csv module when it must be). `read_table` reads such a
file back as text columns; `float_column` turns one into floats (an empty field: NaN), exactly
as Python's ``float`` parses them (correctly rounded: ``%.17g`` round-trips bit for bit).

Only for files the packages wrote themselves: a user's CSV (``--foot FOOT.csv``) keeps pandas'
lenient parser and its messages (`footdesign.FootProfile.from_csv`).
"""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

Table = dict[str, list[str]]
"""A CSV file's columns, by header name, as the text of their fields (in row order)."""


def write_table(path: Path, columns: Mapping[str, Any], *, float_format: str) -> None:
    """Write ``columns`` (name → 1-D values, all one length) as ``path``, as pandas would.

    Parameters
    ----------
    path : Path
        The file (overwritten).
    columns : mapping of str to array_like, each shape (n,)
        In file order. A column's numpy dtype decides its text: floating → ``float_format % v``
        (NaN → empty), integer → ``str(v)``, bool → ``True`` / ``False``, anything else →
        ``str(v)`` (None and NaN → empty).
    float_format : str
        A %-format for floats, e.g. ``"%.10g"``.

    Raises
    ------
    ValueError
        The columns differ in length or one is not 1-D.
    """
    texts = [_column_text(name, values, float_format) for name, values in columns.items()]
    lengths = {len(t) for t in texts}
    if len(lengths) > 1:
        raise ValueError(f"{path}: columns of different lengths {sorted(lengths)}")
    with open(path, "w", encoding="utf-8", newline="") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(list(columns))
        writer.writerows(zip(*texts, strict=True))


def write_rows(path: Path, rows: Sequence[Mapping[str, Any]], names: Sequence[str], *,
               float_format: str) -> None:
    """Write a list of records (``pandas.DataFrame(rows, columns=names)``) as `write_table`.

    Each column's type is inferred as pandas infers it from the records: all bool → bool, all
    int → int, numbers (ints, floats, None) → float, else text.
    """
    columns = {name: _infer_column([row.get(name) for row in rows]) for name in names}
    write_table(path, columns, float_format=float_format)


def read_table(path: Path, names: Sequence[str] = ()) -> Table:
    """Read a CSV file written by `write_table` as text columns.

    Parameters
    ----------
    path : Path
        The file.
    names : sequence of str
        Columns that must be there.

    Raises
    ------
    ValueError
        The file is empty, a row's length differs from the header's, or a column of ``names``
        is missing (the message names the file).
    """
    with open(path, encoding="utf-8", newline="") as handle:
        reader = csv.reader(handle)
        header = next(reader, None)
        if header is None:
            raise ValueError(f"{path}: empty CSV file (no header)")
        rows = [row for row in reader if row]
    if any(len(row) != len(header) for row in rows):
        raise ValueError(f"{path}: a row has not the header's {len(header)} fields")
    missing = [name for name in names if name not in header]
    if missing:
        raise ValueError(f"{path}: missing column(s) {', '.join(missing)}")
    return {name: [row[i] for row in rows] for i, name in enumerate(header)}


def float_column(table: Table, name: str) -> NDArray[np.float64]:
    """Return a column of `read_table` as floats, shape (n,) (an empty field: NaN)."""
    return np.array([float(v) if v else math.nan for v in table[name]], dtype=float)


def float_matrix(table: Table, names: Sequence[str]) -> NDArray[np.float64]:
    """Return the columns ``names`` of `read_table` as floats, shape (n, len(names))."""
    rows = len(next(iter(table.values()), []))
    if not names:
        return np.empty((rows, 0))
    return np.column_stack([float_column(table, name) for name in names]).reshape(rows, len(names))


def _column_text(name: str, values: Any, float_format: str) -> list[str]:
    """Return one column's fields (see `write_table`)."""
    array = np.asarray(values)
    if array.ndim != 1:
        raise ValueError(f"column {name!r} must be 1-D, got shape {array.shape}")
    if array.dtype.kind == "f":
        return [float_format % v if not math.isnan(v) else "" for v in array.tolist()]
    if array.dtype.kind in "iub":
        return [str(v) for v in array.tolist()]
    return ["" if _missing(v) else str(v) for v in array.tolist()]


def _infer_column(values: list[Any]) -> Any:
    """Return a column of records as pandas types it (see `write_rows`)."""
    if values and all(isinstance(v, bool | np.bool_) for v in values):
        return np.array(values, dtype=bool)
    if values and all(isinstance(v, int | np.integer) and not isinstance(v, bool | np.bool_)
                      for v in values):
        return np.array(values, dtype=np.int64)
    if all(v is None or (isinstance(v, int | float | np.integer | np.floating)
                         and not isinstance(v, bool | np.bool_)) for v in values):
        return np.array([math.nan if v is None else float(v) for v in values], dtype=float)
    return np.array(values, dtype=object)


def _missing(value: Any) -> bool:
    """Return whether an object field is empty in pandas' output (None or a float NaN)."""
    return value is None or (isinstance(value, float) and math.isnan(value))

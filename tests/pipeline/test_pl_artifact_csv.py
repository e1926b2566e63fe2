"""The artifacts' CSV files without pandas (`footdesign.csv_table`, issue 11): the same bytes.

`write_table` / `write_rows` replace ``DataFrame.to_csv(index=False, float_format=...)`` in the
``foot/``, ``gait/`` and ``design/`` artifacts; these tests compare their bytes with pandas' on
generated columns and on the artifacts themselves (the reference writers below are the code the
artifacts used before), and read them back exactly.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dynamics.analysis.study_artifact import FORCE_COLUMNS, PORTRAIT_COLUMNS, STEP_COLUMNS
from dynamics.design.gait_analysis import SLOPE_MAP_COLUMNS, GaitAnalysis
from dynamics.design.slope_map import SlopeMap
from dynamics.design.walk_point import GaitPoint
from dynamics.model.state import STATE_NAMES
from footdesign import FootFit, FootProfile
from footdesign.csv_table import float_column, float_matrix, read_table, write_rows, write_table

FORMATS = ("%.9g", "%.10g", "%.17g")
FOOT_CSV = Path(__file__).parents[1] / "dynamics" / "data" / "foot_example_human.csv"

floats = st.floats(allow_nan=True, allow_infinity=True, width=64)
texts = st.text(alphabet=st.sampled_from('ab,"\' -1.e'), max_size=6)


@settings(max_examples=60, deadline=None)
@given(n=st.integers(0, 12), data=st.data(), float_format=st.sampled_from(FORMATS))
def test_write_table_writes_pandas_bytes(tmp_path_factory, n, data, float_format):
    columns = {
        "x_m": np.array(data.draw(st.lists(floats, min_size=n, max_size=n)), dtype=float),
        "index": np.array(data.draw(st.lists(st.integers(-10**12, 10**12), min_size=n,
                                             max_size=n)), dtype=np.int64),
        "flag": np.array(data.draw(st.lists(st.booleans(), min_size=n, max_size=n)), dtype=bool),
        "label": np.array(data.draw(st.lists(texts, min_size=n, max_size=n)), dtype=object),
    }
    folder = tmp_path_factory.mktemp("csv")
    pd.DataFrame(columns).to_csv(folder / "pandas.csv", index=False, float_format=float_format)
    write_table(folder / "ours.csv", columns, float_format=float_format)
    assert (folder / "ours.csv").read_bytes() == (folder / "pandas.csv").read_bytes()


RECORDS = [
    [],
    [{"s": -6.0, "b": "period-1", "f": True, "m": 12.5, "n": None, "k": 3}],
    [{"s": -6.0, "b": "period-1", "f": True, "m": 12.5, "n": None, "k": 3},
     {"s": -5, "b": "period-2", "f": False, "m": math.nan, "n": 0.25, "k": 4}],
]


@pytest.mark.parametrize("rows", RECORDS)
def test_write_rows_types_records_as_pandas_does(tmp_path, rows):
    names = ("s", "b", "f", "m", "n", "k")
    pd.DataFrame(rows, columns=list(names)).to_csv(tmp_path / "pandas.csv", index=False,
                                                   float_format="%.10g")
    write_rows(tmp_path / "ours.csv", rows, names, float_format="%.10g")
    assert (tmp_path / "ours.csv").read_bytes() == (tmp_path / "pandas.csv").read_bytes()


@settings(max_examples=40, deadline=None)
@given(values=st.lists(floats, min_size=1, max_size=20))
def test_seventeen_digits_read_back_bit_for_bit_as_pandas_reads_them(tmp_path_factory, values):
    folder = tmp_path_factory.mktemp("read")
    path = folder / "t.csv"
    x = np.array(values, dtype=float)
    write_table(path, {"x": x, "y": -x}, float_format="%.17g")
    table = read_table(path, ("x", "y"))
    assert np.array_equal(float_column(table, "x"), x, equal_nan=True)
    theirs = pd.read_csv(path)[["x", "y"]].to_numpy(float)
    assert np.array_equal(float_matrix(table, ("x", "y")), theirs, equal_nan=True)


def test_read_table_names_the_file_and_the_problem(tmp_path):
    path = tmp_path / "t.csv"
    path.write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match=r"t\.csv: missing column\(s\) c"):
        read_table(path, ("a", "c"))
    path.write_text("a,b\n1\n")
    with pytest.raises(ValueError, match="t.csv: a row has not the header's 2 fields"):
        read_table(path)
    path.write_text("")
    with pytest.raises(ValueError, match="t.csv: empty CSV file"):
        read_table(path)
    path.write_text("a,b\n")
    assert float_matrix(read_table(path), ("a", "b")).shape == (0, 2)


def test_write_table_rejects_ragged_or_2d_columns(tmp_path):
    with pytest.raises(ValueError, match="different lengths"):
        write_table(tmp_path / "t.csv", {"a": [1.0], "b": [1.0, 2.0]}, float_format="%g")
    with pytest.raises(ValueError, match="must be 1-D"):
        write_table(tmp_path / "t.csv", {"a": np.zeros((2, 2))}, float_format="%g")


# ---------------------------------------------------------------- the artifacts' own files
def _pandas_study_csv(path: Path, data: np.ndarray, columns: tuple[str, ...],
                      ints: tuple[str, ...]) -> None:
    """The gait study's CSV writer before issue 11 (pandas)."""
    frame = pd.DataFrame(data, columns=list(columns))
    for c in ints:
        frame[c] = frame[c].astype(int)
    frame.to_csv(path, index=False, float_format="%.10g")


def _analysis(rng: np.random.Generator) -> GaitAnalysis:
    """A gait artifact with generated tables (NaN ratios, a slope with no gait)."""
    forces = rng.normal(size=(30, 5)) * [1.0, 0.0, 1e3, 1e2, 1.0]
    forces[:, 1] = rng.integers(0, 2, 30)
    forces[::4, 4] = math.nan
    steps = np.column_stack([np.repeat(np.arange(3), 2), np.tile(np.arange(2), 3),
                             rng.normal(size=(6, 12))])
    portrait = np.column_stack([np.zeros(8), np.arange(8), rng.random((8, 3))])
    points = (GaitPoint(-4.0, "period-1", True, False, 1.2, -1.2, 0.3, 1.1, 0.27, 0.4),
              GaitPoint(-3.5, "period-1", False, False, *[math.nan] * 6),
              GaitPoint(-3.5, "period-2", True, True, 0.8, 0.1, 0.31, 1.05, 0.29, 0.5))
    return GaitAnalysis(
        found=True, stable=False, reason="", fixed_point=rng.normal(size=len(STATE_NAMES)),
        multipliers=np.array([1.2 + 0.1j, 1.2 - 0.1j]), structural_multipliers=np.zeros(2),
        step_length_m=0.3, step_period_s=1.1, speed_m_s=0.27, heel_strike={"a_rad": 0.1},
        max_friction_ratio=0.4, friction_coefficient=0.6, friction_normal_threshold_n=10.0,
        slips=False, converged=2, starts=3, steps=steps, portrait=portrait, forces=forces,
        slope_map=SlopeMap(-3.0, points, ("a flip at -3.7 deg",), 12, 0.5))


def test_the_gait_files_are_the_bytes_pandas_wrote(tmp_path):
    analysis = _analysis(np.random.default_rng(11))
    analysis.save(tmp_path / "ours")
    ref = tmp_path / "pandas"
    ref.mkdir()
    _pandas_study_csv(ref / "forces.csv", analysis.forces, FORCE_COLUMNS, ("foot",))
    _pandas_study_csv(ref / "steps.csv", analysis.steps, STEP_COLUMNS, ("start", "step"))
    _pandas_study_csv(ref / "portrait.csv", analysis.portrait, PORTRAIT_COLUMNS,
                      ("start", "step"))
    assert analysis.slope_map is not None
    rows = [{**p.row(), "min_real_multiplier": p.min_real_multiplier}
            for p in analysis.slope_map.points]
    pd.DataFrame(rows, columns=list(SLOPE_MAP_COLUMNS)).to_csv(
        ref / "slope_map.csv", index=False, float_format="%.10g")
    for name in ("forces.csv", "steps.csv", "portrait.csv", "slope_map.csv"):
        assert (tmp_path / "ours" / name).read_bytes() == (ref / name).read_bytes(), name


def test_the_gait_artifact_reads_back_what_it_wrote(tmp_path):
    analysis = _analysis(np.random.default_rng(12))
    analysis.save(tmp_path)
    back = GaitAnalysis.load(tmp_path)
    for name in ("forces", "steps", "portrait"):  # %.10g: ten significant digits
        np.testing.assert_allclose(getattr(back, name), getattr(analysis, name), rtol=1e-9,
                                   atol=1e-300)
    assert back.slope_map is not None and analysis.slope_map is not None
    for ours, theirs in zip(back.slope_map.points, analysis.slope_map.points, strict=True):
        assert (ours.branch, ours.found, ours.stable) == (theirs.branch, theirs.found,
                                                          theirs.stable)
        np.testing.assert_allclose(ours.max_abs_multiplier, theirs.max_abs_multiplier,
                                   rtol=1e-9)
    back.save(tmp_path / "again")
    for name in ("forces.csv", "steps.csv", "portrait.csv", "slope_map.csv", "gait.json"):
        assert (tmp_path / "again" / name).read_bytes() == (tmp_path / name).read_bytes()


def test_the_foot_files_are_the_bytes_pandas_wrote_and_load_exactly(tmp_path):
    profile = FootProfile.from_csv(FOOT_CSV)
    fit = FootFit.from_profile(profile, source="test")
    fit.save(tmp_path)
    xy = pd.DataFrame({"x_m": profile.xy_m[:, 0], "y_m": profile.xy_m[:, 1]})
    xy.to_csv(tmp_path / "ref_foot.csv", index=False, float_format="%.9g")
    table = profile.table
    pd.DataFrame({"gamma_rad": table.gamma_rad, "rho_m": table.rho_m}).to_csv(
        tmp_path / "ref_curvature.csv", index=False, float_format="%.17g")
    from footdesign.fit.result import FULL_POINTS
    from footdesign.rollover import rollover

    full = rollover(profile, np.linspace(-0.5 * math.pi, 0.5 * math.pi, FULL_POINTS))
    full.to_frame().to_csv(tmp_path / "ref_rollover.csv", index=False, float_format="%.9g")
    for name in ("foot.csv", "curvature.csv", "rollover.csv"):
        assert (tmp_path / name).read_bytes() == (tmp_path / f"ref_{name}").read_bytes(), name
    back = FootFit.load(tmp_path).profile
    assert np.array_equal(back.table.rho_m, table.rho_m)
    assert np.array_equal(back.table.gamma_rad, table.gamma_rad)

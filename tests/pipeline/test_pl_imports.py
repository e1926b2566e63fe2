"""What a run imports: the CLI and a fully cached run stay clear of the heavy libraries.

The packages export their public names lazily (`footdesign.lazy`); these tests check that
every public name still resolves to the object its module defines, and, in a fresh
interpreter, which heavy libraries ``import pipeline.cli`` loads (none).
"""

from __future__ import annotations

import importlib
import json
import subprocess
import sys

import pytest

HEAVY = ("matplotlib", "scipy", "pandas", "numba", "dask", "distributed", "trimesh", "ezdxf",
         "c3d", "cv2", "dynamics.simulation", "footdesign.fit.core", "pipeline.stages")
"""Modules a fully cached run does not need (each costs 0.1–0.8 s to import)."""

PACKAGES = ("footdesign", "footdesign.fit", "keypoints", "dynamics", "dynamics.design")

FITTING = ("scipy.optimize", "scipy.linalg", "scipy.interpolate", "footdesign.fit.joint",
           "keypoints.trajectory.extract", "dynamics.design.result", "matplotlib")
"""What the gait stage's own modules do not need (the earlier stages' and the design's fits)."""


def loaded_after(code: str, modules: tuple[str, ...] = HEAVY) -> list[str]:
    """Return the ``modules`` a fresh interpreter holds after running ``code``."""
    probe = (f"{code}\nimport json, sys\n"
             f"print(json.dumps(sorted(m for m in {list(modules)!r} if m in sys.modules)))")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True, timeout=120)
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_importing_the_cli_loads_no_heavy_library():
    assert loaded_after("import pipeline.cli") == []


def test_the_gait_stage_imports_no_fitting_library():
    """``--force gait``: the stages module, the search's seeds and the slope map (issue 11)."""
    code = ("import pipeline.stages, dynamics.analysis.seeds, dynamics.design.slope_map; "
            "from dynamics import find_limit_cycle, study_gait")
    assert loaded_after(code, FITTING) == []


def test_importing_a_package_loads_none_of_its_modules():
    assert loaded_after("import dynamics, footdesign, keypoints; dynamics.DynamicsError") == []


@pytest.mark.parametrize("package", PACKAGES)
def test_every_public_name_resolves_to_its_module_object(package):
    pkg = importlib.import_module(package)
    table = pkg._EXPORTS
    named = [name for names in table.values() for name in names]
    eager = set(pkg.__all__) - set(named)  # imported with the package (footdesign.rollover)
    assert set(named) <= set(pkg.__all__)
    assert len(set(named)) == len(named)
    assert all(name in vars(pkg) for name in eager)
    for module, names in table.items():
        for name in names:
            assert getattr(pkg, name) is getattr(importlib.import_module(module), name)
    assert set(pkg.__all__) <= set(dir(pkg))


def test_an_unknown_name_is_an_attribute_error():
    import footdesign

    with pytest.raises(AttributeError, match="no_such_name"):
        _ = footdesign.no_such_name
    with pytest.raises(ImportError):
        exec("from dynamics import no_such_name", {})


def test_a_submodule_is_reachable_as_an_attribute():
    import footdesign

    assert footdesign.shapes is importlib.import_module("footdesign.shapes")


def test_a_name_shared_with_its_module_stays_the_function():
    importlib.import_module("footdesign.rollover")
    from footdesign import rollover

    assert callable(rollover) and rollover.__name__ == "rollover"


def test_the_figure_registry_imports_matplotlib_only_to_draw():
    # a --force gait run whose figures are unchanged copies them (registry.content_hash)
    probe = ("import sys, pipeline.figures.registry\n"
             "print(sorted(m for m in ('matplotlib', 'cv2') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True, timeout=120)
    assert out.stdout.strip() == "[]"


def test_loading_a_fitted_foot_does_not_import_the_fit():
    # The gait stage loads foot/ (FootFit.load): its FitUncertainty lives apart from the
    # bootstrap that computes it, so no solver comes along (0.69 -> 0.29 s measured).
    code = "from footdesign.fit.result import FootFit"
    assert loaded_after(code, ("scipy.optimize", "footdesign.fit.joint",
                               "footdesign.fit.bootstrap")) == []


def test_the_cli_freezes_the_collector_at_exit():
    # Py_Finalize's collection over numba's objects cost 0.25-0.35 s after --force gait
    probe = ("import atexit, gc\n"
             "atexit.register(lambda: print('frozen', gc.get_freeze_count() > 0))\n"
             "from pipeline.cli import quick_exit\n"
             "quick_exit(); quick_exit()\n"
             "print('not yet', gc.get_freeze_count())")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True, timeout=120)
    assert out.stdout.split("\n")[:2] == ["not yet 0", "frozen True"]


def test_the_stages_run_with_the_collector_paused_and_it_is_restored():
    import gc

    from pipeline.study import collector_paused

    assert gc.isenabled()
    with collector_paused():
        assert not gc.isenabled()
        left = [[]]  # an object the block leaves: frozen, not walked by the next collections
    assert gc.isenabled() and gc.get_freeze_count() > 0 and gc.is_tracked(left)
    with collector_paused():  # the next block hands the frozen objects back first
        assert gc.get_freeze_count() == 0
    gc.unfreeze()
    gc.disable()
    try:
        with collector_paused():
            pass
        assert not gc.isenabled()  # a caller's own setting is kept
    finally:
        gc.enable()
    with pytest.raises(RuntimeError), collector_paused():
        raise RuntimeError("a failing stage")
    assert gc.isenabled()


def test_the_gait_stage_and_its_artifacts_import_no_pandas():
    # --force gait: the stages, the foot artifact's reader, the gait and design artifacts'
    # readers and writers (footdesign.csv_table: pandas' bytes without pandas, issue 11)
    code = ("import pipeline.stages, pipeline.report, pipeline.figures.registry; "
            "from footdesign.fit.result import FootFit; "
            "from dynamics.design.gait_analysis import GaitAnalysis; "
            "from dynamics.design.result import FootDesign")
    assert loaded_after(code, ("pandas",)) == []

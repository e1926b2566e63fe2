"""numba's first cache load without scipy.linalg (`dynamics.model.jit`, issue 11).

Each check runs in a fresh interpreter: what is in ``sys.modules`` depends on what ran before.
"""

from __future__ import annotations

import json
import subprocess
import sys


def fresh(code: str) -> dict:
    """Run ``code`` in a fresh interpreter; return the JSON it prints last."""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=300)
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_a_kernel_runs_from_the_cache_without_importing_scipy_linalg():
    got = fresh(
        "import json, sys\n"
        "import numpy as np\n"
        "from dynamics.model.jit import preload_cython_blas\n"
        "from dynamics.model.equations import energy_k\n"
        "assert preload_cython_blas()\n"
        "from dynamics.model.models import CompliantBiped, body_vector\n"
        "q = np.array([0.0, 0.0, 0.1, 0.9, -0.1, 0.9])\n"
        "t, v, k = energy_k(body_vector(CompliantBiped()), q, np.zeros(6))\n"
        "print(json.dumps({'kinetic': t, 'blas': 'scipy.linalg.cython_blas' in sys.modules,\n"
        "                  'linalg': 'scipy.linalg' in sys.modules}))")
    assert got == {"kinetic": 0.0, "blas": True, "linalg": False}  # at rest: no kinetic energy


def test_scipy_linalg_imports_and_works_after_the_preload():
    got = fresh(
        "import json, sys\n"
        "import numpy as np\n"
        "import dynamics.model.jit as jit\n"
        "assert jit.BLAS_MODULE not in sys.modules  # importing the module preloads nothing\n"
        "assert jit.preload_cython_blas()\n"
        "preloaded = sys.modules[jit.BLAS_MODULE]\n"
        "import scipy.linalg\n"
        "from scipy.linalg import cython_blas\n"
        "a = np.array([[4.0, 1.0], [1.0, 3.0]])\n"
        "x = scipy.linalg.solve(a, np.array([1.0, 2.0]))\n"
        "print(json.dumps({'same': cython_blas is preloaded, 'x': list(x),\n"
        "                  'capi': 'dgemm' in cython_blas.__pyx_capi__,\n"
        "                  'again': jit.preload_cython_blas()}))")
    assert got["same"] and got["capi"] and not got["again"]
    exact = [1.0 / 11.0, 7.0 / 11.0]  # the 2x2 system's solution; LAPACK's to rounding
    assert max(abs(a - b) for a, b in zip(got["x"], exact, strict=True)) < 1e-15


def test_nothing_is_preloaded_once_scipy_linalg_is_there():
    got = fresh(
        "import json, sys\n"
        "import scipy.linalg\n"
        "import dynamics.model.jit as jit\n"
        "print(json.dumps({'loaded': jit.preload_cython_blas(),\n"
        "                  'package': sys.modules['scipy.linalg'].__name__}))")
    assert got == {"loaded": False, "package": "scipy.linalg"}

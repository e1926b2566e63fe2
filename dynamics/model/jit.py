"""The kernels' ``njit`` (numba's), with numba's first cache load spared scipy.linalg's import.

Every compiled kernel of ``dynamics`` is decorated with the ``njit`` imported from here. The
module's one addition is :func:`preload_cython_blas`, which the pipeline calls before its stages
(importing this module does nothing but import numba): numba's
first dispatch (even a cache hit) loads its registries, one of which
(``numba.np.arraymath``) checks that a BLAS is there with ``import scipy.linalg.cython_blas``
— which executes the whole ``scipy.linalg`` package first (0.09–0.17 s of a ``--force gait``
run's start, issue 11), although no kernel calls ``np.linalg``/``np.dot`` and nothing else in
the gait stage imports scipy. Loaded here as its own module, without its package, the check
finds it in ``sys.modules`` and ``scipy.linalg`` is imported only by code that uses it.
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import sys
from pathlib import Path

from numba import njit

__all__ = ["BLAS_MODULE", "njit", "preload_cython_blas"]

BLAS_MODULE = "scipy.linalg.cython_blas"
"""The module numba imports to check for a BLAS (``numba.np.linalg.ensure_blas``)."""


def preload_cython_blas() -> bool:
    """Put scipy's ``cython_blas`` extension in ``sys.modules`` without running ``scipy.linalg``.

    The extension is the file the import system would load (found by the standard extension
    finder in scipy's ``linalg`` folder), executed once under its own name, so the module is
    the same one ``import scipy.linalg.cython_blas`` gives; a later ``import scipy.linalg``
    runs the package as usual (``from scipy.linalg import cython_blas`` finds this module; the
    attribute ``scipy.linalg.cython_blas`` is bound only by such an import). Nothing is done
    when the module or ``scipy.linalg`` is already loaded, or when scipy or the file is not
    there (numba's own check then decides, as without this).

    Returns
    -------
    bool
        True when this call loaded the module.
    """
    if BLAS_MODULE in sys.modules or "scipy.linalg" in sys.modules:
        return False
    spec = _blas_spec()
    if spec is None or spec.loader is None:
        return False
    module = importlib.util.module_from_spec(spec)
    sys.modules[BLAS_MODULE] = module
    try:
        spec.loader.exec_module(module)
    except ImportError:
        del sys.modules[BLAS_MODULE]
        return False
    return True


def _blas_spec() -> importlib.machinery.ModuleSpec | None:
    """Return the spec of scipy's ``linalg/cython_blas`` extension file (None: no scipy or file)."""
    scipy = importlib.util.find_spec("scipy")
    if scipy is None or not scipy.submodule_search_locations:
        return None
    loader = (importlib.machinery.ExtensionFileLoader, importlib.machinery.EXTENSION_SUFFIXES)
    for root in scipy.submodule_search_locations:
        folder = Path(root) / "linalg"
        if folder.is_dir():
            found = importlib.machinery.FileFinder(str(folder), loader).find_spec(BLAS_MODULE)
            if found is not None:
                return found
    return None

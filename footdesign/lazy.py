"""Lazy public names of a package (PEP 562): a name's module is imported on first use.

The packages' ``__init__`` modules export their public names this way, so that importing a
light corner of a package (an error class, a parameter dataclass, an artifact's loader) does not
import scipy, pandas, numba or matplotlib through its siblings. ``from package import Name``
and ``package.Name`` work as before; type checkers see the names through the ``__init__``'s
``if TYPE_CHECKING:`` imports.
"""

from __future__ import annotations

import importlib
import importlib.util
from collections.abc import Callable, Mapping
from typing import Any


def lazy_exports(
    package: str, exports: Mapping[str, tuple[str, ...]]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """Return a package's module-level ``__getattr__`` and ``__dir__``.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    exports : mapping of str to tuple of str
        Module path → the public names it defines.

    Returns
    -------
    (getattr, dir)
        ``getattr(name)`` imports the module that defines ``name`` (or the submodule
        ``package.name``), caches the value in the package's namespace and returns it;
        unknown names raise `AttributeError`. ``dir()`` lists the lazy names and those loaded.
    """
    where = {name: module for module, names in exports.items() for name in names}

    def __getattr__(name: str) -> Any:
        module = where.get(name)
        if module is not None:
            value = getattr(importlib.import_module(module), name)
        elif not name.startswith("__") and importlib.util.find_spec(f"{package}.{name}"):
            value = importlib.import_module(f"{package}.{name}")
        else:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        vars(importlib.import_module(package))[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted(set(where) | set(vars(importlib.import_module(package))))

    return __getattr__, __dir__

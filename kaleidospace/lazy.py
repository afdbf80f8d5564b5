"""Lazy package attributes (PEP 562): a name of a package's ``__all__`` whose module is imported
on first use, or a subpackage imported on first access as an attribute. The symbolic system
(sympy), the linkage graphs (networkx) and the complex homotopy machinery are not needed by most
computations; importing them lazily keeps the start of every command and of every sweep worker
short (sympy alone takes ~0.7 s to import). ``import kaleidospace`` itself imports no numpy,
so that the command line starts its worker pool at once.

Examples
--------
>>> getattr_, dir_ = lazy_attributes("kaleidospace.moduli", {"KaleidocycleSystem": ".system"},
...                                  {})
>>> getattr_("KaleidocycleSystem").__name__
'KaleidocycleSystem'
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["lazy_attributes"]


def lazy_attributes(package: str, names: Mapping[str, str], namespace: dict
                    ) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """(``__getattr__``, ``__dir__``) for ``package``: ``names`` maps an attribute to the
    (relative) module that defines it, or a subpackage's name to itself (``"moduli":
    ".moduli"``: the attribute is the module); the value is imported on first access and
    stored in ``namespace`` (the package's ``globals()``), so later accesses are plain
    lookups. This module imports nothing of the package (the top-level package uses it)."""

    def __getattr__(name: str) -> Any:
        module = names.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        mod = importlib.import_module(module, package)
        value = mod if module == f".{name}" else getattr(mod, name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(names))

    return __getattr__, __dir__

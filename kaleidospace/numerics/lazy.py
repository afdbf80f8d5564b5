"""Lazy package attributes (PEP 562): a name of a package's ``__all__`` whose module is imported
on first use. The symbolic system (sympy), the linkage graphs (networkx) and the complex
homotopy machinery are not needed by most computations; importing them lazily keeps the start
of every command and of every sweep worker short (sympy alone takes ~0.7 s to import).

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
    (relative) module that defines it; the value is imported on first access and stored in
    ``namespace`` (the package's ``globals()``), so later accesses are plain lookups."""

    def __getattr__(name: str) -> Any:
        module = names.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(module, package), name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(names))

    return __getattr__, __dir__

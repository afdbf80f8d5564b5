"""The architecture rules of ARCHITECTURE.md, checked on the source tree.

1. Layers only point down: numerics (with errors, results, fileio, workers, lazy) <- moduli
   <- homotopy <- analysis <- certify <- viz <- cli. A module may import its own layer and the
   layers below it.
2. No private name (``_x``) is imported from another module of the package.
3. The one result contract: every dataclass named ``*Result`` derives from
   :class:`kaleidospace.results.Result` (status, message, method, seed), and no class but
   ``Result`` defines its own ``to_dict`` (one serialiser, ``results.to_jsonable``).
"""

from __future__ import annotations

import ast
import dataclasses
import importlib
import pathlib
import pkgutil

import pytest

import kaleidospace
from kaleidospace.results import Result

ROOT = pathlib.Path(kaleidospace.__file__).parent

#: rank of each layer; a module may import modules of equal or lower rank
LAYERS = {"errors": 0, "results": 0, "fileio": 0, "workers": 0, "lazy": 0, "numerics": 0,
          "moduli": 1,
          "homotopy": 2, "analysis": 3, "certify": 4, "viz": 5, "cli": 6}
#: the package facade and the ``python -m`` entry point sit above everything
FACADES = {"__init__", "__main__"}


def _layer_of(parts: tuple[str, ...]) -> str | None:
    head = parts[0].removesuffix(".py")
    return head if head in LAYERS else None


def _modules() -> list[pathlib.Path]:
    return sorted(p for p in ROOT.rglob("*.py") if "__pycache__" not in p.parts)


def _resolve(path: pathlib.Path, node: ast.ImportFrom) -> tuple[str, ...] | None:
    """Package-relative parts of the module an ImportFrom names (None: outside the package)."""
    rel = path.relative_to(ROOT).with_suffix("").parts
    if node.level == 0:
        mod = node.module or ""
        if not mod.startswith("kaleidospace"):
            return None
        return tuple(mod.split(".")[1:])
    base = rel[:-1] if path.name != "__init__.py" else rel[:-1]
    up = node.level - 1
    if up > len(base):
        return None
    base = base[: len(base) - up]
    return tuple(base) + (tuple(node.module.split(".")) if node.module else ())


def _imports(path: pathlib.Path):
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            target = _resolve(path, node)
            if target is not None:
                yield node.lineno, target, [a.name for a in node.names]
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("kaleidospace."):
                    yield node.lineno, tuple(alias.name.split(".")[1:]), []


def test_layers_only_point_down() -> None:
    bad = []
    for path in _modules():
        rel = path.relative_to(ROOT).parts
        if len(rel) == 1 and rel[0].removesuffix(".py") in FACADES:
            continue
        own = _layer_of(rel)
        assert own is not None, f"{path} is in no layer of {sorted(LAYERS)}"
        for line, target, _ in _imports(path):
            if not target:
                continue
            tgt = _layer_of(target)
            if tgt is not None and LAYERS[tgt] > LAYERS[own]:
                bad.append(f"{path.relative_to(ROOT)}:{line} ({own}) imports {'.'.join(target)}"
                           f" ({tgt})")
    assert not bad, "imports pointing up a layer:\n" + "\n".join(bad)


def test_numerics_imports_only_errors() -> None:
    for path in (ROOT / "numerics").rglob("*.py"):
        for line, target, _ in _imports(path):
            assert target[0] in ("numerics", "errors"), f"{path}:{line} imports {target}"


def test_no_private_names_cross_modules() -> None:
    bad = []
    for path in _modules():
        own = path.relative_to(ROOT).with_suffix("").parts
        for line, target, names in _imports(path):
            if target == own:
                continue
            private = [n for n in names if n.startswith("_") and not n.startswith("__")]
            if private:
                bad.append(f"{path.relative_to(ROOT)}:{line} imports {private} from "
                           f"{'.'.join(target)}")
    assert not bad, "private names imported across modules:\n" + "\n".join(bad)


def _all_classes():
    for info in pkgutil.walk_packages([str(ROOT)], prefix="kaleidospace."):
        module = importlib.import_module(info.name)
        for obj in vars(module).values():
            if isinstance(obj, type) and obj.__module__ == module.__name__:
                yield obj


@pytest.fixture(scope="module")
def classes() -> list[type]:
    return list(_all_classes())


def test_every_result_type_follows_the_contract(classes) -> None:
    bad = [f"{c.__module__}.{c.__name__}" for c in classes
           if dataclasses.is_dataclass(c) and c.__name__.endswith("Result")
           and not issubclass(c, Result)]
    assert not bad, "result dataclasses outside the contract: " + ", ".join(bad)
    for c in classes:
        if isinstance(c, type) and issubclass(c, Result) and dataclasses.is_dataclass(c):
            names = {f.name for f in dataclasses.fields(c)}
            assert {"status", "message", "method", "seed"} <= names, c


def test_one_serialiser(classes) -> None:
    bad = [f"{c.__module__}.{c.__name__}" for c in classes
           if c is not Result and "to_dict" in vars(c)]
    assert not bad, "classes with their own to_dict (use results.to_jsonable): " + ", ".join(bad)

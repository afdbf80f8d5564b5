r"""The result contract of kaleidospace: return codes, the result base class, one serialiser.

Every public computation returns a **result value**: a dataclass deriving from :class:`Result`
that carries

* ``status`` -- a member of a :class:`StatusCode` enum (a return code, as in
  HomotopyContinuation.jl's ``ReturnCode`` and SciPy's ``OptimizeResult.status``) with
  :attr:`StatusCode.is_success`;
* ``message`` -- one line saying what happened (why it failed, what is qualified);
* the numbers (fields of the subclass);
* ``method`` -- how they were computed;
* ``seed`` -- the seed of the random choices (``None`` for deterministic computations).

Nothing is printed instead of returned and nothing fails silently: a method that did not reach
its goal says so in ``status`` and ``message``.

All results, options and value objects are turned into JSON-able data by the one function
:func:`to_jsonable` and read back by :func:`from_jsonable`; :meth:`Result.to_dict` and
:meth:`Result.to_json` are thin wrappers. Fields are serialised in declaration order; a field
declared with ``field(metadata=DETAIL)`` (bulky data such as point lists) is written only with
``detail=True``, one declared with ``field(metadata=PRIVATE)`` (caches) never. Read-only
properties listed in a class's ``derived`` tuple (names, or ``(json_key, attribute)`` pairs) are
written after the fields (and ignored when reading back).

Conventions of the JSON form: non-finite floats become ``None`` (NaN) and ``"inf"`` /
``"-inf"``; complex numbers ``{"real": x, "imag": y}``; enums their value; arrays nested lists;
``mpmath`` and ``python-flint`` numbers their decimal string (all digits kept).

Examples
--------
>>> from dataclasses import dataclass
>>> @dataclass
... class Square(Result):
...     x: float
...     square: float
...     derived = ("root",)
...     @property
...     def root(self) -> float:
...         return abs(self.x)
>>> r = Square(-3.0, 9.0, status=Status.SUCCESS, method="multiplication")
>>> r.success, r.to_dict()["square"], r.to_dict()["root"]
(True, 9.0, 3.0)
>>> from_jsonable(Square, r.to_dict()) == r
True
"""

from __future__ import annotations

import dataclasses
import enum
import functools
import json
import math
import os
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

__all__ = ["StatusCode", "Status", "Result", "DETAIL", "PRIVATE", "to_jsonable", "from_jsonable",
           "dumps"]

#: field metadata: serialised only with ``detail=True`` (bulky data)
DETAIL = {"serialise": "detail"}
#: field metadata: never serialised (caches, internal state)
PRIVATE = {"serialise": "never"}


class StatusCode(enum.StrEnum):
    """Base of every return-code enum of the package.

    A member is a success when its value is in :meth:`success_values` (default: ``"success"``);
    subclasses with other success codes (``"closed"``, ``"certified"``) override it.
    """

    @classmethod
    def success_values(cls) -> frozenset[str]:
        return frozenset({"success"})

    @property
    def is_success(self) -> bool:
        return self.value in type(self).success_values()

    @property
    def is_failure(self) -> bool:
        return not self.is_success


class Status(StatusCode):
    """The generic return codes of the analysis-level results.

    ``SUCCESS``: the computation reached its goal. ``PARTIAL``: it ran but only part of what was
    asked is available or decided (fewer points than requested, an unclear rank gap); the
    message says what. ``FAILED``: it ran and did not reach its goal (no start converged, a
    check failed). ``NOT_COMPUTED``: there was nothing to compute from (zero starts, no
    method); never read as success.
    """

    SUCCESS = "success"
    PARTIAL = "partial"
    FAILED = "failed"
    NOT_COMPUTED = "not_computed"


@dataclass(kw_only=True)
class Result:
    """Base of every public result: ``status``, ``message``, ``method``, ``seed``.

    These four fields are keyword-only, so subclasses keep positional fields of their own.
    A subclass may give ``method`` a default with ``field(default=..., kw_only=True)``.
    """

    status: StatusCode
    message: str = ""
    method: str = ""
    seed: int | None = None

    derived: ClassVar[tuple[str, ...]] = ()
    #: the return-code enum of ``status`` when a subclass uses one other than :class:`Status`;
    #: :func:`from_jsonable` reads a stored status with it (values such as ``"closed"`` occur in
    #: several enums)
    status_codes: ClassVar[type[StatusCode] | None] = None

    @property
    def success(self) -> bool:
        """``status.is_success``."""
        return self.status.is_success

    def to_dict(self, detail: bool = False) -> dict:
        """JSON-able dict of this result (see :func:`to_jsonable`)."""
        return to_jsonable(self, detail=detail)

    def to_json(self, detail: bool = False, indent: int | None = 2) -> str:
        return dumps(self, detail=detail, indent=indent)


# ------------------------------------------------------------------------------- writing
def _float(x: float) -> float | str | None:
    if math.isfinite(x):
        return x
    return None if math.isnan(x) else ("inf" if x > 0 else "-inf")


def _decimal_string(obj: Any) -> str | None:
    """Full-precision decimal string of an mpmath / python-flint number, else None."""
    module = type(obj).__module__ or ""
    if module.startswith("mpmath"):
        import mpmath

        if isinstance(obj, mpmath.mpc):
            return None
        return mpmath.nstr(obj, max(int(mpmath.mp.dps), 1), strip_zeros=False)
    if module.startswith("flint"):
        return obj.str(radius=True) if hasattr(obj, "mid") else str(obj)
    return None


def to_jsonable(obj: Any, *, detail: bool = False) -> Any:
    """JSON-able form of ``obj`` (results, options, configurations, numpy data, containers).

    Raises ``TypeError`` for objects it does not know, rather than writing their repr.
    """
    if obj is None or isinstance(obj, (bool, str)):
        return obj
    if isinstance(obj, enum.Enum):
        return obj.value
    if isinstance(obj, int):
        return int(obj)
    if isinstance(obj, float):
        return _float(obj)
    if isinstance(obj, complex):
        return {"real": _float(obj.real), "imag": _float(obj.imag)}
    if isinstance(obj, np.generic):
        return to_jsonable(obj.item(), detail=detail)
    if isinstance(obj, np.ndarray):
        if obj.dtype == object:
            return [to_jsonable(v, detail=detail) for v in obj.tolist()]
        return to_jsonable(obj.tolist(), detail=detail)
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        out: dict[str, Any] = {}
        for f in dataclasses.fields(obj):
            how = f.metadata.get("serialise", "always")
            if how == "never" or (how == "detail" and not detail) or f.name.startswith("_"):
                continue
            out[f.name] = to_jsonable(getattr(obj, f.name), detail=detail)
        for entry in getattr(type(obj), "derived", ()):
            key, attr = (entry, entry) if isinstance(entry, str) else entry
            out[key] = to_jsonable(getattr(obj, attr), detail=detail)
        return out
    if isinstance(obj, Mapping):
        return {str(k.value if isinstance(k, enum.Enum) else k): to_jsonable(v, detail=detail)
                for k, v in obj.items()}
    if isinstance(obj, (list, tuple, set, frozenset)):
        return [to_jsonable(v, detail=detail) for v in obj]
    if isinstance(obj, os.PathLike):
        return os.fspath(obj)
    text = _decimal_string(obj)
    if text is not None:
        return text
    raise TypeError(f"to_jsonable: no JSON form for {type(obj).__module__}.{type(obj).__name__}")


def dumps(obj: Any, *, detail: bool = False, indent: int | None = 2,
          sort_keys: bool = False) -> str:
    """``json.dumps(to_jsonable(obj))`` (strict JSON: no NaN literals)."""
    return json.dumps(to_jsonable(obj, detail=detail), indent=indent, sort_keys=sort_keys,
                      allow_nan=False)


# ------------------------------------------------------------------------------- reading
def _read_float(v: Any) -> float:
    if v is None:
        return float("nan")
    if isinstance(v, str):
        return float(v)  # "inf", "-inf", or a decimal string
    return float(v)


def _convert(tp: Any, v: Any) -> Any:
    if tp is Any or tp is object:
        return v
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        args = typing.get_args(tp)
        if v is None and type(None) in args:
            return None
        errors = []
        for arg in args:
            if arg is type(None):
                continue
            try:
                return _convert(arg, v)
            except (TypeError, ValueError, KeyError) as exc:
                errors.append(exc)
        raise ValueError(f"cannot read {v!r} as {tp}: {errors}")
    if origin in (list, tuple, set, frozenset, dict) or origin is Mapping:
        args = typing.get_args(tp)
        if origin in (dict, Mapping):
            vt = args[1] if len(args) == 2 else Any
            return {k: _convert(vt, x) for k, x in v.items()}
        if origin is tuple and args and args[-1] is not Ellipsis:
            return tuple(_convert(a, x) for a, x in zip(args, v, strict=True))
        item = args[0] if args else Any
        seq = [_convert(item, x) for x in v]
        return origin(seq) if origin is not list else seq
    if origin is ClassVar:
        return v
    if isinstance(tp, type):
        if dataclasses.is_dataclass(tp):
            return from_jsonable(tp, v)
        if issubclass(tp, enum.Enum):
            return tp(v) if len(tp) else _member_of_subclass(tp, v)
        if tp is np.ndarray:
            return _read_array(v)
        if tp is bool:
            if not isinstance(v, bool):
                raise TypeError(f"expected a bool, got {v!r}")
            return v
        if tp is float:
            return _read_float(v)
        if tp is complex:
            if isinstance(v, Mapping):
                return complex(_read_float(v["real"]), _read_float(v["imag"]))
            return complex(v)
        if tp is int:
            if isinstance(v, bool) or not isinstance(v, int):
                raise TypeError(f"expected an int, got {v!r}")
            return v
        if tp is str:
            if not isinstance(v, str):
                raise TypeError(f"expected a str, got {v!r}")
            return v
        if tp in (list, dict, tuple):
            return tp(v)
    return v


def _member_of_subclass(base: type[enum.Enum], value: Any, home: str | None = None
                        ) -> enum.Enum:
    """See :func:`_find_member` (memoised: the enum classes do not change at run time)."""
    try:
        return _find_member(base, value, home)
    except TypeError:       # an unhashable value: not a member of any enum
        raise ValueError(f"{value!r} is not a value of any {base.__name__}") from None


@functools.lru_cache(maxsize=4096)
def _find_member(base: type[enum.Enum], value: Any, home: str | None = None) -> enum.Enum:
    """The member with ``value`` of a subclass of the member-less enum ``base`` (a field typed
    with the base class, e.g. ``Result.status``): enums of the module ``home`` (the result
    class's own) first, then ``Status``, then the others."""
    queue = list(base.__subclasses__())
    queue.sort(key=lambda c: (c.__module__ != home, c is not Status))
    while queue:
        sub = queue.pop(0)
        try:
            return sub(value)
        except ValueError:
            queue.extend(sub.__subclasses__())
    raise ValueError(f"{value!r} is not a value of any {base.__name__}")


def _read_array(v: Any) -> np.ndarray:
    def fix(x: Any) -> Any:
        if isinstance(x, list):
            return [fix(y) for y in x]
        if isinstance(x, Mapping):
            return complex(_read_float(x["real"]), _read_float(x["imag"]))
        if x is None:
            return float("nan")
        if isinstance(x, str):
            return float(x)
        return x
    return np.asarray(fix(v))


@functools.lru_cache(maxsize=512)
def _reading_plan(cls: type) -> tuple[dict[str, Any], tuple[dataclasses.Field, ...]]:
    """The resolved type hints and the init fields of a dataclass (computed once per class:
    resolving the string annotations is most of the cost of reading a small result)."""
    return typing.get_type_hints(cls), tuple(f for f in dataclasses.fields(cls) if f.init)


def from_jsonable(cls: type, data: Mapping[str, Any]) -> Any:
    """Rebuild a dataclass ``cls`` from :func:`to_jsonable` output (nested types included).

    Fields missing from ``data`` take their defaults (a missing field without default raises
    ``KeyError``); keys that are not fields (derived properties) are ignored.
    """
    if not dataclasses.is_dataclass(cls):
        raise TypeError(f"from_jsonable needs a dataclass, got {cls!r}")
    if not isinstance(data, Mapping):
        raise TypeError(f"from_jsonable({cls.__name__}): expected a mapping, got "
                        f"{type(data).__name__}")
    hints, fields = _reading_plan(cls)
    kwargs = {}
    for f in fields:
        if (f.name == "status" and f.name in data and isinstance(data[f.name], str)
                and not len(hints.get("status", StatusCode))):
            codes = getattr(cls, "status_codes", None)
            kwargs[f.name] = (codes(data[f.name]) if codes is not None else
                              _member_of_subclass(StatusCode, data[f.name], cls.__module__))
        elif f.name in data:
            kwargs[f.name] = _convert(hints.get(f.name, Any), data[f.name])
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            raise KeyError(f"from_jsonable({cls.__name__}): the data lacks the field "
                           f"{f.name!r}")
    return cls(**kwargs)


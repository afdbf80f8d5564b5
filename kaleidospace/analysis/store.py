"""An embedded SQLite results store that makes long sweeps resumable.

Every finished sweep item is written, and committed, the moment its result reaches the parent
process, so a sweep killed at any point (even by SIGKILL) loses no finished item; rerunning the
same sweep against the same store computes only the items that are missing.

An item is identified by the key

    (task kind, N, orientation, c, parameters as canonical JSON, master seed,
     kaleidospace.__version__)

so results of another package version or another seed are never mixed in. Results are stored as
JSON text. Only the parent process writes (workers return their results to it), and the file
runs in WAL mode with a busy timeout, so two parents may share a store safely.

A file that is not SQLite, an SQLite database without this store's metadata table, a
corrupted database (``PRAGMA quick_check``) or one holding a malformed row is rejected with
:class:`StoreError` rather than modified: an existing file is checked through a read-only
connection before anything is written to it. A store that cannot be written (a read-only file
or file system) is opened read-only: it answers every lookup, and a sweep that would have to
compute items refuses up front (:attr:`ResultStore.readonly`).

Seeds are integers >= 0 of any size: the key holds the exact seed; the ``seed`` column holds it
when it fits in SQLite's 64-bit integers and otherwise a stable hash of it (a negative number,
so it cannot be mistaken for a seed; :func:`seed_column`).

Examples
--------
>>> import tempfile, os
>>> path = os.path.join(tempfile.mkdtemp(), "results.sqlite")
>>> with ResultStore(path) as store:
...     key = ItemKey("diagnostic.square", 7, "anti", 0.5, {"x": 3}, seed=0)
...     store.put(key, {"value": 9})
...     store.get(key)
{'value': 9}
"""

from __future__ import annotations

import hashlib
import json
import os
import socket
import sqlite3
import time
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .. import __version__
from ..errors import KaleidospaceError
from ..results import to_jsonable

__all__ = ["ItemKey", "ResultStore", "StoreError", "canonical_json", "seed_column",
           "SCHEMA_NAME", "SCHEMA_VERSION"]

#: value of the ``schema`` entry of the metadata table that marks a kaleidospace store
SCHEMA_NAME = "kaleidospace-results"
SCHEMA_VERSION = 1


class StoreError(KaleidospaceError):
    """The results store file cannot be used (not SQLite, foreign schema, newer schema)."""


def canonical_json(obj: Any) -> str:
    """Canonical JSON text of the package's serialiser (:func:`kaleidospace.results.to_jsonable`
    with detail, so that results read back with ``from_jsonable``): sorted keys, no
    whitespace, strict (NaN written as null).

    Two equal parameter sets always give the same text, so it can be part of a key.

    >>> canonical_json({"b": 1, "a": [1.5, None]})
    '{"a":[1.5,null],"b":1}'
    """
    return json.dumps(to_jsonable(obj, detail=True), sort_keys=True, separators=(",", ":"),
                      allow_nan=False)


def seed_column(seed: int) -> int:
    """The value stored in the ``seed`` column: the seed itself when it fits in a signed 64-bit
    integer, otherwise a deterministic hash of it in [-2^63, -1] (seeds are >= 0, so a negative
    value marks a hashed one; the exact seed is in the item key).

    >>> seed_column(7), seed_column(2**64) == seed_column(2**64) < 0
    (7, True)
    """
    seed = int(seed)
    if 0 <= seed < 2**63:
        return seed
    digest = hashlib.sha256(str(seed).encode()).digest()
    return -(int.from_bytes(digest[:8], "little") >> 1) - 1


def _loads(text: str, where: str) -> Any:
    try:
        return json.loads(text)
    except (TypeError, ValueError) as exc:
        raise StoreError(f"{where} holds a malformed result ({type(exc).__name__}: {exc}); the "
                         "store was not modified: move it away or pass another --store") \
            from None


@dataclass(frozen=True)
class ItemKey:
    """Identity of one sweep item in the store.

    ``c`` and ``n``/``orientation`` may be None for task kinds that do not have them.
    ``params`` is any JSON-able mapping; it is compared through :func:`canonical_json`.
    """

    kind: str
    n: int | None
    orientation: str | None
    c: float | None
    params: Mapping[str, Any] = field(default_factory=dict)
    seed: int = 0
    version: str = __version__

    @property
    def params_json(self) -> str:
        return canonical_json(self.params)

    @property
    def text(self) -> str:
        """The whole key as canonical JSON (the primary key in the table)."""
        return canonical_json({"kind": self.kind, "n": self.n, "orientation": self.orientation,
                               "c": None if self.c is None else float(self.c),
                               "params": self.params, "seed": int(self.seed),
                               "version": self.version})


_SCHEMA = """
CREATE TABLE IF NOT EXISTS kaleidospace_meta (
    key   TEXT PRIMARY KEY,
    value TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS results (
    item_key    TEXT PRIMARY KEY,
    kind        TEXT NOT NULL,
    n           INTEGER,
    orientation TEXT,
    c           REAL,
    params      TEXT NOT NULL,
    seed        INTEGER NOT NULL,
    version     TEXT NOT NULL,
    item_seed   INTEGER,
    result      TEXT NOT NULL,
    elapsed     REAL,
    host        TEXT,
    created     REAL NOT NULL
);
CREATE INDEX IF NOT EXISTS results_kind_n ON results (kind, n, orientation);
"""


class ResultStore:
    """Resumable store of sweep results in one SQLite file.

    Parameters
    ----------
    path : str or Path
        The database file; created (with its parent folder) if absent. An existing file must be
        a kaleidospace store (or an empty file).
    timeout : float
        Seconds to wait for a lock held by another process (default 30).

    Raises
    ------
    StoreError
        The file is not an SQLite database, is a foreign SQLite database (no
        ``kaleidospace_meta`` table with schema ``kaleidospace-results``), or has a newer schema.
    """

    def __init__(self, path: str | os.PathLike, timeout: float = 30.0):
        self.path = Path(path)
        self.readonly = False
        if self.path.exists() and self.path.is_dir():
            raise StoreError(f"results store {str(self.path)!r} is a directory, not a file")
        try:
            if self.path.exists() and self.path.stat().st_size > 0:
                try:
                    self._open_existing(timeout)
                except StoreError as exc:
                    raise StoreError(f"{exc}; the file was not modified (move it away or pass "
                                     "another --store)") from None
            else:
                self._create(timeout)
        except sqlite3.DatabaseError as exc:
            raise StoreError(f"{str(self.path)!r} is not a kaleidospace results store (not an "
                             f"SQLite database, or a damaged one: {exc}); the file was not "
                             "modified") from None
        except OSError as exc:
            raise StoreError(f"cannot open results store {str(self.path)!r}: "
                             f"{exc.strerror or exc}") from None

    def _writable(self) -> bool:
        parent = self.path.parent if str(self.path.parent) else Path(".")
        return os.access(self.path, os.W_OK) and os.access(parent, os.W_OK)

    def _create(self, timeout: float) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._con = sqlite3.connect(str(self.path), timeout=timeout)
        try:
            self._open()
        except BaseException:
            self._con.close()
            raise

    def _open_existing(self, timeout: float) -> None:
        """Check the file through a read-only connection (nothing is written to a foreign or
        damaged file), then reopen it for writing when the file and its folder allow it."""
        uri = self.path.resolve().as_uri()
        try:
            ro = sqlite3.connect(f"{uri}?mode=ro", uri=True, timeout=timeout)
            ro.execute("SELECT name FROM sqlite_master").fetchall()
        except sqlite3.OperationalError:
            # a WAL database on a read-only file system cannot create its -shm file
            ro = sqlite3.connect(f"{uri}?immutable=1", uri=True, timeout=timeout)
        try:
            self.meta = self._check(ro)
        except BaseException:
            ro.close()
            raise
        if not self._writable():
            self._con, self.readonly = ro, True
            return
        ro.close()
        self._con = sqlite3.connect(str(self.path), timeout=timeout)
        try:
            self._open()
        except BaseException:
            self._con.close()
            raise

    def _check(self, con: sqlite3.Connection) -> dict:
        """The metadata of an existing store, after the checks of the class docstring."""
        problems = [r[0] for r in con.execute("PRAGMA quick_check")]
        if problems != ["ok"]:
            detail = " ".join(" ".join(map(str, problems)).split())[:160]
            raise StoreError(f"results store {str(self.path)!r} is corrupted (sqlite "
                             f"quick_check: {detail})")
        tables = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        if "kaleidospace_meta" not in tables:
            raise StoreError(f"{str(self.path)!r} is an SQLite database of another application "
                             f"(tables: {', '.join(sorted(tables)) or 'none'}); not a "
                             "kaleidospace store")
        meta = dict(con.execute("SELECT key, value FROM kaleidospace_meta"))
        if meta.get("schema") != SCHEMA_NAME:
            raise StoreError(f"{str(self.path)!r} has a metadata table but schema "
                             f"{meta.get('schema')!r}, not {SCHEMA_NAME!r}")
        try:
            version = int(meta.get("schema_version", "-1"))
        except ValueError:
            version = -1
        if version != SCHEMA_VERSION:
            raise StoreError(f"{str(self.path)!r} has store schema version "
                             f"{meta.get('schema_version')!r}; this kaleidospace reads "
                             f"version {SCHEMA_VERSION}")
        if "results" not in tables:
            raise StoreError(f"{str(self.path)!r} lacks the results table")
        return meta

    def _open(self) -> None:
        con = self._con
        tables = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        if not tables:
            # a new or empty database (no tables at all): initialise it as a store
            con.execute("PRAGMA journal_mode=WAL")
            con.executescript(_SCHEMA)
            with con:
                con.executemany("INSERT INTO kaleidospace_meta VALUES (?, ?)",
                                [("schema", SCHEMA_NAME), ("schema_version", str(SCHEMA_VERSION)),
                                 ("created_by", f"kaleidospace {__version__}"),
                                 ("created", repr(time.time()))])
        meta = self._check(con)
        con.execute("PRAGMA journal_mode=WAL")
        # synchronous=FULL: a committed item survives even an OS crash, not only SIGKILL
        con.execute("PRAGMA synchronous=FULL")
        self.meta = meta

    def _query(self, sql: str, args: tuple | list = ()) -> list:
        """Run a read query; a database error (a page damaged after opening) is a StoreError."""
        try:
            return self._con.execute(sql, args).fetchall()
        except sqlite3.DatabaseError as exc:
            raise StoreError(f"results store {str(self.path)!r} cannot be read (sqlite: {exc}); "
                             "the file was not modified") from None

    # ----------------------------------------------------------------- access
    def put(self, key: ItemKey, result: Any, *, item_seed: int | None = None,
            elapsed: float | None = None, text: str | None = None) -> None:
        """Write one result and commit at once (replaces an earlier one with the same key).

        ``text``: ``canonical_json(result)`` when the caller has it already (a sweep worker
        returns it), so that the result is not serialised a second time."""
        if self.readonly:
            raise StoreError(f"results store {str(self.path)!r} is read-only; cannot store a "
                             "new result (pass a writable --store)")
        text = canonical_json(result) if text is None else text
        try:
            with self._con:
                self._con.execute(
                    "INSERT OR REPLACE INTO results VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?)",
                    (key.text, key.kind, key.n, key.orientation,
                     None if key.c is None else float(key.c), key.params_json,
                     seed_column(key.seed), key.version,
                     None if item_seed is None else seed_column(item_seed), text, elapsed,
                     socket.gethostname(), time.time()))
        except sqlite3.DatabaseError as exc:
            raise StoreError(f"cannot write to results store {str(self.path)!r} (sqlite: "
                             f"{exc})") from None

    def get(self, key: ItemKey) -> Any | None:
        """The stored result (decoded JSON) or None."""
        rows = self._query("SELECT result FROM results WHERE item_key = ?", (key.text,))
        return None if not rows else _loads(rows[0][0], f"results store {str(self.path)!r}")

    def get_many(self, keys: Iterable[ItemKey]) -> dict[str, Any]:
        """{key.text: result} for the keys present (one query per 500 keys)."""
        texts = [k.text for k in keys]
        out: dict[str, Any] = {}
        for i in range(0, len(texts), 500):
            chunk = texts[i:i + 500]
            marks = ",".join("?" * len(chunk))
            for k, r in self._query(
                    f"SELECT item_key, result FROM results WHERE item_key IN ({marks})", chunk):
                out[k] = _loads(r, f"results store {str(self.path)!r}")
        return out

    def __contains__(self, key: ItemKey) -> bool:
        return bool(self._query("SELECT 1 FROM results WHERE item_key = ?", (key.text,)))

    def __len__(self) -> int:
        return int(self._query("SELECT COUNT(*) FROM results")[0][0])

    def rows(self, kind: str | None = None) -> Iterator[dict]:
        """All stored items (optionally of one kind) as dicts with key fields and result."""
        sql = ("SELECT kind, n, orientation, c, params, item_key, version, item_seed, result, "
               "elapsed, host, created FROM results")
        args: tuple = ()
        if kind is not None:
            sql += " WHERE kind = ?"
            args = (kind,)
        where = f"results store {str(self.path)!r}"
        for row in self._query(sql + " ORDER BY kind, n, orientation, c", args):
            (k, n, o, c, p, key, v, item_seed, r, el, host, created) = row
            seed = _loads(key, where).get("seed") if isinstance(key, str) else None
            yield {"kind": k, "n": n, "orientation": o, "c": c, "params": _loads(p, where),
                   "seed": seed, "version": v, "item_seed": item_seed,
                   "result": _loads(r, where), "elapsed": el, "host": host,
                   "created": created}

    def close(self) -> None:
        self._con.close()

    def __enter__(self) -> ResultStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"ResultStore({str(self.path)!r})"

"""Reliability (issue 18): every bad input is a one-line error, nothing hangs or lies, workers
die with their parent.

One test (or parametrised family) per defect class of the issue. CLI cases run in-process
through :func:`kaleidospace.cli.main`; bad-input cases fail at validation, and a guard makes
sure no extreme value or fibre sample is computed before the error.
"""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from kaleidospace.analysis.store import ItemKey, ResultStore, StoreError
from kaleidospace.analysis.sweep import SweepItem, run_sweep
from kaleidospace.cli import main
from kaleidospace.errors import InvalidInputError
from kaleidospace.moduli import Configuration
from kaleidospace.results import Status

ROOT = Path(__file__).resolve().parents[1]


def run(capsys, *argv: str) -> tuple[int, str, str]:
    """Exit code, stdout and stderr of ``kaleidospace ARGV`` run in this process."""
    try:
        code = main(list(argv))
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else 1
    out, err = capsys.readouterr()
    return code, out, err


def one_line(code: int, err: str, expected: int = 2) -> str:
    """The single stderr line of a handled error (asserting code, one line, no traceback)."""
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert code == expected, (code, err)
    assert len(lines) == 1 and "Traceback" not in err, err
    assert lines[0].startswith("kaleidospace: "), lines[0]
    return lines[0]


@pytest.fixture
def no_compute(monkeypatch):
    """Fail the test if an extreme value or a fibre sample is computed (bad input must be
    refused before any computation)."""
    import importlib

    def boom(*args, **kwargs):
        raise AssertionError("computed before the input was checked")

    for mod in ("kaleidospace.homotopy.extreme", "kaleidospace.cli.viz",
                "kaleidospace.cli.flow", "kaleidospace.cli.topology", "kaleidospace.cli.extreme"):
        m = importlib.import_module(mod)
        monkeypatch.setattr(m, "extreme_value", boom, raising=False)
    for mod in ("kaleidospace.homotopy.sampling", "kaleidospace.cli.viz"):
        monkeypatch.setattr(importlib.import_module(mod), "sample_fibre", boom, raising=False)
    monkeypatch.setattr("kaleidospace.analysis.tables.table.run_sweep", boom)
    monkeypatch.setattr("kaleidospace.analysis.verify.run.run_sweep", boom)


def _hexagon() -> Configuration:
    """Six planar unit hinges at 60 degrees: a valid configuration whose Darboux curve is a
    straight line (it does not close)."""
    t = np.arange(6) * np.pi / 3
    return Configuration(np.stack([np.cos(t), np.sin(t), 0 * t], axis=1), "oriented")


# ---------------------------------------------------------------------------------- seeds
SEEDED = [["extreme", "8"], ["fibre", "8", "--c", "0.3"], ["flow", "7"], ["topology", "7"],
          ["circle", "7"], ["render", "7", "--out", "x.png"], ["animate", "7", "--out", "a.gif"],
          ["net", "7", "--out", "n.svg"], ["stl", "7", "--out", "s.stl"],
          ["view", "7", "--out", "v.html"], ["certify", "extreme", "7", "--out", "c.json"],
          ["images", "--n", "6:7"], ["limit"], ["table", "--out", "t"], ["verify", "--out", "v"],
          ["linkage", "x.json"]]


@pytest.mark.parametrize("argv", SEEDED, ids=lambda a: " ".join(a[:2]))
def test_negative_seed_is_one_line(argv, capsys, no_compute, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    line = one_line(*run(capsys, *argv, "--seed", "-1")[::2])
    assert "--seed" in line and "-1" in line


@pytest.mark.parametrize("seed", [0.5, 1.0, -1, True, "3"])
def test_api_refuses_non_integer_and_negative_seeds(seed):
    with pytest.raises(InvalidInputError, match="seed"):
        run_sweep([SweepItem("diagnostic.sleep_square", params={"x": 1})], seed=seed,
                  workers=1, progress=False)
    from kaleidospace.homotopy.sampling import sample_fibre
    with pytest.raises(InvalidInputError, match="seed"):
        sample_fibre(8, "anti", 0.3, 1, seed=seed)
    from kaleidospace.analysis.tables import fibre_dimension_table
    with pytest.raises(InvalidInputError, match="seed"):
        fibre_dimension_table([6], 2, ["anti"], seed=seed, workers=1, progress=False)


@pytest.mark.parametrize("seed", [2**63, 2**64 + 5, 10**40])
def test_huge_seeds_are_stored_and_resumed_exactly(seed, tmp_path):
    items = [SweepItem("diagnostic.sleep_square", params={"x": x}) for x in range(2)]
    first = run_sweep(items, seed=seed, workers=1, progress=False, store=tmp_path / "s.sqlite")
    again = run_sweep(items, seed=seed, workers=1, progress=False, store=tmp_path / "s.sqlite")
    assert first.computed == 2 and again.from_store == 2 and again.results == first.results
    other = run_sweep(items, seed=seed + 1, workers=1, progress=False,
                      store=tmp_path / "s.sqlite")
    assert other.computed == 2            # another seed is another key, never mixed in
    with ResultStore(tmp_path / "s.sqlite") as st:
        assert sorted({r["seed"] for r in st.rows()}) == [seed, seed + 1]
    # the seed column holds a deterministic negative hash of a seed beyond int64
    from kaleidospace.analysis.store import seed_column
    assert seed_column(seed) == seed_column(seed) < 0 and seed_column(7) == 7


# ------------------------------------------------------------------------------- large N
@pytest.mark.parametrize("argv", [["topology", "12000"], ["flow", "12000"],
                                  ["render", "12000", "--out", "r.png"],
                                  ["view", "12000", "--out", "v.html"],
                                  ["net", "12000", "--out", "n.svg"]],
                         ids=lambda a: a[0])
def test_failed_extreme_is_one_line_failure(argv, capsys, monkeypatch, tmp_path):
    """A continuation in N that fails returns a failed result without configuration (as for
    N > 10240); every command on it reports that in one line with exit code 1."""
    import kaleidospace.homotopy.extreme as ex

    def failed(n, orientation, **kw):
        msg = "the continuation in N did not converge"
        return ex.ExtremeResult(
            n=n, orientation=orientation, sense=1, c_star=float("nan"), c_star_digits="nan",
            configuration=None, multipliers=np.zeros(0), residual=float("inf"),
            feasibility_residual=float("inf"), starts=2, agreeing_starts=0,
            spread=float("nan"), start_values=[], local_extremum=None, hessian_kernel=0,
            hessian_eigenvalues=[], seconds=0.0, gauge_point=np.zeros(0), notes=[msg],
            status=Status.FAILED, message=msg, seed=0, method="test")

    monkeypatch.setattr(ex, "extreme_value", failed)
    for mod in ("kaleidospace.cli.viz", "kaleidospace.cli.flow", "kaleidospace.cli.topology"):
        monkeypatch.setattr(mod + ".extreme_value", failed, raising=False)
    monkeypatch.chdir(tmp_path)
    line = one_line(*run(capsys, *argv)[::2], expected=1)
    assert "continuation in N did not converge" in line


def test_symbolic_system_size_is_limited_up_front(capsys):
    line = one_line(*run(capsys, "system", "100000")[::2])
    assert "--max-n" in line
    line = one_line(*run(capsys, "system", "1000000000")[::2])
    assert "1000000000" in line


# ------------------------------------------------------------------------ failing sweeps
def test_table_with_failed_items_exits_1_naming_count_and_details(capsys, monkeypatch,
                                                                   tmp_path):
    import kaleidospace.analysis.tables.tasks as tasks

    def boom(item, seed):
        raise RuntimeError(f"no memory for N = {item.n}\n  a traceback line")

    monkeypatch.setattr(tasks, "fibre_task", boom)
    code, _, err = run(capsys, "table", "--n", "6", "--c-grid", "2", "-o", "anti",
                       "--no-extremes", "--workers", "1", "--no-progress", "--out",
                       str(tmp_path / "t"))
    line = one_line(code, err, expected=1)
    assert "2 of 2 item(s) failed" in line and "table.json" in line
    table = json.loads((tmp_path / "t" / "table.json").read_text())
    assert table["status"] == "failed" and table["failed"] == 2
    assert all("traceback line" in e for e in table["errors"].values())
    csv = (tmp_path / "t" / "table.csv").read_text()
    assert "no memory for N = 6" in csv and "traceback line" not in csv   # one line per row


def test_verify_zero_small_n_starts_refused(capsys, no_compute, tmp_path):
    line = one_line(*run(capsys, "verify", "--n", "6", "--small-n-starts", "0", "--out",
                         str(tmp_path / "v"))[::2])
    assert "--small-n-starts" in line
    from kaleidospace.analysis.verify import verify
    with pytest.raises(InvalidInputError, match="small_n_starts"):
        verify([6], small_n_starts=0, workers=1, progress=False)


def test_small_n_verdict_on_zero_starts_is_not_computed():
    from kaleidospace.analysis.verify.verdicts import small_n_verdicts
    from kaleidospace.homotopy.images import SmallNResult
    from kaleidospace.results import Status

    # even a result that claims success is no evidence when no start was made
    zero = SmallNResult(4, "anti", 0, 0, 0, {}, 0, [], status=Status.SUCCESS)
    (v,) = small_n_verdicts([4], lambda check, n, o: zero, 0)
    assert v.verdict.value == "not computed"


# --------------------------------------------------------------------------- output paths
OUTPUTS = [["render", "7", "--out"], ["animate", "7", "--out"], ["net", "7", "--out"],
           ["stl", "7", "--out"], ["view", "7", "--out"], ["certify", "extreme", "7", "--out"],
           ["table", "--n", "6", "--out"], ["verify", "--n", "6", "--out"]]
SUFFIX = {"render": ".png", "animate": ".gif", "net": ".svg", "stl": ".stl", "view": ".html",
          "certify": ".json", "table": "", "verify": ""}


@pytest.mark.parametrize("where", ["under-a-file", "proc", "directory"])
@pytest.mark.parametrize("argv", OUTPUTS, ids=lambda a: a[0])
def test_unwritable_output_is_one_line_before_computing(argv, where, capsys, no_compute,
                                                        tmp_path):
    name = "x" + SUFFIX[argv[0]]
    (tmp_path / "file").write_text("x")
    if where == "directory" and not SUFFIX[argv[0]]:
        target = str(tmp_path / "file")            # a folder option given a regular file
    else:
        target = {"under-a-file": str(tmp_path / "file" / name),
                  "proc": f"/proc/kaleidospace-test/{name}",
                  "directory": str(tmp_path)}[where]
    line = one_line(*run(capsys, *argv, target)[::2])
    assert "--out" in line


@pytest.mark.parametrize("argv,bad", [(["render", "7"], "x.qqq"), (["render", "7"], "x"),
                                      (["net", "7"], "x.qqq"), (["stl", "7"], "x.obj"),
                                      (["animate", "7"], "x.png"), (["view", "7"], "x")])
def test_output_suffix_checked_first(argv, bad, capsys, no_compute, tmp_path):
    line = one_line(*run(capsys, *argv, "--out", str(tmp_path / bad))[::2])
    assert "must end in" in line
    assert not (tmp_path / bad).exists() and not list(tmp_path.glob("x*"))


def test_writers_create_folders_and_write_atomically(tmp_path):
    from kaleidospace.viz.mesh import link_mesh, write_stl
    from kaleidospace.viz.render import plot_configuration

    cfg = _hexagon()
    out = tmp_path / "new" / "deeper" / "x.png"
    plot_configuration(cfg, out=out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    mesh = link_mesh(cfg)
    path = write_stl(mesh, tmp_path / "m" / "x.stl")
    assert path.stat().st_size == 84 + 50 * mesh.n_faces
    assert not [p for p in tmp_path.rglob(".*") if p.is_file()]   # no temporary file left
    with pytest.raises(InvalidInputError, match="must end in"):
        plot_configuration(cfg, out=tmp_path / "x.qqq")


def test_writers_refuse_non_finite_geometry(tmp_path):
    from dataclasses import replace

    from kaleidospace.viz.mesh import link_mesh, write_stl

    mesh = link_mesh(_hexagon())
    bad = replace(mesh, vertices=np.where(np.arange(mesh.n_vertices)[:, None] == 3, np.nan,
                                          mesh.vertices))
    with pytest.raises(InvalidInputError, match="non-finite"):
        write_stl(bad, tmp_path / "nan.stl")
    huge = replace(mesh, vertices=mesh.vertices * 1e300)
    with pytest.raises(InvalidInputError, match="limit|non-finite"):
        write_stl(huge, tmp_path / "huge.stl")
    assert not list(tmp_path.iterdir())


# ---------------------------------------------------------------------- unchecked options
BAD_OPTIONS = [
    ["animate", "7", "--out", "a.gif", "--fps", "0"],
    ["animate", "7", "--out", "a.gif", "--fps", "-1"],
    ["animate", "7", "--out", "a.gif", "--dpi", "0"],
    ["animate", "7", "--out", "a.gif", "--dpi", "-1"],
    ["animate", "7", "--out", "a.gif", "--dpi", "100000"],
    ["animate", "7", "--out", "a.gif", "--eps", "nan"],
    ["net", "7", "--out", "n.svg", "--unit-mm", "0"],
    ["net", "7", "--out", "n.svg", "--unit-mm", "-1"],
    ["net", "7", "--out", "n.svg", "--unit-mm", "nan"],
    ["stl", "7", "--out", "s.stl", "--eps", "1e300"],
    ["stl", "7", "--out", "s.stl", "--eps", "inf"],
    ["flow", "7", "--rtol", "nan"],
    ["flow", "7", "--rtol", "-1"],
    ["flow", "7", "--rtol", "10"],
    ["flow", "7", "--atol", "nan"],
    ["flow", "7", "--rtol", "0", "--atol", "0"],
    ["circle", "7", "--tol", "inf"],
    ["circle", "7", "--tol", "nan"],
    ["view", "7", "--out", "v.html", "--thickness", "-1"],
    ["render", "7", "--out", "r.png", "--c", "nan"],
    ["theta", "7", "--t", "inf"],
]


@pytest.mark.parametrize("argv", BAD_OPTIONS, ids=lambda a: " ".join(a[:1] + a[-2:]))
def test_bad_option_values_are_one_line(argv, capsys, no_compute, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    line = one_line(*run(capsys, *argv)[::2])
    assert argv[-2] in line or argv[-1] in line
    assert not list(tmp_path.iterdir())


def test_api_tolerances_and_counts_checked():
    from kaleidospace.analysis.circle import circle_test
    from kaleidospace.analysis.flows import check_flow_tolerances, integrate_flow
    from kaleidospace.viz.motion import turning_motion

    for rtol, atol in ((float("nan"), 1e-12), (-1.0, 1e-12), (10.0, 1e-12), (1e-11, 0.0),
                       (0.0, 0.0), (1e-11, float("nan"))):
        with pytest.raises(InvalidInputError, match="tol"):
            check_flow_tolerances(rtol, atol)
        with pytest.raises(InvalidInputError, match="tol"):
            integrate_flow(_hexagon(), rtol=rtol, atol=atol)
    for tol in (float("inf"), float("nan"), 0.0, -1.0, 1.0):
        with pytest.raises(InvalidInputError, match="tol"):
            circle_test(7, tol=tol)
    for frames in (0, -1, 1.5, 10**9):
        with pytest.raises(InvalidInputError, match="n_frames"):
            turning_motion(_hexagon(), n_frames=frames)


# --------------------------------------------------------------------------------- files
def _network_file(path: Path, text: str | bytes) -> str:
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text)
    return str(path)


GOOD_NETWORK = {"kind": "pin", "dim": 2, "vertices": [{"id": "a", "fixed": [0, 0]},
                                                      {"id": "b"}, {"id": "c", "fixed": [2, 0]}],
                "edges": [{"id": 0, "tail": "a", "head": "b", "length": 1.5},
                          {"id": 1, "tail": "b", "head": "c", "length": 1.5}]}


@pytest.mark.parametrize("kind", ["binary", "utf16", "huge-int", "huge-network", "not-object"])
def test_bad_linkage_files_are_one_line(kind, capsys, tmp_path):
    text = json.dumps(GOOD_NETWORK)
    n = 10**5
    data = {"binary": bytes(range(256)) * 8,
            "utf16": text.encode("utf-16"),
            "huge-int": text.replace('"length": 1.5', '"length": ' + "9" * 400, 1),
            "huge-network": json.dumps({"kind": "hinged", "vertices": [{"id": i}
                                                                       for i in range(n)],
                                        "edges": [{"id": i, "tail": i, "head": (i + 1) % n,
                                                   "nu": 1.0, "eps": 1.0} for i in range(n)]}),
            "not-object": "[1, 2]"}[kind]
    t0 = time.perf_counter()
    one_line(*run(capsys, "linkage", _network_file(tmp_path / "net.json", data))[::2])
    assert time.perf_counter() - t0 < 20          # refused before the network is built


def _filled_store(path: Path) -> bytes:
    items = [SweepItem("diagnostic.sleep_square", params={"x": x}) for x in range(40)]
    run_sweep(items, seed=0, workers=1, progress=False, store=path)
    con = sqlite3.connect(path)
    con.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    con.close()
    return path.read_bytes()


def test_corrupted_and_malformed_stores_reported_and_unchanged(tmp_path):
    raw = _filled_store(tmp_path / "base.sqlite")
    damaged = bytearray(raw)
    damaged[4096 + 8: 4096 + 600] = bytes(range(256)) * 2 + bytes(80)
    (tmp_path / "page.sqlite").write_bytes(bytes(damaged))
    (tmp_path / "row.sqlite").write_bytes(raw)
    con = sqlite3.connect(tmp_path / "row.sqlite")
    con.execute("UPDATE results SET result = '{not json' WHERE rowid = 3")
    con.commit()
    con.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    con.close()
    for name in ("page.sqlite", "row.sqlite"):
        before = (tmp_path / name).read_bytes()
        with pytest.raises(StoreError) as info:
            with ResultStore(tmp_path / name) as st:
                list(st.rows())
        assert "\n" not in str(info.value) and "not modified" in str(info.value)
        assert (tmp_path / name).read_bytes() == before


def test_malformed_stored_table_row_is_one_line(capsys, tmp_path):
    from kaleidospace.analysis.tables import fibre_dimension_table

    store = tmp_path / "t" / "results.sqlite"
    fibre_dimension_table([5], 2, ["anti"], starts=1, samples=1, include_extremes=False,
                          workers=1, progress=False, store=store)
    con = sqlite3.connect(store)
    con.execute("UPDATE results SET result = '{\"a\": 1}'")
    con.commit()
    con.close()
    line = one_line(*run(capsys, "table", "--n", "5", "--c-grid", "2", "-o", "anti",
                         "--no-extremes", "--starts", "1", "--samples", "1", "--workers", "1",
                         "--no-progress", "--out", str(tmp_path / "t"))[::2])
    assert "malformed" in line


def test_store_opened_read_only_when_it_cannot_be_written(tmp_path, monkeypatch):
    """A store the process may not write is read (nothing to compute), and a sweep that
    would have to compute refuses up front."""
    _filled_store(tmp_path / "s.sqlite")
    import kaleidospace.analysis.store as store_mod

    real_access = os.access
    monkeypatch.setattr(store_mod.os, "access",
                        lambda p, mode: False if mode == os.W_OK else real_access(p, mode))
    items = [SweepItem("diagnostic.sleep_square", params={"x": x}) for x in range(40)]
    res = run_sweep(items, seed=0, workers=1, progress=False, store=tmp_path / "s.sqlite")
    assert res.from_store == 40 and res.computed == 0
    with pytest.raises(StoreError, match="read-only"):
        run_sweep(items + [SweepItem("diagnostic.sleep_square", params={"x": 99})], seed=0,
                  workers=1, progress=False, store=tmp_path / "s.sqlite")
    with ResultStore(tmp_path / "s.sqlite") as st:
        assert st.readonly
        with pytest.raises(StoreError, match="read-only"):
            st.put(ItemKey("diagnostic.sleep_square", None, None, None, {"x": 1}, 0), {})


def test_store_on_a_read_only_file_system(tmp_path):
    """The real thing (root only: a tmpfs remounted read-only)."""
    if os.geteuid() != 0 or subprocess.run(["which", "mount"], capture_output=True).returncode:
        pytest.skip("needs root and mount")
    mnt = tmp_path / "ro"
    mnt.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "tmpfs", str(mnt)],
                      capture_output=True).returncode:
        pytest.skip("mount not permitted here")
    try:
        _filled_store(mnt / "s.sqlite")
        subprocess.run(["mount", "-o", "remount,ro", str(mnt)], check=True)
        items = [SweepItem("diagnostic.sleep_square", params={"x": x}) for x in range(40)]
        res = run_sweep(items, seed=0, workers=1, progress=False, store=mnt / "s.sqlite")
        assert res.from_store == 40 and [r["square"] for r in res.results] == [
            x * x for x in range(40)]
    finally:
        subprocess.run(["umount", "-l", str(mnt)], capture_output=True)


# ----------------------------------------------------------------------------- processes
def test_sweep_workers_die_with_a_killed_parent():
    psutil = pytest.importorskip("psutil")
    code = ("from kaleidospace.analysis.sweep import SweepItem, run_sweep\n"
            "run_sweep([SweepItem('diagnostic.sleep_square', params={'x': x, 'sleep': 120})"
            " for x in range(4)], workers=2, progress=False)\n")
    parent = subprocess.Popen([sys.executable, "-c", code], cwd=ROOT)
    try:
        proc = psutil.Process(parent.pid)
        deadline = time.monotonic() + 90
        workers: list = []
        while time.monotonic() < deadline:
            kids = proc.children(recursive=True)
            workers = [k for k in kids if "resource_tracker" not in " ".join(k.cmdline())]
            # a worker is running its items once its initializer has started the watchdog
            if len(workers) == 2 and all(w.num_threads() >= 2 for w in workers):
                break
            time.sleep(0.2)
        kids = proc.children(recursive=True)
        assert len(kids) >= 2, kids
    finally:
        os.kill(parent.pid, signal.SIGKILL)
        parent.wait()
    deadline = time.monotonic() + 10
    alive = kids
    while alive and time.monotonic() < deadline:
        alive = [k for k in alive if k.is_running() and k.status() != psutil.STATUS_ZOMBIE]
        time.sleep(0.2)
    for k in alive:
        k.kill()
    assert not alive, [" ".join(k.cmdline())[:80] for k in alive]


# ----------------------------------------------------------------------------- resources
def test_huge_c_grid_refused_up_front(capsys, no_compute, tmp_path):
    t0 = time.perf_counter()
    line = one_line(*run(capsys, "table", "--c-grid", "1000000", "--out",
                         str(tmp_path / "t"))[::2])
    assert "--max-items" in line and "100000" in line
    assert time.perf_counter() - t0 < 5 and not (tmp_path / "t").exists()


class _Stop(Exception):
    """Raised by a stubbed computation to stop a command at its first computation."""


def test_progress_visible_before_the_first_computation(capsys, monkeypatch, tmp_path):
    import kaleidospace.homotopy.sampling as sampling

    def stop(*args, **kwargs):
        raise _Stop

    monkeypatch.setattr(sampling, "sample_fibre", stop)
    monkeypatch.setattr("kaleidospace.cli.viz.sample_fibre", stop, raising=False)
    with pytest.raises(_Stop):
        main(["animate", "8", "--c", "0", "--out", str(tmp_path / "a.gif")])
    assert "animate: finding the configuration" in capsys.readouterr().err
    monkeypatch.setattr("kaleidospace.analysis.tables.table.run_sweep", stop)
    with pytest.raises(_Stop):
        main(["table", "--n", "6", "--out", str(tmp_path / "t")])
    assert "table: up to" in capsys.readouterr().err


# ---------------------------------------------------------------------------- Python API
def test_api_wrong_shapes_types_and_complex_values():
    from kaleidospace.homotopy.sampling import sample_fibre

    for starts in ("abc", [np.zeros((8, 2))], [np.full((8, 3), np.nan)], [np.zeros((8, 3))]):
        with pytest.raises(InvalidInputError, match="start_hinges"):
            sample_fibre(8, "anti", 0.3, 1, start_hinges=starts)
    for c in (np.complex128(0.3 + 0.1j), np.complex128(0.3), 0.3 + 0j):
        with pytest.raises(InvalidInputError, match="c must be a real number"):
            sample_fibre(8, "anti", c, 1)
    from kaleidospace.analysis.tables import fibre_dimension_table
    for grid in (10**6, 1, [float("nan")], "abc"):
        with pytest.raises(InvalidInputError, match="c_grid|c values|limit"):
            fibre_dimension_table([6], grid, ["anti"], workers=1, progress=False)


def test_twisting_number_of_an_open_curve_raises():
    from kaleidospace.analysis.topology import gauss_bonnet, twisting_number

    cfg = _hexagon()
    assert cfg.closure_error() > 1              # the Darboux curve is a straight line
    with pytest.raises(InvalidInputError, match="does not close"):
        twisting_number(cfg)
    with pytest.raises(InvalidInputError, match="does not close"):
        gauss_bonnet(cfg)


def test_option_objects_validate_their_counts():
    from dataclasses import dataclass

    from kaleidospace.moduli.validation import check_option_fields

    @dataclass
    class Options:
        max_iters: int = 3
        window: int = 0
        atol: float = 1e-12
        decrease: float = 0.5

        def __post_init__(self):
            check_option_fields(self, counts=("max_iters",), nonnegative_counts=("window",),
                                positive=("atol",), fractions=("decrease",))

    Options()
    for bad in ({"max_iters": -1}, {"max_iters": 1.5}, {"window": -1}, {"atol": float("nan")},
                {"atol": -1.0}, {"decrease": 2.0}):
        with pytest.raises(InvalidInputError, match="Options."):
            Options(**bad)


# ------------------------------------------- commands merged after the first sweep (issue 18)
@pytest.fixture
def deadline():
    """Fail (instead of hanging the suite) when a call that must be refused up front runs for
    more than 20 s (a hang of the unfixed code)."""
    def alarm(signum, frame):
        raise AssertionError("still running after 20 s: the input was not refused up front")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(20)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, old)


def _no_certify_search(monkeypatch):
    """A bad certify argument must be refused before the float search or the fibre sampling."""
    def boom(*args, **kwargs):
        raise AssertionError("computed before the input was checked")

    for mod, name in (("kaleidospace.certify.extreme", "float_extreme"),
                      ("kaleidospace.certify.extreme", "kkt_certificate_data"),
                      ("kaleidospace.certify.topology", "kkt_certificate_data"),
                      ("kaleidospace.certify.topology", "_fibre_points"),
                      ("kaleidospace.certify.witness", "witness_points")):
        monkeypatch.setattr(f"{mod}.{name}", boom)


@pytest.mark.parametrize("kind", ["binary", "utf16", "deep", "fifo", "dev-zero"])
def test_files_that_are_not_certificates_are_one_line(kind, capsys, tmp_path, deadline):
    """``check``: binary / UTF-16 / deeply nested files, a FIFO (would block) and /dev/zero
    (never ends) are one line, exit 2."""
    p = tmp_path / "c.json"
    if kind == "binary":
        p.write_bytes(bytes(range(256)))
    elif kind == "utf16":
        p.write_bytes('{"format": "kaleidospace-certificate"}'.encode("utf-16"))
    elif kind == "deep":
        p.write_text("[" * 100_000 + "]" * 100_000)
    elif kind == "fifo":
        os.mkfifo(p)
    else:
        p = Path("/dev/zero")
    line = one_line(*run(capsys, "check", str(p))[::2])
    assert str(p) in line or "certificate" in line


@pytest.fixture(scope="module")
def certificate6(tmp_path_factory):
    from kaleidospace.certify import certify_extreme

    path = tmp_path_factory.mktemp("cert") / "e6.json"
    certify_extreme(6, "anti", digits=20, starts=1, out=str(path))
    return json.loads(path.read_text())


@pytest.mark.parametrize("key,value", [("result", None), ("result", 1e308), ("result", []),
                                       ("box", "x")])
def test_certificate_with_a_malformed_field_is_one_line(key, value, certificate6, capsys,
                                                        tmp_path):
    """A valid certificate whose ``result`` (or ``box``) is not an object used to crash the
    checker (AttributeError)."""
    p = tmp_path / "c.json"
    p.write_text(json.dumps({**certificate6, key: value}))
    line = one_line(*run(capsys, "check", str(p))[::2])
    assert repr(key) in line and "must be an object" in line


@pytest.mark.parametrize("argv", [["linkage", "{fifo}"], ["view", "--from", "{fifo}", "--out",
                                                          "{tmp}/v.html"],
                                  ["linkage", "/dev/zero"]])
def test_input_files_that_are_not_regular_files_are_refused(argv, capsys, tmp_path, deadline):
    fifo = tmp_path / "f.json"
    os.mkfifo(fifo)
    argv = [a.format(fifo=fifo, tmp=tmp_path) for a in argv]
    line = one_line(*run(capsys, *argv)[::2])
    assert "not a regular file" in line


@pytest.mark.parametrize("cmd", ["table", "verify"])
@pytest.mark.parametrize("out", ["", " "])
def test_empty_output_folder_refused(cmd, out, capsys, no_compute, tmp_path, monkeypatch):
    """``--out ''`` used to write into the current folder (Path('') is '.')."""
    monkeypatch.chdir(tmp_path)
    line = one_line(*run(capsys, cmd, "--n", "6:6", "--out", out)[::2])
    assert "--out" in line and not list(tmp_path.iterdir())


@pytest.mark.parametrize("address", ["bogus", "", "tcp://host", "host:0", "ftp://h:1",
                                     "h:99999"])
def test_bad_scheduler_address_one_line_before_computing(address, capsys, no_compute,
                                                         tmp_path):
    line = one_line(*run(capsys, "table", "--n", "6:6", "--out", str(tmp_path / "t"),
                         "--scheduler", address)[::2])
    assert "--scheduler" in line and not (tmp_path / "t").exists()


def test_unreachable_scheduler_is_one_line():
    from kaleidospace.analysis import sweep as sweep_mod

    items = [SweepItem("diagnostic.sleep_square", params={"x": 1})]
    old = sweep_mod.SCHEDULER_TIMEOUT
    sweep_mod.SCHEDULER_TIMEOUT = 2
    try:
        with pytest.raises(InvalidInputError, match="cannot connect"):
            run_sweep(items, seed=0, scheduler="tcp://127.0.0.1:9", progress=False)
    finally:
        sweep_mod.SCHEDULER_TIMEOUT = old


@pytest.mark.parametrize("value", ["-1", "0", "47", "10001"])
def test_limit_checks_n_max_with_either_method(value, capsys, monkeypatch):
    """``limit --method continuum --n-max -1`` used to succeed, ignoring the option."""
    monkeypatch.setattr("kaleidospace.cli.extreme.continuum_limit",
                        lambda *a, **k: (_ for _ in ()).throw(AssertionError("computed")))
    line = one_line(*run(capsys, "limit", "--method", "continuum", "--n-max", value)[::2])
    assert "--n-max" in line


@pytest.mark.parametrize("argv", [["theta", "7", "--t", "1e300"], ["theta", "7", "--t", "-2e6"],
                                  ["theta", "20000000"]])
def test_theta_time_and_size_limits(argv, capsys, deadline):
    """|t| > 10^6 used to hang; N = 2 10^7 was accepted (~11 GB: out of memory here)."""
    one_line(*run(capsys, *argv)[::2])


def test_api_theta_and_continuum_arguments(deadline):
    from kaleidospace.analysis import continuum
    from kaleidospace.moduli import theta as th

    for kw in ({"t": float("inf")}, {"t": 1e300}, {"guess": (1, 2, 3)},
               {"guess": "0.4,0.6"}, {"guess": (float("inf"), float("inf"))},
               {"parameters": "p"}, {"digits": 10**6}, {"digits": 2.5}):
        with pytest.raises(InvalidInputError):
            th.theta_kaleidocycle(7, **kw)
    for args in ((1, float("nan"), 0.5), (1, "x", 0.5), (1, 0.5, float("inf"))):
        with pytest.raises(InvalidInputError):
            th.jacobi_theta(*args)
    for kw in ({"start": (1, 2, 3)}, {"start": "x"}, {"start": (-5.0, -1.0)},
               {"digits": 10**6}, {"branch": 0.5}):
        with pytest.raises(InvalidInputError):
            continuum.continuum_limit(**kw)
    for kw in ({"ns": "abc"}, {"ns": (float("nan"),)}, {"ns": (5, 8)}):
        with pytest.raises(InvalidInputError):
            continuum.correction_fit(**kw)
    for kw in ({"samples": 0}, {"samples": -1}, {"tolerance": float("nan")},
               {"tolerance": -1.0}, {"ns": 7}):
        with pytest.raises(InvalidInputError):
            continuum.conjecture5(**kw)
    from kaleidospace.errors import ConvergenceError
    with pytest.raises(ConvergenceError, match="start"):        # Newton leaves |q| < 1
        continuum.continuum_limit(start=(-5.0, 100.0))
    with pytest.raises(InvalidInputError, match="ContinuumLimit"):
        continuum.limit_curve_points(np.linspace(0, 1, 3), None)
    with pytest.raises(InvalidInputError, match="ContinuumLimit"):
        continuum.limit_curve_distance(7, "lim")


def test_api_certify_arguments_checked_before_computing(monkeypatch, tmp_path):
    from kaleidospace.certify import (
        certify_extreme,
        certify_topology,
        certify_witness,
        check_certificate,
    )
    from kaleidospace.errors import KaleidospaceError

    _no_certify_search(monkeypatch)
    (tmp_path / "afile").write_text("x")
    for kw in ({"seed": -1}, {"seed": 0.5}, {"starts": 0}, {"digits": 10**6},
               {"out": "/proc/x.json"}, {"out": str(tmp_path / "afile" / "x.json")},
               {"out": 5}, {"out": str(tmp_path / "x.txt")}):
        with pytest.raises(InvalidInputError):
            certify_extreme(6, **kw)
    for kw in ({"c": "abc"}, {"c": [0.1]}, {"c": "nan"}, {"c": 0.1, "twist": -1},
               {"c": 0.1, "samples": 0}, {"digits": 0}, {"seed": -1},
               {"out": "/proc/x.json"}):
        with pytest.raises(InvalidInputError):
            certify_topology(6, **kw)
    for kw in ({"c": "abc"}, {"c": float("nan")}, {"c": 0.1, "dimension": 1.5},
               {"c": 0.1, "dimension": -1}, {"c": 0.1, "seed": -1},
               {"c": 0.1, "out": "/proc/x.json"}):
        with pytest.raises(InvalidInputError):
            certify_witness(6, **kw)
    for bad in (None, 5, [], b"bytes"):
        with pytest.raises(KaleidospaceError, match="certificate"):
            check_certificate(bad)


# ------------------------------------- defects the sweep found in the critical / io / API code
def test_critical_and_inspect_of_a_valid_input_run(capsys):
    code, out, err = run(capsys, "critical", "6", "--starts", "0", "--families", "extreme")
    assert code == 0 and "Traceback" not in err


@pytest.mark.parametrize("families", ["", ","])
def test_critical_empty_families_refused(families, capsys):
    one_line(*run(capsys, "critical", "6", "--starts", "0", "--families", families)[::2])


@pytest.mark.parametrize("argv", [["--starts", "-1"], ["--starts", "1000000000"],
                                  ["--torus-max-m", "1"], ["--seed", "-3"]])
def test_critical_counts_are_bounded(argv, capsys):
    one_line(*run(capsys, "critical", "7", *argv)[::2])


@pytest.mark.parametrize("kw", [dict(seed=-1), dict(starts=10**9), dict(torus_max_m=1),
                                dict(ascent_starts=-2)])
def test_critical_set_arguments(kw):
    from kaleidospace.analysis.critical import critical_set

    with pytest.raises(InvalidInputError):
        critical_set(7, "anti", **kw)


@pytest.mark.parametrize("kind", ["huge-int", "deep", "rows"])
def test_inspect_of_undecodable_json_is_one_line(kind, capsys, tmp_path):
    p = tmp_path / ("x.json" if kind != "rows" else "x.csv")
    if kind == "huge-int":
        p.write_text('{"hinges": [[1' + "0" * 400 + ', 0, 0]], "orientation": "anti"}')
    elif kind == "deep":
        p.write_text("[" * 100_000 + "]" * 100_000)
    else:  # more rows than N may have: refused before parsing
        p.write_text("1,0,0\n" * 1_100_000)
    one_line(*run(capsys, "inspect", str(p), "--no-dimensions")[::2])


@pytest.mark.parametrize("path", [None, 5])
def test_read_configuration_of_a_non_path(path):
    from kaleidospace.moduli.io import read_configuration

    with pytest.raises(InvalidInputError, match="path"):
        read_configuration(path)


@pytest.mark.parametrize("kw", [dict(digits=0), dict(seed=2.5), dict(seed=-1),
                                dict(x0=np.zeros(3)), dict(x0="abc"), dict(starts=-1)])
def test_extreme_value_arguments(kw):
    from kaleidospace.homotopy.extreme import extreme_value

    with pytest.raises(InvalidInputError):
        extreme_value(7, "anti", **kw)


@pytest.mark.parametrize("hinges", [np.full((6, 3), np.nan), np.zeros(()), np.zeros((6, 2)),
                                    np.ones((6, 3)) * 1j, "abc"])
def test_projection_refuses_bad_hinges(hinges):
    from kaleidospace.homotopy.projection import project_configuration

    with pytest.raises(InvalidInputError):
        project_configuration(hinges, "anti")


@pytest.mark.parametrize("cmd,c", [("animate", "-1"), ("render", "1")])
def test_pictures_of_the_degenerate_fibres_refused_at_once(cmd, c, capsys, tmp_path):
    """<b_n, b_{n+1}> = +-1 forces b_{n+1} = +-b_n: no centre curve; refused before any search
    (animate 7 --c -1 used to run past a minute)."""
    suffix = ".gif" if cmd == "animate" else ".png"
    line = one_line(*run(capsys, cmd, "7", "--c", c, "--out", str(tmp_path / f"x{suffix}"))[::2])
    assert "degenerate" in line


@pytest.mark.parametrize("kw", [dict(seed=-1), dict(c=float("nan")), dict(c="x"),
                                dict(c=1.5)])
def test_inspect_configuration_arguments(kw):
    from kaleidospace.analysis.inspection import inspect_configuration
    from kaleidospace.homotopy.extreme import extreme_value

    cfg = extreme_value(7, "anti", starts=1).configuration
    with pytest.raises(InvalidInputError):
        inspect_configuration(cfg, dimensions=False, **kw)


@pytest.mark.parametrize("text", ['["\\u001e0"]', '["a\\u2028b"]', '["x\\ry"]', '["\\u0085"]'])
def test_error_quoting_a_line_separator_from_the_file_is_one_line(tmp_path, capsys, text):
    """A message that quotes a user's value containing a character ``str.splitlines`` breaks at
    (record separator, line / paragraph separators, carriage return, NEL) is still one line:
    the character is escaped (found by the property test of ``view --from``)."""
    f = tmp_path / "in.json"
    f.write_text(text)
    with pytest.raises(SystemExit) as exc:
        main(["inspect", str(f)])
    err = capsys.readouterr().err
    assert exc.value.code == 2
    assert len(err.splitlines()) == 1 and err.startswith("kaleidospace: error:"), err

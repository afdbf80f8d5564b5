"""Property-based tests (hypothesis): generated bad values for every command's options and the
public functions' arguments, and generated valid inputs with their invariants.

Bad values must give exit code 2 and one line without a traceback (CLI, run in-process through
:func:`kaleidospace.cli.main`) or :class:`~kaleidospace.errors.InvalidInputError` (API), before
anything is computed. Valid inputs must give residuals below the stated bound and results that
depend only on the seed.

The profile ``ci`` (the default; ``HYPOTHESIS_PROFILE=dev`` for a longer run) bounds the
number of examples and has no deadline, so that the suite stays within its time budget.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import kaleidospace.analysis.critical  # noqa: F401  (imported before any guard replaces
import kaleidospace.analysis.inspection  # noqa: F401  extreme_value: a module imported while
import kaleidospace.certify  # noqa: F401  the guard is in place would keep the guard)
import kaleidospace.viz.view  # noqa: F401
from kaleidospace.cli import main
from kaleidospace.errors import InvalidInputError

# "ci": the same examples on every run (a CI result is reproducible); "dev": new random
# examples each run, to look for new defects (HYPOTHESIS_PROFILE=dev)
settings.register_profile("ci", max_examples=12, deadline=None, derandomize=True,
                          suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                 HealthCheck.too_slow])
settings.register_profile("dev", max_examples=200, deadline=None,
                          suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                 HealthCheck.too_slow])
PROFILE = settings.get_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


def _guard(monkeypatch) -> None:
    """No extreme value, fibre sample or sweep may run for a bad input."""
    import importlib

    def boom(*args, **kwargs):
        raise AssertionError("computed before the input was checked")

    monkeypatch.setattr(importlib.import_module("kaleidospace.homotopy.extreme"),
                        "extreme_value", boom)
    monkeypatch.setattr(importlib.import_module("kaleidospace.homotopy.sampling"),
                        "sample_fibre", boom)
    monkeypatch.setattr("kaleidospace.analysis.tables.table.run_sweep", boom)
    monkeypatch.setattr("kaleidospace.analysis.verify.run.run_sweep", boom)


def _run(capsys, argv: list[str]) -> tuple[int, str]:
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else 1
    return code, capsys.readouterr().err


def _assert_one_line(code: int, err: str, argv: list[str]) -> None:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert code == 2, (argv, code, err)
    assert len(lines) == 1 and "Traceback" not in err, (argv, err)
    assert lines[0].startswith("kaleidospace: error:"), (argv, err)


# ------------------------------------------------------------------- generated bad values
def _fmt(x: float) -> str:
    return repr(float(x))


non_finite = st.sampled_from(["nan", "inf", "-inf", "NaN", "1e400"])
not_a_number = st.text(alphabet="abcxyz,;+j ", min_size=1, max_size=6).filter(
    lambda s: s.strip() not in ("", "j") and not s.strip().startswith("-"))
negative_int = st.integers(max_value=-1).map(str)
non_integer = st.floats(allow_nan=False, allow_infinity=False).filter(
    lambda x: not float(x).is_integer()).map(_fmt)

#: a bad seed: negative, non-integer or not a number
bad_seed = st.one_of(negative_int, non_integer, not_a_number)


def bad_count(minimum: int, maximum: int | None = None) -> st.SearchStrategy[str]:
    """Integers below ``minimum`` or above ``maximum``, non-integers, text."""
    parts = [st.integers(max_value=minimum - 1).map(str), non_integer, not_a_number]
    if maximum is not None:
        parts.append(st.integers(min_value=maximum + 1, max_value=maximum * 10**6).map(str))
    return st.one_of(*parts)


def bad_positive(maximum: float | None = None, allow_zero: bool = False
                 ) -> st.SearchStrategy[str]:
    """Non-finite, negative (and zero unless allowed), too large, text."""
    neg = st.floats(max_value=-1e-300, allow_nan=False, allow_infinity=False).map(_fmt)
    parts = [non_finite, neg, not_a_number]
    if not allow_zero:
        parts.append(st.just("0"))
    if maximum is not None:
        parts.append(st.floats(min_value=maximum * 1.01, max_value=1e300).map(_fmt))
    return st.one_of(*parts)


bad_c = st.one_of(non_finite, not_a_number, st.sampled_from(["1+1j", "0.3j"]),
                  st.floats(min_value=1.0 + 1e-9, max_value=1e300).map(_fmt),
                  st.floats(max_value=-1.0 - 1e-9, min_value=-1e300).map(_fmt))
def bad_n(minimum: int = 6, maximum: int = 10**6) -> st.SearchStrategy[str]:
    """N below ``minimum`` or above the limit (10^6), non-integers, text."""
    return st.one_of(st.integers(min_value=-10, max_value=minimum - 1).map(str),
                     st.integers(min_value=maximum + 1, max_value=10**30).map(str),
                     non_integer, not_a_number)

#: (base command line, option, strategy of bad values). Commands whose positional argument is
#: N get an entry with option None: the value replaces N.
OUT = "{tmp}/x"
OPTIONS = [
    (["extreme", "8"], "--seed", bad_seed), (["extreme", "8"], "--starts", bad_count(1, 1000)),
    (["extreme", "8"], "--digits", bad_count(1, 2000)), (["extreme", "{n}"], None, bad_n()),
    (["fibre", "8", "--c", "0.3"], "--seed", bad_seed),
    (["fibre", "8", "--c", "0.3"], "--samples", bad_count(1, 10_000)),
    (["fibre", "8", "--c", "0.3"], "--max-starts", bad_count(1, 1_000_000)),
    (["fibre", "8"], "--c", bad_c), (["fibre", "{n}", "--c", "0.3"], None, bad_n(3)),
    (["flow", "7"], "--seed", bad_seed), (["flow", "7"], "--rtol", bad_positive(1e-3)),
    (["flow", "7"], "--atol", bad_positive(1e-3)),
    (["flow", "7"], "--periods", bad_positive(1000.0)), (["flow", "{n}"], None, bad_n()),
    (["topology", "7"], "--seed", bad_seed), (["topology", "{n}"], None, bad_n()),
    (["circle", "7"], "--seed", bad_seed), (["circle", "7"], "--starts", bad_count(1, 1000)),
    (["circle", "7"], "--tol", bad_positive(1e-2)), (["circle", "{n}"], None, bad_n()),
    (["render", "7", "--out", OUT + ".png"], "--seed", bad_seed),
    (["render", "7", "--out", OUT + ".png"], "--c", bad_c),
    (["render", "7", "--out", OUT + ".png"], "--eps", bad_positive(1e6)),
    (["render", "7", "--out", OUT + ".png"], "--hinge-length", bad_positive(1e6)),
    (["render", "7", "--out", OUT + ".png"], "--dpi", bad_count(1, 1200)),
    (["render", "{n}", "--out", OUT + ".png"], None, bad_n()),
    (["animate", "7", "--out", OUT + ".gif"], "--seed", bad_seed),
    (["animate", "7", "--out", OUT + ".gif"], "--fps", bad_count(1, 120)),
    (["animate", "7", "--out", OUT + ".gif"], "--dpi", bad_count(1, 600)),
    (["animate", "7", "--out", OUT + ".gif"], "--frames", bad_count(2, 2000)),
    (["animate", "7", "--out", OUT + ".gif"], "--eps", bad_positive(1e6)),
    (["animate", "7", "--out", OUT + ".gif"], "--max-time", bad_positive(1e5)),
    (["animate", "7", "--out", OUT + ".gif"], "--c", bad_c),
    (["net", "7", "--out", OUT + ".svg"], "--seed", bad_seed),
    (["net", "7", "--out", OUT + ".svg"], "--unit-mm", bad_positive(1e4)),
    (["net", "7", "--out", OUT + ".svg"], "--hinge-length", bad_positive(1e6)),
    (["stl", "7", "--out", OUT + ".stl"], "--seed", bad_seed),
    (["stl", "7", "--out", OUT + ".stl"], "--eps", bad_positive(1e6)),
    (["stl", "7", "--out", OUT + ".stl"], "--clearance", bad_positive(1e6, allow_zero=True)),
    (["stl", "7", "--out", OUT + ".stl"], "--c", bad_c),
    (["view", "7", "--out", OUT + ".html"], "--seed", bad_seed),
    (["view", "7", "--out", OUT + ".html"], "--frames", bad_count(2, 2000)),
    (["view", "7", "--out", OUT + ".html"], "--eps", bad_positive(1e6)),
    (["view", "7", "--out", OUT + ".html"], "--thickness", bad_positive(1e6, allow_zero=True)),
    (["view", "7", "--out", OUT + ".html"], "--t-final", bad_positive(1e5)),
    (["system"], None, bad_n(3)), (["system", "6"], "--c", bad_c),
    (["system", "6"], "--max-n", bad_count(3)),
    (["theta", "7"], "--t", st.one_of(non_finite, not_a_number)),
    (["theta", "7"], "--m", bad_count(1, 10_000)),
    (["witness", "6", "--c", "0"], "--dim", st.one_of(non_integer, not_a_number)),
    (["certify", "extreme", "7", "--out", OUT + ".json"], "--seed", bad_seed),
    (["certify", "extreme", "7", "--out", OUT + ".json"], "--digits", bad_count(1, 1000)),
    (["certify", "topology", "7", "--out", OUT + ".json"], "--c", bad_c),
    (["certify", "witness", "6", "--out", OUT + ".json"], "--c", bad_c),
    (["images"], "--seed", bad_seed), (["images"], "--starts", bad_count(1, 100)),
    (["images"], "--n", bad_n()),
    (["limit"], "--seed", bad_seed), (["limit"], "--n-max", bad_count(48, 10_000)),
    (["table", "--out", OUT], "--seed", bad_seed),
    (["table", "--out", OUT], "--c-grid", bad_count(2, 10_000_000)),
    (["table", "--out", OUT], "--starts", bad_count(1, 100_000)),
    (["table", "--out", OUT], "--samples", bad_count(1, 100_000)),
    (["table", "--out", OUT], "--workers", bad_count(1, 1024)),
    (["table", "--out", OUT], "--max-items", bad_count(1)),
    (["table", "--out", OUT], "--n", bad_n(3)),
    (["verify", "--out", OUT], "--seed", bad_seed),
    (["verify", "--out", OUT], "--small-n-starts", bad_count(1, 1_000_000)),
    (["verify", "--out", OUT], "--certify-digits", bad_count(1, 1000)),
    (["verify", "--out", OUT], "--n", bad_n()),
    (["linkage", "{tmp}/none.json"], "--seed", bad_seed),
    (["linkage", "{tmp}/none.json"], "--starts", bad_count(1, 100_000)),
    (["linkage", "{tmp}/none.json"], "--max-memory", bad_positive()),
    # commands merged after the first sweep
    (["theta", "7"], "--digits", bad_count(1, 2000)),
    (["theta", "7"], "--guess", st.one_of(not_a_number, st.sampled_from(
        ["nan,0.5", "inf,inf", "1,2,3", "0.4", "1e400,0.5"]))),
    (["theta", "{n}"], None, bad_n(6, 10**7)),
    (["certify", "extreme", "{n}", "--out", OUT + ".json"], None, bad_n()),
    (["certify", "extreme", "7", "--out", OUT + ".json"], "--starts", bad_count(1, 100)),
    (["certify", "topology", "7", "--out", OUT + ".json"], "--samples", bad_count(1, 1000)),
    (["certify", "topology", "7", "--out", OUT + ".json", "--c", "0.1"], "--twist",
     bad_count(0, 10_000)),
    (["certify", "topology", "7", "--out", OUT + ".json"], "--seed", bad_seed),
    (["certify", "witness", "6", "--c", "0.1", "--out", OUT + ".json"], "--dim",
     bad_count(0, 10_000)),
    (["certify", "witness", "6", "--c", "0.1", "--out", OUT + ".json"], "--seed", bad_seed),
    (["critical", "6"], "--starts", negative_int), (["critical", "6"], "--seed", bad_seed),
    (["critical", "6"], "--torus-max-m", st.integers(max_value=1).map(str)),
    (["critical", "{n}"], None, bad_n()),
    (["limit", "--method", "continuum"], "--digits", bad_count(5, 2000)),
    (["limit", "--method", "continuum"], "--n-max", bad_count(48, 10_000)),
    (["inspect", "{tmp}/none.json"], "--seed", bad_seed),
    (["view", "7", "--out", OUT + ".html"], "--hinge-length", bad_positive(1e6)),
    (["view", "{n}", "--out", OUT + ".html"], None, bad_n()),
    (["table", "--out", OUT], "--scheduler", st.one_of(not_a_number, st.sampled_from(
        ["tcp://h", "h:0", "h:70000", "ftp://h:1", ""]))),
]


@pytest.mark.parametrize("base,option,values", OPTIONS,
                         ids=[" ".join(b[:1] + [o or "N"]) for b, o, _ in OPTIONS])
def test_cli_bad_values_are_one_line(base, option, values, capsys, monkeypatch):
    _guard(monkeypatch)
    tmp = tempfile.mkdtemp(prefix="ks-prop-")

    @settings(PROFILE)
    @given(value=values)
    def check(value):
        argv = [a.format(tmp=tmp, n=value) for a in base]
        if option is not None:
            argv += [option, value]
        elif "{n}" not in " ".join(base):
            argv.insert(1, value)
        code, err = _run(capsys, argv)
        _assert_one_line(code, err, argv)

    check()
    assert not any(Path(tmp).iterdir())       # nothing written for a bad input


# ------------------------------------------------------------------ generated bad files
_json_leaf = st.one_of(st.none(), st.booleans(), st.integers(-10**12, 10**12),
                       st.floats(allow_nan=False, allow_infinity=False), st.text(max_size=8))
_json = st.recursive(_json_leaf, lambda kids: st.one_of(
    st.lists(kids, max_size=4), st.dictionaries(st.text(max_size=8), kids, max_size=4)),
    max_leaves=12)
#: bytes that are not a configuration, certificate or network: binary, UTF-16, random text,
#: random JSON documents (also objects with the expected keys holding random values)
bad_file = st.one_of(
    st.binary(min_size=1, max_size=64).map(lambda b: b"\x00" + b),
    st.text(max_size=40).map(lambda t: t.encode("utf-16")),
    st.text(alphabet="abc{}[],: \n\"", max_size=40).map(str.encode),
    _json.map(lambda d: json.dumps(d).encode()),
    st.fixed_dictionaries({"hinges": _json, "orientation": _json}).map(
        lambda d: json.dumps(d).encode()),
    st.fixed_dictionaries({"format": st.just("kaleidospace-certificate"), "version": st.just(1),
                           "kind": st.sampled_from(["extreme", "topology", "witness", "x"]),
                           "system": _json, "box": _json, "claims": _json}).map(
        lambda d: json.dumps(d).encode()),
    st.fixed_dictionaries({"vertices": _json, "edges": _json}).map(
        lambda d: json.dumps(d).encode()))

FILE_COMMANDS = [["check", "{f}"], ["linkage", "{f}"], ["inspect", "{f}", "--no-dimensions"],
                 ["view", "--from", "{f}", "--out", "{tmp}/v.html"]]


@pytest.mark.parametrize("argv", FILE_COMMANDS, ids=lambda a: a[0])
def test_cli_bad_files_are_one_line(argv, capsys, monkeypatch):
    """A file that is not what the command reads gives exit 2 and one line (or, for ``check``
    of a well-formed but false certificate, exit 1 and one line); never a traceback."""
    _guard(monkeypatch)
    tmp = tempfile.mkdtemp(prefix="ks-prop-")

    @settings(PROFILE, max_examples=3 * PROFILE.max_examples)
    @given(data=bad_file)
    def check(data):
        f = Path(tmp) / "in.json"
        f.write_bytes(data)
        args = [a.format(f=f, tmp=tmp) for a in argv]
        code, err = _run(capsys, args)
        lines = [ln for ln in err.splitlines() if ln.strip()]
        assert code in ((1, 2) if argv[0] == "check" else (2,)), (args, data, code, err)
        assert len(lines) == 1 and "Traceback" not in err, (args, data, err)
        assert lines[0].startswith("kaleidospace:"), (args, err)

    check()
    assert not (Path(tmp) / "v.html").exists()


@settings(PROFILE, max_examples=3 * PROFILE.max_examples)
@given(data=_json)
def test_api_check_certificate_of_random_data_is_a_certificate_error(data):
    """``check_certificate`` of any parsed JSON either raises CertificateError (one line) or
    returns a verdict that is not 'verified'; no other exception."""
    from kaleidospace.certify import check_certificate
    from kaleidospace.certify.certificate import CertificateError

    doc = {"format": "kaleidospace-certificate", "version": 1, "kind": "extreme",
           "system": data, "box": data, "claims": data, "result": data}
    for d in (data, doc, {**doc, "kind": "topology"}, {**doc, "kind": "witness"}):
        try:
            r = check_certificate(d)
        except CertificateError as exc:
            assert "\n" not in str(exc)
        else:
            assert not r.verified


# --------------------------------------------------------------------- API bad arguments
def _not_a_float(text: str) -> bool:
    """Text that does not parse as a finite number (the API, like the CLI, reads "1e-3")."""
    try:
        return not math.isfinite(float(text))
    except ValueError:
        return True


api_bad_seed = st.one_of(st.integers(max_value=-1), st.floats(), st.booleans(), st.text(),
                         st.complex_numbers())
api_bad_c = st.one_of(st.floats().filter(lambda x: not -1 <= x <= 1),
                      st.complex_numbers().filter(lambda z: z.imag != 0),
                      st.builds(np.complex128, st.floats(-1, 1)), st.text(), st.booleans())


@settings(PROFILE)
@given(seed=api_bad_seed)
def test_api_bad_seeds(seed):
    from kaleidospace.analysis.sweep import SweepItem, run_sweep
    from kaleidospace.homotopy.sampling import sample_fibre
    from kaleidospace.moduli.validation import check_seed

    with pytest.raises(InvalidInputError):
        check_seed(seed)
    with pytest.raises(InvalidInputError):
        run_sweep([SweepItem("diagnostic.sleep_square")], seed=seed, workers=1, progress=False)
    with pytest.raises(InvalidInputError):
        sample_fibre(7, "anti", 0.2, 1, seed=seed)


@settings(PROFILE)
@given(c=api_bad_c)
def test_api_bad_c(c):
    from kaleidospace.homotopy.sampling import sample_fibre
    from kaleidospace.moduli.validation import check_c

    with pytest.raises(InvalidInputError):
        check_c(c)
    with pytest.raises(InvalidInputError):
        sample_fibre(7, "anti", c, 1)


@settings(PROFILE)
@given(rtol=st.one_of(st.floats().filter(lambda x: not 2.3e-14 <= x <= 1e-3),
                      st.text().filter(_not_a_float)),
       atol=st.floats(1e-15, 1e-6))
def test_api_bad_flow_tolerances(rtol, atol):
    from kaleidospace.analysis.flows import check_flow_tolerances, flow_orbit

    with pytest.raises(InvalidInputError, match="rtol"):
        check_flow_tolerances(rtol, atol)
    with pytest.raises(InvalidInputError, match="rtol"):
        flow_orbit(None, rtol=rtol, atol=atol)         # refused before the configuration


@settings(PROFILE)
@given(tol=st.one_of(st.floats().filter(lambda x: not 0 < x <= 1e-2),
                    st.text().filter(_not_a_float)),
       starts=st.one_of(st.integers(max_value=0), st.floats()))
def test_api_bad_circle_arguments(tol, starts):
    from kaleidospace.analysis.circle import circle_test

    with pytest.raises(InvalidInputError):
        circle_test(7, tol=tol)
    with pytest.raises(InvalidInputError):
        circle_test(7, starts=starts)


@settings(PROFILE)
@given(grid=st.one_of(st.integers(max_value=1), st.integers(min_value=10**7 + 1),
                      st.lists(st.floats().filter(lambda x: not -1 <= x <= 1), min_size=1,
                               max_size=3)),
       starts=st.integers(max_value=0))
def test_api_bad_table_arguments(grid, starts):
    from kaleidospace.analysis.tables import fibre_dimension_table

    with pytest.raises(InvalidInputError):
        fibre_dimension_table([6], grid, ["anti"], workers=1, progress=False)
    with pytest.raises(InvalidInputError):
        fibre_dimension_table([6], 3, ["anti"], starts=starts, workers=1, progress=False)


@settings(PROFILE)
@given(unit_tol=st.one_of(st.floats().filter(lambda x: not (x > 0 and math.isfinite(x))),
                          st.text().filter(_not_a_float)),
       bad=st.sampled_from([np.nan, np.inf, -np.inf]), row=st.integers(0, 5))
def test_api_bad_hinges(unit_tol, bad, row):
    from kaleidospace.moduli import Configuration
    from kaleidospace.moduli.validation import check_hinges

    b = np.eye(3)[[2, 0, 1, 2, 0, 1]]
    with pytest.raises(InvalidInputError):
        check_hinges(b, unit_tol=unit_tol)
    b = b.copy()
    b[row, 1] = bad
    with pytest.raises(InvalidInputError):
        Configuration(b, "anti")


@settings(PROFILE)
@given(fps=st.one_of(st.integers(max_value=0), st.integers(min_value=121), st.floats()),
       dpi=st.one_of(st.integers(max_value=0), st.integers(min_value=601)),
       unit_mm=st.one_of(st.floats().filter(lambda x: not (x > 0 and math.isfinite(x))),
                         st.text().filter(_not_a_float)))
def test_api_bad_writer_options(fps, dpi, unit_mm, tmp_path_factory):
    from kaleidospace.viz.animate import check_animation_output
    from kaleidospace.viz.net import development, draw_net

    out = tmp_path_factory.mktemp("w")
    with pytest.raises(InvalidInputError):
        check_animation_output(out / "a.gif", fps=fps)
    with pytest.raises(InvalidInputError):
        check_animation_output(out / "a.gif", dpi=dpi)
    with pytest.raises(InvalidInputError):
        draw_net(development(7, 0.3), out / "n.svg", unit_mm=unit_mm)
    assert not list(out.iterdir())


@settings(PROFILE)
@given(t=st.one_of(st.floats().filter(lambda x: not abs(x) <= 1e6), st.text().filter(
    _not_a_float)), guess=st.one_of(st.tuples(st.floats(), st.floats()).filter(
        lambda g: not all(map(math.isfinite, g))), st.text(), st.lists(st.floats(), min_size=3)))
def test_api_bad_theta_arguments(t, guess):
    from kaleidospace.moduli.theta import theta_kaleidocycle

    with pytest.raises(InvalidInputError):
        theta_kaleidocycle(7, t=t)
    with pytest.raises(InvalidInputError):
        theta_kaleidocycle(7, guess=guess)


@settings(PROFILE)
@given(c=st.one_of(bad_c, st.text().filter(_not_a_float)),
       digits=st.one_of(st.integers(max_value=0), st.integers(min_value=1001), st.floats()))
def test_api_bad_certify_arguments(c, digits, monkeypatch):
    """Refused before any float search (the search functions are replaced by a guard)."""
    from kaleidospace.certify import certify_extreme, certify_topology, certify_witness

    def boom(*args, **kwargs):
        raise AssertionError("computed before the input was checked")

    for name in ("kaleidospace.certify.extreme.kkt_certificate_data",
                 "kaleidospace.certify.topology.kkt_certificate_data",
                 "kaleidospace.certify.topology._fibre_points",
                 "kaleidospace.certify.witness.witness_points"):
        monkeypatch.setattr(name, boom)
    with pytest.raises(InvalidInputError):
        certify_topology(7, c=c)
    with pytest.raises(InvalidInputError):
        certify_witness(6, c=c)
    with pytest.raises(InvalidInputError):
        certify_extreme(7, digits=digits)


# ----------------------------------------------------------------- valid inputs: invariants
@settings(PROFILE)
@given(seed=st.integers(min_value=0, max_value=2**200), xs=st.lists(st.integers(0, 50),
                                                                    min_size=1, max_size=4))
def test_sweep_results_depend_only_on_the_seed(seed, xs):
    from kaleidospace.analysis.sweep import SweepItem, run_sweep

    items = [SweepItem("diagnostic.sleep_square", params={"x": x}) for x in xs]
    with tempfile.TemporaryDirectory() as d:
        a = run_sweep(items, seed=seed, workers=1, progress=False, store=Path(d) / "s.sqlite")
        b = run_sweep(items[::-1], seed=seed, workers=1, progress=False,
                      store=Path(d) / "s.sqlite")
    c = run_sweep(items, seed=seed, workers=1, progress=False)
    assert a.results == b.results[::-1] == c.results
    assert b.computed == 0 and all(0 <= r["draw"] < 1 and r["square"] == r["x"] ** 2
                                   for r in a.results)


@settings(PROFILE, max_examples=min(PROFILE.max_examples, 4))
@given(n=st.integers(7, 9), c=st.floats(-0.6, -0.1), seed=st.integers(0, 2**70))
def test_fibre_points_solve_the_system_and_repeat_with_the_seed(n, c, seed):
    """Points of pi_c^-1(c) (anti, c in the image [-1, c*_N]) have (eq:DH) residual below the
    sampler's acceptance bound, and the same seed gives the same points."""
    from kaleidospace.homotopy.sampling import ACCEPT_TOL, sample_fibre
    from kaleidospace.moduli.equations import KaleidocycleEquations

    a = sample_fibre(n, "anti", c, 1, seed=seed, max_starts=10)
    b = sample_fibre(n, "anti", c, 1, seed=seed, max_starts=10)
    # the same seed gives the same outcome; 10 random starts do not always reach the fibre
    # (N = 8, c = -0.5, seed 0: none of them converges), so the residual bound is stated for
    # the points found
    assert a.nonempty == b.nonempty and a.residuals == b.residuals
    assert a.nonempty or a.status.value == "failed"
    eq = KaleidocycleEquations(n, "anti", c=c)
    for cfg, r in zip(a.configurations, a.residuals, strict=True):
        assert r <= ACCEPT_TOL
        assert float(np.max(np.abs(eq.residual(eq.join(cfg.hinges))))) <= ACCEPT_TOL
        assert abs(cfg.c - c) <= 1e-9


@settings(PROFILE)
@given(seed=st.integers(0, 2**64), n=st.integers(6, 40))
def test_distance_mod_o3_is_invariant(seed, n):
    """A configuration and its image under a random orthogonal map are at distance 0 mod
    O(3)."""
    from kaleidospace.moduli import Configuration
    from kaleidospace.numerics.hinges import random_hinges

    rng = np.random.default_rng(seed)
    cfg = Configuration(random_hinges(n, rng), "anti")
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    assert cfg.distance(cfg.transformed(q)) < 1e-9


@settings(PROFILE)
@given(seed=st.integers(min_value=0, max_value=2**300))
def test_seed_column_is_deterministic(seed):
    from kaleidospace.analysis.store import seed_column

    v = seed_column(seed)
    assert v == seed_column(seed) and -(2**63) <= v < 2**63
    assert (v == seed) if seed < 2**63 else v < 0


@settings(PROFILE)
@given(lo=st.integers(3, 500), span=st.integers(0, 500), step=st.integers(1, 7))
def test_n_ranges(lo, span, step):
    from kaleidospace.cli.common import parse_n_range

    ns = parse_n_range(f"{lo}:{lo + span}:{step}")
    assert ns[0] == lo and ns[-1] <= lo + span and len(ns) == span // step + 1


@settings(PROFILE, max_examples=min(PROFILE.max_examples, 6))
@given(n=st.integers(6, 60), t=st.floats(-1.0, 1.0))
def test_theta_kaleidocycles_solve_the_system(n, t):
    """The theta construction (m = 3) at any time t is a point of M_N^- with c = c*_N: (eq:DH)
    residual below its bound, unit hinges, c independent of t."""
    from kaleidospace.moduli.theta import theta_kaleidocycle

    a, b = theta_kaleidocycle(n, t=t), theta_kaleidocycle(n)
    assert a.status.is_success and a.residual <= a.residual_bound
    assert np.allclose(np.linalg.norm(a.configuration.hinges, axis=1), 1, atol=1e-14)
    assert abs(a.c_float - b.c_float) <= 1e-14 and a.c == b.c


@pytest.fixture(scope="module")
def certificate6(tmp_path_factory):
    from kaleidospace.certify import certify_extreme

    path = tmp_path_factory.mktemp("cert") / "e6.json"
    certify_extreme(6, "anti", digits=20, starts=1, out=str(path))
    return json.loads(path.read_text())


@settings(PROFILE, max_examples=min(PROFILE.max_examples, 6))
@given(shift=st.integers(1, 10**6), widen=st.booleans())
def test_check_rejects_an_enclosure_that_misses_the_value(certificate6, shift, widen):
    """Moving the stored lower end above the stored upper end (the enclosure then misses
    c*_N) is rejected by ``check``; widening the enclosure downwards keeps it verified."""
    from decimal import Decimal

    from kaleidospace.certify import check_certificate

    d = json.loads(json.dumps(certificate6))
    lo, hi = Decimal(d["result"]["lower"]), Decimal(d["result"]["upper"])
    width = hi - lo
    if widen:
        d["result"]["lower"] = str(lo - shift * width)
        assert check_certificate(d).verified
    else:
        d["result"]["lower"] = str(hi + shift * width)
        r = check_certificate(d)
        assert not r.verified and "enclosure" in r.reason

"""The verification report: a small run of ``kaleidospace verify`` and the table command."""

from __future__ import annotations

import json

import pytest

from kaleidospace.analysis.verify import CLAIMS, FAILS, HOLDS, NOT_COMPUTED, QUALIFIED
from kaleidospace.cli import main


def _verdicts(path):
    data = json.loads((path / "report.json").read_text())
    return data, {(v["claim"], v["n"], v["orientation"]): v for v in data["verdicts"]}


def test_verify_small_range(tmp_path, capsys):
    out = tmp_path / "v"
    main(["verify", "--n", "6:7", "--out", str(out), "--workers", "1", "--no-progress",
          "--small-n-starts", "12", "--seed", "0"])
    data, v = _verdicts(out)
    assert (out / "report.md").read_text().startswith("# Verification")
    assert {x["verdict"] for x in data["verdicts"]} <= {HOLDS, FAILS, QUALIFIED, NOT_COMPUTED}
    assert {x["claim"] for x in data["verdicts"]} == set(CLAIMS)   # every claim reported
    for x in data["verdicts"]:                                     # with its evidence
        assert x["verdict"] == NOT_COMPUTED or (x["numbers"] and x["method"])
        assert x["seed"] == 0
    # the paper's images, the circle, the involution, the flows and 3 half twists, N = 7
    for claim, o in (("images", "anti"), ("images", "oriented"), ("conj1_circle", "anti"),
                     ("conj1_involution", "anti"), ("conj2_sine_gordon", "anti"),
                     ("conj4_three_half_twists", "anti"), ("generic_dof", "anti"),
                     ("generic_dof", "oriented")):
        assert v[(claim, 7, o)]["verdict"] == HOLDS, (claim, v[(claim, 7, o)])
    assert v[("fibre_1d", 7, None)]["numbers"]["+c*_real"] == 1
    assert v[("conj2_sine_gordon", 7, "anti")]["numbers"]["orbit_to_loop"] < 1e-6
    assert v[("conj4_three_half_twists", 7, "anti")]["numbers"]["twisting_numbers"] == "[3]"
    # N = 6: c*_6 = 0 and the Bricard fibre has one DOF in all three senses
    n6 = v[("n6_remark", 6, "anti")]
    assert n6["verdict"] == HOLDS and abs(n6["numbers"]["c_star_6"]) < 1e-9
    assert (n6["numbers"]["zariski"], n6["numbers"]["complex"], n6["numbers"]["real"]) == (1,) * 3
    for n in (3, 4, 5):                          # no Kaleidocycles for N <= 5
        assert v[("small_n", n, None)]["verdict"] == HOLDS
        assert v[("small_n", n, None)]["numbers"]["anti_nondegenerate"] == 0
    c5 = v[("conj5_limit_curve", None, None)]      # from the theta continuum limit
    assert c5["verdict"] == QUALIFIED and c5["numbers"]["decreasing"]
    assert c5["numbers"]["torsion_sign_constant"] and c5["numbers"]["rate"] > 1.5
    assert v[("n_arccos", None, None)]["numbers"]["values"][0] > \
        v[("n_arccos", None, None)]["numbers"]["values"][1]
    # the critical circles: N = 7, the maximum c*_7 on M^- and its image -c*_7 on M^+
    crit = v[("critical_circles", 7, None)]
    assert crit["verdict"] == HOLDS
    c_star = v[("conj1_circle", 7, "anti")]["numbers"]["c_star"]
    assert any(abs(x - c_star) < 1e-9 for x in crit["numbers"]["anti_values"])
    assert any(abs(x + c_star) < 1e-9 for x in crit["numbers"]["oriented_values"])
    assert v[("critical_circles", 6, None)]["verdict"] == HOLDS
    # a rerun reads everything from the store and reaches the same verdicts
    out2 = tmp_path / "v2"
    capsys.readouterr()
    main(["verify", "--n", "6:7", "--out", str(out2), "--workers", "1", "--no-progress",
          "--small-n-starts", "12", "--store", str(out / "results.sqlite"), "--json"])
    summary = json.loads(capsys.readouterr().out)
    data2, v2 = _verdicts(out2)
    # its summary states the throughput: verdicts and computed items per second (none
    # computed: all read from the store)
    assert summary["verdicts"] == len(data2["verdicts"]) and summary["items_computed"] == 0
    assert summary["items_per_second"] == 0.0
    assert abs(summary["verdicts_per_second"] * summary["elapsed"] - summary["verdicts"]) \
        <= 0.005 * summary["verdicts"]
    assert {k: x["verdict"] for k, x in v.items()} == {k: x["verdict"] for k, x in v2.items()}
    assert data2["elapsed"] < data["elapsed"]


def test_table_command_generic_dimensions(tmp_path, capsys):
    out = tmp_path / "t"
    main(["table", "--n", "7:8", "--c-grid", "3", "--orientation", "anti", "--no-extremes",
          "--out", str(out), "--workers", "1", "--no-progress", "--starts", "3",
          "--samples", "1", "--seed", "1", "--json"])
    summary = json.loads(capsys.readouterr().out)
    rows = json.loads((out / "table.json").read_text())["rows"]
    # the summary states the throughput: rows / elapsed seconds (3 significant digits; the
    # elapsed it prints is rounded to 0.01 s)
    assert summary["rows"] == len(rows) == 6 and summary["elapsed"] > 0
    rate = summary["rows_per_second"]
    assert rate > 0
    assert abs(rate * summary["elapsed"] - len(rows)) <= 0.01 * len(rows) + 0.005 * rate
    by = {(r["n"], r["c"]): r for r in rows}
    for n in (7, 8):   # c = 0 lies inside pi_c(M_N^-): generic fibre of dimension N - 6
        r = by[(n, 0.0)]
        if r["generic_samples"]:
            assert (r["zariski"], r["complex"], r["real"]) == (n - 6,) * 3
        else:
            assert r["degenerate_strata"]       # only degenerate points: reported as such
    assert by[(7, 0.0)]["generic_samples"] == 1
    assert not by[(7, 1.0)]["nonempty"] and not by[(8, 1.0)]["nonempty"]   # c = 1 not in M^-
    assert not by[(8, -1.0)]["nonempty"]      # even N: c = -1 is not in M_N^- either


def test_bad_input_exits_2(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["verify", "--n", "4:7", "--out", str(tmp_path)])
    assert exc.value.code == 2
    bad = tmp_path / "not_a_store.sqlite"
    bad.write_bytes(b"garbage" * 200)
    with pytest.raises(SystemExit) as exc:
        main(["table", "--n", "7", "--out", str(tmp_path / "x"), "--store", str(bad),
              "--no-progress"])
    assert exc.value.code == 2
    assert "not a kaleidospace results store" in capsys.readouterr().err


def test_critical_verdict_fails_without_the_extreme_and_holds_with_it():
    import dataclasses

    from kaleidospace.analysis.verify.computations import critical_circles_evidence
    from kaleidospace.analysis.verify.verdicts import critical_verdict
    from kaleidospace.homotopy.extreme import extreme_value

    n = 8
    found = critical_circles_evidence(n, "anti", 0)
    ext = extreme_value(n, "anti", starts=1, seed=0)
    ok = critical_verdict(n, {"anti": found, "oriented": None}, {"anti": ext}, 0)
    assert ok.verdict == HOLDS                 # max (2, 0, 1) at c*_8, min (0, 2, 1) at -c*_8
    assert any(abs(x - ext.c_star) < 1e-9 for x in ok.numbers["anti_values"])
    assert any(abs(x + ext.c_star) < 1e-9 for x in ok.numbers["anti_values"])
    keep = [i for i, x in enumerate(found.values) if abs(abs(x) - ext.c_star) > 1e-6]
    cut = dataclasses.replace(found, **{k: [getattr(found, k)[i] for i in keep] for k in (
        "values", "inertia", "kinds", "twisting_numbers", "knots", "hinges")})
    bad = critical_verdict(n, {"anti": cut, "oriented": None}, {"anti": ext}, 0)
    assert bad.verdict == FAILS and any("no critical circle" in x for x in bad.notes)
    nothing = critical_verdict(n, {"anti": None, "oriented": None}, {"anti": ext}, 0)
    assert nothing.verdict == NOT_COMPUTED

"""``kaleidospace linkage FILE.json``: counts and mobility of a general linkage (section 2).

The file format is documented in :mod:`kaleidospace.moduli.linkage` (``NETWORK_JSON_SCHEMA``).
Bad files exit with code 2 and a message naming the bad field.
"""

from __future__ import annotations

import json

import click

from ..errors import InvalidInputError
from ..moduli.linkage import network_from_dict, solve_state
from ..moduli.mobility import mobility
from .common import JSON, SEED, emit


def analyse_file(path: str, seed: int = 0, starts: int = 8) -> dict:
    """Read a network file and return its counts and mobility (a JSON-ready dict)."""
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except OSError as exc:
        raise InvalidInputError(f"cannot read {path!r}: {exc.strerror}") from None
    except json.JSONDecodeError as exc:
        raise InvalidInputError(f"{path!r} is not valid JSON: {exc.msg} at line {exc.lineno}") \
            from None
    system, state = network_from_dict(data)
    out: dict = {"file": path, "kind": data.get("kind", "hinged"), "system": system.counts,
                 "count": system.count().to_dict()}
    if state is None:
        found = solve_state(system, seed=seed, starts=starts)
        out["state_source"] = "newton"
        out["newton"] = {k: v for k, v in found.to_dict().items() if k != "x"}
        if not found.success:
            out["mobility"] = None
            out["message"] = (f"no real state found from {starts} seeded random starts "
                              f"(best residual {found.residual:.3g}); the real configuration "
                              "space may be empty")
            return out
        state = found.x
    else:
        out["state_source"] = "file"
        if state.size != system.n_unknowns:
            raise InvalidInputError(f"state has {state.size} numbers, expected "
                                    f"{system.n_unknowns}")
    out["state"] = state.tolist()
    out["mobility"] = mobility(system, state, seed=seed).to_dict()
    return out


def _text(out: dict) -> str:
    s = out["system"]
    lines = [f"unknowns: {s['unknowns']}", f"equations: {s['equations']}",
             f"group dimension: {s['group_dimension']}",
             f"expected DOF ({s['count_formula']}): {s['expected_dof']}"]
    for k, v in out["count"]["alternatives"].items():
        lines.append(f"  alternative count {k}: {v}")
    m = out["mobility"]
    if m is None:
        lines.append(out["message"])
        return "\n".join(lines)
    lines += [f"state: {out['state_source']} (residual {m['residual']:.3g})",
              f"rank J: {m['rank']} (gap {m['gap']:.3g}, clear: {m['gap_clear']})",
              f"orbit dimension: {m['orbit_dimension']}",
              f"Zariski tangent dimension: {m['zariski_dimension']}",
              f"real local dimension: {m['real_dimension']} ({m['real_method']})",
              f"versus count: {m['verdict']}"]
    return "\n".join(lines)


@click.command("linkage")
@click.argument("file", type=str)
@SEED
@click.option("--starts", type=int, default=8, show_default=True,
              help="Random Newton starts when the file holds no state.")
@JSON
def linkage_command(file: str, seed: int, starts: int, as_json: bool) -> None:
    """Counts and mobility of the hinged network / pin-joint linkage in FILE (JSON)."""
    if starts < 1:
        raise InvalidInputError(f"--starts must be >= 1, got {starts}")
    out = analyse_file(file, seed=seed, starts=starts)
    emit(out, as_json, None if as_json else _text(out))


COMMANDS = (linkage_command,)

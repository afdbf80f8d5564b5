"""``kaleidospace system``: counts, every output format, bad input (exit code 2, one line)."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from kaleidospace.cli import main

FORMATS = ["text", "latex", "json", "bertini", "macaulay2", "hc"]


def run(capsys: pytest.CaptureFixture, *args: str) -> tuple[int, str, str]:
    """Run the CLI in-process; (exit code, stdout, stderr)."""
    try:
        code = main(list(args))
    except SystemExit as exc:
        code = exc.code
    out, err = capsys.readouterr()
    return int(code or 0), out, err


@pytest.mark.parametrize("orientation", ["anti", "oriented"])
@pytest.mark.parametrize("n", [6, 8, 13])
def test_json_counts(capsys: pytest.CaptureFixture, n: int, orientation: str) -> None:
    """Full form: 3N+1 unknowns, 2N+3 equations, dim N-5 and fibre N-6 mod O(3); gauge form
    3N-3 and 2N+2; c fixed: one unknown fewer."""
    code, out, _ = run(capsys, "system", str(n), "--format", "json", "-o", orientation)
    assert code == 0
    d = json.loads(out)
    assert (d["n"], d["orientation"], d["gauge"], d["c"]) == (n, orientation, False, None)
    assert (d["n_unknowns"], d["n_equations"]) == (3 * n + 1, 2 * n + 3)
    assert (d["expected_dim"], d["expected_fibre_dim"]) == (n - 5, n - 6)
    assert len(d["variables"]) == 3 * n + 1 and len(d["equations"]) == 2 * n + 3
    code, out, _ = run(capsys, "system", str(n), "--json", "--gauge", "--c", "0.25")
    d = json.loads(out)
    assert (d["n_unknowns"], d["n_equations"], d["c"]) == (3 * n - 4, 2 * n + 2, "0.25")


@pytest.mark.parametrize("fmt", FORMATS)
def test_every_format(capsys: pytest.CaptureFixture, fmt: str) -> None:
    """Each format prints one entry per equation (2N+3 for the full form, N = 8)."""
    n = 8
    code, out, err = run(capsys, "system", str(n), "--format", fmt)
    assert code == 0 and err == ""
    n_eq = 2 * n + 3
    if fmt == "text":
        assert sum(line.endswith(" = 0") for line in out.splitlines()) == n_eq
        assert f"unknowns {3 * n + 1}, equations {n_eq}" in out
    elif fmt == "latex":
        assert out.count("&= 0") == n_eq
    elif fmt == "json":
        assert len(json.loads(out)["equations"]) == n_eq
    elif fmt == "bertini":
        declared = [line for line in out.splitlines() if line.startswith("function ")]
        names = declared[0][len("function "):-1].split(", ")
        assert len(names) == n_eq
        assert names[:n] == [f"f_norm_{k}" for k in range(n)]
        assert names[n:2 * n] == [f"f_dot_{k}" for k in range(n)]
        assert all(f"\n{name} = " in out for name in names)
        assert out.startswith("%") and "CONFIG" in out and out.rstrip().endswith("END;")
    elif fmt == "macaulay2":
        assert out.count(" -- norm_") + out.count(" -- dot_") + out.count(" -- closure_") == n_eq
        assert "R = QQ[" in out and "I = ideal(" in out
    else:
        assert "using HomotopyContinuation" in out and "F = System([" in out
        assert out.count(", # ") == n_eq


def test_parameters_of_the_fibre(capsys: pytest.CaptureFixture) -> None:
    code, out, _ = run(capsys, "system", "7", "--format", "bertini", "--c", "-0.5", "--gauge",
                       "-o", "oriented")
    assert code == 0 and "constant c;\nc = -0.5;" in out
    assert "variable_group b1x, b1z, b2x," in out


@pytest.mark.parametrize(("args", "shown"), [
    (["system", "2"], "2"),
    (["system", "x"], "'x'"),
    (["system", "6.5"], "6.5"),
    (["system", "6", "--c", "2"], "'2'"),
    (["system", "6", "--c", "nan"], "'nan'"),
    (["system", "6", "--c", "-1.5"], "'-1.5'"),
    (["system", "6", "--orientation", "sideways"], "'sideways'"),
    (["system", "6", "--format", "pdf"], "'pdf'"),
])
def test_bad_input_exits_2_with_one_line(capsys: pytest.CaptureFixture, args: list,
                                         shown: str) -> None:
    code, out, err = run(capsys, *args)
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("kaleidospace: error: ") and shown in lines[0]
    assert "Traceback" not in err


def _console_script() -> list[str] | None:
    here = Path(sys.executable).parent / "kaleidospace"
    found = str(here) if here.exists() else shutil.which("kaleidospace")
    return None if found is None else [found]


@pytest.mark.parametrize("how", ["console-script", "python-m"])
def test_subprocess(how: str) -> None:
    """A real process (the installed ``kaleidospace`` script, or ``python -m kaleidospace``):
    JSON on stdout, and exit code 2 with a one-line message (no traceback) for bad input."""
    command = _console_script() if how == "console-script" else [sys.executable, "-m",
                                                                  "kaleidospace"]
    if command is None:
        pytest.skip("the kaleidospace console script is not installed")
    ok = subprocess.run([*command, "system", "9", "--json"], capture_output=True, text=True,
                        timeout=120, check=False)
    assert ok.returncode == 0, ok.stderr
    d = json.loads(ok.stdout)
    assert (d["n_unknowns"], d["n_equations"], d["expected_dim"]) == (28, 21, 4)
    bad = subprocess.run([*command, "system", "2"], capture_output=True, text=True,
                         timeout=120, check=False)
    assert bad.returncode == 2
    assert bad.stdout == "" and len(bad.stderr.strip().splitlines()) == 1
    assert "Traceback" not in bad.stderr and "got 2" in bad.stderr


def test_command_table_names_every_command_once() -> None:
    """kaleidospace.cli.COMMAND_MODULES (used for lazy loading) equals the modules' COMMANDS."""
    import importlib
    import importlib.util
    import pkgutil

    import kaleidospace.cli as cli_pkg

    found = {}
    for info in pkgutil.iter_modules(cli_pkg.__path__):
        if info.name.startswith("_") or info.name == "common":
            continue
        module = importlib.import_module(f"kaleidospace.cli.{info.name}")
        for command in getattr(module, "COMMANDS", ()):
            assert command.name not in found, f"{command.name} defined twice"
            found[command.name] = info.name
    listed = {k: v for k, v in cli_pkg.COMMAND_MODULES.items() if k in found}
    assert listed == found
    missing = set(cli_pkg.COMMAND_MODULES) - set(found)
    assert all(importlib.util.find_spec(f"kaleidospace.cli.{cli_pkg.COMMAND_MODULES[m]}")
               is None for m in missing), missing


def test_help_lists_every_command_with_its_own_short_help() -> None:
    """``kaleidospace --help`` lists the commands from COMMAND_SUMMARIES without importing them;
    each summary is the command's own short help (the first sentence of its help), shortened
    to the width exactly as click shortens it."""
    import click

    import kaleidospace.cli as cli_pkg

    ctx = click.Context(cli_pkg.cli)
    assert set(cli_pkg.COMMAND_SUMMARIES) == set(cli_pkg.COMMAND_MODULES)
    for name in cli_pkg.COMMAND_MODULES:
        command = cli_pkg.cli.get_command(ctx, name)
        assert cli_pkg.COMMAND_SUMMARIES[name] == command.get_short_help_str(10**6), name
        for limit in range(0, 130):
            assert (cli_pkg.short_help(cli_pkg.COMMAND_SUMMARIES[name], limit)
                    == command.get_short_help_str(limit)), (name, limit)
    # the whole help page equals click's own rendering of the imported commands
    eager = click.Group("kaleidospace", commands=[cli_pkg.cli.get_command(ctx, name)
                                                  for name in cli_pkg.COMMAND_MODULES])
    for width in (60, 80, 120):
        lazy_f, eager_f = click.HelpFormatter(width=width), click.HelpFormatter(width=width)
        cli_pkg.cli.format_commands(ctx, lazy_f)
        eager.format_commands(click.Context(eager), eager_f)
        assert lazy_f.getvalue() == eager_f.getvalue()


def test_help_imports_no_command_module() -> None:
    code = ("import sys\nfrom kaleidospace.cli import main\n"
            "try:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
            "print(sorted(m for m in ('numpy', 'scipy', 'kaleidospace.cli.sweeps', "
            "'kaleidospace.moduli') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, check=True)
    assert "Commands:" in out.stdout and "verify" in out.stdout
    assert out.stdout.strip().splitlines()[-1] == "[]"

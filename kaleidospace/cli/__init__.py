"""The ``kaleidospace`` command.

Sub-commands live in the modules of this package; each module lists its click commands in a
module-level ``COMMANDS`` tuple. The table :data:`COMMAND_MODULES` names the module of every
command, so that a command imports only its own module (and the API it calls) when it runs:
start-up does not load the whole package. ``kaleidospace --help`` imports them all to list
them; ``tests/test_cli_system.py`` checks that the table and the modules' ``COMMANDS`` agree.
Bad input exits with code 2 and a one-line message on stderr (no traceback); a computation
that failed (:class:`~kaleidospace.errors.ConvergenceError`, a sweep with failed items) exits
with code 1 and one line.
"""

from __future__ import annotations

import importlib
import importlib.util
import os
import sys
import textwrap

import click

from .. import __version__
from ..errors import ConvergenceError, KaleidospaceError
from ..workers import DEFAULT_WORKERS, discard_prestarted, pool_size, prestart_pool

__all__ = ["cli", "main", "COMMAND_MODULES", "COMMAND_SUMMARIES", "short_help"]

#: command name -> module of this package defining it (in its ``COMMANDS``)
COMMAND_MODULES = {
    "animate": "viz", "certify": "certify", "check": "check", "circle": "topology",
    "critical": "critical", "extreme": "extreme", "fibre": "fibre", "flow": "flow",
    "images": "extreme", "inspect": "inspect", "limit": "extreme", "linkage": "linkage",
    "net": "viz", "render": "viz", "stl": "viz", "system": "system", "table": "sweeps",
    "theta": "theta", "topology": "topology", "verify": "sweeps", "view": "view",
    "witness": "witness",
}

#: each command's short help (the first sentence of its help, as click shows it), so that
#: ``kaleidospace --help`` lists the commands without importing their modules (about 4 s);
#: a test holds these to the commands' own help
COMMAND_SUMMARIES = {
    "animate": "Animate the turning-over motion of an N-Kaleidocycle over one period.",
    "certify": ("Certificates: rigorous ball arithmetic (python-flint / Arb) turning evidence into "
                "proofs; each writes a file for ``kaleidospace check``."),
    "check": ("Re-verify a certificate written by ``kaleidospace certify`` (ball arithmetic only, "
              "no float solver)."),
    "circle": "Circle test of conjecture 1 on the extreme fibre of the N-Kaleidocycle.",
    "critical": "Critical circles of c on M_N: value, Morse-Bott inertia, Tt, knot type, starts.",
    "extreme": ("Extreme torsion cosine of N-Kaleidocycles: max c on M_N^- (anti) or min on M_N^+ "
                "(oriented, odd N), with residual, agreeing starts and method."),
    "fibre": ("Sample real points of the fibre pi_c^-1(C) of M_N and report, for each, the "
              "Zariski, complex local and real local dimension (modulo O(3)) with the "
              "singular-value gap."),
    "flow": ("Integrate the flow from the extreme N-Kaleidocycle (c = c*_N on M_N^- or -c*_N on "
             "M_N^+, odd N; or from the configuration of --from FILE) and report its period, the "
             "drift of the invariants and the return distance modulo O(3)."),
    "images": "Images pi_c(M_N^+) and pi_c(M_N^-) as intervals, compared with the paper.",
    "inspect": ("Report on a configuration file: residuals, criticality and inertia, dimensions, "
                "twisting number, knot type, energies (JSON, catalogue JSON, CSV/text or .npy)."),
    "limit": ("Limit of N arccos(c*_N): Richardson extrapolation in 1/N^2, 1/N^4, ... of the "
              "numerical extremes, or the closed expression of the theta construction's continuum "
              "limit."),
    "linkage": "Counts and mobility of the hinged network / pin-joint linkage in FILE (JSON).",
    "net": "Printable development plan (paper net) of the extreme N-Kaleidocycle.",
    "render": "Draw a Kaleidocycle with N links (default: the extreme one).",
    "stl": ("Binary STL of the N links as closed tetrahedral shells (default: extreme "
            "Kaleidocycle)."),
    "system": "Print the system (eq:DH) for N hinges.",
    "table": ("Fibre-dimension table: nonempty? and the three local dimensions, per (N, "
              "orientation, c)."),
    "theta": ("Explicit N-Kaleidocycle from Jacobi theta functions (Kaji-Kajiwara-Shigetomi): c, N "
              "arccos(c), the parameters (v, r, y), the closing and (eq:DH) residuals."),
    "topology": ("Twisting number (two routes), writhe and twist of the extreme N-Kaleidocycle (or "
                 "of the configuration of --from FILE)."),
    "verify": "Check every numerical claim of sec:final (and its Conjecture) for a range of N.",
    "view": "Interactive offline 3D view of a Kaleidocycle and its motion (one HTML page).",
    "witness": ("Irreducible components of the fibre pi_c^{-1}(c) of (eq:DH) (or of M_N with --c "
                "free): dimension, degree, trace test, real points, modulo SO(3) and O(3)."),
}


#: sweep commands whose local pool is started before their module is imported, so that the
#: workers import the analysis (about 2 s) while this process imports the command (3-4 s):
#: command -> the modules its workers import first
PRESTART = {"table": ("kaleidospace.analysis",), "verify": ("kaleidospace.analysis",)}


def prestart_workers(args: list[str]) -> int | None:
    """The local processes K a sweep command with these arguments will compute on (this one
    and a pool of K - 1 workers), read off them before they are parsed (``--workers K``,
    default 2), or None when it uses no local pool (``--help``, ``--scheduler``, one worker),
    asks for more workers than there are cores, or the arguments do not say clearly. Only a
    guess for :func:`~kaleidospace.workers.prestart_pool`: a pool the sweep does not take over
    is ended."""
    n = DEFAULT_WORKERS
    for i, arg in enumerate(args):
        if arg in ("-h", "--help") or arg.startswith("--scheduler"):
            return None
        if arg.startswith("--workers"):
            value = arg.partition("=")[2] if "=" in arg else (args[i + 1] if i + 1 < len(args)
                                                              else "")
            try:
                n = int(value)
            except ValueError:
                return None
    # more workers than cores: left to the sweep, which starts no more than it has items for
    return n if 2 <= n <= max(DEFAULT_WORKERS, os.cpu_count() or 1) else None


class _LazyGroup(click.Group):
    """A group whose commands are imported from :data:`COMMAND_MODULES` when first used; the
    pool of a sweep command (:data:`PRESTART`) is started before its module is imported (not
    when it already is: a later command of the same process) and ended when the command ends,
    if its sweep did not take it over."""

    def resolve_command(self, ctx: click.Context, args: list[str]):
        # only while the command's module is still to be imported (the first command of a
        # process): that import is what the workers' start overlaps
        if (args and args[0] in PRESTART
                and f"{__name__}.{COMMAND_MODULES[args[0]]}" not in sys.modules):
            n = prestart_workers(list(args[1:]))
            if n is not None:
                prestart_pool(pool_size(n), PRESTART[args[0]])
        return super().resolve_command(ctx, args)

    def invoke(self, ctx: click.Context):
        try:
            return super().invoke(ctx)
        finally:
            discard_prestarted()

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(name for name in COMMAND_MODULES if self._find(name) is not None)

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        """The command list of ``--help`` from :data:`COMMAND_SUMMARIES`, laid out as click
        lays it out (the first sentence, shortened to the width), without importing the
        commands; the commands whose module is not installed are left out."""
        names = sorted(name for name in COMMAND_MODULES
                       if importlib.util.find_spec(f"{__name__}.{COMMAND_MODULES[name]}"))
        if not names:
            return
        limit = formatter.width - 6 - max(len(name) for name in names)
        with formatter.section("Commands"):
            formatter.write_dl([(name, short_help(COMMAND_SUMMARIES[name], limit))
                                for name in names])

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        return self._find(cmd_name)

    def _find(self, name: str) -> click.Command | None:
        module_name = COMMAND_MODULES.get(name)
        if module_name is None:
            return None
        try:
            module = importlib.import_module(f"{__name__}.{module_name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"{__name__}.{module_name}":
                return None       # a command listed here whose module is not installed
            raise
        return next((c for c in getattr(module, "COMMANDS", ()) if c.name == name), None)


@click.group(cls=_LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="kaleidospace")
def cli() -> None:
    """Configuration spaces of Kaleidocycles: systems, extreme values, fibres, flows."""


def short_help(text: str, limit: int) -> str:
    """``text`` (one sentence) shortened to ``limit`` characters as click shortens a command's
    short help in a command list (whole words, then "...")."""
    if len(text) <= limit:
        return text
    if limit < 3:
        return "..."
    return textwrap.shorten(text, limit, placeholder="...", break_on_hyphens=False)


def _one_line(text: str) -> str:
    """``text`` on one line: line breaks and tabs become spaces, every other character that is
    not printable (e.g. the separators that ``str.splitlines`` also breaks at, such as
    \\x1e or \\u2028, from a user's file quoted in a message) its escape."""
    return "".join(c if c.isprintable() else " " if c in "\n\r\t"
                   else c.encode("unicode_escape").decode("ascii") for c in text)


def main(argv: list[str] | None = None) -> int:
    """Entry point of the console script; returns the exit code."""
    try:
        code = cli.main(args=argv, prog_name="kaleidospace", standalone_mode=False)
    except click.exceptions.UsageError as exc:
        click.echo(_one_line(f"kaleidospace: error: {exc.format_message()}"), err=True)
        sys.exit(2)
    except ConvergenceError as exc:
        click.echo(_one_line(f"kaleidospace: failed: {exc}"), err=True)
        sys.exit(1)
    except KaleidospaceError as exc:
        click.echo(_one_line(f"kaleidospace: error: {exc}"), err=True)
        sys.exit(2)
    except MemoryError:
        click.echo("kaleidospace: error: out of memory (the computation is too large for this "
                   "machine; use a smaller N or grid)", err=True)
        sys.exit(1)
    except click.exceptions.Abort:
        click.echo("kaleidospace: aborted", err=True)
        sys.exit(1)
    except click.exceptions.Exit as exc:
        sys.exit(exc.exit_code)
    return int(code) if isinstance(code, int) else 0

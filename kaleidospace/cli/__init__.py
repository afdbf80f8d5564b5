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
import os
import sys

import click

from .. import __version__
from ..errors import ConvergenceError, KaleidospaceError
from ..workers import DEFAULT_WORKERS, discard_prestarted, prestart_pool

__all__ = ["cli", "main", "COMMAND_MODULES"]

#: command name -> module of this package defining it (in its ``COMMANDS``)
COMMAND_MODULES = {
    "animate": "viz", "certify": "certify", "check": "check", "circle": "topology",
    "critical": "critical", "extreme": "extreme", "fibre": "fibre", "flow": "flow",
    "images": "extreme", "inspect": "inspect", "limit": "extreme", "linkage": "linkage",
    "net": "viz", "render": "viz", "stl": "viz", "system": "system", "table": "sweeps",
    "theta": "theta", "topology": "topology", "verify": "sweeps", "view": "view",
    "witness": "witness",
}


#: sweep commands whose local pool is started before their module is imported, so that the
#: workers import the analysis (about 2 s) while this process imports the command (3-4 s):
#: command -> the modules its workers import first
PRESTART = {"table": ("kaleidospace.analysis",), "verify": ("kaleidospace.analysis",)}


def prestart_workers(args: list[str]) -> int | None:
    """The local pool size a sweep command with these arguments will use, read off them before
    they are parsed (``--workers K``, default 2), or None when it uses no local pool (``--help``,
    ``--scheduler``, one worker), asks for more workers than there are cores, or the arguments
    do not say clearly. Only a guess for
    :func:`~kaleidospace.workers.prestart_pool`: a pool the sweep does not take over is ended."""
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
                prestart_pool(n, PRESTART[args[0]])
        return super().resolve_command(ctx, args)

    def invoke(self, ctx: click.Context):
        try:
            return super().invoke(ctx)
        finally:
            discard_prestarted()

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(name for name in COMMAND_MODULES if self._find(name) is not None)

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

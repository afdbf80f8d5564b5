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
import sys

import click

from .. import __version__
from ..errors import ConvergenceError, KaleidospaceError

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


class _LazyGroup(click.Group):
    """A group whose commands are imported from :data:`COMMAND_MODULES` when first used."""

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

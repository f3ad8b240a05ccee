"""The ``anmrehab`` command group, its error handling, and ``main``.

Every command answers bad input (a wrong path, a malformed CSV, an out-of-range option) with
one line on stderr, ``anmrehab: error: ...``, and exit status 2, never a traceback.
"""

from __future__ import annotations

import sys
import warnings

import click

from anmrehab import __version__
from anmrehab.errors import AnmRehabError


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="anmrehab")
def cli() -> None:
    """The artificial neuromolecular (ANM) system for robot-assisted stroke rehabilitation."""


def _show_warning(message, category, filename, lineno, file=None, line=None):
    click.echo(f"anmrehab: warning: {message}", err=True)


def fail(message: str) -> None:
    """Print one clear line on stderr and exit with status 2."""
    one_line = " ".join(part.strip() for part in str(message).splitlines() if part.strip())
    click.echo(f"anmrehab: error: {one_line}", err=True)
    sys.exit(2)


def main(argv: list[str] | None = None) -> None:
    """Entry point: run the CLI, turning every known error into one stderr line and exit 2."""
    warnings.showwarning = _show_warning
    try:
        rv = cli.main(args=argv, prog_name="anmrehab", standalone_mode=False)
    except click.exceptions.Abort:
        click.echo("anmrehab: interrupted", err=True)
        sys.exit(130)
    except click.UsageError as exc:
        hint = ""
        if exc.ctx is not None:
            hint = f" (see '{exc.ctx.command_path} --help')"
        fail(exc.format_message() + hint)
    except click.ClickException as exc:
        fail(exc.format_message())
    except AnmRehabError as exc:
        fail(str(exc))
    except KeyboardInterrupt:
        click.echo("anmrehab: interrupted", err=True)
        sys.exit(130)
    if isinstance(rv, int) and rv != 0:
        sys.exit(rv)

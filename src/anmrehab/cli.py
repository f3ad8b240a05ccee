"""The ``anmrehab`` command line. The only module that prints for people or reads argv.

Every command answers bad input (a wrong path, a malformed CSV, an out-of-range option) with
one line on stderr, ``anmrehab: error: ...``, and exit status 2, never a traceback.
"""

from __future__ import annotations

import sys

import click

from anmrehab import __version__
from anmrehab.errors import AnmRehabError


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="anmrehab")
def cli() -> None:
    """The artificial neuromolecular (ANM) system for robot-assisted stroke rehabilitation."""


def fail(message: str) -> None:
    """Print one clear line on stderr and exit with status 2."""
    click.echo(f"anmrehab: error: {message}", err=True)
    sys.exit(2)


# Commands are defined in this module below; see the sections marked "# --- command: NAME".


# --- command: dtw
@cli.command("dtw")
@click.argument("a", metavar="A.csv", type=click.Path(dir_okay=True, path_type=str))
@click.argument("b", metavar="B.csv", type=click.Path(dir_okay=True, path_type=str))
@click.option(
    "--fast",
    is_flag=True,
    help="Use the paper's FastDTW (approximate; needs the fastdtw extra) instead of exact DTW.",
)
@click.option(
    "--radius",
    type=click.IntRange(min=1),
    default=None,
    help="FastDTW radius (integer >= 1, default 1); only with --fast.",
)
def dtw_command(a: str, b: str, fast: bool, radius: int | None) -> None:
    """Print the DTW between two trajectory CSVs (x, y, z per axis, summed; Eq. 3).

    Exact DTW by default. With --fast, the paper's FastDTW, an approximation that is never
    below the exact value.
    """
    from anmrehab.data.trajectory import read_csv
    from anmrehab.metrics import dtw, fastdtw_build

    if radius is not None and not fast:
        raise click.UsageError("--radius applies only with --fast")
    ta, tb = read_csv(a), read_csv(b)
    if not fast:
        click.echo(f"DTW (exact): {dtw(ta, tb):.6f}")
        return
    radius = 1 if radius is None else radius
    value = dtw(ta, tb, fast=True, radius=radius)
    click.echo(f"FastDTW (approximate, radius {radius}): {value:.6f}")
    if fastdtw_build() == "pure-python":
        click.echo(
            "anmrehab: note: fastdtw is the slow pure-Python build, whose values can differ "
            "from the compiled build's; see docs/metrics.md",
            err=True,
        )


def main(argv: list[str] | None = None) -> None:
    """Entry point: run the CLI, turning every known error into one stderr line and exit 2."""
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


if __name__ == "__main__":  # pragma: no cover
    main()

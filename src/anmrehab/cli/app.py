"""The ``anmrehab`` command group, its lazy loading, its error handling, and ``main``.

Every command answers bad input (a wrong path, a malformed CSV, an out-of-range option) with
one line on stderr, ``anmrehab: error: ...``, and exit status 2, never a traceback.

**One line means one line.** Warnings, banners and other notices (:func:`notice`) are held
until the command's checks are over, that is until its progress display starts or it ends;
a refusal drops them, so that its line is the only one. The environment variables are
checked before a command's body is imported (:func:`anmrehab.schema.env.check_environment`),
each problem one such notice.

**Lazy loading.** The group maps each command name to the ``module:attribute`` of its
options (:data:`COMMANDS`) and imports that module only when the command is asked for
(click's documented "LazyGroup" pattern). An options module imports click and nothing
heavy; the command's body is another ``module:function`` (see :func:`command`), imported
when the command runs. So ``anmrehab --help``, ``anmrehab COMMAND --help`` and usage errors
answer without importing NumPy, numba or MuJoCo (``benchmarks/bench_cli.py``).
"""

from __future__ import annotations

import errno
import functools
import importlib
import signal
import sys
import threading
import warnings

import click

from anmrehab import __version__
from anmrehab.errors import AnmRehabError, write_error

__all__ = [
    "COMMANDS",
    "NOTICES",
    "LazyGroup",
    "cli",
    "command",
    "fail",
    "load",
    "main",
    "notice",
]

#: The commands, in ``--help`` order: name → ``module:attribute`` of the click command.
COMMANDS = {
    "world": "anmrehab.cli.world:world_command",
    "learn": "anmrehab.cli.learn:learn_command",
    "reproduce": "anmrehab.cli.reproduce:reproduce_group",
    "compare": "anmrehab.cli.compare:compare_command",
    "plan": "anmrehab.cli.plan:plan_command",
    "trsp": "anmrehab.cli.trsp:trsp_group",
    "dtw": "anmrehab.cli.dtw:dtw_command",
}


#: A full disk, a used-up quota, a read-only file system: ``errno`` values that are the
#: machine's, never a bug's, and become one line wherever they are raised.
DISK_ERRNOS = (errno.ENOSPC, errno.EDQUOT, errno.EROFS)
#: What checks the environment variables before a command's body is imported.
ENV_CHECK = "anmrehab.schema.env:check_environment"


class Notices:
    """Lines for people besides the result (warnings, banners), held while :attr:`holding`
    (the command's checks are running) and shown by :meth:`release`; see the module
    docstring."""

    def __init__(self):
        self.held: list = []
        self.holding = True

    def add(self, show) -> None:
        """Show (``show()``) now, or when released."""
        if self.holding:
            self.held.append(show)
        else:
            show()

    def release(self) -> None:
        """The checks are over: show what is held, and from now on show at once."""
        self.holding = False
        held, self.held = self.held, []
        for show in held:
            show()

    def reset(self) -> None:
        """A new command starts (or a refusal drops what is held)."""
        self.held, self.holding = [], True


NOTICES = Notices()


def notice(text: str, console=None, *, markup: bool = False) -> None:
    """A line for people on stderr (``anmrehab: <text>``; with ``console``, rich markup
    printed as it is), held until the checks are over (:class:`Notices`)."""
    if console is None:
        NOTICES.add(lambda: click.echo(f"anmrehab: {text}", err=True))
    else:
        NOTICES.add(lambda: console.print(text, soft_wrap=True, markup=markup, highlight=False))


def load(target: str):
    """The object ``"package.module:attribute"`` names, importing its module."""
    module, _, attr = target.partition(":")
    return getattr(importlib.import_module(module), attr)


class LazyGroup(click.Group):
    """A group whose subcommands are ``module:attribute`` strings, imported on first use."""

    def __init__(self, *args, lazy_subcommands: dict[str, str] | None = None, **kwargs):
        super().__init__(*args, **kwargs)
        self.lazy_subcommands = dict(lazy_subcommands or {})

    def list_commands(self, ctx) -> list[str]:
        eager = [n for n in super().list_commands(ctx) if n not in self.lazy_subcommands]
        return [*self.lazy_subcommands, *sorted(eager)]

    def get_command(self, ctx, cmd_name: str):
        if cmd_name in self.lazy_subcommands:
            cmd = load(self.lazy_subcommands[cmd_name])
            if not isinstance(cmd, click.Command):  # pragma: no cover - a wrong table entry
                raise TypeError(f"{self.lazy_subcommands[cmd_name]} is not a click command")
            return cmd
        return super().get_command(ctx, cmd_name)

    def resolve_command(self, ctx, args):
        try:
            return super().resolve_command(ctx, args)
        except click.exceptions.NoSuchCommand:
            # click suggests from the eager commands only; suggest from every command
            raise click.exceptions.NoSuchCommand(
                click.utils.make_str(args[0]), possibilities=self.list_commands(ctx), ctx=ctx
            ) from None


def command(name: str, run: str, *, group: click.Group | None = None, **attrs):
    """Decorator: a click command whose options and help come from the decorated function and
    whose body is ``run`` (``"module:function"``, called with the parsed options), imported
    only when the command runs. With ``group`` the command is added to it."""

    def decorator(f) -> click.Command:
        cmd = click.command(name, **attrs)(f)

        @functools.wraps(f)
        def callback(**kwargs):
            for line in load(ENV_CHECK)():
                notice(f"warning: {line}")
            return load(run)(**kwargs)

        cmd.callback = callback
        if group is not None:
            group.add_command(cmd)
        return cmd

    return decorator


@click.group(
    cls=LazyGroup,
    lazy_subcommands=COMMANDS,
    context_settings={"help_option_names": ["-h", "--help"]},
)
@click.version_option(__version__, prog_name="anmrehab")
def cli() -> None:
    """The artificial neuromolecular (ANM) system for robot-assisted stroke rehabilitation."""


def _show_warning(message, category, filename, lineno, file=None, line=None):
    notice(f"warning: {one_line(str(message))}")


def one_line(message: str) -> str:
    """``message`` on one line."""
    return " ".join(part.strip() for part in str(message).splitlines() if part.strip())


def fail(message: str) -> None:
    """Print one clear line on stderr and exit with status 2 (held notices are dropped)."""
    NOTICES.reset()
    click.echo(f"anmrehab: error: {one_line(message)}", err=True)
    sys.exit(2)


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def _own_signals() -> dict:
    """Ctrl-C and ``kill`` stop a command cleanly, however it was started; returns the
    handlers to put back.

    A shell without job control starts a background command (``cmd &``) with SIGINT ignored,
    and Python then leaves it ignored: restore Python's handler. SIGTERM is handled as Ctrl-C
    (the command says what it leaves and exits with status 130)."""
    if threading.current_thread() is not threading.main_thread():
        return {}
    old = {}
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        old[signal.SIGINT] = signal.signal(signal.SIGINT, signal.default_int_handler)
    if signal.getsignal(signal.SIGTERM) is signal.SIG_DFL:
        old[signal.SIGTERM] = signal.signal(signal.SIGTERM, _interrupt)
    return old


def main(argv: list[str] | None = None) -> None:
    """Entry point: run the CLI, turning every known error into one stderr line and exit 2."""
    warnings.showwarning = _show_warning
    NOTICES.reset()
    old = _own_signals()
    try:
        rv = cli.main(args=argv, prog_name="anmrehab", standalone_mode=False)
    except click.exceptions.Abort:
        _interrupted()
    except click.UsageError as exc:
        hint = ""
        if exc.ctx is not None:
            hint = f" (see '{exc.ctx.command_path} --help')"
        fail(exc.format_message() + hint)
    except click.ClickException as exc:
        fail(exc.format_message())
    except AnmRehabError as exc:
        fail(str(exc))
    except OSError as exc:  # a write outside anmrehab.atomic (a folder made, a cache)
        if exc.errno not in DISK_ERRNOS:
            raise
        fail(str(write_error(exc.filename or "a file", exc)))
    except KeyboardInterrupt:
        _interrupted()
    finally:
        for signum, handler in old.items():
            signal.signal(signum, handler)
    NOTICES.release()
    if isinstance(rv, int) and rv != 0:
        sys.exit(rv)


def _interrupted() -> None:
    NOTICES.release()
    click.echo("anmrehab: interrupted", err=True)
    sys.exit(130)

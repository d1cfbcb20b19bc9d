"""Entry point of the ``rescon`` command.

Each subcommand lives in its own module ``rescon.cli.<name>`` exposing
``register(subparsers)`` (adds its parser; must import nothing heavy) and
``run(args) -> int``. Errors rescon raises on purpose, and files that cannot be read or
written (named with the flag that gave them), become one line on stderr and exit code 2; a
failed claim or check is the command's own non-zero code.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
from pathlib import Path

from rescon import __version__

# order = order in ``rescon --help``
COMMANDS = (
    "robustness",
    "simulate",
    "design",
    "grow",
    "augment",
    "reproduce",
    "sweep",
    "plot",
)


class _Parser(argparse.ArgumentParser):
    """argparse's own errors (a missing or malformed flag) as one line, like rescon's;
    subcommand parsers are made of the same class (argparse's ``parser_class`` default)."""

    def error(self, message: str):
        m = re.fullmatch(r"argument (--[\w-]+)(?:/[^:]*)?: expected one argument", message)
        if m and _next_starts_with_dash(m.group(1)):
            # argparse reads a value such as "-1,4,4" as a flag and reports it missing
            message += f" (a value starting with '-' is written {m.group(1)}=VALUE)"
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


#: the arguments main() is parsing, for the hint of _Parser.error
_argv: list[str] = []


def _next_starts_with_dash(flag: str) -> bool:
    """Whether ``flag`` is followed on the command line by a token starting with '-'."""
    return any(a == flag and b.startswith("-") for a, b in zip(_argv, _argv[1:], strict=False))


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser (each subcommand registers itself)."""
    parser = _Parser(
        prog="rescon",
        description="Resilient consensus in heterogeneous networks: robustness, simulation, design.",
    )
    parser.add_argument("--version", action="version", version=f"rescon {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        try:
            mod = importlib.import_module(f"rescon.cli.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"rescon.cli.{name}":
                continue  # subcommand not built in this installation
            raise
        mod.register(sub)
    return parser


def _os_error(exc: OSError, parser: argparse.ArgumentParser, args: argparse.Namespace) -> str:
    """An OSError as ``--flag 'path': reason`` when it names the file a flag gave (say
    ``--save``, on a full disk), ``'path': reason`` for any other file, and the bare reason
    when it names none."""
    reason = exc.strerror or str(exc)
    if not exc.filename:
        return reason
    name = str(exc.filename)
    for action in parser._actions:
        value = getattr(args, action.dest, None)
        if action.option_strings and isinstance(value, str) and value and Path(value) == Path(name):
            return f"{action.option_strings[-1]} {value!r}: {reason}"
    return f"{name!r}: {reason}"


def _caused_by_interrupt(exc: BaseException) -> bool:
    """Whether a KeyboardInterrupt is behind ``exc`` (its cause or context chain)."""
    seen: set[int] = set()
    cur: BaseException | None = exc
    while cur is not None and id(cur) not in seen:
        if isinstance(cur, KeyboardInterrupt):
            return True
        seen.add(id(cur))
        cur = cur.__cause__ or cur.__context__
    return False


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; returns the process exit code."""
    from rescon.errors import ResconError

    global _argv
    _argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    args, extra = parser.parse_known_args(argv)
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    sub_parser = sub.choices.get(args.command) or parser
    if extra:
        # argparse reports unknown flags from the top parser, whose --help does not list the
        # subcommand's flags: report them from the subcommand's parser instead
        sub_parser.error(f"unrecognized arguments: {' '.join(extra)}")
    if args.command is None:
        parser.print_help()
        return 2
    try:
        return int(args.run(args) or 0)
    except ResconError as exc:
        print(f"rescon {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # the reader went away (e.g. `| head`): nothing left to say to it
        sys.stderr.close()
        return 141
    except OSError as exc:
        print(f"rescon {args.command}: error: {_os_error(exc, sub_parser, args)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"rescon {args.command}: interrupted", file=sys.stderr)
        return 130
    except SystemError as exc:
        # a Ctrl-C that lands while numba's dispatcher loads or types a kernel comes out
        # as "SystemError: CPUDispatcher(...) returned a result with an exception set",
        # the KeyboardInterrupt as its cause: an abort by Ctrl-C (130), not a crash (1)
        if not _caused_by_interrupt(exc):
            raise
        print(f"rescon {args.command}: interrupted", file=sys.stderr)
        return 130

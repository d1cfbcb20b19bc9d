"""``rescon sweep CONFIG.yaml``: run a parameter sweep into a SQLite results database.

Exit codes: 0 = every task ran (or was already done), 1 = some tasks recorded an error
(their rows hold the message), 2 = bad input (config, database, scheduler).
"""

from __future__ import annotations

import argparse
import os
import sys

from rescon.cli._common import print_json

EPILOG = """\
examples:
  rescon sweep examples/diversity.yaml                  results in examples/diversity.sqlite
  rescon sweep study.yaml --workers 2 --db runs/study.sqlite
  rescon sweep study.yaml --resume                      run only the tasks still missing
  rescon sweep study.yaml --force-new                   replace the database, start over
  rescon sweep study.yaml --scheduler tcp://10.0.0.5:8786   on a Dask cluster

The config schema is documented in rescon.experiments.config (and examples/README.md).
A database is refused if it holds another config (unless --force-new) or if it is not a
rescon results database at all (never overwritten)."""


def register(subparsers) -> None:
    """Add the ``sweep`` subcommand."""
    p = subparsers.add_parser(
        "sweep",
        help="run a parameter sweep (graphs x colors x strategies x F x attacks x algorithms)",
        description=(
            "Run every task of a YAML sweep config (robustness figures and simulation "
            "outcomes per grid point) and store one row per task in a SQLite database, "
            "written as tasks finish, so that an interrupted sweep can be resumed."
        ),
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("config", metavar="CONFIG.yaml", help="sweep configuration (YAML)")
    p.add_argument(
        "--db",
        metavar="FILE",
        help="results database (default: <config stem>.sqlite next to the config)",
    )
    mode = p.add_mutually_exclusive_group()
    mode.add_argument(
        "--resume",
        action="store_true",
        help="continue a database of the same config: run only missing tasks",
    )
    mode.add_argument(
        "--force-new",
        action="store_true",
        help="replace an existing rescon database (of any config) and start over",
    )
    p.add_argument(
        "--retry-errors",
        action="store_true",
        help="with --resume, run again the tasks that recorded an error",
    )
    where = p.add_mutually_exclusive_group()
    where.add_argument(
        "--workers",
        type=int,
        metavar="N",
        help="local worker processes (default: number of CPUs, and at most that; 0 = in process)",
    )
    where.add_argument(
        "--scheduler",
        metavar="tcp://HOST:PORT",
        help="run on this Dask distributed scheduler instead",
    )
    p.add_argument(
        "--scheduler-timeout",
        type=float,
        default=5.0,
        metavar="SECONDS",
        help="give up on an unreachable scheduler after this long (default 5)",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--json", action="store_true", help="print a JSON summary on stdout")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run the sweep; see the module docstring for exit codes."""
    from rescon.errors import GraphInputError
    from rescon.experiments.sweep import run_sweep

    # NaN compares false both ways; an infinite wait is not a timeout (sockets refuse it)
    if not 0 < args.scheduler_timeout < float("inf"):
        raise GraphInputError(
            f"--scheduler-timeout must be a finite number of seconds > 0, "
            f"got {args.scheduler_timeout}"
        )
    if args.retry_errors and not args.resume:
        raise GraphInputError("--retry-errors needs --resume")
    workers = args.workers
    cpus = os.cpu_count() or 1
    if workers is not None and workers > cpus:
        # the tasks are CPU-bound: more processes than cores only add start-up and
        # switching (--workers 1000 on 2 cores ran about 10x slower)
        print(
            f"rescon sweep: note: --workers {workers} capped at {cpus}, the number of CPUs",
            file=sys.stderr,
        )
        workers = cpus
    summary = run_sweep(
        args.config,
        args.db,
        resume=args.resume,
        force_new=args.force_new,
        workers=workers,
        scheduler=args.scheduler,
        scheduler_timeout=args.scheduler_timeout,
        retry_errors=args.retry_errors,
        progress=not args.no_progress,
    )
    if args.json:
        print_json(summary.to_dict())
    else:
        print(
            f"{summary.db}: {summary.total} tasks, {summary.already_done} already done, "
            f"{summary.ran} run now, {summary.errors} with errors ({summary.seconds:.1f} s)"
        )
    if summary.errors:
        print(
            f"rescon sweep: {summary.errors} task(s) recorded an error; see the 'error' "
            f"column (rescon plot {summary.db} --errors)",
            file=sys.stderr,
        )
        return 1
    return 0

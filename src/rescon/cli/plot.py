"""``rescon plot DB --x COL --y COL [COL ...] [--by COL]``: plot a sweep's results.

Prints the aggregated table (mean, standard error, count per point) and writes the figure.
Exit codes: 0 = plotted, 2 = bad input (unknown column, foreign database, no rows).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from rescon.cli._common import check_distinct_paths, print_json

EPILOG = """\
examples:
  rescon plot examples/diversity.sqlite --x k --y colored_F_total agreement_rate \\
      --by colors --filter strategy=designed --out examples/diversity.png
  rescon plot study.sqlite --x avg_degree --y agreement_rate --by colors
  rescon plot study.sqlite --x F --y agreement_rate --by algorithm
  rescon plot study.sqlite --x colors --y colored_F_total --by strategy --filter F=1
  rescon plot study.sqlite --errors                 list the tasks that failed

y may be any numeric column or <yes/no column>_rate (agreement_rate, safety_held_rate).
An unknown column is an error that lists the available ones."""


def register(subparsers) -> None:
    """Add the ``plot`` subcommand."""
    p = subparsers.add_parser(
        "plot",
        help="plot the results of a sweep (mean and standard error per point)",
        description="Aggregate a sweep results database and draw one line per --by value.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("db", metavar="DB", help="results database written by `rescon sweep`")
    p.add_argument("--x", help="column on the x axis (e.g. avg_degree, F, colors)")
    p.add_argument(
        "--y",
        nargs="+",
        metavar="COL",
        help="column(s) to average; several give side-by-side panels",
    )
    p.add_argument("--by", help="one line per value of this column (e.g. colors, algorithm)")
    p.add_argument(
        "--filter",
        nargs="+",
        action="extend",
        default=[],
        metavar="KEY=VALUE",
        help="keep rows with KEY == VALUE (the same KEY twice: either value)",
    )
    p.add_argument(
        "--bins",
        type=int,
        metavar="N",
        help="cut a numeric x into N equal-width bins, each drawn and listed at its centre "
        "(a text or yes/no x is never cut)",
    )
    p.add_argument(
        "--out", metavar="FILE", help="figure file (default: <DB stem>-<y>-vs-<x>.png next to DB)"
    )
    p.add_argument("--title", help="figure title")
    p.add_argument("--json", action="store_true", help="print the table(s) as JSON")
    p.add_argument(
        "--errors", action="store_true", help="list the failed tasks instead of plotting"
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Plot; see the module docstring for exit codes."""
    from rescon.errors import GraphInputError
    from rescon.experiments import views

    if args.errors:
        df = views.load_results(args.db, errors=True)
        bad = views.summarize_errors(df)
        if args.json:
            print_json(bad)
        else:
            for row in bad:
                first = str(row["error"]).splitlines()[0]
                print(
                    f"{row['task_key']}  {row['family']} n={row['n']} {row['params']} "
                    f"seed={row['seed']} colors={row['colors']} {row['strategy']} "
                    f"F={row['F']} {row['attack']} {row['algorithm']}: {first}"
                )
            print(f"{len(bad)} failed task(s)", file=sys.stderr)
        return 0
    if not args.x or not args.y:
        raise GraphInputError("rescon plot needs --x and --y (or --errors)")
    if args.bins is not None and args.bins < 1:
        raise GraphInputError(f"--bins must be >= 1, got {args.bins}")
    from rescon.plotting import check_figure_path

    out = Path(args.out) if args.out else _default_out(Path(args.db), args.x, args.y)
    check_figure_path(out, "--out")
    if args.title:
        _check_title(args.title)
    check_distinct_paths({"DB": args.db}, {"--out": str(out)})
    df = views.load_results(args.db)
    if df.empty:
        raise GraphInputError(f"{args.db}: no finished task without error to plot")
    df = views.filter_results(df, args.filter)
    if df.empty:
        raise GraphInputError(f"--filter {' '.join(args.filter)}: no row matches")
    tables = [views.aggregate(df, args.x, y, args.by, bins=args.bins) for y in args.y]
    if args.bins is not None and not tables[0].attrs.get("binned", True):
        # otherwise --bins on a text or yes/no x would be dropped without a word
        print(
            f"rescon plot: note: --bins ignored: x column {args.x!r} is not numeric "
            "(--bins applies only to a numeric x)",
            file=sys.stderr,
        )
    for y, t in zip(args.y, tables, strict=True):
        for col, n in t.attrs.get("left_out", {}).items():
            why = (
                f"its figure was not proven (bounds in {col}_lower / {col}_upper)"
                if col == y and col in views.FIGURE_COLUMNS
                else f"no {col}"
            )
            unit = t.attrs.get("counts", "rows")
            print(f"rescon plot: note: {y}: {n} {unit} left out: {why}", file=sys.stderr)

    from rescon.plotting.sweeps import plot_tables, save_figure

    fig = plot_tables(tables, args.x, args.y, args.by, title=args.title)
    save_figure(fig, out, tight=True)  # a legend beside the axes (many groups) included
    if args.json:
        print_json(
            {
                "figure": str(out),
                "tables": {y: _records(t) for y, t in zip(args.y, tables, strict=True)},
            }
        )
    else:
        for y, t in zip(args.y, tables, strict=True):
            print(f"# {y} by {args.x}" + (f" and {args.by}" if args.by else ""))
            print(t.to_string(index=False))
        print(f"wrote {out}")
    return 0


def _check_title(title: str) -> None:
    """Draw --title once, on a small canvas: matplotlib reads '$...$' as math text, and math
    it cannot parse ('$x^{$', '$\\foo$') was a ValueError traceback raised by savefig, after
    the table was computed and with no figure written."""
    from rescon.errors import GraphInputError, require

    require("matplotlib", "plot")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(1, 1))
    FigureCanvasAgg(fig)
    fig.text(0, 0, title)
    try:
        fig.canvas.draw()
    except ValueError as exc:
        lines = [ln.strip() for ln in str(exc).splitlines() if ln.strip()]
        raise GraphInputError(
            f"--title {title!r}: matplotlib cannot draw its math text"
            + (f" ({lines[-1]})" if lines else "")
            + "; write \\$ for a literal dollar sign"
        ) from None


def _records(table) -> list[dict]:
    # a missing number is null in JSON, not the text "nan"
    return [
        {k: (None if isinstance(v, float) and v != v else v) for k, v in row.items()}
        for row in table.to_dict("records")
    ]


def _default_out(db: Path, x: str, ys: list[str]) -> Path:
    # the default figure goes next to DB: a DB that is missing or a directory is reported as
    # such, not as a --out the user never gave (or, for '.', a ValueError traceback)
    from rescon.experiments.db import DatabaseError

    if not db.exists():
        raise DatabaseError(f"{db}: no such results database")
    if db.is_dir():
        raise DatabaseError(f"{db}: is a directory, not a results database")
    return db.with_name(f"{db.stem}-{'-'.join(ys)}-vs-{x}.png")

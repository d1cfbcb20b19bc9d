"""``rescon robustness``: the robustness report of a graph file, or one robustness check.

Exit codes: 0 = report printed / the check holds, 1 = the check does not hold (a violating
pair is printed), 3 = a time limit, Ctrl-C or ``--method heuristic`` (which proves no
robustness) left the check undecided, 2 = bad input.
"""

from __future__ import annotations

import argparse
import os
import sys

from rescon._interrupt import graceful
from rescon.cli._common import (
    COLORS_FILE_HELP,
    add_graph_input_args,
    check_distinct_paths,
    check_time_limit_flag,
    load_graph,
    print_json,
)
from rescon.robustness.results import FIGURES  # light: no numpy, no solver

METHODS = ("auto", "exact", "cpsat", "milp", "heuristic")
CHECKS = ("rs", "r", "mono")

EPILOG = """\
examples:
  rescon robustness g.graphml                       full report (classic and with coloring)
  rescon robustness g.graphml --json                the same as one JSON object
  rescon robustness g.edgelist --colors c.csv       colors from a separate file
  rescon robustness g.graphml --check rs --r 3 --s 3             (3,3)-robust with coloring?
  rescon robustness g.graphml --check rs --r 2 --s 2 --classic   classic (2,2)-robust?
  rescon robustness g.graphml --check r --r 4                    4-robust with coloring?
  rescon robustness g.graphml --check mono                       mono-chromatic robust?
  rescon robustness g.graphml --check rs --r 4 --s 4 --plot pair.png   draw the violating pair
  rescon robustness big.graphml --figure colored_F_total --time-limit 60   one figure, all the time

exit codes: 0 report or figure printed (some figures may be bounds only) / check holds, 1 check does
not hold, 3 check undecided (time limit, Ctrl-C, or --method heuristic, which finds violating
pairs but proves no robustness), 2 bad input, 130 aborted.  Ctrl-C stops
a long solve and prints what is proven so far (as a time limit would); press it twice to
abort.  In the JSON report a plain figure is null when unbounded (its <name>_bounds has
"unbounded": true) or not proven (then <name>_bounds holds the proven lower and upper);
F_total and F_local are -1 where not even F = 0 holds, r is 0 for a graph that is not even
1-robust; a check's "holds" is null when undecided."""


def register(subparsers) -> None:
    """Add the ``robustness`` subcommand."""
    p = subparsers.add_parser(
        "robustness",
        help="robustness report of a graph file, or one robustness check",
        description=(
            "Compute every robustness figure of a colored network (classic and with\n"
            "coloring: max r, max s, F_total, F_local, mono-chromatic robustness), or check\n"
            "one notion, with a violating pair (S1, S2) as certificate when it does not hold."
        ),
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    add_graph_input_args(
        p, colors_help=COLORS_FILE_HELP + " (overrides the file's color attribute)"
    )
    p.add_argument(
        "--check",
        choices=CHECKS,
        help="check one notion: rs = (r,s)-robust, r = r-robust (with coloring "
        "unless --classic), mono = mono-chromatic robust",
    )
    p.add_argument(
        "--r", type=int, metavar="R", help="r of --check rs / r, or of --figure classic_s (>= 1)"
    )
    p.add_argument("--s", type=int, metavar="S", help="s of --check rs (>= 1)")
    p.add_argument(
        "--classic",
        action="store_true",
        help="with --check rs / r: the classic notion (colors ignored)",
    )
    p.add_argument(
        "--method",
        choices=METHODS,
        default="auto",
        help="backend (default: auto = exact up to 26 nodes, 30 if dense unless --time-limit "
        "is shorter than the exact engine needs there; past that MILP if dense, else CP-SAT)",
    )
    p.add_argument(
        "--time-limit",
        type=float,
        metavar="SEC",
        help="stop solvers after SEC seconds and report proven bounds (default: no limit, "
        "Ctrl-C stops and prints what is proven so far; inf: no limit)",
    )
    p.add_argument(
        "--figure",
        choices=FIGURES,
        help="compute this one figure of the report alone, with the whole time limit "
        "(a report shares it among all its figures); classic_s is max s at --r R, or at "
        "the max r without --r",
    )
    p.add_argument(
        "--plot",
        metavar="FILE",
        help="with --check or --figure: draw the network to FILE (.png, .pdf, .svg, ...) "
        "with the violating pair marked, S1 as squares and S2 as diamonds",
    )
    p.set_defaults(run=run)


def _fail(msg: str):
    from rescon.errors import GraphInputError

    raise GraphInputError(msg)


def _validate(args) -> str | None:
    """Check the flag combination before any file is read; returns the notion name."""
    check_time_limit_flag(args.time_limit)
    if args.plot is not None:
        if args.check is None and args.figure is None:
            _fail("--plot needs --check or --figure (the drawing marks its violating pair)")
        from rescon.plotting import check_figure_path

        check_distinct_paths({"FILE": args.file, "--colors": args.colors}, {"--plot": args.plot})
        check_figure_path(args.plot, "--plot")
        from rescon.errors import require

        # before the check, which may be a long solve whose verdict then exits 2
        require("matplotlib", "plot")
    for name in ("r", "s"):
        val = getattr(args, name)
        if val is not None and val < 1:
            _fail(f"--{name} must be >= 1, got {val}")
    if args.figure is not None:
        if args.check is not None:
            _fail("--figure and --check ask different questions; give one of them")
        if args.classic:
            _fail(
                "--classic does not apply to --figure (the figure's name says classic_ or colored_)"
            )
        if args.s is not None:
            _fail("--figure takes no --s")
        if args.r is not None and args.figure != "classic_s":
            _fail(f"--r goes only with --figure classic_s, not {args.figure}")
        return None
    if args.check is None:
        if args.r is not None:
            _fail("--r needs --check (e.g. --check rs --r 2 --s 2) or --figure classic_s")
        if args.s is not None:
            _fail("--s needs --check (e.g. --check rs --r 2 --s 2)")
        if args.classic:
            _fail("--classic needs --check rs or --check r")
        return None
    if args.check == "mono":
        if args.classic:
            _fail("--classic does not apply to --check mono (a colored notion)")
        for name in ("r", "s"):
            if getattr(args, name) is not None:
                _fail(f"--check mono takes no --{name}")
        return "mono"
    if args.r is None:
        _fail(f"--check {args.check} needs --r R")
    if args.check == "rs":
        if args.s is None:
            _fail("--check rs needs --s S")
        return "classic_rs" if args.classic else "colored_rs"
    if args.s is not None:
        _fail("--check r takes no --s (use --check rs for (r,s)-robustness)")
    return "classic_r" if args.classic else "colored_r"


def run(args) -> int:
    """Read the graph, run the report or the check, print it."""
    from rescon.errors import GraphInputError

    notion = _validate(args)

    net = load_graph(args)

    from rescon.robustness import api

    # progress lines go to stderr, only for a person watching a terminal
    progress = sys.stderr.isatty()
    if progress and args.time_limit is None and net.n > api.AUTO_EXACT_MAX_NODES:
        print(
            "[rescon] no --time-limit: Ctrl-C stops and prints what is proven so far",
            file=sys.stderr,
            flush=True,
        )
    if args.method == "exact":
        from rescon.robustness.exact import EXACT_MAX_NODES

        if net.n > EXACT_MAX_NODES:
            raise GraphInputError(
                f"{args.file}: {net.n} nodes, more than the exact method's {EXACT_MAX_NODES} "
                f"(it needs 2^n bytes per pass); use --method cpsat (or auto) instead"
            )
    if args.figure is not None:
        return _run_figure(args, net)
    if notion is None:
        # figures left open by Ctrl-C carry the note "interrupted (Ctrl-C)"
        with graceful():
            report = api.robustness_report(
                net, method=args.method, time_limit=args.time_limit, progress=progress
            )
        if args.json:
            print_json(report.to_dict())
        else:
            print(format_report(report, source=args.file, notes=net.notes))
        return 0

    with graceful() as stopped:
        res = api.is_robust(
            net,
            notion,
            r=args.r,
            s=args.s,
            method=args.method,
            time_limit=args.time_limit,
            progress=progress,
        )
    if args.json:
        out = res.to_dict()
        # what reading the file dropped (self-loops, duplicates, weights), as in the report
        out["notes"] = [*net.notes, *out.get("notes", [])]
        if stopped.interrupted:
            out["notes"].append("interrupted (Ctrl-C)")
        elif res.holds is None:
            # the text output says why the check is undecided; a script reads it here
            out["notes"].append(f"undecided: {_undecided_why(res, interrupted=False)}")
        print_json(out)
    else:
        print(
            format_check(
                res,
                source=args.file,
                notes=net.notes,
                interrupted=stopped.interrupted,
                quote=_needs_quotes(net.labels),
            )
        )
    if args.plot:
        _plot_check(net, res, args.plot, source=args.file)
    if res.holds is None:
        return 3
    return 0 if res.holds else 1


def _run_figure(args, net) -> int:
    """``--figure NAME``: one figure with the whole time limit, printed; exit 0."""
    import time

    from rescon.robustness import api

    method = api.resolve_method(
        args.method, net, time_limit=args.time_limit, work=api.figure_work(args.figure)
    )
    t0 = time.perf_counter()
    r = args.r
    s_notes: list[str] = []
    with graceful() as stopped:
        if args.figure == "classic_s":
            # through the helper that also says at which r max s was taken
            fig, r, s_notes = api._classic_s_figure(
                net, args.r, method=args.method, time_limit=args.time_limit
            )
        else:
            fig = api.robustness_figure(
                net, args.figure, method=args.method, time_limit=args.time_limit
            )
    seconds = time.perf_counter() - t0
    notes = [*net.notes, *s_notes]
    if not fig.proven and not s_notes:
        notes.append(
            "interrupted (Ctrl-C)"
            if stopped.interrupted
            else "heuristic method: bounds only"
            if method == "heuristic"
            else "time limit reached: bounds only"
        )
    if args.json:
        out = {"figure": args.figure, **fig.to_dict()}
        # the README's key set: null when no pair is behind the figure (unbounded, or no
        # finite upper bound found), as a check prints "certificate": null
        out.setdefault("certificate", None)
        if args.figure == "classic_s":
            out["r"] = r  # the r max s was taken at (null: max r not proven)
        out.update(method=method, seconds=seconds, notes=notes)
        print_json(out)
    else:
        quote = _needs_quotes(net.labels)
        print(format_figure(args.figure, fig, source=args.file, r=r, quote=quote))
        print(f"method: {method}, {_secs(seconds)}")
        if notes:
            print("notes: " + "; ".join(notes))
    if args.plot:
        _save_drawing(
            net,
            fig.certificate,
            args.plot,
            f"{_file_name(args.file)}: {_figure_title(args.figure, r)} "
            f"= {_fig(fig, kind=_kind(args.figure))}",
        )
    return 0


def _kind(figure: str) -> str:
    return figure.split("_", 1)[1][0]  # "r", "s" or "F"


def _figure_title(figure: str, r: int | None) -> str:
    side, what = figure.split("_", 1)
    at = (" (at max r)" if r is None else f" (at r = {r})") if figure == "classic_s" else ""
    return f"{side} {'max ' + what if what in ('r', 's') else what}{at}"


def _breaks(figure: str, upper: int, r: int | None) -> str:
    """What the certificate of a figure with this upper bound violates, in words."""
    colored = figure.startswith("colored_")
    what = figure.split("_", 1)[1]
    if what == "r":
        p = f"{upper + 1}-robustness"
    elif what == "s":
        p = f"({'max r' if r is None else r}, {upper + 1})-robustness"
    elif what == "F_total":
        p = f"({upper + 2}, {upper + 2})-robustness"
    else:
        p = f"{2 * upper + 3}-robustness"
    return p + (" with coloring" if colored else "")


def format_figure(
    figure: str, fig, *, source: str = "", r: int | None = None, quote: bool = False
) -> str:
    """One figure in words, with the pair behind its upper bound (labels as ``repr`` when
    ``quote``, see :func:`_needs_quotes`)."""
    lines = [f"{source}: {_figure_title(figure, r)} = {_fig(fig, kind=_kind(figure))}"]
    if fig.certificate is not None and fig.upper is not None:
        lines.append(f"  pair breaking {_breaks(figure, fig.upper, r)}:")
        lines.append(f"    S1 = {_set(fig.certificate.S1, quote)}")
        lines.append(f"    S2 = {_set(fig.certificate.S2, quote)}")
    return "\n".join(lines)


def _file_name(path: str) -> str:
    """The file name a drawing's title shows (the path itself if it has none)."""
    return os.path.basename(path) or path


def _save_drawing(net, certificate, path: str, title: str) -> None:
    from rescon.plotting import literal_text, save_figure
    from rescon.plotting.graphs import draw_network

    ax = draw_network(net, title=title, certificate=certificate)
    literal_text([ax.title])  # it names the file, which may hold a '$'
    save_figure(ax.figure, path, tight=True)


def _plot_check(net, res, path: str, *, source: str) -> None:
    """The network with the check's violating pair marked, titled with the verdict."""
    what = _NOTION_TEXT[res.notion.value].format(r=res.r, s=res.s)
    name = _file_name(source)
    if res.holds is None:
        title = f"{name}: {what}? undecided"
    else:
        title = f"{name} {'is' if res.holds else 'is not'} {what}"
    _save_drawing(net, res.certificate, path, title)


# ---------------------------------------------------------------------------- human output
def _fig(fig, *, kind: str) -> str:
    """One figure as text: a value, 'unbounded', or proven bounds."""
    if fig.proven:
        if fig.value is None:
            return "unbounded"
        if kind == "F" and fig.value < 0:
            return "none (not even F = 0)"
        if kind == "r" and fig.value == 0:
            return "0 (not even 1-robust)"
        return str(fig.value)
    if fig.upper is None:
        return f"at least {fig.lower}, no upper bound found (not proven)"
    return f"between {fig.lower} and {fig.upper} (not proven)"


def _secs(t: float) -> str:
    return "< 0.01 s" if t < 0.01 else f"{t:.2f} s"


def _tolerates(fig) -> str | None:
    if not fig.proven or (fig.value is not None and fig.value < 0):
        return None
    if fig.value is None:
        return "any number of malicious nodes"
    return f"{fig.value} malicious node{'' if fig.value == 1 else 's'}"


def _summary(report) -> str | None:
    """One sentence reading the F_total row, when both figures are proven."""
    if not (report.classic_F_total.proven and report.colored_F_total.proven):
        return None
    a, b = _tolerates(report.classic_F_total), _tolerates(report.colored_F_total)
    tail = f" (the largest color class has {report.largest_class})."
    if a is None or b is None:
        # F_total = -1: (1, 1)-robustness with coloring is classic (1, 1)-robustness
        # (k >= 2 outside colors need d >= 2), so both are -1 together
        return (
            "In short: neither W-MSR nor RCP-C has a guarantee, not even of agreement "
            f"without attackers{tail}"
        )
    return (
        f"In short: W-MSR is guaranteed against {a} in total; RCP-C against {b} of one color{tail}"
    )


def _needs_quotes(labels) -> bool:
    """Whether node labels printed bare would make a pair ``{a, b}`` ambiguous: two that
    print alike (the int 1 and the string "1" of node-link JSON), or one that is empty,
    has outer spaces, a comma, a brace or a line break (a CSV label "Paris, FR")."""
    from rescon._labels import printed_twice, unstable_text

    labels = list(labels)
    if printed_twice(labels) is not None:
        return True
    return any(unstable_text(s) or any(c in s for c in ",{}") for s in map(str, labels))


def _set(labels, quote: bool = False) -> str:
    return "{" + ", ".join(repr(x) if quote else str(x) for x in labels) + "}"


def format_report(report, *, source: str = "", notes=()) -> str:
    """The report as a small table a person reads at a glance."""
    kind = "directed" if report.directed else "undirected"
    lines = [
        f"{source}: {report.nodes} nodes, {report.edges} edges, {kind}, "
        f"{report.n_colors} color{'s' if report.n_colors != 1 else ''} "
        f"(largest color class: {report.largest_class} nodes)",
        "",
    ]
    mono = report.monochromatic_robust
    mono_txt = "undecided" if mono is None else ("yes" if mono else "no")
    rows = [
        ("figure", "classic", "with coloring"),
        ("max r (r-robust)", _fig(report.classic_r, kind="r"), _fig(report.colored_r, kind="r")),
        ("max s at that r", _fig(report.classic_s, kind="s"), "-"),
        (
            "F_total  ((F+1,F+1)-robust)",
            _fig(report.classic_F_total, kind="F"),
            _fig(report.colored_F_total, kind="F"),
        ),
        (
            "F_local  ((2F+1)-robust)",
            _fig(report.classic_F_local, kind="F"),
            _fig(report.colored_F_local, kind="F"),
        ),
        ("mono-chromatic robust", "-", mono_txt),
    ]
    w0 = max(len(r[0]) for r in rows)
    w1 = max(len(r[1]) for r in rows)
    for i, (a, b, c) in enumerate(rows):
        lines.append(f"  {a:<{w0}}  {b:<{w1}}  {c}")
        if i == 0:
            lines.append(f"  {'-' * w0}  {'-' * w1}  {'-' * max(len(c), 13)}")
    lines += [
        "",
        "  F_total: W-MSR (classic) / RCP-C (with coloring) reach consensus against up to F",
        "  malicious nodes in total; F_local: against up to F in every neighbourhood.",
        f"  Attackers share one color, so they never exceed the largest color class "
        f"({report.largest_class} nodes);",
        "  a colored figure at or above it (or unbounded) covers every one-color attacker.",
        "  'unbounded' = holds for every value.",
    ]
    if not all(f.proven for f in report.figures().values()):
        lines.append(
            "  Bounds are proven; the search ended (time limit, Ctrl-C, or a heuristic method"
            " that cannot prove robustness) before they met."
        )
    summary = _summary(report)
    if summary:
        lines += ["", summary]
    lines.append(f"\nmethod: {report.method}, {_secs(report.seconds)}")
    all_notes = list(dict.fromkeys([*notes, *report.notes]))
    if all_notes:
        lines.append("notes: " + "; ".join(all_notes))
    return "\n".join(lines)


_NOTION_TEXT = {
    "classic_r": "classic {r}-robust",
    "classic_rs": "classic ({r},{s})-robust",
    "colored_r": "{r}-robust with coloring",
    "colored_rs": "({r},{s})-robust with coloring",
    "mono": "mono-chromatic robust",
}


def _undecided_why(res, *, interrupted: bool) -> str:
    """Why a check came out undecided (``holds`` is None), for the text and the JSON."""
    if res.method == "heuristic":
        return "the heuristic found no violating pair (it cannot prove robustness)"
    if interrupted:
        return "Ctrl-C stopped the search"
    return "the time limit stopped the search"


def format_check(
    res, *, source: str = "", notes=(), interrupted: bool = False, quote: bool = False
) -> str:
    """A check result in words, with the violating pair when it does not hold (labels as
    ``repr`` when ``quote``, see :func:`_needs_quotes`)."""
    what = _NOTION_TEXT[res.notion.value].format(r=res.r, s=res.s)
    if res.holds is None:
        why = _undecided_why(res, interrupted=interrupted)
        head = f"undecided: {why}; {source} may or may not be {what}"
    elif res.holds:
        head = f"holds: {source} is {what}"
    else:
        head = f"does not hold: {source} is not {what}"
    lines = [head]
    if res.certificate is not None:
        lines.append(f"  violating pair: S1 = {_set(res.certificate.S1, quote)}")
        lines.append(f"                  S2 = {_set(res.certificate.S2, quote)}")
    lines.append(
        f"method: {res.method}{'' if res.proven else ' (not proven)'}, {_secs(res.seconds)}"
    )
    if notes:
        lines.append("notes: " + "; ".join(notes))
    return "\n".join(lines)

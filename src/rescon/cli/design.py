"""``rescon design``: choose node colors that reach a robustness target or maximise F_total.

Exit codes: 0 = a coloring meeting the target was found (and written with ``--out``);
1 = proven infeasible (no coloring with k colors can reach the target; the JSON says
``"feasible": false`` and why) or undecided (time limit / heuristic: ``"feasible": null``);
2 = bad input.
"""

from __future__ import annotations

import argparse

from rescon.cli._common import (
    SEED_HELP_TAIL,
    add_format_args,
    check_distinct_paths,
    check_graph_out,
    check_time_limit_flag,
    load_graph,
    print_json,
    resolve_seed,
    say_flags,
    seed_line,
    write_result_graph,
)

EPILOG = """\
targets (one syntax for design, grow, augment):
  F_total=F     (F+1,F+1)-robust with coloring (RCP-C tolerates F malicious of one color)
  F_local=F     the same as r=2F+1 (RCP-C tolerates F-local attackers, Theorem 1b)
  rs=R,S        (R,S)-robust with coloring
  r=R           R-robust with coloring
  mono          mono-chromatic robust (needs >= 5 colors, Theorem 4)
  max:F_total   maximise F_total with coloring

examples:
  rescon design g.graphml --colors 3 --target F_total=3 --out colored.graphml
  rescon design g.graphml --colors 3 --target max:F_total --json
  rescon design g.graphml --colors 3 --target rs=4,4 --fixed fixed.json --capacity 4,4,4
  rescon design g.graphml --colors 3 --target rs=3,3 --capacity a=4,b=4,c=4 --cost a=1,b=2,c=5

note: here --colors is the NUMBER of colors k; the input graph's own colors are ignored
(use --fixed FILE to keep some nodes' colors, a JSON object node -> color or a CSV).

JSON: "coloring" is a list of [node, color] pairs (labels as in the file); "figures" holds
"colored.F_total" (null = unbounded when "colored.F_total_proven" is true, else not
computed: past the exact engine's size; a number with "colored.F_total_proven" false is a
proven lower bound, the time limit having ended the figure), "target_met", "colors_used",
"largest_class" (and "cost"; for r=R and F_local=F targets "colored.r" and "colored.F_local", null = unbounded
when "colored.r_proven" is true, else not proven within the time limit); "bound" is the proven upper bound on F_total for max:F_total (with --cost and any other target: the proven lower bound on the cost); "seed" is the seed
used (drawn when --seed is absent).

exit codes: 0 found (written to --out), 1 proven infeasible or undecided (an unverified
candidate coloring is still printed and written), 2 bad input."""


def _per_color(text: str | None, what: str):
    """'4,4,4' -> [4,4,4]; 'a=4,b=3' -> {'a': 4, 'b': 3}."""
    from rescon.errors import GraphInputError

    if text is None:
        return None
    parts = [p.strip() for p in text.split(",") if p.strip()]
    if not parts:
        raise GraphInputError(f"--{what}: empty list")
    num = float if what == "cost" else int

    def conv(x: str):
        try:
            return num(x)
        except ValueError:
            raise GraphInputError(f"--{what}: {x!r} is not a number") from None

    if all("=" in p for p in parts):
        out = {}
        for p in parts:
            key, val = p.split("=", 1)
            key = key.strip()
            name = int(key) if key.lstrip("-").isdigit() else key
            if name in out:
                raise GraphInputError(f"--{what}: color {key!r} is given twice")
            out[name] = conv(val.strip())
        return out
    if any("=" in p for p in parts):
        raise GraphInputError(f"--{what}: use either a plain list or color=value pairs")
    return [conv(p) for p in parts]


def register(subparsers) -> None:
    """Add the ``design`` subcommand."""
    p = subparsers.add_parser(
        "design",
        help="choose node colors that reach a robustness target (or maximise F_total)",
        description="Choose a coloring with k colors that makes the graph reach a robustness "
        "target with coloring, or maximises colored F_total; exact (CEGAR CP-SAT with the "
        "exact engine) for small graphs, local search beyond.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("file", metavar="FILE", help="graph file (GraphML, GML, JSON, edge list)")
    p.add_argument(
        "--colors",
        dest="k",
        metavar="K",
        type=int,
        required=True,
        help="number of colors available (k >= 1)",
    )
    p.add_argument(
        "--target", required=True, help="F_total=F, F_local=F, rs=R,S, r=R, mono or max:F_total"
    )
    p.add_argument(
        "--fixed",
        metavar="FILE",
        help="colors file (JSON node -> color, or CSV) of nodes whose color is given",
    )
    p.add_argument(
        "--capacity",
        metavar="LIST",
        help="max nodes per color: 4,4,4 (colors 0, 1, 2 in order; --fixed must use them) "
        "or a=4,b=4,c=4 (names the colors)",
    )
    p.add_argument(
        "--cost",
        metavar="LIST",
        help="cost per node of each color: 1,2,5 or a=1,b=2,c=5 (cheapest wins)",
    )
    p.add_argument(
        "--method",
        default="auto",
        choices=("auto", "exact", "heuristic"),
        help="search (default: auto = exact CP-SAT search up to 24 nodes, else local search)",
    )
    p.add_argument(
        "--time-limit",
        type=float,
        metavar="SEC",
        help="seconds for the whole run, the last fifth (at most 5 s) kept for the result's "
        "figures (default: no limit for the exact search, 60 s for the local search; inf: "
        "no limit)",
    )
    p.add_argument(
        "--seed",
        type=int,
        help="seed of the random starts / local search" + SEED_HELP_TAIL,
    )
    p.add_argument(
        "--out",
        metavar="FILE",
        help="write the colored graph here (format by extension, GraphML default)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    add_format_args(p)
    p.set_defaults(run=run)


def run(args) -> int:
    """Run ``rescon design``."""
    from rescon.design import design_coloring
    from rescon.errors import GraphInputError
    from rescon.io import LabelMatcher, read_colors

    if args.k < 1:
        raise GraphInputError(f"--colors must be >= 1, got {args.k}")
    check_time_limit_flag(args.time_limit)
    check_distinct_paths({"FILE": args.file, "--fixed": args.fixed}, {"--out": args.out})
    check_graph_out(args.out, colored=args.k > 1)
    # the file's own colors play no part (partial ones included): --fixed keeps colors
    net = load_graph(args, colors=False)
    check_graph_out(args.out, colored=args.k > 1, labels=net.labels)
    fixed = None
    if args.fixed:
        source = f"--fixed file {args.fixed!r}"
        match = LabelMatcher(net.labels, text=True)
        try:
            raw = read_colors(args.fixed, nodes=net.labels)
        except GraphInputError as exc:
            raise GraphInputError(f"--fixed: {exc}") from None
        fixed = {match.find(v, source): c for v, c in raw.items()}
    seed, drawn = resolve_seed(args.seed)
    try:
        res = design_coloring(
            net,
            args.k,
            args.target,
            fixed=fixed,
            capacity=_per_color(args.capacity, "capacity"),
            cost=_per_color(args.cost, "cost"),
            method=args.method,
            time_limit=args.time_limit,
            seed=seed,
        )
    except GraphInputError as exc:
        # the API names its parameters: say the flags instead
        names = (
            ("`fixed`", "--fixed"),
            ("`capacity`", "--capacity"),
            ("`cost`", "--cost"),
            ("a dict color -> value", "color=value pairs"),
            (" k=", " --colors "),
        )
        raise say_flags(exc, names) from None
    out = write_result_graph(res, args)
    notes = list(dict.fromkeys([*net.notes, *res.notes]))
    if args.json:
        out["notes"] = notes
        out["seed"] = seed
        print_json(out)
    else:
        if res.feasible is False:
            print(f"infeasible: {res.reason}")
        elif res.network is None:
            print(f"undecided: {res.reason}")
        else:
            F = res.figures.get("colored.F_total")
            proven_F = res.figures.get("colored.F_total_proven", False)
            if F is None:
                # null means unbounded only when proven; otherwise it was not computed
                F = "unbounded" if proven_F else "not computed"
            elif not proven_F:
                # the time limit ended the figure: a proven lower bound, not the value
                F = f"at least {F} (not proven)"
            head = "coloring found" if res.feasible else f"undecided: {res.reason}; candidate"
            print(
                f"{head} ({res.method}, {res.iterations} engine calls, "
                f"{res.seconds:.2f} s); proven optimal: {res.proven_optimal}"
            )
            print(
                f"  colored F_total: {F}"
                f"   colors used: {res.figures.get('colors_used')}"
                f"   largest class: {res.figures.get('largest_class')}"
            )
            if "colored.r" in res.figures:
                r_val, fl = res.figures["colored.r"], res.figures["colored.F_local"]
                if not res.figures.get("colored.r_proven", True):
                    print("  colored r: not proven within the time limit")
                elif r_val is None:
                    print("  colored r: unbounded (mono-chromatic robust)")
                else:
                    print(f"  colored r: {r_val}   colored F_local: {fl}")
            if "cost" in res.figures:
                print(f"  cost: {res.figures['cost']}")
            if args.out:
                print(f"  written to {args.out}")
            elif res.coloring is not None:
                for v, c in res.coloring.items():
                    print(f"  {v}\t{c}")
        print(seed_line(seed, drawn))
        if notes:
            print("notes: " + "; ".join(notes))
    # a coloring whose check did not finish is a candidate, not a success
    if res.network is None or not res.feasible:
        return 1
    return 0

"""``rescon grow``: grow a robust network node by node (Theorem 2 and relatives).

Exit codes: 0 = grown and written; 2 = bad input (including a start graph that does not
meet the target, or a rule the graph cannot apply).
"""

from __future__ import annotations

import argparse

from rescon.cli._common import (
    SEED_HELP_TAIL,
    add_format_args,
    check_distinct_paths,
    check_graph_out,
    load_graph,
    print_json,
    resolve_seed,
    say_flags,
    seed_line,
)

EPILOG = """\
targets and rules:
  --target rs=R,S  (or F_total=F = rs=F+1,F+1)  Theorem 2, (R,S)-robust with coloring:
        rule i    R+S-1 neighbours of one color
        rule ii   max(R,S) of one color + 1 of another
        rule iii  three neighbours of distinct colors
  --target r=R     R-robust with coloring: rule i = R neighbours of any color, rule iii
                   (F_local=F is r=2F+1)
  --target mono    K5 with 5 colors, each new node joined to 3 distinct colors (no --rule;
                   new nodes draw their color from --colors K >= 5, default 5)
  --classic        classic (R,S)-robust: R+S-1 neighbours (LeBlanc et al. 2013; no --rule)
  --rule mixed     an applicable rule at random for each node (default)

--nodes N is the number of nodes of the final graph (start graph included).
Without --start the growth begins from the smallest complete graph, colored round-robin,
that the exact engine verifies meets the target.

examples:
  rescon grow --target rs=3,3 --rule mixed --nodes 20 --colors 3 --seed 4 --out g.graphml
  rescon grow --target mono --nodes 30 --seed 1 --out mono.graphml
  rescon grow --target rs=2,2 --rule iii --nodes 40 --start seed.graphml --out g.graphml"""


def register(subparsers) -> None:
    """Add the ``grow`` subcommand."""
    p = subparsers.add_parser(
        "grow",
        help="grow a network that provably keeps a robustness target (Theorem 2)",
        description="Grow a colored network node by node so that it keeps (r,s)-robustness "
        "with coloring (Theorem 2), r-robustness with coloring, mono-chromatic robustness, "
        "or classic (r,s)-robustness.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--target", required=True, help="rs=R,S, F_total=F, r=R, F_local=F or mono")
    p.add_argument(
        "--rule",
        choices=("i", "ii", "iii", "mixed"),
        help="growth rule of Theorem 2 (default: mixed)",
    )
    p.add_argument("--nodes", type=int, required=True, help="number of nodes of the result")
    p.add_argument(
        "--colors",
        type=int,
        default=None,
        metavar="K",
        help="number of colors new nodes draw from (default 3, or the --start graph's number "
        "if larger; mono: 5, at least 5)",
    )
    p.add_argument("--classic", action="store_true", help="classic (one-color) growth")
    p.add_argument(
        "--seed", type=int, help="seed of the colors and attachments drawn" + SEED_HELP_TAIL
    )
    p.add_argument("--start", metavar="FILE", help="start graph (must meet the target)")
    p.add_argument("--out", metavar="FILE", required=True, help="output graph file")
    p.add_argument("--json", action="store_true", help="print a JSON summary")
    add_format_args(p, of="--start file's")
    p.set_defaults(run=run)


def run(args) -> int:
    """Run ``rescon grow``."""
    from rescon.design import (
        grow_classic_rs,
        grow_r_colored,
        grow_rs_colored,
        mono_robust_growth,
        parse_target,
    )
    from rescon.errors import GraphInputError
    from rescon.io import write_graph

    tgt = parse_target(args.target)
    if tgt.maximize:
        raise GraphInputError("--target max:F_total is not a growth target")
    if args.colors is not None and args.colors < 1:
        raise GraphInputError(f"--colors must be >= 1, got {args.colors}")
    if args.classic and args.colors is not None:
        raise GraphInputError("--classic grows a one-color graph; it takes no --colors")
    if args.classic and tgt.kind == "mono":
        raise GraphInputError("--target mono is a colored notion; it has no --classic growth")
    if args.rule is not None and (args.classic or tgt.kind == "mono"):
        which = "--classic" if args.classic else "--target mono"
        raise GraphInputError(f"{which} grows by its own rule; it takes no --rule")
    rule = args.rule or "mixed"
    n_colors = args.colors
    from rescon.design.constructions import MAX_GROWTH_NODES

    if not 1 <= args.nodes <= MAX_GROWTH_NODES:
        raise GraphInputError(
            f"--nodes must be between 1 and {MAX_GROWTH_NODES:,}, got {args.nodes}"
        )
    # before the growth: a one-color growth (classic, or --colors 1) may go to an edge list
    check_distinct_paths({"--start": args.start}, {"--out": args.out})
    check_graph_out(args.out, colored=not args.classic and args.colors != 1)
    if not args.start and (args.fmt or args.directed):
        raise GraphInputError("--format and --directed describe the --start file; give --start")
    start = load_graph(args, args.start) if args.start else None
    if start is not None:
        # a classic growth keeps the start's colors, which an edge list would drop; the
        # start's labels are kept too
        check_graph_out(args.out, colored=start.n_colors > 1, labels=start.labels)
    if n_colors is None and start is not None and not args.classic and tgt.kind != "mono":
        # a start of more colors than the default 3 keeps them all (it was refused as
        # "more than n_colors=3", naming a --colors the user never gave)
        n_colors = max(3, start.n_colors)
    r, s = int(tgt.r or 1), int(tgt.s or 1)
    seed, drawn = resolve_seed(args.seed)
    try:
        if tgt.kind == "mono":
            if start is not None:
                raise GraphInputError("--target mono grows from K5; --start is not supported")
            con = mono_robust_growth(args.nodes, seed=seed, n_colors=n_colors or 5)
        elif args.classic:
            if tgt.kind == "r":
                con = grow_classic_rs(r, 1, args.nodes, seed=seed, start=start)
            else:
                con = grow_classic_rs(r, s, args.nodes, seed=seed, start=start)
        elif tgt.kind == "r":
            if rule == "ii":
                raise GraphInputError("rule 'ii' is for rs targets; r targets take i, iii or mixed")
            con = grow_r_colored(
                r, args.nodes, rule=rule, n_colors=n_colors or 3, seed=seed, start=start
            )
        else:
            con = grow_rs_colored(
                r, s, args.nodes, rule=rule, n_colors=n_colors or 3, seed=seed, start=start
            )
    except GraphInputError as exc:
        # the constructions name their Python parameters: say the flags instead
        names = (("`n_nodes`", "--nodes"), ("n_nodes=", "--nodes "), ("n_colors=", "--colors "))
        raise say_flags(exc, names) from None
    write_graph(con.network, args.out)
    notes = list(dict.fromkeys([*(start.notes if start is not None else ()), *con.notes]))
    if args.json:
        d = con.to_dict()
        d["out"] = args.out
        d["notes"] = notes
        d["seed"] = seed
        print_json(d)
    else:
        print(
            f"grew {con.network.n} nodes, {con.network.n_edges} edges, "
            f"guaranteed {tgt.describe() if con.guarantee is None else con.guarantee.describe()}; written to {args.out}"
        )
        print(f"  {seed_line(seed, drawn)}")
        for note in notes:
            print(f"  {note}")
    return 0

"""``rescon augment``: the fewest edges to add for a classic robustness target.

The "edges" side of the paper's Figure 4 comparison (edges versus colors). Exit codes:
0 = an augmentation was found; 1 = impossible (even the complete graph misses the target;
``"feasible": false``) or undecided; 2 = bad input.
"""

from __future__ import annotations

import argparse

from rescon.cli._common import (
    add_graph_input_args,
    check_distinct_paths,
    check_graph_out,
    check_time_limit_flag,
    load_graph,
    print_json,
    write_result_graph,
)

EPILOG = """\
targets (classic notions): rs=R,S  r=R  F_total=F (= rs=F+1,F+1)  F_local=F (= r=2F+1)

examples:
  rescon augment g.graphml --target rs=4,4 --json
  rescon augment g.graphml --target F_total=2 --out denser.graphml
compare with: rescon design g.graphml --colors 3 --target rs=4,4

--out: the augmented graph is written when one was found, and also when the search was
undecided (the edges tried, not verified to meet the target; exit code 1 then); nothing is
written when the target is impossible. JSON "out" names the file written, or is null.

exit codes: 0 found, 1 impossible or undecided, 2 bad input."""


def register(subparsers) -> None:
    """Add the ``augment`` subcommand."""
    p = subparsers.add_parser(
        "augment",
        help="fewest edges to add so that a graph meets a classic robustness target",
        description="Minimum edge augmentation for classic (r,s)-, r-robustness or F_total: "
        "exact (CEGAR CP-SAT with the exact engine) for small graphs, greedy beyond.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_graph_input_args(
        p, colors_help="colors file (JSON node -> color, or CSV): kept in the --out graph"
    )
    p.add_argument("--target", required=True, help="rs=R,S, r=R, F_total=F or F_local=F (classic)")
    p.add_argument(
        "--method",
        default="auto",
        choices=("auto", "exact", "heuristic"),
        help="search (default: auto = exact up to 16 nodes, else greedy)",
    )
    p.add_argument(
        "--time-limit",
        type=float,
        metavar="SEC",
        help="seconds for the search (exact can take minutes on sparse graphs past about 10 "
        "nodes); past it, the best augmentation found so far is reported as not proven "
        "minimal (default: no limit for the exact search, 60 s for greedy; inf: no limit)",
    )
    p.add_argument("--out", metavar="FILE", help="write the augmented graph here")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def run(args) -> int:
    """Run ``rescon augment``."""
    from rescon.design import min_edge_augmentation
    from rescon.errors import GraphInputError

    check_time_limit_flag(args.time_limit)
    dropped = []
    try:
        net = load_graph(args)
    except GraphInputError as exc:
        if args.colors is not None:
            raise
        # colors play no part in a classic target: a file whose colors cannot be read
        # (some node without one) is augmented without them, and says so
        net = load_graph(args, colors=False)
        dropped.append(f"the file's colors are not kept ({exc})")
    # before the search; the augmented graph keeps the input's colors
    check_distinct_paths({"FILE": args.file, "--colors": args.colors}, {"--out": args.out})
    check_graph_out(args.out, colored=net.n_colors > 1, network=net)
    res = min_edge_augmentation(net, args.target, method=args.method, time_limit=args.time_limit)
    out = write_result_graph(res, args)
    notes = list(dict.fromkeys([*net.notes, *dropped, *res.notes]))
    if args.json:
        out["notes"] = notes
        print_json(out)
    elif res.feasible is False:
        print(f"impossible: {res.reason}")
    else:
        head = "add" if res.feasible else "undecided: the checks ran out of time; tried adding"
        print(
            f"{head} {res.k} edge(s) ({res.method}; proven minimum: {res.proven_optimal}, "
            f"{res.seconds:.2f} s)"
        )
        arrow = "->" if net.directed else "--"
        for u, v in res.added_edges:
            print(f"  {u} {arrow} {v}")
        if out["out"] is not None:
            unverified = "" if res.feasible else " (not verified to meet the target)"
            print(f"  written to {out['out']}{unverified}")
    if notes and not args.json:
        print("notes: " + "; ".join(notes))
    # an augmentation not proven to meet the target is not a success
    return 0 if res.feasible else 1
